//! The checks of one URDF joint (its links, kind, origin, axis, limits, speeds, mimic) and
//! of the mimic joints together.

use std::collections::HashMap;

use nalgebra::{Unit, Vector3};

use super::values::{bad, check_values, pose};
use super::{JointKind, Mimic, UrdfJoint};
use crate::arm::MAX_JOINT_MAGNITUDE;
use crate::error::{ModelError, UrdfError};

/// What a joint's checks look names up in.
pub(super) struct Names<'a> {
    pub robot: &'a urdf_rs::Robot,
    pub links: &'a HashMap<&'a str, usize>,
    pub joints: &'a HashMap<&'a str, usize>,
}

/// One joint, checked: its links exist and it is the only parent of its child (recorded in
/// `parent_of`), its origin, axis, limits and mimic are sane.
pub(super) fn joint(
    names: &Names<'_>,
    ji: usize,
    j: &urdf_rs::Joint,
    parent_of: &mut [Option<usize>],
) -> Result<UrdfJoint, ModelError> {
    let element = || format!("joint {:?}", j.name);
    let (parent, child) = links_of(names, ji, j, parent_of)?;
    let kind = kind_of(&j.joint_type);
    let parent_from_joint = pose(&element, &j.origin)?;
    let axis = joint_axis(j, kind)?;
    let (lower, upper) = limits(j, kind)?;
    check_speeds(j)?;
    let mimic = mimic_of(names, j)?;
    Ok(UrdfJoint {
        name: j.name.clone(),
        kind,
        parent,
        child,
        parent_from_joint,
        axis,
        lower,
        upper,
        velocity: j.limit.velocity,
        acceleration: j.limit.acceleration,
        effort: j.limit.effort,
        mimic,
        arm_joint: None,
    })
}

/// The joint's parent and child links: both exist, differ, and the child has no other
/// parent (recorded in `parent_of`).
fn links_of(
    names: &Names<'_>,
    ji: usize,
    j: &urdf_rs::Joint,
    parent_of: &mut [Option<usize>],
) -> Result<(usize, usize), ModelError> {
    let find = |role: &'static str, link: &str| {
        names.links.get(link).copied().ok_or_else(|| {
            ModelError::from(UrdfError::DanglingJoint {
                joint: j.name.clone(),
                role,
                link: link.to_owned(),
            })
        })
    };
    let parent = find("parent link", &j.parent.link)?;
    let child = find("child link", &j.child.link)?;
    if parent == child {
        return Err(ModelError::from(UrdfError::Cycle {
            link: j.child.link.clone(),
        }));
    }
    if let Some(first) = parent_of[child] {
        return Err(ModelError::from(UrdfError::TwoParents {
            link: j.child.link.clone(),
            first: names.robot.joints[first].name.clone(),
            second: j.name.clone(),
        }));
    }
    parent_of[child] = Some(ji);
    Ok((parent, child))
}

fn kind_of(t: &urdf_rs::JointType) -> JointKind {
    match t {
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        urdf_rs::JointType::Floating => JointKind::Floating,
        urdf_rs::JointType::Planar => JointKind::Planar,
        urdf_rs::JointType::Spherical => JointKind::Spherical,
    }
}

/// The joint's range: from `<limit>` for a revolute or prismatic joint (bounded numbers,
/// lower < upper; a missing `<limit>` reads as 0, 0 and is refused), unlimited for a
/// continuous one, none for the others.
fn limits(j: &urdf_rs::Joint, kind: JointKind) -> Result<(f64, f64), ModelError> {
    let element = || format!("joint {:?}", j.name);
    match kind {
        JointKind::Revolute | JointKind::Prismatic => {
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            for (field, x) in [("limit lower", lo), ("limit upper", hi)] {
                if x.is_nan() || (x.is_finite() && x.abs() > MAX_JOINT_MAGNITUDE) {
                    return Err(bad(
                        element(),
                        field,
                        x,
                        &format!(
                            "must be a number of at most {MAX_JOINT_MAGNITUDE:e} in magnitude, or infinite"
                        ),
                    ));
                }
            }
            #[allow(clippy::float_cmp)] // urdf-rs gives exactly 0, 0 for a missing <limit>
            if lo == hi {
                return Err(ModelError::from(UrdfError::MissingLimits {
                    joint: j.name.clone(),
                    kind: kind.name(),
                    value: lo,
                }));
            }
            if lo > hi {
                return Err(bad(
                    element(),
                    "limit lower",
                    lo,
                    &format!("must be below the upper limit {hi}"),
                ));
            }
            Ok((lo, hi))
        }
        JointKind::Continuous => Ok((f64::NEG_INFINITY, f64::INFINITY)),
        _ => Ok((0.0, 0.0)),
    }
}

/// Velocity, acceleration and effort limits: from 0 (not given) to 1e6.
fn check_speeds(j: &urdf_rs::Joint) -> Result<(), ModelError> {
    for (field, x) in [
        ("limit velocity", j.limit.velocity),
        ("limit acceleration", j.limit.acceleration),
        ("limit effort", j.limit.effort),
    ] {
        // +inf is how urdf-rs reports a missing acceleration; a finite value above
        // 1e6 (rad/s, m/s, per second) is no real joint's.
        if x.is_nan() || x < 0.0 || (x.is_finite() && x > 1e6) {
            return Err(bad(
                format!("joint {:?}", j.name),
                field,
                x,
                "must be a number from 0 (not given) to 1e6",
            ));
        }
    }
    Ok(())
}

/// The joint this one mimics, with a bounded multiplier and offset.
fn mimic_of(names: &Names<'_>, j: &urdf_rs::Joint) -> Result<Option<Mimic>, ModelError> {
    let Some(m) = &j.mimic else {
        return Ok(None);
    };
    let element = || format!("joint {:?}", j.name);
    let joint = names.joints.get(m.joint.as_str()).copied().ok_or_else(|| {
        ModelError::from(UrdfError::DanglingJoint {
            joint: j.name.clone(),
            role: "mimicked joint",
            link: m.joint.clone(),
        })
    })?;
    let multiplier = m.multiplier.unwrap_or(1.0);
    let offset = m.offset.unwrap_or(0.0);
    check_values(&element, "mimic multiplier", &[multiplier], 1e6, false)?;
    check_values(
        &element,
        "mimic offset",
        &[offset],
        MAX_JOINT_MAGNITUDE,
        false,
    )?;
    Ok(Some(Mimic {
        joint,
        multiplier,
        offset,
    }))
}

/// Refuses mimic joints that follow each other in a circle (no value would satisfy them).
pub(super) fn check_mimic_cycles(joints: &[UrdfJoint]) -> Result<(), ModelError> {
    // 0: not visited, 1: on the current path, 2: done (leads to a joint that is not a mimic).
    let mut state = vec![0u8; joints.len()];
    for start in 0..joints.len() {
        let mut path = Vec::new();
        let mut i = start;
        while state[i] == 0 {
            state[i] = 1;
            path.push(i);
            match &joints[i].mimic {
                Some(m) => i = m.joint,
                None => break,
            }
        }
        if state[i] == 1 && joints[i].mimic.is_some() && path.contains(&i) {
            return Err(ModelError::from(UrdfError::MimicCycle {
                joint: joints[i].name.clone(),
            }));
        }
        for p in path {
            state[p] = 2;
        }
    }
    Ok(())
}

/// The unit axis of a joint: as given for a movable joint (URDF's default is x), refused
/// when zero; ignored (x) for a fixed joint, whose axis means nothing.
fn joint_axis(j: &urdf_rs::Joint, kind: JointKind) -> Result<Unit<Vector3<f64>>, ModelError> {
    if !kind.is_single_dof() {
        return Ok(Vector3::x_axis());
    }
    let a = j.axis.xyz.0;
    let element = || format!("joint {:?}", j.name);
    check_values(&element, "axis", &a, 1e6, false)?;
    let v = Vector3::from(a);
    let norm = v.norm();
    if norm.is_nan() || norm <= 1e-9 {
        return Err(ModelError::from(UrdfError::ZeroAxis {
            joint: j.name.clone(),
            axis: a,
        }));
    }
    Ok(Unit::new_normalize(v))
}
