//! The real URDFs of `../shared/robots/` (written by others, read in place, never copied):
//! they load with no options, pick the tool link their README names, agree with an
//! independent product of the URDF origins, and solve exactly to the file.

use std::path::PathBuf;

use lv5150_kin::limits::{LIMIT_CLAMP_TOLERANCE, REFINED_TOLERANCE};
use lv5150_kin::urdf::{UrdfModel, UrdfOptions, load_urdf};
use lv5150_kin::{CandidateStatus, Joints};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::{pose_diff, workspace};

/// The shared robots folder, or `None` (the test then says so and passes) where a checkout
/// has none beside it.
fn robots() -> Option<PathBuf> {
    let dir = workspace().join("../shared/robots");
    dir.is_dir().then_some(dir)
}

fn load(rel: &str) -> Option<UrdfModel> {
    let Some(dir) = robots() else {
        eprintln!("no ../shared/robots beside the checkout: skipped");
        return None;
    };
    match load_urdf(dir.join(rel), &UrdfOptions::default()) {
        Ok(m) => Some(m),
        Err(e) => panic!("{rel} does not load with no options: {e}"),
    }
}

/// An independent FK: the URDF as urdf-rs parses it (not our loader), origins and axes
/// composed from the tool link up to the base along the chain.
mod independent {
    use super::*;

    /// Per joint: name, parent and child link, origin, axis, whether it turns.
    pub struct J {
        pub name: String,
        pub parent: String,
        pub child: String,
        pub origin: Isometry3<f64>,
        pub axis: Vector3<f64>,
        pub moves: bool,
    }

    pub fn joints(xml: &str) -> Vec<J> {
        let robot = urdf_rs::read_from_string(xml).unwrap();
        robot
            .joints
            .iter()
            .map(|j| {
                let [x, y, z] = j.origin.xyz.0;
                let [roll, pitch, yaw] = j.origin.rpy.0;
                // URDF: R = Rz(yaw)·Ry(pitch)·Rx(roll).
                let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
                    * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
                    * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
                J {
                    name: j.name.clone(),
                    parent: j.parent.link.clone(),
                    child: j.child.link.clone(),
                    origin: Isometry3::from_parts(Translation3::new(x, y, z), r),
                    axis: Vector3::from(j.axis.xyz.0),
                    moves: matches!(
                        j.joint_type,
                        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous
                    ),
                }
            })
            .collect()
    }

    /// `base_from_tool` with the named arm joints at `q`, others at zero.
    pub fn fk(all: &[J], base: &str, tool: &str, arm: &[String; 5], q: &Joints) -> Isometry3<f64> {
        let mut t = Isometry3::identity();
        let mut link = tool.to_owned();
        while link != base {
            let j = all.iter().find(|j| j.child == link).unwrap();
            let value = arm.iter().position(|n| *n == j.name).map_or(0.0, |k| q[k]);
            let motion = if j.moves {
                UnitQuaternion::from_axis_angle(&Unit::new_normalize(j.axis), value)
            } else {
                UnitQuaternion::identity()
            };
            t = j.origin * motion * t;
            link = j.parent.clone();
        }
        t
    }
}

/// Configurations spread within the limits (an unlimited joint over one turn).
fn configs(model: &UrdfModel, n: u32) -> Vec<Joints> {
    let arm = &model.arm;
    let range: Vec<(f64, f64)> = arm
        .joints()
        .iter()
        .map(|j| {
            if j.lower.is_finite() && j.upper.is_finite() {
                (j.lower, j.upper)
            } else {
                (-3.0, 3.0)
            }
        })
        .collect();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    (0..n)
        .map(|_| {
            Joints::from_fn(|i, _| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                range[i].0 + u * (range[i].1 - range[i].0)
            })
        })
        .collect()
}

fn check_robot(rel: &str, tool: &str, exact: bool) {
    let Some(model) = load(rel) else { return };
    let dir = robots().unwrap();
    assert_eq!(model.links[model.tool_link].name, tool, "{rel}: tool link");
    let names: [String; 5] =
        std::array::from_fn(|k| model.joints[model.arm_joints[k]].name.clone());
    let xml = std::fs::read_to_string(dir.join(rel)).unwrap();
    let all = independent::joints(&xml);
    let base = model.links[model.base_link].name.clone();
    let fit = model.arm.urdf_fit().expect("a URDF arm reports its fit");
    assert_eq!(fit.is_exact(), exact, "{rel}: fit {fit:?}");
    for q in configs(&model, 200) {
        let reference = independent::fk(&all, &base, tool, &names, &q);
        let d = pose_diff(&reference, &model.arm.fk(&q));
        assert!(
            d <= 1e-12,
            "{rel}: FK differs from the origins' product by {d:e} at {q:?}"
        );
        let values = model.joint_values(&q, &[]);
        let d = pose_diff(&reference, &model.chain_fk(&values)[model.tool_link]);
        assert!(d <= 1e-12, "{rel}: chain FK differs by {d:e}");
    }
    // Round trips: the original configuration is among the solutions, every solution
    // reproduces the target by the file's FK.
    let arm = &model.arm;
    let (mut missing, mut wrong) = (0, 0);
    for q in configs(&model, 10_000) {
        let target = independent::fk(&all, &base, tool, &names, &q);
        let candidates = arm.ik_candidates(&target, &arm.home()).unwrap();
        let mut found = false;
        for c in &candidates.candidates {
            if let (CandidateStatus::Solution, Some(s)) = (c.status, c.q) {
                let reached = independent::fk(&all, &base, tool, &names, &s);
                // A solution clamped onto a limit reproduces the target to the clamp's lever.
                let tol = if c.clamped.is_empty() {
                    REFINED_TOLERANCE
                } else {
                    LIMIT_CLAMP_TOLERANCE * (1.0 + arm.scale())
                };
                if pose_diff(&reached, &target) > tol {
                    wrong += 1;
                }
                let d = (s - q).map(|x| {
                    (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI
                });
                if d.amax() < 1e-6 {
                    found = true;
                }
            }
        }
        if !found {
            missing += 1;
            if missing < 6 {
                eprintln!("missing {q:?}");
                for c in &candidates.candidates {
                    eprintln!(
                        "  {:?} {:?} {:e} {:e}",
                        c.status,
                        c.q.map(|x| x - q),
                        c.position_error,
                        c.rotation_error
                    );
                }
            }
        }
    }
    assert_eq!(
        (missing, wrong),
        (0, 0),
        "{rel}: round trips missing / wrong"
    );
}

#[test]
fn wx250_loads_and_solves_exactly() {
    check_robot("wx250/wx250.urdf", "wx250/ee_gripper_link", true);
}

#[test]
fn so101_loads_and_solves_exactly_to_the_file() {
    check_robot("so101/so101.urdf", "gripper_frame_link", false);
}

#[test]
fn youbot_loads_and_solves_exactly() {
    check_robot("youbot_arm/youbot_arm.urdf", "gripper_palm_link", true);
}

/// Task space on the SO-101, whose tool point is 7.9 mm off the roll axis: the position of
/// `fk_xyzpr` is the tool point, and `ik_xyzpr` of it reaches that point exactly.
#[test]
fn so101_task_space_is_the_tool_point() {
    let Some(model) = load("so101/so101.urdf") else {
        return;
    };
    let arm = &model.arm;
    for q in configs(&model, 200) {
        let x = arm.fk_xyzpr(&q);
        let tool = arm.fk(&q).translation.vector;
        assert!(
            (x.position - tool).norm() < 1e-12,
            "{:?} vs {tool:?}",
            x.position
        );
        if let Ok(s) = arm.ik_xyzpr(&x, &q) {
            let reached = arm.fk(&s.q).translation.vector;
            assert!(
                (reached - x.position).norm() < 1e-9,
                "{:e}",
                (reached - x.position).norm()
            );
        }
    }
}

/// `ik_nearest` on the SO-101 for tilted targets: the position kept exactly, the joints
/// within the limits whenever a solution within them reaches a nearby orientation.
#[test]
fn so101_nearest_reachable_keeps_the_position_within_the_limits() {
    let Some(model) = load("so101/so101.urdf") else {
        return;
    };
    let arm = &model.arm;
    let (mut solved, mut total) = (0, 0);
    for q in configs(&model, 100) {
        for tilt in [0.02, 0.1, 0.3] {
            let target = arm.fk(&q) * Isometry3::rotation(Vector3::x() * tilt);
            total += 1;
            // Turning the approach about the tool point can move the wrist out of reach, or
            // onto branches outside the limits only: those are errors, not wrong answers.
            if let Ok((s, reached, _)) = arm.ik_nearest(&target, &q) {
                solved += 1;
                let d = (arm.fk(&s.q).translation.vector - target.translation.vector).norm();
                assert!(d < 1e-9, "position moved by {d:e}");
                assert!(pose_diff(&arm.fk(&s.q), &reached) < 1e-9);
                assert!(arm.limit_violations(&s.q).is_empty());
            }
        }
    }
    assert!(solved * 4 >= total * 3, "{solved} of {total}");
}
