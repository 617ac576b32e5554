//! Teleoperation streams for the tracker's tests and benchmarks: targets at 60 Hz, made
//! deterministically (a fixed seed), from joint paths and from a phone-like 6-D pose.

#![allow(dead_code, reason = "each user takes the streams it needs")]

use std::f64::consts::PI;

use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Joints};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The Lab-Volt and the shared robots that load (`../shared/robots` beside the checkout).
pub fn robots() -> Vec<Arm> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/robots");
    let mut arms = vec![Arm::lab_volt_5150()];
    for rel in [
        "so101/so101.urdf",
        "wx250/wx250.urdf",
        "youbot_arm/youbot_arm.urdf",
    ] {
        match load_urdf(dir.join(rel), &UrdfOptions::default()) {
            Ok(m) => arms.push(m.arm),
            Err(e) => eprintln!("{rel}: {e} (skipped)"),
        }
    }
    arms
}

/// The tick of every stream (s).
pub const DT: f64 = 1.0 / 60.0;

/// A small deterministic generator (xorshift64*), so the streams need no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// The finite limits of joint `i`, a span of at most a turn about the middle.
fn span(arm: &Arm, i: usize) -> (f64, f64) {
    let j = &arm.joints()[i];
    let lo = if j.lower.is_finite() { j.lower } else { -3.0 };
    let hi = if j.upper.is_finite() { j.upper } else { 3.0 };
    let mid = 0.5 * (lo + hi);
    let half = (0.5 * (hi - lo)).min(3.0);
    (mid - half, mid + half)
}

/// The elbow's limits on one side of the stretched and folded arm (0.3 rad clear of both), the
/// side with more room: a path there stays on one elbow branch.
fn elbow_span(arm: &Arm) -> (f64, f64) {
    let j = &arm.joints()[2];
    let (lo, hi) = span(arm, 2);
    let sides = [(0.3, PI - 0.3), (-PI + 0.3, -0.3)].map(|(a, b): (f64, f64)| {
        let (qa, qb) = (j.q_of_theta(a), j.q_of_theta(b));
        let (qa, qb) = (qa.min(qb), qa.max(qb));
        // The turn of the interval nearest the limits' middle.
        let mid = 0.5 * (lo + hi);
        let k = ((mid - 0.5 * (qa + qb)) / (2.0 * PI)).round() * 2.0 * PI;
        ((qa + k).max(lo), (qb + k).min(hi))
    });
    let room = |s: &(f64, f64)| s.1 - s.0;
    if room(&sides[0]) >= room(&sides[1]) {
        sides[0]
    } else {
        sides[1]
    }
}

/// A smooth joint path inside the limits (sums of slow sines, `fraction` of each joint's
/// half range about its middle) and its poses: the reachable stream. Returns the joints too.
pub fn smooth(
    arm: &Arm,
    ticks: usize,
    fraction: f64,
    seed: u64,
) -> (Vec<Joints>, Vec<Isometry3<f64>>) {
    let mut rng = Rng::new(seed);
    let waves: Vec<(f64, f64, f64)> = (0..5)
        .map(|_| {
            (
                rng.range(0.15, 0.5),
                rng.range(0.0, std::f64::consts::TAU),
                rng.range(0.5, 1.0),
            )
        })
        .collect();
    let spans: Vec<(f64, f64)> = (0..5)
        .map(|i| {
            if i == 2 {
                elbow_span(arm)
            } else {
                span(arm, i)
            }
        })
        .collect();
    let qs: Vec<Joints> = (0..ticks)
        .map(|k| {
            let t = k as f64 * DT;
            Joints::from_fn(|i, _| {
                let (lo, hi) = spans[i];
                let (w, p, a) = waves[i];
                0.5 * (lo + hi) + fraction * a * 0.5 * (hi - lo) * (w * t + p).sin()
            })
        })
        .collect();
    let poses = qs.iter().map(|q| arm.fk(q)).collect();
    (qs, poses)
}

/// A phone-like 6-D pose: the position drifts on a slow Lissajous figure that leaves the
/// workspace (out to 1.4 times the reach) and comes back, the orientation turns slowly about
/// all three axes (almost never one a 5-DOF arm can take).
pub fn phone(arm: &Arm, ticks: usize, seed: u64) -> Vec<Isometry3<f64>> {
    let mut rng = Rng::new(seed);
    let home = arm.fk(&arm.home());
    let reach = arm.dh().a2 + arm.dh().a3 + arm.dh().d5.abs() + arm.dh().a4.abs();
    let centre = home.translation.vector;
    let (wx, wy, wz) = (
        rng.range(0.2, 0.4),
        rng.range(0.15, 0.3),
        rng.range(0.1, 0.25),
    );
    (0..ticks)
        .map(|k| {
            let t = k as f64 * DT;
            let p = centre
                + Vector3::new(
                    0.9 * reach * (wx * t).sin(),
                    0.9 * reach * (wy * t + 1.0).sin(),
                    0.5 * reach * (wz * t + 2.0).sin(),
                );
            let turn = UnitQuaternion::from_euler_angles(
                0.6 * (0.31 * t).sin(),
                0.8 * (0.23 * t + 0.5).sin(),
                1.5 * (0.17 * t).sin(),
            );
            Isometry3::from_parts(Translation3::from(p), turn * home.rotation)
        })
        .collect()
}

/// `stream` with one-tick glitches: about every 90 ticks, one target moved by 10–20 cm in a
/// random direction.
pub fn glitched(stream: &[Isometry3<f64>], seed: u64) -> Vec<Isometry3<f64>> {
    let mut rng = Rng::new(seed);
    stream
        .iter()
        .enumerate()
        .map(|(k, pose)| {
            if k % 90 == 45 {
                let dir = Vector3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
                let jump = dir.normalize() * rng.range(0.1, 0.2);
                Isometry3::from_parts(
                    Translation3::from(pose.translation.vector + jump),
                    pose.rotation,
                )
            } else {
                *pose
            }
        })
        .collect()
}
