//! The Lab-Volt and youBot assets.

use std::f64::consts::PI;
use std::sync::LazyLock;

use approx::assert_abs_diff_eq;
use lv5150_kin::urdf::{Geometry, JointKind, UrdfModel, UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Joints, joints_from_deg};
use proptest::prelude::*;

use super::{check_model_is_chain, pose_diff, workspace};
use crate::common::{config_within, residual, same_mod_2pi};

static LAB_VOLT: LazyLock<UrdfModel> = LazyLock::new(|| {
    load_urdf(
        workspace().join("assets/lv5150/lv5150.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap()
});

static YOUBOT: LazyLock<UrdfModel> = LazyLock::new(|| {
    load_urdf(
        workspace().join("assets/youbot/youbot_arm.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap()
});

fn lab_volt() -> UrdfModel {
    LAB_VOLT.clone()
}

fn youbot() -> UrdfModel {
    YOUBOT.clone()
}

#[test]
fn lab_volt_asset_is_the_preset() {
    let model = lab_volt();
    let arm = &model.arm;
    let preset = Arm::lab_volt_5150();
    assert_eq!(model.links[model.tool_link].name, "tool");
    let dh = arm.dh();
    let p = preset.dh();
    for (a, b) in [
        (dh.d1, p.d1),
        (dh.a1, p.a1),
        (dh.a2, p.a2),
        (dh.a3, p.a3),
        (dh.a4, p.a4),
        (dh.d5, p.d5),
    ] {
        assert_abs_diff_eq!(a, b, epsilon = 1e-12);
    }
    for (j, pj) in arm.joints().iter().zip(preset.joints()) {
        assert_eq!(j.name, pj.name);
        assert_abs_diff_eq!(j.lower, pj.lower, epsilon = 1e-12);
        assert_abs_diff_eq!(j.upper, pj.upper, epsilon = 1e-12);
        assert_abs_diff_eq!(j.offset, 0.0, epsilon = 1e-12);
        assert_eq!(j.direction, pj.direction);
    }
    assert!(pose_diff(&arm.spec().mount, &nalgebra::Isometry3::identity()) < 1e-15);
    assert!(pose_diff(&arm.spec().tool, &nalgebra::Isometry3::identity()) < 1e-15);
    // Table 2 of the paper.
    for case in lv5150_kin::paper::TABLE_2 {
        let q = joints_from_deg(case.joints_deg);
        assert!(pose_diff(&arm.fk(&q), &preset.fk(&q)) < 1e-12, "{case:?}");
    }
}

#[test]
fn lab_volt_asset_has_the_parts_a_viewer_needs() {
    let model = lab_volt();
    let names: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
    for n in [
        "base",
        "turntable",
        "upper_arm",
        "forearm",
        "wrist",
        "gripper",
        "finger_left",
        "finger_right",
        "tool",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    let frame = |n: &str| model.links[model.link_index(n).unwrap()].dh_frame;
    assert_eq!(
        [
            frame("base"),
            frame("turntable"),
            frame("upper_arm"),
            frame("forearm"),
            frame("wrist"),
            frame("gripper"),
            frame("tool")
        ],
        [0, 1, 2, 3, 4, 5, 5]
    );
    let left = model.joint_index("finger_left_joint").unwrap();
    let right = &model.joints[model.joint_index("finger_right_joint").unwrap()];
    assert_eq!(right.kind, JointKind::Prismatic);
    assert_eq!(right.mimic.as_ref().unwrap().joint, left);
    let finger = &model.links[model.link_index("finger_right").unwrap()];
    assert_eq!(
        finger.moving_joints,
        vec![model.joint_index("finger_right_joint").unwrap()]
    );
    for l in &model.links {
        if l.name == "tool" {
            continue;
        }
        assert!(
            !l.visuals.is_empty() && !l.collisions.is_empty(),
            "{}",
            l.name
        );
        for v in &l.visuals {
            let m = v.material.as_ref().unwrap();
            assert!(m.rgba.is_some(), "{}: colour of {:?}", l.name, m.name);
            assert!(!matches!(v.geometry, Geometry::Mesh { .. }));
        }
    }
    // The base stands on the table: its box reaches from z = 0 up.
    let base = &model.links[0];
    let Geometry::Box { size } = base.collisions[0].geometry else {
        panic!("box base")
    };
    assert_abs_diff_eq!(
        base.collisions[0].link_from_geometry.translation.vector.z - size.z / 2.0,
        0.0,
        epsilon = 1e-12
    );
}

#[test]
fn lab_volt_asset_snapshot() {
    let model = lab_volt();
    let r6 = |x: f64| (x * 1e6).round() / 1e6;
    let arm = &model.arm;
    let dh = arm.dh();
    let summary = serde_json::json!({
        "name": model.name,
        "dh_mm": [r6(dh.d1 * 1e3), r6(dh.a1 * 1e3), r6(dh.a2 * 1e3), r6(dh.a3 * 1e3), r6(dh.a4 * 1e3), r6(dh.d5 * 1e3)],
        "joints": arm.joints().iter().map(|j| serde_json::json!({
            "name": j.name,
            "offset_deg": r6(j.offset.to_degrees()),
            "direction": format!("{:?}", j.direction),
            "limits_deg": [r6(j.lower.to_degrees()), r6(j.upper.to_degrees())],
        })).collect::<Vec<_>>(),
        "tool_link": model.links[model.tool_link].name,
        "links": model.links.iter().map(|l| serde_json::json!({
            "name": l.name,
            "dh_frame": l.dh_frame,
            "dh_frame_from_link_mm": l.dh_frame_from_link.translation.vector.iter().map(|v| r6(v * 1e3)).collect::<Vec<_>>(),
            "visuals": l.visuals.len(),
            "collisions": l.collisions.len(),
            "moving_joints": l.moving_joints.iter().map(|&j| model.joints[j].name.clone()).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    insta::assert_yaml_snapshot!(summary);
}

#[test]
fn youbot_is_a_family_member_with_its_dimensions() {
    let model = youbot();
    let arm = &model.arm;
    let dh = arm.dh();
    assert_abs_diff_eq!(dh.d1, 0.147, epsilon = 1e-12);
    assert_abs_diff_eq!(dh.a1, 0.033, epsilon = 1e-12);
    assert_abs_diff_eq!(dh.a2, 0.155, epsilon = 1e-12);
    assert_abs_diff_eq!(dh.a3, 0.135, epsilon = 1e-12);
    assert_abs_diff_eq!(dh.a4, 0.0, epsilon = 1e-12);
    assert_abs_diff_eq!(dh.d5, 0.2175, epsilon = 1e-12);
    for j in arm.joints() {
        assert!(j.offset.abs() > 0.1, "{} has offset {}", j.name, j.offset);
    }
    // Candle: the arm upright, the tool point straight above the shoulder.
    let candle = joints_from_deg([169.0, 65.0, -146.0, 102.5, 167.5]);
    assert!(arm.limit_violations(&candle).is_empty());
    let p = arm.fk(&candle).translation.vector;
    assert_abs_diff_eq!(p.x, 0.033, epsilon = 1e-12);
    assert_abs_diff_eq!(p.y, 0.0, epsilon = 1e-12);
    assert_abs_diff_eq!(p.z, 0.147 + 0.155 + 0.135 + 0.2175, epsilon = 1e-12);
    assert!(
        arm.limit_violations(&Joints::zeros()).is_empty(),
        "zeros at the stops"
    );
}

#[test]
fn assets_models_are_their_chains() {
    for model in [lab_volt(), youbot()] {
        let lo = model.arm.lower_limits();
        let hi = model.arm.upper_limits();
        for k in 0..50 {
            let q = Joints::from_fn(|i, _| {
                let t = 0.5 + 0.5 * (1.7 * f64::from(k) + 2.3 * i as f64).sin();
                lo[i] + t * (hi[i] - lo[i])
            });
            check_model_is_chain(&model, &q, 0.01, 1e-12);
        }
    }
}

fn round_trip(arm: &Arm, q: &Joints, current: &Joints) -> Result<(), TestCaseError> {
    let target = arm.fk(q);
    let all = arm.ik_candidates(&target, current).unwrap();
    let mut found = false;
    for c in all.solutions() {
        let qc = c.q.unwrap();
        let (dp, dr) = residual(arm, &qc, &target);
        // A solution clamped onto a limit reproduces the target to the clamp's lever.
        let tol = if c.clamped.is_empty() {
            1e-9
        } else {
            lv5150_kin::limits::LIMIT_CLAMP_TOLERANCE * (1.0 + arm.scale())
        };
        prop_assert!(dp <= tol && dr <= tol, "residual {dp:e} {dr:e}");
        let mut alt = *q;
        alt[4] += PI;
        found |= same_mod_2pi(&qc, q, 1e-6) || (c.roll_flipped && same_mod_2pi(&qc, &alt, 1e-6));
    }
    prop_assert!(found, "{q:?} not among {:#?}", all.candidates);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn lab_volt_asset_fk_is_the_preset(q in config_within(&Arm::lab_volt_5150())) {
        let preset = Arm::lab_volt_5150();
        prop_assert!(pose_diff(&LAB_VOLT.arm.fk(&q), &preset.fk(&q)) <= 1e-12);
    }

    #[test]
    fn youbot_round_trips(q in config_within(&YOUBOT.arm), current in config_within(&YOUBOT.arm)) {
        round_trip(&YOUBOT.arm, &q, &current)?;
    }

    #[test]
    fn lab_volt_asset_round_trips(q in config_within(&LAB_VOLT.arm), current in config_within(&LAB_VOLT.arm)) {
        round_trip(&LAB_VOLT.arm, &q, &current)?;
    }
}

/// The crate ships copies of two workspace files for its doctests (`data/`, so that a
/// packaged crate reads nothing outside itself): they must stay the files they copy.
#[test]
fn the_crates_doctest_data_are_the_workspace_files() {
    let crate_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for (copy, original) in [
        ("data/lv5150.urdf", "assets/lv5150/lv5150.urdf"),
        (
            "data/inertia_triangle.urdf",
            "tests/urdf_corpus/inertia_triangle.urdf",
        ),
    ] {
        let copy_text = std::fs::read_to_string(crate_dir.join(copy)).unwrap();
        let original_text = std::fs::read_to_string(workspace().join(original)).unwrap();
        assert!(
            copy_text == original_text,
            "{copy} differs from {original}: copy it again"
        );
    }
}
