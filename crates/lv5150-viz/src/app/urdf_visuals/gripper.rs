//! The file's gripper in the arm's visuals: which joints the gripper control drives, their
//! closed and open values, and the chain of joint steps from a link's rigid ancestor (on a
//! DH frame) down to the link.

use lv5150_kin::urdf::{JointKind, UrdfModel};

use crate::app::arm_scene::{GripperJoint, JointStep};

/// The joints the gripper control drives: the loader's gripper joints (driven joints below
/// the arm's fifth joint; mimic joints follow them).
#[must_use]
pub fn gripper_joints(model: &UrdfModel) -> Vec<usize> {
    model.gripper_joints.clone()
}

/// The gripper control's view of joint `ji`: its name, and its limits as closed (the
/// one nearer zero) and open (a full turn each way when the file gives none).
pub(super) fn gripper_joint(model: &UrdfModel, ji: usize) -> GripperJoint {
    let j = &model.joints[ji];
    let prismatic = j.kind == JointKind::Prismatic;
    let (lower, upper) = if j.lower.is_finite() && j.upper.is_finite() {
        (j.lower, j.upper)
    } else {
        (-std::f64::consts::PI, std::f64::consts::PI)
    };
    let (closed, open) = if lower.abs() <= upper.abs() {
        (lower, upper)
    } else {
        (upper, lower)
    };
    GripperJoint {
        name: j.name.clone(),
        closed,
        open,
        prismatic,
    }
}

/// The link's chain of joints (gripper joints and any fixed joints between them) from its
/// rigid ancestor, top down, and that ancestor. Fixed joints are steps that never move.
pub(super) fn joint_steps(
    model: &UrdfModel,
    link: usize,
    drivers: &[usize],
) -> (usize, Vec<JointStep>) {
    let mut steps = Vec::new();
    let mut l = link;
    while !model.links[l].moving_joints.is_empty() && steps.len() <= model.joints.len() {
        let Some(ji) = model.links[l].parent_joint else {
            break;
        };
        let j = &model.joints[ji];
        let (driver, multiplier, offset) = match (&j.mimic, j.kind.is_single_dof()) {
            (_, false) => (usize::MAX, 0.0, 0.0),
            (Some(m), true) => match drivers.iter().position(|&d| d == m.joint) {
                Some(d) => (d, m.multiplier, m.offset),
                None => (usize::MAX, 0.0, m.offset),
            },
            (None, true) => match drivers.iter().position(|&d| d == ji) {
                Some(d) => (d, 1.0, 0.0),
                None => (usize::MAX, 0.0, 0.0),
            },
        };
        steps.push(JointStep {
            before: j.parent_from_joint,
            axis: j.axis,
            prismatic: j.kind == JointKind::Prismatic,
            driver,
            multiplier,
            offset,
        });
        l = j.parent;
    }
    steps.reverse();
    if let Some(first) = steps.first_mut() {
        first.before = model.links[l].dh_frame_from_link * first.before;
    }
    (l, steps)
}
