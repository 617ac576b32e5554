//! Real URDFs of `../shared/robots/` (read in place): loading, and `ik` on an exact file and
//! on a file the family fits only within the tolerance (refined on the file's chain), with
//! the Lab-Volt preset's `ik` as the in-run baseline. Skips the arms whose files are absent.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Joints};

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

criterion_group!(benches, bench);
criterion_main!(benches);
