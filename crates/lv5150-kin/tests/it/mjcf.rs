//! MuJoCo models: our MJCF of the WidowX-250 has MuJoCo's own FK (its site poses from
//! `tests/mjcf/mujoco_reference.py`) and the shared URDF's, to 1e-12; what is not read is
//! refused with the file, the line and the element.

use std::path::{Path, PathBuf};

use lv5150_kin::mjcf::{load_mjcf, load_mjcf_str};
use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Joints, ModelError, UrdfError};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::urdf::{pose_diff, workspace};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mjcf")
}

fn options() -> UrdfOptions {
    UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    }
}

#[test]
fn our_wx250_mjcf_has_mujoco_s_fk() {
    let model = load_mjcf(dir().join("wx250.xml"), &options()).unwrap();
    assert_eq!(model.links[model.tool_link].name, "ee_gripper");
    let names: Vec<_> = model
        .arm_joints
        .iter()
        .map(|&j| model.joints[j].name.as_str())
        .collect();
    assert_eq!(
        names,
        ["waist", "shoulder", "elbow", "wrist_angle", "wrist_rotate"]
    );
    let grippers: Vec<_> = model
        .gripper_joints
        .iter()
        .map(|&j| model.joints[j].name.as_str())
        .collect();
    assert_eq!(grippers, ["left_finger", "right_finger"]);
    let text = std::fs::read_to_string(dir().join("wx250.mujoco.json")).unwrap();
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let poses = reference["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 200);
    let mut worst: f64 = 0.0;
    for p in poses {
        let f = |k: &str| -> Vec<f64> {
            p[k].as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        let q = Joints::from_row_slice(&f("q"));
        let (pos, mat) = (f("pos"), f("mat"));
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_row_slice(&mat));
        let mujoco = Isometry3::from_parts(
            Translation3::new(pos[0], pos[1], pos[2]),
            UnitQuaternion::from_rotation_matrix(&r),
        );
        worst = worst.max(pose_diff(&model.arm.fk(&q), &mujoco));
    }
    assert!(worst < 1e-12, "largest difference from MuJoCo: {worst:e}");
}

#[test]
fn our_wx250_mjcf_has_the_fk_of_the_urdf() {
    let urdf = workspace().join("../shared/robots/wx250/wx250.urdf");
    if !urdf.is_file() {
        eprintln!("no ../shared/robots beside the checkout: skipped");
        return;
    }
    let file = load_urdf(&urdf, &UrdfOptions::default()).unwrap();
    let arm = Arm::from_mjcf_file(dir().join("wx250.xml"), &options()).unwrap();
    for k in 0..300 {
        let t = f64::from(k) * 0.37;
        let q = Joints::from_fn(|i, _| {
            let j = &file.arm.spec().joints[i];
            let u = 0.5 + 0.5 * (t * (1.0 + i as f64)).sin();
            j.lower + u * (j.upper - j.lower)
        });
        let d = pose_diff(&arm.fk(&q), &file.arm.fk(&q));
        assert!(d < 1e-12, "{q:?}: {d:e}");
    }
}

fn refusal(body: &str) -> (u32, String, String) {
    let xml = format!("<mujoco>\n<worldbody>\n{body}\n</worldbody></mujoco>");
    match load_mjcf_str(&xml, &options().with_base_dir(dir())) {
        Err(ModelError::Urdf {
            error:
                UrdfError::Mjcf {
                    line,
                    element,
                    reason,
                    ..
                },
            ..
        }) => (line, element, reason),
        other => panic!("{body}: {other:?}"),
    }
}

#[test]
fn what_is_not_read_is_refused_by_line_and_element() {
    for (body, element, reason) in [
        ("<body><freejoint/></body>", "freejoint", "free joints"),
        ("<body><joint type=\"ball\"/></body>", "joint", "ball"),
        ("<body><joint/><joint/></body>", "body", "2 joints"),
        (
            "<body><joint class=\"nope\"/></body>",
            "joint",
            "no default class",
        ),
        ("<body pos=\"1 2\"/>", "body", "2 numbers"),
        (
            "<body quat=\"1 0 0 0\" euler=\"0 0 0\"/>",
            "body",
            "more than one orientation",
        ),
        ("<body><joint ref=\"0.5\"/></body>", "joint", "ref"),
        (
            "<body><geom type=\"mesh\" mesh=\"m\"/></body>",
            "geom",
            "no mesh asset",
        ),
        (
            "<body><joint type=\"slide\"/></body>",
            "joint",
            "needs a range",
        ),
        (
            "<include file=\"../../../../../etc/passwd\"/>",
            "include",
            "",
        ),
    ] {
        let (line, e, r) = refusal(body);
        assert_eq!(line, 3, "{body}");
        assert_eq!(e, element, "{body}: {r}");
        assert!(r.contains(reason), "{body}: {r}");
    }
}

#[test]
fn joint_positions_and_angles_follow_the_compiler() {
    // A hinge half a metre along x from its body's origin, in radians then degrees.
    for (compiler, range) in [("radian", "-1 1"), ("degree", "-57 57")] {
        let xml = format!(
            "<mujoco><compiler angle=\"{compiler}\"/><worldbody><body name=\"a\"><joint name=\"j1\" range=\"{range}\"/>\
             <body name=\"b\" pos=\"0 0 0.1\"><joint name=\"j2\" axis=\"0 1 0\" range=\"{range}\"/>\
             <body name=\"c\" pos=\"0.3 0 0\"><joint name=\"j3\" axis=\"0 1 0\" range=\"{range}\"/>\
             <body name=\"d\" pos=\"0.8 0 0\"><joint name=\"j4\" axis=\"0 1 0\" pos=\"-0.5 0 0\" range=\"{range}\"/>\
             <body name=\"e\" pos=\"0.1 0 0\"><joint name=\"j5\" axis=\"1 0 0\" range=\"{range}\"/>\
             <site name=\"tip\" pos=\"0.1 0 0\"/></body></body></body></body></body></worldbody></mujoco>"
        );
        let model = load_mjcf_str(&xml, &options()).unwrap();
        let upper = model.arm.spec().joints[0].upper;
        assert!((upper - 1.0).abs() < 0.01, "{compiler}: {upper}");
        let q = Joints::new(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0);
        let tip = model.arm.fk(&q).translation.vector;
        // The wrist hinge at x = 1.1 - 0.5: the 0.7 m beyond it turn down about y.
        assert!(
            (tip - Vector3::new(0.6, 0.0, 0.1 - 0.7)).norm() < 1e-12,
            "{tip:?}"
        );
    }
}
