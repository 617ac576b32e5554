//! Random round trips, for the worst residual over many: a configuration uniform within the
//! Lab-Volt's limits → FK → `ik_candidates` and `ik` from another random configuration → the
//! original must be among the solutions, and every solution must reproduce the target.
//!
//! ```text
//! cargo run --release -p lv5150-kin --example round_trips [COUNT] [SEED]
//! ```
//!
//! COUNT defaults to 10^7. Residuals are measured by the reference DH product, independent
//! of the closed form the solver uses. Not part of the test run: in release mode it takes
//! about half a minute per 10^7 on one core.

use std::f64::consts::{PI, TAU};
use std::time::Instant;

use lv5150_kin::{Arm, Joints, reference};
use nalgebra::Matrix3;

/// splitmix64: a small seeded generator, so that a run can be repeated.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        u
    }
    fn within(&mut self, arm: &Arm) -> Joints {
        let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
        Joints::from_fn(|i, _| lo[i] + (hi[i] - lo[i]) * self.unit())
    }
}

fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    2.0 * ((a - b).norm() / (2.0 * std::f64::consts::SQRT_2))
        .min(1.0)
        .asin()
}

/// Largest per-joint distance modulo 2π.
fn distance_mod_2pi(a: &Joints, b: &Joints) -> f64 {
    (0..5)
        .map(|i| {
            let d = (a[i] - b[i]).rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, f64::max)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let count: u64 = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(5150);
    let arm = Arm::lab_volt_5150();
    let mut rng = Rng(seed);
    let (mut worst_p, mut worst_r, mut worst_q) = (0.0f64, 0.0f64, 0.0f64);
    let mut worst_case = None;
    let (mut unreachable, mut missing) = (0u64, 0u64);
    let start = Instant::now();
    for n in 0..count {
        let q = rng.within(&arm);
        let current = rng.within(&arm);
        let target = arm.fk(&q);
        let t = target.to_homogeneous();
        let tp = t.fixed_view::<3, 1>(0, 3).into_owned();
        let tr = t.fixed_view::<3, 3>(0, 0).into_owned();
        let Ok(all) = arm.ik_candidates(&target, &current) else {
            unreachable += 1;
            continue;
        };
        let mut nearest = f64::INFINITY;
        for c in all.solutions() {
            let Some(qc) = c.q else { continue };
            let m = reference::fk_dh_product(&arm, &qc);
            let dp = (m.fixed_view::<3, 1>(0, 3) - tp).norm();
            let dr = rotation_angle(&m.fixed_view::<3, 3>(0, 0).into_owned(), &tr);
            if dp > worst_p || dr > worst_r {
                worst_case = Some((n, q, qc));
            }
            worst_p = worst_p.max(dp);
            worst_r = worst_r.max(dr);
            nearest = nearest.min(distance_mod_2pi(&qc, &q));
        }
        worst_q = worst_q.max(if nearest.is_finite() { nearest } else { PI });
        if nearest > 1e-6 {
            missing += 1;
            if missing <= 5 {
                eprintln!("round trip {n}: {q:?} not among the solutions (nearest {nearest:e})");
            }
        }
        if let Err(e) = arm.ik(&target, &current) {
            unreachable += 1;
            if unreachable <= 5 {
                eprintln!("round trip {n}: FK of {q:?} reported unreachable: {e}");
            }
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!("round trips: {count} (seed {seed}) in {secs:.1} s");
    println!("worst position residual: {worst_p:.3e} m");
    println!("worst rotation residual: {worst_r:.3e} rad");
    println!("worst distance of the original from the nearest solution: {worst_q:.3e} rad");
    println!(
        "unreachable: {unreachable}; original not among the solutions (> 1e-6 rad): {missing}"
    );
    if let Some((n, q, qc)) = worst_case {
        println!("worst residual at round trip {n}: q = {q:?}, solution = {qc:?}");
    }
    if unreachable > 0 || missing > 0 {
        std::process::exit(1);
    }
}
