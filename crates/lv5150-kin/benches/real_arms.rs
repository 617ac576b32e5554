//! Real URDFs of `../shared/robots/` (read in place): loading, and `ik` on an exact file and
//! on a file the family fits only within the tolerance (refined on the file's chain), with
//! the Lab-Volt preset's `ik` as the in-run baseline. Skips the arms whose files are absent.
//!
//! `family_ik_batch_10k`: `ik_batch` of 10,000 poses on 2 threads for the Lab-Volt (the
//! in-run baseline), a family member with a mount, a tool, offsets and signs, and the three
//! real files (wx250 and youBot exact members of the family; the SO-101 refined on its chain).

#![allow(
    clippy::unwrap_used,
    reason = "a benchmark set up wrongly should stop loudly"
)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::batch::POSE_LEN;
use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Direction, IkOptions, Joints};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

const ROBOTS: [(&str, &str); 3] = [
    ("wx250", "wx250/wx250.urdf"),
    ("youbot", "youbot_arm/youbot_arm.urdf"),
    ("so101", "so101/so101.urdf"),
];

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/robots")
}

/// Deterministic configurations spread over the joint limits.
fn configurations(arm: &Arm, n: usize) -> Vec<Joints> {
    let mut state: u64 = 0x5150_5150;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let span = |lo: f64, hi: f64| {
        if lo.is_finite() && hi.is_finite() {
            (lo, hi)
        } else {
            (-3.0, 3.0)
        }
    };
    (0..n)
        .map(|_| {
            Joints::from_fn(|i, _| {
                let (lo, hi) = span(arm.joints()[i].lower, arm.joints()[i].upper);
                lo + (hi - lo) * next()
            })
        })
        .collect()
}

fn bench_ik(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    arm: &Arm,
) {
    let qs = configurations(arm, 1024);
    let targets: Vec<_> = qs.iter().map(|q| arm.fk(q)).collect();
    let home = arm.home();
    let mut i = 0;
    g.bench_function(format!("ik/{name}"), |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            arm.ik(black_box(&targets[i]), &home)
        });
    });
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("real_arms");
    bench_ik(&mut g, "lab_volt_baseline", &Arm::lab_volt_5150());
    for (name, rel) in ROBOTS {
        let path = robots().join(rel);
        let Ok(model) = load_urdf(&path, &UrdfOptions::default()) else {
            eprintln!("{} not found or not loadable: skipped", path.display());
            continue;
        };
        g.bench_function(format!("load/{name}"), |b| {
            b.iter(|| load_urdf(black_box(&path), &UrdfOptions::default()));
        });
        bench_ik(&mut g, name, &model.arm);
    }
    g.finish();
}

/// The Lab-Volt's DH model with everything the family allows on top: a mount turned and
/// shifted, a tool 120 mm out and turned about the roll axis, an offset and a sign on every
/// joint (built with the public `ArmSpec` API).
fn dressed_family_member() -> Arm {
    let mut spec = Arm::lab_volt_5150().spec().clone();
    spec.name = "dressed".into();
    spec.mount = Isometry3::from_parts(
        Translation3::new(0.1, -0.05, 0.3),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.2, 0.7)),
    );
    spec.tool = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.12),
        UnitQuaternion::from_scaled_axis(Vector3::z() * 0.4),
    );
    for (i, j) in spec.joints.iter_mut().enumerate() {
        j.offset = 0.1 * (i as f64 + 1.0);
        if i % 2 == 1 {
            j.direction = Direction::Negative;
        }
    }
    Arm::new(spec).unwrap()
}

fn bench_ik_batch(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    pool: &rayon::ThreadPool,
    name: &str,
    arm: &Arm,
) {
    let n = 10_000;
    let q: Vec<f64> = configurations(arm, n)
        .iter()
        .flat_map(|q| q.iter().copied())
        .collect();
    let mut targets = vec![0.0; n * POSE_LEN];
    arm.fk_batch(&q, &mut targets).unwrap();
    let home = arm.home();
    let (mut out, mut ok) = (vec![0.0; n * 5], vec![false; n]);
    g.bench_function(format!("ik_batch_2_threads/{name}"), |b| {
        b.iter(|| {
            pool.install(|| {
                arm.ik_batch(
                    black_box(&targets),
                    home.as_slice(),
                    IkOptions::default(),
                    &mut out,
                    &mut ok,
                )
            })
        });
    });
}

fn family(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut g = c.benchmark_group("family_ik_batch_10k");
    g.sample_size(20);
    bench_ik_batch(&mut g, &pool, "lab_volt_baseline", &Arm::lab_volt_5150());
    bench_ik_batch(&mut g, &pool, "dressed", &dressed_family_member());
    for (name, rel) in ROBOTS {
        let path = robots().join(rel);
        let Ok(model) = load_urdf(&path, &UrdfOptions::default()) else {
            eprintln!("{} not found or not loadable: skipped", path.display());
            continue;
        };
        bench_ik_batch(&mut g, &pool, name, &model.arm);
    }
    g.finish();
}

criterion_group!(benches, bench, family);
criterion_main!(benches);
