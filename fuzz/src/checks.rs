//! The invariant checks, by the reference DH product.

use std::f64::consts::PI;

use lv5150_kin::limits::{POSITION_TOLERANCE, ROTATION_TOLERANCE};
use lv5150_kin::{Arm, CandidateStatus, Candidates, JointSet, Joints, Solution, reference, urdf};
use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Vector3};

/// Angle between two rotation matrices, precise for small angles.
#[must_use]
pub fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let x = (a - b).norm() / (2.0 * std::f64::consts::SQRT_2);
    2.0 * x.min(1.0).asin()
}

/// Position and rotation residual of `q` against `target` by the plain DH product.
#[must_use]
pub fn residual(arm: &Arm, q: &Joints, target: &IsometryMatrix3<f64>) -> (f64, f64) {
    let m = reference::fk_dh_product(arm, q);
    let p = m.fixed_view::<3, 1>(0, 3).into_owned();
    let r = m.fixed_view::<3, 3>(0, 0).into_owned();
    (
        (p - target.translation.vector).norm(),
        rotation_angle(&r, target.rotation.matrix()),
    )
}

/// What a solution of `target` must reach: the target, or for a half-turned roll of a
/// symmetric tool the target turned by π about its approach.
fn reached_target(target: &IsometryMatrix3<f64>, roll_flipped: bool) -> IsometryMatrix3<f64> {
    if roll_flipped {
        target * Rotation3::from_axis_angle(&Vector3::z_axis(), PI)
    } else {
        *target
    }
}

/// Tolerance of the reference check: the solver's tolerance plus the rounding of two
/// different FK evaluations (closed form against the DH product) at the arm's scale; for a
/// solution with joints clamped onto a limit, the clamp's lever
/// (`LIMIT_CLAMP_TOLERANCE` times the arm's size).
fn tolerances(arm: &Arm, target: &IsometryMatrix3<f64>, clamped: JointSet) -> (f64, f64) {
    let size = arm.scale() + target.translation.vector.norm() + 1.0;
    if !clamped.is_empty() {
        let t = lv5150_kin::limits::LIMIT_CLAMP_TOLERANCE * size;
        return (t, t);
    }
    (
        POSITION_TOLERANCE + 1e-13 * size,
        ROTATION_TOLERANCE + 1e-13,
    )
}

/// The pose the solver solves for `target`: itself, or, when its approach is off the arm's
/// plane by more than the rotation tolerance but no more than `PLANE_TOLERANCE` (rounding at
/// the door), the pose turned into the plane (the solver reports the angle).
fn solved_target(arm: &Arm, target: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
    match arm.nearest_reachable(target) {
        Ok((reachable, angle))
            if angle > lv5150_kin::limits::ROTATION_TOLERANCE
                && angle <= lv5150_kin::limits::PLANE_TOLERANCE =>
        {
            IsometryMatrix3::from_parts(
                reachable.translation,
                reachable.rotation.to_rotation_matrix(),
            )
        }
        _ => *target,
    }
}

/// Every candidate marked `Solution` reproduces `target` (validated; turned into the arm's
/// plane when rounding left it just off) within the tolerance.
pub fn check_candidates(arm: &Arm, all: &Candidates, target: &IsometryMatrix3<f64>) {
    let target = &solved_target(arm, target);
    for c in &all.candidates {
        if c.status == CandidateStatus::Solution {
            let (tp, tr) = tolerances(arm, target, c.clamped);
            let Some(q) = c.q else {
                panic!("solution without joints: {c:?}");
            };
            assert!(q.iter().all(|v| v.is_finite()), "{c:?}");
            assert!(arm.limit_violations(&q).is_empty(), "outside limits: {c:?}");
            let (dp, dr) = residual(arm, &q, &reached_target(target, c.roll_flipped));
            assert!(
                dp <= tp && dr <= tr,
                "candidate {} residual {dp:e} m, {dr:e} rad for {target:?}: {c:?}",
                c.index
            );
        }
    }
}

/// The chosen solution reproduces `target`.
pub fn check_solution(arm: &Arm, s: &Solution, target: &IsometryMatrix3<f64>) {
    let target = &solved_target(arm, target);
    let (tp, tr) = tolerances(arm, target, s.clamped);
    let (dp, dr) = residual(arm, &s.q, &reached_target(target, s.roll_flipped));
    assert!(
        dp <= tp && dr <= tr,
        "solution residual {dp:e} m, {dr:e} rad for {target:?}: {s:?}"
    );
    assert!(arm.limit_violations(&s.q).is_empty(), "{s:?}");
}

/// FK of a configuration within the limits, then IK from `current`: never unreachable, and
/// every solution exact. With `must_solve` false only exactness is checked.
pub fn round_trip(arm: &Arm, q: &Joints, current: &Joints, must_solve: bool) {
    let target = arm.fk_frame(q);
    let Ok(all) = arm.ik_candidates(&target, current) else {
        return; // an invalid current
    };
    check_candidates(arm, &all, &target);
    match arm.ik(&target, current) {
        Ok(s) => check_solution(arm, &s, &target),
        Err(e) => assert!(
            !must_solve,
            "FK of {q:?} (within the limits) reported unreachable from {current:?}: {e}\n{:#?}",
            all.candidates
        ),
    }
}

/// Everything a loaded URDF model offers, with the invariants that must hold: the arm's FK
/// agrees with the URDF chain's at the tool link, and FK of home is solved exactly.
pub fn exercise_model(model: &urdf::UrdfModel) {
    let arm = &model.arm;
    let home = arm.home();
    let values = model.joint_values(&home, &[]);
    let _ = model.chain_fk(&values);
    let links = model.world_from_links(&home, &values);
    let tool = arm.fk(&home);
    if let Some(t) = links.get(model.tool_link) {
        let d = (t.translation.vector - tool.translation.vector).norm();
        let size = arm.scale() + tool.translation.vector.norm() + 1.0;
        assert!(
            d <= 1e-6 * size,
            "URDF chain and arm FK disagree by {d:e} m at the tool link"
        );
    }
    let sane = arm.scale() > 1e-3 && arm.scale() < 1e2;
    round_trip(arm, &home, &home, sane);
}
