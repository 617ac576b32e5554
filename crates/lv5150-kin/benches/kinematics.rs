//! FK, IK and selection on the Lab-Volt 5150, with the plain DH product as the in-run baseline.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::{Arm, Joints, reference};

/// Deterministic configurations spread over the joint limits (splitmix64).
fn configurations(arm: &Arm, n: usize) -> Vec<Joints> {
    let mut state: u64 = 0x5150_5150;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    (0..n)
        .map(|_| Joints::from_fn(|i, _| lo[i] + (hi[i] - lo[i]) * next()))
        .collect()
}

fn bench(c: &mut Criterion) {
    let arm = Arm::lab_volt_5150();
    let qs = configurations(&arm, 1024);
    let targets: Vec<_> = qs.iter().map(|q| arm.fk(q)).collect();
    let home = arm.home();

    let mut g = c.benchmark_group("lab_volt");
    let mut i = 0;
    g.bench_function("fk_dh_product_baseline", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            reference::fk_dh_product(&arm, black_box(&qs[i]))
        });
    });
    g.bench_function("fk", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            arm.fk(black_box(&qs[i]))
        });
    });
    g.bench_function("fk_frame", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            arm.fk_frame(black_box(&qs[i]))
        });
    });
    g.bench_function("ik_candidates", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            arm.ik_candidates(black_box(&targets[i]), &home)
        });
    });
    g.bench_function("ik", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            arm.ik(black_box(&targets[i]), &home)
        });
    });
    g.bench_function("jacobian", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            arm.jacobian(black_box(&qs[i]))
        });
    });
    g.finish();

    // The benchmark of the motion issue: a 400 mm line sampled every 0.4 mm, 1,000 IK
    // solves with continuity (and midpoint checks).
    let down =
        |x_mm: f64, y_mm: f64| lv5150_kin::Xyzpr::from_mm_deg([x_mm, y_mm, 80.0], -90.0, 0.0);
    if let Ok(start) = arm.ik_xyzpr(&down(200.0, -200.0), &home) {
        let start = start.q;
        if let Ok(goal) = arm.pose_from_xyzpr(&down(200.0, 200.0), &start) {
            let options = lv5150_kin::CartesianOptions {
                step: 0.4e-3,
                ..lv5150_kin::CartesianOptions::default()
            };
            c.bench_function("plan_line_400mm_1000_samples", |b| {
                b.iter(|| arm.plan_line(black_box(&start), &goal, &options));
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
