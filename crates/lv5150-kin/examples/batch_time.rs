//! A fixed amount of batch work on one thread, for `perf stat -e cycles:u` (cycles of this
//! process only, so that two builds compare on a loaded machine): `fk` or `ik` batches of
//! 10,000 Lab-Volt poses, `reps` times, on the `sse2` (baseline) or the detected SIMD build.
//! `cargo run --release -p lv5150-kin --example batch_time -- ik avx2 50`

#![allow(
    clippy::unwrap_used,
    reason = "an example set up wrongly should stop loudly"
)]

use std::hint::black_box;
use std::time::Instant;

use lv5150_kin::batch::{POSE_LEN, force_baseline_simd};
use lv5150_kin::{Arm, IkOptions, Joints};

fn main() {
    let mut args = std::env::args().skip(1);
    let phase = args.next().unwrap_or_else(|| "ik".into());
    let level = args.next().unwrap_or_else(|| "avx2".into());
    let reps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(50);
    force_baseline_simd(level == "sse2");
    let arm = Arm::lab_volt_5150();
    let n = 10_000;
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let mut seed = 1u64;
    let q: Vec<f64> = (0..n)
        .flat_map(|_| {
            Joints::from_fn(|i, _| {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                lo[i] + (hi[i] - lo[i]) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
            })
            .iter()
            .copied()
            .collect::<Vec<_>>()
        })
        .collect();
    let mut poses = vec![0.0; n * POSE_LEN];
    arm.fk_batch(&q, &mut poses).unwrap();
    let (mut out, mut ok) = (vec![0.0; n * 5], vec![false; n]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let start = Instant::now();
    pool.install(|| {
        for _ in 0..reps {
            if phase == "fk" {
                arm.fk_batch(black_box(&q), &mut poses).unwrap();
            } else {
                let home = arm.home();
                arm.ik_batch(
                    black_box(&poses),
                    home.as_slice(),
                    IkOptions::default(),
                    &mut out,
                    &mut ok,
                )
                .unwrap();
            }
        }
    });
    let ns = start.elapsed().as_secs_f64() * 1e9 / (reps * n) as f64;
    println!("{phase} {level}: {ns:.1} ns/pose (wall, 1 thread)");
}
