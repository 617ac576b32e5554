//! Collision checks on the Lab-Volt asset (primitive shapes), and IK with and without them.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, CollisionModel, IkOptions, Joints};

fn configurations(arm: &Arm, n: usize) -> Vec<Joints> {
    let mut state: u64 = 0x0bad_cafe;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    (0..n)
        .map(|_| Joints::from_fn(|i, _| lo[i] + (hi[i] - lo[i]) * next()))
        .collect()
}

fn bench(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/lv5150/lv5150.urdf"
    );
    let Ok(model) = load_urdf(path, &UrdfOptions::default()) else {
        eprintln!("cannot load {path}");
        return;
    };
    let Ok(collision) = CollisionModel::from_urdf(&model, true) else {
        eprintln!("cannot build the collision model");
        return;
    };
    let arm = model.arm.with_collision(collision);
    let Some(checker) = arm.collision() else {
        return;
    };
    // Configurations that IK reaches without collision, so that `check` does its full work
    // (a colliding configuration can stop early).
    let qs: Vec<Joints> = configurations(&arm, 4096)
        .into_iter()
        .filter(|q| !checker.collides(&arm, q))
        .take(1024)
        .collect();
    let targets: Vec<_> = qs.iter().map(|q| arm.fk(q)).collect();
    let n = qs.len();
    let home = arm.home();

    let mut g = c.benchmark_group("collision");
    let mut i = 0;
    g.bench_function("check", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            checker.check(&arm, black_box(&qs[i]))
        });
    });
    g.bench_function("clearance", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            checker.clearance(&arm, black_box(&qs[i]))
        });
    });
    g.bench_function("ik_without_collision", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            arm.ik_with(
                black_box(&targets[i]),
                &home,
                IkOptions {
                    check_collisions: false,
                },
            )
        });
    });
    g.bench_function("ik_with_collision", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            arm.ik(black_box(&targets[i]), &home)
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
