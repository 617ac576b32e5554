//! Arbitrary f64 bit patterns for the target and the current configuration into
//! `ik_candidates` / `ik`: no panic; every reported solution reproduces the target within
//! 1e-9 by the reference DH product; FK of a configuration within the limits is never
//! reported unreachable.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use lv5150_fuzz::{
    Current, JointPick, arm, check_candidates, check_solution, config_within, round_trip,
};
use lv5150_kin::{Target, Xyzpr};
use nalgebra::{Isometry3, Matrix4, Quaternion, Translation3, UnitQuaternion, Vector3};

#[derive(Arbitrary, Debug)]
enum Pose {
    /// A 4×4 homogeneous matrix, any bits (the last row forced to 0 0 0 1 unless `raw_last`).
    Matrix { m: [u64; 16], raw_last: bool },
    /// Translation and quaternion, any bits; the quaternion normalised when it can be.
    Quat { t: [u64; 3], q: [u64; 4] },
    /// A task-space pose, any bits.
    Xyzpr { p: [u64; 3], pitch: u64, roll: u64 },
    /// FK of a configuration within the limits, its position moved by `d·10^-e`.
    Near {
        q: [JointPick; 5],
        d: [i8; 3],
        e: u8,
    },
}

#[derive(Arbitrary, Debug)]
struct Input {
    arm: u8,
    pose: Pose,
    current: Current,
    /// A configuration within the limits for the round trip.
    q: [JointPick; 5],
}

fn solve(arm: &lv5150_kin::Arm, target: &impl Target, current: &lv5150_kin::Joints) {
    let Ok(frame) = target.to_frame() else {
        assert!(arm.ik_candidates(target, current).is_err());
        assert!(arm.ik(target, current).is_err());
        return;
    };
    if let Ok(all) = arm.ik_candidates(target, current) {
        check_candidates(arm, &all, &frame);
        let _ = all.failure();
    }
    if let Ok(s) = arm.ik(target, current) {
        check_solution(arm, &s, &frame);
    }
    let _ = arm.nearest_reachable(target);
    if let Ok((s, reached, _)) = arm.ik_nearest(target, current) {
        check_solution(arm, &s, &reached.to_frame().unwrap_or(frame));
    }
}

fuzz_target!(|input: Input| {
    let arm = arm(input.arm);
    let current = input.current.get(arm);
    match input.pose {
        Pose::Matrix { m, raw_last } => {
            let mut t = Matrix4::from_fn(|r, c| f64::from_bits(m[r * 4 + c]));
            if !raw_last {
                t.set_row(3, &nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0));
            }
            solve(arm, &t, &current);
        }
        Pose::Quat { t, q } => {
            let q = Quaternion::new(
                f64::from_bits(q[0]),
                f64::from_bits(q[1]),
                f64::from_bits(q[2]),
                f64::from_bits(q[3]),
            );
            let n = q.norm();
            let q = if n.is_finite() && n > 0.0 { q / n } else { q };
            let iso = Isometry3::from_parts(
                Translation3::new(
                    f64::from_bits(t[0]),
                    f64::from_bits(t[1]),
                    f64::from_bits(t[2]),
                ),
                UnitQuaternion::new_unchecked(q),
            );
            solve(arm, &iso, &current);
        }
        Pose::Xyzpr { p, pitch, roll } => {
            let x = Xyzpr::new(
                Vector3::from_fn(|i, _| f64::from_bits(p[i])),
                f64::from_bits(pitch),
                f64::from_bits(roll),
            );
            if let (Ok(s), Ok(frame)) = (
                arm.ik_xyzpr(&x, &current),
                arm.pose_from_xyzpr(&x, &current),
            ) {
                let frame = frame.to_frame().unwrap_or_else(|_| arm.fk_frame(&s.q));
                check_solution(arm, &s, &frame);
            }
        }
        Pose::Near { q, d, e } => {
            let q = config_within(arm, &q);
            let mut t = arm.fk_frame(&q);
            let scale = 10f64.powi(-i32::from(e % 16));
            t.translation.vector +=
                Vector3::new(f64::from(d[0]), f64::from(d[1]), f64::from(d[2])) * scale;
            solve(arm, &t, &current);
        }
    }
    let q = config_within(arm, &input.q);
    round_trip(arm, &q, &current, true);
});
