//! FK against the plain DH product, link frames, Jacobian against finite differences.

use approx::assert_abs_diff_eq;
use lv5150_kin::{Arm, Joints, reference};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::{config_within, family_member};

proptest! {
    #[test]
    fn closed_form_equals_dh_product_lab_volt(q in config_within(&Arm::lab_volt_5150())) {
        let arm = Arm::lab_volt_5150();
        let diff = (arm.fk_matrix(&q) - reference::fk_dh_product(&arm, &q)).amax();
        prop_assert!(diff <= 1e-12, "diff {diff:e}");
    }

    #[test]
    fn closed_form_equals_dh_product_family(arm in family_member(), q in prop::array::uniform5(-7.0..7.0f64)) {
        let q = Joints::from(q);
        let diff = (arm.fk_matrix(&q) - reference::fk_dh_product(&arm, &q)).amax();
        prop_assert!(diff <= 1e-12, "diff {diff:e}");
        let frames = arm.link_frames(&q);
        let tool = frames.tool.to_homogeneous();
        prop_assert!((tool - arm.fk_matrix(&q)).amax() <= 1e-12);
    }

    #[test]
    fn jacobian_matches_finite_differences(arm in family_member(), q in prop::array::uniform5(-3.0..3.0f64)) {
        let q = Joints::from(q);
        let j = arm.jacobian(&q);
        let h = 1e-6;
        for i in 0..5 {
            let mut qp = q;
            let mut qm = q;
            qp[i] += h;
            qm[i] -= h;
            let (tp, tm) = (arm.fk(&qp), arm.fk(&qm));
            let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let w = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
            for k in 0..3 {
                prop_assert!((j[(k, i)] - v[k]).abs() < 1e-6, "linear ({k},{i}): {} vs {}", j[(k, i)], v[k]);
                prop_assert!((j[(k + 3, i)] - w[k]).abs() < 1e-6, "angular ({k},{i}): {} vs {}", j[(k + 3, i)], w[k]);
            }
        }
    }

    #[test]
    fn xyzpr_round_trip(q in config_within(&Arm::lab_volt_5150())) {
        let arm = Arm::lab_volt_5150();
        let task = arm.fk_xyzpr(&q);
        let pose = arm.pose_from_xyzpr(&task, &q).unwrap();
        let fk = arm.fk(&q);
        prop_assert!((pose.translation.vector - fk.translation.vector).norm() < 1e-12);
        prop_assert!(pose.rotation.angle_to(&fk.rotation) < 1e-9);
    }
}

#[test]
fn link_frames_are_the_dh_chain() {
    let arm = Arm::lab_volt_5150();
    let frames = arm.link_frames(&arm.home());
    // Home: upper arm upright, so the elbow (origin of frame 2) is a2 above the shoulder.
    assert_abs_diff_eq!(
        frames.links[1].translation.vector,
        Vector3::new(0.0, 0.0, 0.2554 + 0.19025),
        epsilon = 1e-12
    );
    assert_abs_diff_eq!(
        frames.links[2].translation.vector,
        Vector3::new(0.19025, 0.0, 0.2554 + 0.19025),
        epsilon = 1e-12
    );
    assert_abs_diff_eq!(
        frames.tool.translation.vector,
        Vector3::new(0.19025, 0.0, 0.2554 + 0.19025 - 0.115),
        epsilon = 1e-12
    );
    // Gripper points down.
    assert_abs_diff_eq!(
        frames.tool.rotation * Vector3::z(),
        -Vector3::z(),
        epsilon = 1e-12
    );
}

#[test]
fn manipulability_vanishes_on_a_stretched_elbow() {
    let arm = Arm::lab_volt_5150();
    let stretched = Joints::new(0.3, 0.4, 0.0, 0.5, 0.1);
    let bent = Joints::new(0.3, 0.4, -1.0, 0.5, 0.1);
    assert!(arm.manipulability(&stretched) < 1e-6 * arm.manipulability(&bent));
    assert!(arm.manipulability(&bent) > 1e-4);
}
