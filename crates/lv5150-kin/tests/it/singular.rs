//! Singular and boundary sets: tool point on the base axis, θ5 = ±90°, stretched and folded
//! elbow, targets on the reach boundary, joints at their limits and at ±π.

use std::f64::consts::{FRAC_PI_2, PI};

use lv5150_kin::{Arm, Joints, joints_from_deg};

use crate::common::{residual, same_mod_2pi};

fn unlimited() -> Arm {
    (0..5).fold(Arm::lab_volt_5150(), |a, j| {
        a.with_limits(j, -10.0, 10.0).unwrap()
    })
}

/// The configuration is recovered: among the solutions, and each solution exact.
fn recovers(arm: &Arm, q: &Joints, current: &Joints) {
    let target = arm.fk(q);
    let all = arm.ik_candidates(&target, current).unwrap();
    let mut found = false;
    for c in all.solutions() {
        let qc = c.q.unwrap();
        let (dp, dr) = residual(arm, &qc, &target);
        assert!(
            dp < 1e-9 && dr < 1e-9,
            "{q:?}: candidate {} residual {dp:e} {dr:e}",
            c.index
        );
        let mut alt = *q;
        alt[4] += PI;
        found |= same_mod_2pi(&qc, q, 1e-7) || (c.roll_flipped && same_mod_2pi(&qc, &alt, 1e-7));
    }
    assert!(found, "{q:?} not recovered: {:#?}", all.candidates);
    assert!(arm.ik(&target, current).is_ok());
}

#[test]
fn theta5_at_plus_minus_90_degrees() {
    let arm = Arm::lab_volt_5150();
    for t5 in [-90.0, 90.0] {
        for t234 in [0.0, 30.0, 90.0] {
            let q = joints_from_deg([20.0, 60.0, -80.0, t234 - 60.0 + 80.0, t5]);
            recovers(&arm, &q, &arm.home());
        }
    }
}

#[test]
fn tool_point_on_the_base_axis() {
    let arm = unlimited();
    // Gripper pointing down with the tool point over the base axis: the wrist is on the axis
    // too, so θ1 is free and the current θ1 is kept.
    // Tool on the axis: radial = a2 c2 + a3 c23 + d5 s234 = 0.
    let (t2, t3) = (100f64.to_radians(), -150f64.to_radians());
    let radial = 0.19025 * t2.cos() + 0.19025 * (t2 + t3).cos();
    // Choose θ234 so that d5·s234 = −radial.
    let t234 = (-radial / 0.115).asin();
    let q = Joints::new(0.7, t2, t3, t234 - t2 - t3, 0.3);
    let p = arm.fk(&q).translation.vector;
    assert!(p.xy().norm() < 1e-15, "{p:?}");
    recovers(&arm, &q, &Joints::new(0.7, 1.0, -1.0, 0.0, 0.0));

    // Forearm folded straight down from an upright upper arm: the wrist is on the shoulder
    // axis and the tool point on the base axis, so θ1 and θ2 are both free; the current ones
    // are kept and every solution is exact.
    let q = Joints::new(0.4, FRAC_PI_2, PI, -FRAC_PI_2 - PI, 0.2);
    let target = arm.fk(&q);
    assert!(target.translation.vector.xy().norm() < 1e-12);
    let current = Joints::new(0.5, 1.0, 3.0, -4.0, 0.0);
    let all = arm.ik_candidates(&target, &current).unwrap();
    assert!(all.solutions().count() >= 2);
    for c in all.solutions() {
        let (dp, dr) = residual(&arm, &c.q.unwrap(), &target);
        assert!(dp < 1e-9 && dr < 1e-9, "{c:?}");
    }
    let chosen = arm.ik(&target, &current).unwrap();
    assert!(
        (chosen.q[0] - current[0]).abs() < 1e-12 && (chosen.q[1] - current[1]).abs() < 1e-12,
        "{chosen:?}"
    );
}

#[test]
fn stretched_and_folded_elbow() {
    let arm = unlimited();
    for t3 in [0.0, 1e-9, -1e-9, PI, PI - 1e-9, -PI + 1e-9] {
        let q = Joints::new(0.3, 0.5, t3, 0.2, -0.4);
        let target = arm.fk(&q);
        let all = arm.ik_candidates(&target, &q).unwrap();
        let best = all
            .solutions()
            .map(|c| residual(&arm, &c.q.unwrap(), &target))
            .fold(0.0f64, |m, (a, b)| m.max(a).max(b));
        assert!(best < 1e-9, "θ3 = {t3}: worst residual {best:e}");
        let chosen = arm.ik(&target, &q).unwrap();
        let (dp, dr) = residual(&arm, &chosen.q, &target);
        assert!(dp < 1e-9 && dr < 1e-9);
        // Continuity: the solution near q is q itself, to the precision the singularity allows.
        assert!((chosen.q - q).amax() < 1e-4, "θ3 = {t3}: {:?}", chosen.q);
    }
}

#[test]
fn targets_exactly_on_the_reach_boundary_are_kept() {
    let arm = Arm::lab_volt_5150();
    for t2 in [0.1, 0.5, 1.0, 1.5] {
        let q = Joints::new(-0.3, t2, 0.0, -0.2, 0.1);
        let target = arm.fk(&q);
        let chosen = arm.ik(&target, &q).unwrap();
        let (dp, dr) = residual(&arm, &chosen.q, &target);
        assert!(dp < 1e-9 && dr < 1e-9, "θ2 = {t2}: {dp:e} {dr:e}");
    }
}

#[test]
fn joints_exactly_at_their_limits() {
    let arm = Arm::lab_volt_5150();
    let lo = arm.lower_limits();
    let hi = arm.upper_limits();
    for j in 0..5 {
        for limit in [lo[j], hi[j]] {
            let mut q = joints_from_deg([10.0, 60.0, -70.0, 40.0, 20.0]);
            q[j] = limit;
            let target = arm.fk(&q);
            let chosen = arm
                .ik(&target, &q)
                .unwrap_or_else(|e| panic!("joint {j} at {limit}: {e}"));
            let (dp, dr) = residual(&arm, &chosen.q, &target);
            assert!(dp < 1e-9 && dr < 1e-9);
            assert!(
                chosen.displacement < 1e-8,
                "joint {j} at {limit}: {:?}",
                chosen.q
            );
        }
    }
}

#[test]
fn wrap_around_at_plus_minus_pi() {
    // Unlimited roll: the representative nearest the current value is chosen, across ±π.
    let arm = Arm::lab_volt_5150().with_limits(4, -10.0, 10.0).unwrap();
    let q = joints_from_deg([10.0, 60.0, -70.0, 40.0, 179.0]);
    let mut current = q;
    current[4] = -179f64.to_radians();
    let chosen = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!(
        (chosen.q[4] + 181f64.to_radians()).abs() < 1e-9,
        "{}",
        chosen.q[4].to_degrees()
    );
    current[4] = 179f64.to_radians() + 2.0 * PI;
    let chosen = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!((chosen.q[4] - current[4]).abs() < 1e-9);
}

#[test]
fn symmetric_gripper_accepts_a_half_turn_of_roll() {
    let arm = Arm::lab_volt_5150().with_symmetric_tool(true).unwrap();
    let q = joints_from_deg([10.0, 60.0, -70.0, 40.0, 170.0]);
    // From a current roll of −10°, the half-turned grasp (−10°) is nearer than 170°.
    let mut current = q;
    current[4] = -10f64.to_radians();
    let chosen = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!(chosen.roll_flipped);
    assert!(
        (chosen.q[4] - current[4]).abs() < 1e-9,
        "{}",
        chosen.q[4].to_degrees()
    );
    // The pose reached is the target turned by π about the approach: same point, same axis.
    let (reached, wanted) = (arm.fk(&chosen.q), arm.fk(&q));
    assert!((reached.translation.vector - wanted.translation.vector).norm() < 1e-12);
    let (za, zb) = (
        reached.rotation * nalgebra::Vector3::z(),
        wanted.rotation * nalgebra::Vector3::z(),
    );
    assert!((za - zb).norm() < 1e-12);
    assert!((reached.rotation.angle_to(&wanted.rotation) - PI).abs() < 1e-9);
    // Without the declaration the roll stays where the target puts it.
    let plain = Arm::lab_volt_5150();
    let chosen = plain.ik(&plain.fk(&q), &current).unwrap();
    assert!(!chosen.roll_flipped && (chosen.q[4] - q[4]).abs() < 1e-9);
}
