//! Batch FK and IK against a loop of `fk_matrix` / `ik` (the in-run baseline), on 1 and 2
//! threads, each on the baseline SIMD build (`sse2`) and on the one detected at run time
//! (`avx2` on a CPU with AVX2 and FMA), and the Lab-Volt's reachability map at 10 mm × 36
//! pitches against the scalar per-pitch path.

#![allow(
    clippy::unwrap_used,
    reason = "a benchmark set up wrongly should stop loudly"
)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::batch::{POSE_LEN, SimdLevel, force_baseline_simd, simd_level};
use lv5150_kin::{Arm, IkOptions, Joints};

/// The SIMD builds to compare: the baseline, and the detected one when it differs.
fn levels() -> Vec<(&'static str, bool)> {
    let mut v = vec![("sse2", true)];
    if simd_level() == SimdLevel::Avx2Fma {
        v.push(("avx2", false));
    }
    v
}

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

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn batch(c: &mut Criterion) {
    let arm = Arm::lab_volt_5150();
    let n = 10_000;
    let qs = configurations(&arm, n);
    let q: Vec<f64> = qs.iter().flat_map(|q| q.iter().copied()).collect();
    let mut targets = vec![0.0; n * POSE_LEN];
    arm.fk_batch(&q, &mut targets).unwrap();
    let matrices: Vec<_> = qs.iter().map(|q| arm.fk_matrix(q)).collect();
    let home = arm.home();
    let (mut out, mut ok) = (vec![0.0; n * 5], vec![false; n]);

    let mut poses = vec![0.0; n * POSE_LEN];
    let mut g = c.benchmark_group("fk_10k");
    g.sample_size(30);
    g.bench_function("fk_matrix_loop_baseline", |b| {
        b.iter(|| {
            for (q, o) in qs.iter().zip(poses.chunks_exact_mut(POSE_LEN)) {
                let m = arm.fk_matrix(black_box(q));
                for r in 0..4 {
                    for c in 0..4 {
                        o[4 * r + c] = m[(r, c)];
                    }
                }
            }
        });
    });
    for threads in [1, 2] {
        let p = pool(threads);
        for (level, baseline) in levels() {
            force_baseline_simd(baseline);
            g.bench_function(format!("fk_batch_{level}_{threads}_threads"), |b| {
                b.iter(|| p.install(|| arm.fk_batch(black_box(&q), &mut poses)));
            });
        }
    }
    force_baseline_simd(false);
    g.finish();

    let mut g = c.benchmark_group("batch_10k");
    g.sample_size(20);
    g.bench_function("ik_loop_baseline", |b| {
        b.iter(|| {
            matrices
                .iter()
                .filter(|t| arm.ik(black_box(*t), &home).is_ok())
                .count()
        });
    });
    for threads in [1, 2] {
        let p = pool(threads);
        for (level, baseline) in levels() {
            force_baseline_simd(baseline);
            g.bench_function(format!("ik_batch_{level}_{threads}_threads"), |b| {
                b.iter(|| {
                    p.install(|| {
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
    }
    force_baseline_simd(false);
    g.finish();
}

fn reach(c: &mut Criterion) {
    let arm = Arm::lab_volt_5150();
    let mut g = c.benchmark_group("reach_lab_volt");
    g.sample_size(10);
    for threads in [1, 2] {
        let p = pool(threads);
        g.bench_function(
            format!("scalar_per_pitch_10mm_36_pitches_{threads}_threads"),
            |b| {
                b.iter(|| p.install(|| arm.reachability_map_scalar(0.01, 36, None)));
            },
        );
        for (level, baseline) in levels() {
            force_baseline_simd(baseline);
            g.bench_function(
                format!("map_{level}_10mm_36_pitches_{threads}_threads"),
                |b| {
                    b.iter(|| p.install(|| arm.reachability_map(0.01, 36, false, None)));
                },
            );
        }
    }
    force_baseline_simd(false);
    g.finish();
}

criterion_group!(benches, batch, reach);
criterion_main!(benches);
