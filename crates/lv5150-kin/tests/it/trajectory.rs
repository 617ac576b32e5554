//! Joint and Cartesian moves: limits at every sample, exact goals, analytic durations, lines
//! followed within tolerance, no branch flips, failures with their location.

use lv5150_kin::{Arm, CartesianOptions, Joints, PlanError, Profile, Xyzpr, joints_from_deg};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

fn distance_to_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let s = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * s)).norm()
}

#[test]
fn trapezoidal_joint_move_has_the_analytic_duration_and_respects_limits() {
    let arm = Arm::lab_volt_5150();
    let start = arm.home();
    let goal = joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
    let traj = arm
        .plan_joint(&start, &goal, Profile::Trapezoidal, 200.0)
        .unwrap();
    let limits = arm.spec().motion;
    // The slowest joint sets the duration: D/v + v/a when it reaches its cruise speed.
    let expected = (0..5)
        .map(|i| {
            let d = (goal[i] - start[i]).abs();
            let (v, a) = (limits.velocity[i], limits.acceleration[i]);
            if d >= v * v / a {
                d / v + v / a
            } else {
                2.0 * (d / a).sqrt()
            }
        })
        .fold(0.0, f64::max);
    assert!(
        (traj.duration() - expected).abs() < 1e-12,
        "{} vs {expected}",
        traj.duration()
    );
    let last = traj.samples().last().unwrap();
    assert_eq!(last.q, goal);
    assert!(last.qd.amax() < 1e-9);
    for s in &traj {
        for i in 0..5 {
            assert!(s.qd[i].abs() <= limits.velocity[i] * (1.0 + 1e-12), "{s:?}");
            assert!(
                s.qdd[i].abs() <= limits.acceleration[i] * (1.0 + 1e-12),
                "{s:?}"
            );
            let lo = start[i].min(goal[i]) - 1e-12;
            let hi = start[i].max(goal[i]) + 1e-12;
            assert!(s.q[i] >= lo && s.q[i] <= hi);
        }
    }
    // Sampled at 200 Hz.
    assert!((traj.samples()[1].t - 0.005).abs() < 1e-15);
}

#[test]
fn quintic_joint_move_starts_and_stops_smoothly() {
    let arm = Arm::lab_volt_5150();
    let goal = joints_from_deg([-30.0, 60.0, -70.0, 40.0, 90.0]);
    let traj = arm
        .plan_joint(&arm.home(), &goal, Profile::Quintic, 100.0)
        .unwrap();
    let (first, last) = (traj.samples()[0], *traj.samples().last().unwrap());
    assert!(first.qdd.amax() < 1e-12 && last.qdd.amax() < 1e-9 && last.qd.amax() < 1e-9);
    let limits = arm.spec().motion;
    let worst = (0..5)
        .map(|i| {
            let d = (goal[i] - arm.home()[i]).abs();
            (15.0 * d / (8.0 * limits.velocity[i]))
                .max((10.0 * d / (3f64.sqrt() * limits.acceleration[i])).sqrt())
        })
        .fold(0.0, f64::max);
    assert!((traj.duration() - worst).abs() < 1e-12);
    for s in &traj {
        for i in 0..5 {
            assert!(s.qd[i].abs() <= limits.velocity[i] * (1.0 + 1e-9));
            assert!(s.qdd[i].abs() <= limits.acceleration[i] * (1.0 + 1e-9));
        }
    }
}

#[test]
fn joint_move_refuses_bad_input() {
    let arm = Arm::lab_volt_5150();
    let mut bad = arm.home();
    bad[2] = 3.0;
    assert!(matches!(
        arm.plan_joint(&arm.home(), &bad, Profile::Trapezoidal, 100.0),
        Err(PlanError::OutsideLimits {
            which: "goal",
            joint: 2,
            ..
        })
    ));
    assert!(matches!(
        arm.plan_joint(&arm.home(), &arm.home(), Profile::Trapezoidal, f64::NAN),
        Err(PlanError::InvalidInput { .. })
    ));
    let still = arm
        .plan_joint(&arm.home(), &arm.home(), Profile::Quintic, 100.0)
        .unwrap();
    assert_eq!(still.samples().len(), 1);
}

fn down(x_mm: f64, y_mm: f64, z_mm: f64) -> Xyzpr {
    Xyzpr::from_mm_deg([x_mm, y_mm, z_mm], -90.0, 0.0)
}

#[test]
fn a_line_is_followed_within_tolerance_with_no_branch_flip() {
    let arm = Arm::lab_volt_5150();
    let start = arm
        .ik_xyzpr(&down(200.0, -150.0, 60.0), &arm.home())
        .unwrap()
        .q;
    let goal = arm
        .pose_from_xyzpr(&down(250.0, 150.0, 150.0), &start)
        .unwrap();
    let options = CartesianOptions::default();
    let traj = arm.plan_line(&start, &goal, &options).unwrap();
    let (a, b) = (arm.fk(&start).translation.vector, goal.translation.vector);
    let first_branch = arm.ik(&arm.fk(&start), &start).unwrap().branch;
    let samples = traj.samples();
    let length = (b - a).norm();
    assert!(
        samples.len() as f64 >= length / options.step,
        "{}",
        samples.len()
    );
    for pair in samples.windows(2) {
        for q in [pair[0].q, pair[1].q, 0.5 * (pair[0].q + pair[1].q)] {
            let p = arm.fk(&q).translation.vector;
            assert!(
                distance_to_segment(&p, &a, &b) <= options.tolerance,
                "{p:?}"
            );
        }
        let branch = arm.ik(&arm.fk(&pair[1].q), &pair[1].q).unwrap().branch;
        assert_eq!(
            (branch.shoulder, branch.elbow()),
            (first_branch.shoulder, first_branch.elbow())
        );
        assert!(pair[1].t > pair[0].t);
    }
    let end = arm.fk(&samples.last().unwrap().q);
    assert!((end.translation.vector - b).norm() < 1e-9);
    // Trapezoid along the line: length / speed + speed / acceleration.
    let expected = length / options.speed + options.speed / options.acceleration;
    assert!(
        (traj.duration() - expected).abs() < 1e-9,
        "{} vs {expected}",
        traj.duration()
    );
    // Plain data with serde, in SI units: the same samples come back.
    let json = serde_json::to_string(&traj).unwrap();
    let back: lv5150_kin::Trajectory = serde_json::from_str(&json).unwrap();
    assert_eq!(back, traj);
}

#[test]
fn a_line_out_of_reach_fails_where_it_leaves_the_workspace() {
    let arm = Arm::lab_volt_5150();
    let start = arm
        .ik_xyzpr(&down(200.0, 0.0, 60.0), &arm.home())
        .unwrap()
        .q;
    let goal = arm
        .pose_from_xyzpr(&down(600.0, 0.0, 60.0), &start)
        .unwrap();
    let err = arm
        .plan_line(&start, &goal, &CartesianOptions::default())
        .unwrap_err();
    // Gripper down at z = 60 mm: the wrist is 195.4 mm below... the shoulder height minus
    // 115 mm; the reach ends where hypot(x, 80.4 mm) = 380.5 mm, x ≈ 371.9 mm.
    let edge = (0.3805f64.powi(2) - (0.2554 - 0.06 - 0.115f64).powi(2)).sqrt();
    match err {
        PlanError::Unreachable { position, .. } | PlanError::NearSingular { position, .. } => {
            assert!(
                (position.x - edge).abs() < 0.01,
                "{position:?} vs edge {edge}"
            );
        }
        e => panic!("{e}"),
    }
}

#[test]
fn a_line_through_the_base_axis_fails_there() {
    let arm = Arm::lab_volt_5150();
    // High enough that the elbow can fold the wrist over the base: only the axis is in the way.
    let start = arm
        .ik_xyzpr(&down(150.0, 0.0, 300.0), &arm.home())
        .unwrap()
        .q;
    let goal = arm
        .pose_from_xyzpr(
            &Xyzpr::from_mm_deg([-150.0, 0.0, 300.0], -90.0, 0.0),
            &start,
        )
        .unwrap();
    let err = arm
        .plan_line(&start, &goal, &CartesianOptions::default())
        .unwrap_err();
    let position = match &err {
        PlanError::JointJump { position, .. }
        | PlanError::NearSingular { position, .. }
        | PlanError::BranchFlip { position, .. }
        | PlanError::Unreachable { position, .. } => *position,
        e => panic!("{e}"),
    };
    assert!(position.xy().norm() < 0.03, "{err}");
    assert!(err.to_string().contains("mm"), "{err}");
}

#[test]
fn an_arc_passes_through_its_via_point() {
    let arm = Arm::lab_volt_5150();
    let start = arm
        .ik_xyzpr(&down(250.0, -100.0, 80.0), &arm.home())
        .unwrap()
        .q;
    let via = Point3::new(0.30, 0.0, 0.08);
    let goal = arm
        .pose_from_xyzpr(&down(250.0, 100.0, 80.0), &start)
        .unwrap();
    let traj = arm
        .plan_arc(&start, &via, &goal, &CartesianOptions::default())
        .unwrap();
    let closest = traj
        .iter()
        .map(|s| (arm.fk(&s.q).translation.vector - via.coords).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 1e-3, "{closest}");
    // Every sample on the circle through the three points (centre on the x axis here).
    let center_x = {
        let (a, c) = (0.25f64, 0.30f64);
        // (a - x0)² + 0.1² = (c - x0)²
        (c * c - a * a - 0.01) / (2.0 * (c - a))
    };
    let radius = 0.30 - center_x;
    for s in &traj {
        let p = arm.fk(&s.q).translation.vector;
        let r = ((p.x - center_x).powi(2) + p.y.powi(2)).sqrt();
        assert!(
            (r - radius).abs() < 1e-4 && (p.z - 0.08).abs() < 1e-4,
            "{p:?}"
        );
    }
    let collinear = Point3::new(0.25, 0.0, 0.08);
    let flat = arm
        .pose_from_xyzpr(&down(250.0, 100.0, 80.0), &start)
        .unwrap();
    let start_on_line = arm.ik_xyzpr(&down(250.0, -100.0, 80.0), &start).unwrap().q;
    assert!(matches!(
        arm.plan_arc(
            &start_on_line,
            &collinear,
            &flat,
            &CartesianOptions::default()
        ),
        Err(PlanError::DegenerateArc)
    ));
}

#[test]
fn waypoints_in_task_space() {
    let arm = Arm::lab_volt_5150();
    let start = arm
        .ik_xyzpr(&down(200.0, 0.0, 100.0), &arm.home())
        .unwrap()
        .q;
    let waypoints = [
        Xyzpr::from_mm_deg([250.0, 50.0, 100.0], -60.0, 10.0),
        Xyzpr::from_mm_deg([250.0, 50.0, 150.0], -60.0, 10.0),
    ];
    let traj = arm
        .plan_waypoints(&start, &waypoints, &CartesianOptions::default())
        .unwrap();
    let end = arm.fk_xyzpr(&traj.samples().last().unwrap().q);
    assert!((end.position - waypoints[1].position).norm() < 1e-9);
    assert!(
        (end.pitch - waypoints[1].pitch).abs() < 1e-9
            && (end.roll - waypoints[1].roll).abs() < 1e-9
    );
    assert!(matches!(
        arm.plan_waypoints(&start, &[], &CartesianOptions::default()),
        Err(PlanError::InvalidInput { .. })
    ));
}

fn inside_box() -> impl Strategy<Value = Vector3<f64>> {
    (150.0..300.0f64, -150.0..150.0f64, 50.0..200.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random lines in a box well inside the workspace, gripper down: every plan succeeds,
    /// samples and midpoints stay on the line, the end is exact.
    #[test]
    fn random_reachable_lines(a in inside_box(), b in inside_box()) {
        prop_assume!((a - b).norm() > 5.0);
        let arm = Arm::lab_volt_5150();
        let start = arm.ik_xyzpr(&down(a.x, a.y, a.z), &arm.home()).unwrap().q;
        let goal = arm.pose_from_xyzpr(&down(b.x, b.y, b.z), &start).unwrap();
        let options = CartesianOptions { step: 2e-3, ..CartesianOptions::default() };
        let traj = arm.plan_line(&start, &goal, &options).unwrap();
        let (pa, pb) = (a * 1e-3, b * 1e-3);
        for pair in traj.samples().windows(2) {
            let mid = arm.fk(&(0.5 * (pair[0].q + pair[1].q))).translation.vector;
            prop_assert!(distance_to_segment(&mid, &pa, &pb) <= options.tolerance);
            prop_assert!((pair[1].q - pair[0].q).amax() <= options.max_joint_step);
        }
        let end = arm.fk(&traj.samples().last().unwrap().q).translation.vector;
        prop_assert!((end - pb).norm() < 1e-9);
        let _ = Joints::zeros();
    }
}

/// A step that asks for more than `MAX_SAMPLES` samples is refused at once (it took 15 s and
/// 3 GB within the old bound of 10^7).
#[test]
fn plans_are_bounded_in_samples() {
    use lv5150_kin::limits::MAX_SAMPLES;
    use lv5150_kin::{CartesianOptions, PlanError};
    let arm = Arm::lab_volt_5150();
    let start = arm.home();
    let goal = arm.fk(&start) * nalgebra::Isometry3::translation(0.0, 0.0, 0.033);
    let options = CartesianOptions {
        step: 3.3e-8,
        ..CartesianOptions::default()
    };
    let e = arm.plan_line(&start, &goal, &options).unwrap_err();
    assert!(
        matches!(&e, PlanError::InvalidInput { reason } if reason.contains(&MAX_SAMPLES.to_string())),
        "{e}"
    );
}
