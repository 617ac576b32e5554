//! Every error path: bad input is refused with a reason, unreachable targets say why.

use lv5150_kin::{Arm, IkError, Joints, Xyzpr, joints_from_deg};
use nalgebra::{Isometry3, Matrix4, Quaternion, Translation3, UnitQuaternion, Vector3};

#[test]
fn non_finite_and_non_rigid_poses_are_refused() {
    let arm = Arm::lab_volt_5150();
    let home = arm.home();
    let good = arm.fk_matrix(&home);

    for (i, j) in [(0, 3), (1, 1), (2, 0)] {
        for bad_value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut m = good;
            m[(i, j)] = bad_value;
            let e = arm.ik(&m, &home).unwrap_err();
            assert!(matches!(e, IkError::InvalidPose { .. }), "{e}");
        }
    }
    let mut sheared = good;
    sheared[(0, 1)] += 1e-3;
    let e = arm.ik(&sheared, &home).unwrap_err();
    assert!(e.to_string().contains("not orthonormal"), "{e}");

    let mut mirrored = good;
    for k in 0..3 {
        mirrored[(k, 0)] = -mirrored[(k, 0)];
    }
    let e = arm.ik(&mirrored, &home).unwrap_err();
    assert!(e.to_string().contains("determinant"), "{e}");

    let mut projective = good;
    projective[(3, 0)] = 0.5;
    assert!(matches!(
        arm.ik(&projective, &home),
        Err(IkError::InvalidPose { .. })
    ));

    let huge = Matrix4::new_translation(&Vector3::new(1e300, 0.0, 0.0));
    assert!(matches!(
        arm.ik(&huge, &home),
        Err(IkError::InvalidPose { .. })
    ));

    let not_unit = Isometry3::from_parts(
        Translation3::new(0.2, 0.0, 0.1),
        UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0)),
    );
    assert!(matches!(
        arm.ik(&not_unit, &home),
        Err(IkError::InvalidPose { .. })
    ));
    let nan_q = Isometry3::from_parts(
        Translation3::new(0.2, 0.0, 0.1),
        UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, 0.0, 0.0, 0.0)),
    );
    assert!(matches!(
        arm.ik(&nan_q, &home),
        Err(IkError::InvalidPose { .. })
    ));
}

#[test]
fn bad_current_configuration_is_refused_with_the_joint() {
    let arm = Arm::lab_volt_5150();
    let target = arm.fk(&arm.home());
    let mut current = arm.home();
    current[3] = f64::NAN;
    assert!(matches!(
        arm.ik(&target, &current),
        Err(IkError::InvalidCurrent { joint: 3, .. })
    ));
    current[3] = 1e300;
    assert!(matches!(
        arm.ik(&target, &current),
        Err(IkError::InvalidCurrent { joint: 3, .. })
    ));
}

#[test]
fn out_of_reach_says_by_how_much() {
    let arm = Arm::lab_volt_5150();
    // Gripper down, 500 mm out: the wrist is 115 mm above the tool point.
    let t = Xyzpr::from_mm_deg([500.0, 0.0, 255.4], -90.0, 0.0);
    let IkError::OutOfReach { distance } = arm.ik_xyzpr(&t, &arm.home()).unwrap_err() else {
        panic!()
    };
    let wrist_r = (0.5f64.powi(2) + 0.115f64.powi(2)).sqrt();
    assert!(
        (distance - (wrist_r - 2.0 * 0.19025)).abs() < 1e-12,
        "{distance}"
    );
    assert!(
        arm.ik_xyzpr(&t, &arm.home())
            .unwrap_err()
            .to_string()
            .contains("mm")
    );
}

#[test]
fn orientation_out_of_the_plane_gives_the_angle() {
    let arm = Arm::lab_volt_5150();
    let q = joints_from_deg([30.0, 60.0, -90.0, 20.0, 10.0]);
    let fk = arm.fk(&q);
    // Turn the orientation by 5° about the vertical axis through the tool point.
    let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 5f64.to_radians());
    let target = Isometry3::from_parts(fk.translation, yaw * fk.rotation);
    let e = arm.ik(&target, &q).unwrap_err();
    let IkError::OrientationUnreachable { angle } = e else {
        panic!("{e}")
    };
    let a = fk.rotation * Vector3::z();
    let expected = (a.xy().norm() * 5f64.to_radians().sin()).asin();
    assert!((angle - expected).abs() < 1e-9, "{angle} vs {expected}");
    // The nearest reachable pose is the original one (the tilt is recovered exactly here
    // only to first order, so check it is reachable and close).
    let (solution, reached, moved) = arm.ik_nearest(&target, &q).unwrap();
    assert!((moved - angle).abs() < 1e-12);
    assert!((arm.fk(&solution.q).translation.vector - reached.translation.vector).norm() < 1e-9);
    assert!((reached.translation.vector - fk.translation.vector).norm() < 1e-12);
}

#[test]
fn all_solutions_outside_limits_names_the_joints() {
    // A waist limited to ±30°: a target at 90° needs the waist at 90° (front) or −90° (back).
    let free = Arm::lab_volt_5150();
    let arm = free.with_limits(0, -0.5, 0.5).unwrap();
    let q = joints_from_deg([90.0, 60.0, -90.0, 20.0, 0.0]);
    let target = free.fk(&q);
    let e = arm.ik(&target, &arm.home()).unwrap_err();
    let IkError::OutsideLimits { violations } = &e else {
        panic!("{e}")
    };
    assert!(!violations.is_empty());
    assert!(violations.iter().all(|v| !v.joints.is_empty()));
    assert!(e.to_string().contains("q1 = 90.00°"), "{e}");
}

#[test]
fn xyzpr_with_nan_is_refused() {
    let arm = Arm::lab_volt_5150();
    let t = Xyzpr::new(Vector3::new(0.2, f64::NAN, 0.1), 0.0, 0.0);
    assert!(matches!(
        arm.ik_xyzpr(&t, &arm.home()),
        Err(IkError::InvalidPose { .. })
    ));
    let t = Xyzpr::new(Vector3::new(0.2, 0.0, 0.1), f64::INFINITY, 0.0);
    assert!(matches!(
        arm.ik_xyzpr(&t, &Joints::zeros()),
        Err(IkError::InvalidPose { .. })
    ));
}
