//! Finding the arm in a URDF tree: the base link, the five joints of the chain, the tool
//! link, and the gripper joints left out.
//!
//! The rule, when no tool link is named:
//! 1. From the base link, follow the only branch that has driven revolute (or continuous)
//!    joints below it; the first five such joints are the arm. Fixed joints between them are
//!    part of the chain; any other joint on the way (prismatic, mimic, floating) is refused.
//! 2. The tool link is among the links fixed to the fifth joint's child (through fixed joints
//!    only, the child itself included): first those whose name says it is the tool point
//!    (a word `tcp`, `tool`, `tool0`, `ee`, `eef`, `effector`, `endeffector`, `grasp`, `tip`,
//!    or `end_effector`, `gripper_frame`, `grasp_frame` in the name), the deepest of them;
//!    else the deepest link that is not a sensor frame (a word `camera`, `cam`, `optical`,
//!    `depth`, `rgb`, `imu`, `lidar`, `laser`, `sensor`, `ar`, `tag`, `marker`).
//!    Links tied with the chosen one are reported as alternatives.
//! 3. Driven joints below the fifth joint (a jaw, fingers) are the gripper joints.

use super::{JointKind, Tree};
use crate::error::ModelError;
use crate::error::UrdfError;

/// The arm found in the tree.
pub(super) struct Found {
    pub base: usize,
    pub arm_joints: [usize; 5],
    pub tool: usize,
    pub alternatives: Vec<String>,
    pub gripper_joints: Vec<usize>,
}

/// Whether a revolute or continuous joint that is not a mimic: one the arm or a user drives.
fn is_driven_revolute(tree: &Tree, ji: usize) -> bool {
    let j = &tree.joints[ji];
    matches!(j.kind, JointKind::Revolute | JointKind::Continuous) && j.mimic.is_none()
}

fn link_named(tree: &Tree, name: &str) -> Result<usize, ModelError> {
    tree.links
        .iter()
        .position(|l| l.name == name)
        .ok_or_else(|| {
            ModelError::from(UrdfError::UnknownLink {
                link: name.to_owned(),
                links: tree.links.iter().map(|l| l.name.clone()).collect(),
            })
        })
}

/// Finds the base link, the chain and the tool link (see the module documentation).
pub(super) fn find(
    tree: &Tree,
    base_link: Option<&str>,
    tool_link: Option<&str>,
) -> Result<Found, ModelError> {
    let n = tree.links.len();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (ji, j) in tree.joints.iter().enumerate() {
        children[j.parent].push(ji);
    }
    let base = match base_link {
        Some(name) => link_named(tree, name)?,
        None => 0,
    };
    // The base hangs from the root by fixed joints only.
    let mut l = base;
    while let Some(ji) = tree.links[l].parent_joint {
        let j = &tree.joints[ji];
        if j.kind != JointKind::Fixed {
            return Err(not_family(
                &j.name,
                format!(
                    "a {} joint above the base link {:?} (the base must be fixed to the root)",
                    j.kind.name(),
                    tree.links[base].name
                ),
            ));
        }
        l = j.parent;
    }
    let (arm_joints, tool, alternatives) = if let Some(name) = tool_link {
        let tool = link_named(tree, name)?;
        (named_chain(tree, base, tool)?, tool, Vec::new())
    } else {
        let (arm_joints, flange) = default_chain(tree, &children, base)?;
        let (tool, alternatives) = default_tool(tree, &children, flange);
        (arm_joints, tool, alternatives)
    };
    let gripper_joints = gripper_joints(tree, &children, tree.joints[arm_joints[4]].child, tool);
    Ok(Found {
        base,
        arm_joints,
        tool,
        alternatives,
        gripper_joints,
    })
}

fn not_family(joint: &str, condition: String) -> ModelError {
    ModelError::from(UrdfError::NotFamily {
        joint: joint.to_owned(),
        condition,
        value: 0.0,
    })
}

/// A joint on the arm's path that is neither fixed nor a driven revolute joint.
fn refuse_on_path(tree: &Tree, ji: usize) -> ModelError {
    let j = &tree.joints[ji];
    if j.mimic.is_some() {
        not_family(
            &j.name,
            "a mimic joint in the arm's chain (the family's joints are independent)".into(),
        )
    } else {
        not_family(
            &j.name,
            format!(
                "a {} joint in the arm's chain (the family has only revolute joints)",
                j.kind.name()
            ),
        )
    }
}

fn joint_count(tree: &Tree, base: usize, end: usize, found: &[usize]) -> ModelError {
    ModelError::from(UrdfError::JointCount {
        root: tree.links[base].name.clone(),
        tool: tree.links[end].name.clone(),
        count: found.len(),
        joints: found
            .iter()
            .map(|&ji| tree.joints[ji].name.clone())
            .collect(),
    })
}

/// The chain from `base` to a named tool link: exactly five driven revolute joints.
fn named_chain(tree: &Tree, base: usize, tool: usize) -> Result<[usize; 5], ModelError> {
    let mut path = Vec::new();
    let mut l = tool;
    while l != base {
        let Some(ji) = tree.links[l].parent_joint else {
            return Err(ModelError::from(UrdfError::AmbiguousChain {
                link: tree.links[tool].name.clone(),
                condition: format!(
                    "the tool link is not below the base link {:?}",
                    tree.links[base].name
                ),
            }));
        };
        path.push(ji);
        l = tree.joints[ji].parent;
    }
    path.reverse();
    let mut arm = Vec::new();
    for ji in path {
        if is_driven_revolute(tree, ji) {
            arm.push(ji);
        } else if tree.joints[ji].kind != JointKind::Fixed {
            return Err(refuse_on_path(tree, ji));
        }
    }
    <[usize; 5]>::try_from(arm.as_slice()).map_err(|_| joint_count(tree, base, tool, &arm))
}

/// The first five driven revolute joints down the only branch that has them; returns them
/// and the fifth joint's child link.
fn default_chain(
    tree: &Tree,
    children: &[Vec<usize>],
    base: usize,
) -> Result<([usize; 5], usize), ModelError> {
    let n = tree.links.len();
    // Links are parents first: a reverse pass fills "has a driven revolute joint below".
    let mut below = vec![false; n];
    for l in (0..n).rev() {
        below[l] = children[l]
            .iter()
            .any(|&ji| is_driven_revolute(tree, ji) || below[tree.joints[ji].child]);
    }
    let mut arm = Vec::with_capacity(5);
    let mut link = base;
    while arm.len() < 5 {
        let next: Vec<usize> = children[link]
            .iter()
            .copied()
            .filter(|&ji| is_driven_revolute(tree, ji) || below[tree.joints[ji].child])
            .collect();
        let ji = match next.as_slice() {
            [] => return Err(joint_count(tree, base, link, &arm)),
            [one] => *one,
            many => {
                let names: Vec<String> = many
                    .iter()
                    .map(|&ji| format!("{:?}", tree.joints[ji].name))
                    .collect();
                return Err(ModelError::from(UrdfError::AmbiguousChain {
                    link: tree.links[link].name.clone(),
                    condition: format!(
                        "the tree branches into {} chains with revolute joints ({})",
                        many.len(),
                        names.join(", ")
                    ),
                }));
            }
        };
        if is_driven_revolute(tree, ji) {
            arm.push(ji);
        } else if tree.joints[ji].kind != JointKind::Fixed {
            return Err(refuse_on_path(tree, ji));
        }
        link = tree.joints[ji].child;
    }
    let arm =
        <[usize; 5]>::try_from(arm.as_slice()).map_err(|_| joint_count(tree, base, link, &arm))?;
    Ok((arm, link))
}

/// The lower-case words of a link name (split at anything not a letter or digit).
fn words(name: &str) -> Vec<String> {
    name.to_lowercase()
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_owned)
        .collect()
}

/// Whether a link's name says it is the tool point.
pub(super) fn names_tool_point(name: &str) -> bool {
    const WORDS: [&str; 9] = [
        "tcp",
        "tool",
        "tool0",
        "ee",
        "eef",
        "effector",
        "endeffector",
        "grasp",
        "tip",
    ];
    const PHRASES: [&str; 3] = ["end_effector", "gripper_frame", "grasp_frame"];
    let lower = name.to_lowercase();
    words(name).iter().any(|w| WORDS.contains(&w.as_str()))
        || PHRASES.iter().any(|p| lower.contains(p))
}

/// Whether a link's name says it is a sensor frame.
pub(super) fn names_sensor(name: &str) -> bool {
    const WORDS: [&str; 12] = [
        "camera", "cam", "optical", "depth", "rgb", "imu", "lidar", "laser", "sensor", "ar", "tag",
        "marker",
    ];
    words(name).iter().any(|w| WORDS.contains(&w.as_str()))
}

/// The tool link among the links fixed to `flange` (see the module documentation), and the
/// links tied with it.
fn default_tool(tree: &Tree, children: &[Vec<usize>], flange: usize) -> (usize, Vec<String>) {
    // (link, depth in fixed joints from the flange), breadth first.
    let mut fixed = vec![(flange, 0usize)];
    let mut i = 0;
    while i < fixed.len() {
        let (l, depth) = fixed[i];
        for &ji in &children[l] {
            if tree.joints[ji].kind == JointKind::Fixed {
                fixed.push((tree.joints[ji].child, depth + 1));
            }
        }
        i += 1;
    }
    let score = |&(l, depth): &(usize, usize)| {
        let name = &tree.links[l].name;
        let rank = if names_tool_point(name) {
            2
        } else {
            u8::from(!names_sensor(name))
        };
        (rank, depth)
    };
    let best = fixed.iter().map(score).max().unwrap_or((1, 0));
    let mut tied = fixed.iter().filter(|c| score(c) == best).map(|c| c.0);
    let tool = tied.next().unwrap_or(flange);
    let alternatives = tied.map(|l| tree.links[l].name.clone()).collect();
    (tool, alternatives)
}

/// Driven joints (not mimics) below `flange` that are not on the way to `tool`.
fn gripper_joints(tree: &Tree, children: &[Vec<usize>], flange: usize, tool: usize) -> Vec<usize> {
    let mut on_path = Vec::new();
    let mut l = tool;
    while l != flange {
        let Some(ji) = tree.links[l].parent_joint else {
            break;
        };
        on_path.push(ji);
        l = tree.joints[ji].parent;
    }
    let mut out = Vec::new();
    let mut stack = vec![flange];
    while let Some(l) = stack.pop() {
        for &ji in &children[l] {
            let j = &tree.joints[ji];
            if j.kind.is_single_dof() && j.mimic.is_none() && !on_path.contains(&ji) {
                out.push(ji);
            }
            stack.push(j.child);
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tool_point_names() {
        for name in [
            "tcp",
            "tool0",
            "wx250/ee_gripper_link",
            "gripper_frame_link",
            "end_effector_link",
            "panda_EEF",
            "grasp_point",
        ] {
            assert!(names_tool_point(name), "{name}");
        }
        for name in ["gripper_link", "wrist_link", "tooling_plate", "feet"] {
            assert!(!names_tool_point(name), "{name}");
        }
    }

    #[test]
    fn sensor_names() {
        for name in [
            "camera_link",
            "wrist_cam",
            "camera_color_optical_frame",
            "ar_tag",
        ] {
            assert!(names_sensor(name), "{name}");
        }
        for name in ["gripper_palm_link", "arm_link_5", "card"] {
            assert!(!names_sensor(name), "{name}");
        }
    }
}
