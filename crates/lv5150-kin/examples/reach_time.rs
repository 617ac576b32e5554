//! Times the Lab-Volt's reachability map (10 mm, 36 pitches by default) on 1 and 2 threads:
//! the scalar per-pitch path (the in-run baseline), then the map on the baseline SIMD build
//! and on the one [`lv5150_kin::batch::simd_level`] detects, with a checksum of the fractions of each
//! (equal: the same fractions to the bit).
//! `cargo run --release -p lv5150-kin --example reach_time -- 0.01 36 [scalar|sse2|map]`

#![allow(
    clippy::unwrap_used,
    reason = "an example set up wrongly should stop loudly"
)]

use std::time::Instant;

use lv5150_kin::Arm;
use lv5150_kin::batch::{force_baseline_simd, simd_level};

fn main() {
    let mut args = std::env::args().skip(1);
    let resolution: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(0.01);
    let pitches: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(36);
    // One path only (for a profiler).
    let only = args.next();
    let arm = Arm::lab_volt_5150();
    println!("detected: {:?}", simd_level());
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for path in ["scalar", "sse2", "map"] {
            if only.as_deref().is_some_and(|o| o != path) {
                continue;
            }
            force_baseline_simd(path == "sse2");
            let start = Instant::now();
            let map = pool
                .install(|| {
                    if path == "scalar" {
                        arm.reachability_map_scalar(resolution, pitches, None)
                    } else {
                        arm.reachability_map(resolution, pitches, false, None)
                    }
                })
                .unwrap();
            let seconds = start.elapsed().as_secs_f64();
            let checksum = map.fractions.iter().fold(0u64, |h, f| {
                (h ^ u64::from(f.to_bits())).wrapping_mul(0x100_0000_01b3)
            });
            let reachable = map.fractions.iter().filter(|&&f| f > 0.0).count();
            println!(
                "{path} ({:?}), {threads} thread(s): {seconds:.2} s, {:?} voxels ({} solves), {reachable} reachable, checksum {checksum:016x}",
                simd_level(),
                map.shape,
                map.fractions.len() * pitches
            );
        }
    }
}
