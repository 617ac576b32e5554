//! Helpers shared by the tests: independent residuals, random family members.

use lv5150_kin::{Arm, ArmSpec, DhParams, Direction, Joint, Joints, MotionLimits, reference};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Position and rotation residual between FK (by the plain DH product) and a target.
pub fn residual(arm: &Arm, q: &Joints, target: &Isometry3<f64>) -> (f64, f64) {
    let m = reference::fk_dh_product(arm, q);
    let t = target.to_homogeneous();
    let dp = (m.fixed_view::<3, 1>(0, 3) - t.fixed_view::<3, 1>(0, 3)).norm();
    let r = m.fixed_view::<3, 3>(0, 0).transpose() * t.fixed_view::<3, 3>(0, 0);
    let angle = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    // acos is coarse near 0; use the skew part there.
    let skew = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let angle = if angle < 1e-3 {
        (skew.norm() / 2.0).asin()
    } else {
        angle
    };
    (dp, angle)
}

/// Whether two joint vectors are equal modulo 2π per joint.
pub fn same_mod_2pi(a: &Joints, b: &Joints, tol: f64) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| {
        let d = (x - y).rem_euclid(std::f64::consts::TAU);
        d < tol || std::f64::consts::TAU - d < tol
    })
}

/// A uniformly random configuration within the limits of `arm`.
pub fn config_within(arm: &Arm) -> impl Strategy<Value = Joints> + use<> {
    let lo = arm.lower_limits();
    let hi = arm.upper_limits();
    let ranges: Vec<_> = (0..5)
        .map(|i| {
            let (l, h) = (
                lo[i].max(-3.0 * std::f64::consts::PI),
                hi[i].min(3.0 * std::f64::consts::PI),
            );
            l..h
        })
        .collect();
    ranges.prop_map(Joints::from_iterator)
}

/// A random member of the family: lengths, offsets a1 and a4, joint offsets and directions,
/// a mount and a tool transform, unlimited joints (so every branch is kept).
pub fn family_member() -> impl Strategy<Value = Arm> {
    (
        (
            0.0..0.5f64,
            -0.1..0.1f64,
            0.05..0.5f64,
            0.05..0.5f64,
            -0.05..0.05f64,
            0.0..0.3f64,
        ),
        prop::array::uniform5(-3.0..3.0f64),
        prop::array::uniform5(any::<bool>()),
        (
            prop::array::uniform3(-0.5..0.5f64),
            prop::array::uniform3(-3.0..3.0f64),
        ),
        (-0.05..0.05f64, -3.0..3.0f64),
    )
        .prop_map(
            |((d1, a1, a2, a3, a4, d5), offsets, dirs, (mt, mr), (tz, troll))| {
                let joints = std::array::from_fn(|i| Joint {
                    name: format!("j{i}"),
                    offset: offsets[i],
                    direction: if dirs[i] {
                        Direction::Positive
                    } else {
                        Direction::Negative
                    },
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    weight: 1.0 + i as f64 * 0.1,
                });
                let spec = ArmSpec {
                    name: "random".into(),
                    dh: DhParams {
                        d1,
                        a1,
                        a2,
                        a3,
                        a4,
                        d5,
                    },
                    joints,
                    mount: Isometry3::from_parts(
                        Translation3::from(Vector3::from(mt)),
                        UnitQuaternion::from_scaled_axis(Vector3::from(mr)),
                    ),
                    tool: Isometry3::from_parts(
                        Translation3::new(0.0, 0.0, tz),
                        UnitQuaternion::from_scaled_axis(Vector3::z() * troll),
                    ),
                    symmetric_tool: false,
                    home: [0.0; 5],
                    motion: MotionLimits::default(),
                    chain: None,
                };
                Arm::new(spec).expect("valid random arm")
            },
        )
}
