//! Solves many poses in a loop: a workload for profilers (`valgrind --tool=callgrind`).
//! `cargo run --release -p lv5150-kin --example ik_loop -- 100000`

use lv5150_kin::{Arm, Joints};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let arm = Arm::lab_volt_5150();
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let mut seed = 1u64;
    let mut solved = 0usize;
    for _ in 0..n {
        let q = Joints::from_fn(|i, _| {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo[i] + (hi[i] - lo[i]) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        });
        if arm.ik(&arm.fk(&q), &arm.home()).is_ok() {
            solved += 1;
        }
    }
    println!("{solved} of {n} solved");
}
