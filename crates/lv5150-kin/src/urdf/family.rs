//! Finding the arm's chain in a URDF tree and deriving the family's DH model from the joint
//! axes (all in the root frame at the zero configuration).
//!
//! With `z_k` the DH axis of joint k, `x_k` the DH x axis of frame k and `o_k` its origin:
//! `z0 = ±w0` (pointing up rather than down), `o0` the root origin's foot on the yaw axis,
//! `x0` the root's x (or y) made perpendicular to `z0`. The shoulder axis must be
//! perpendicular to `z0`; `z1 = ±w1` with `x1 = z0 × z1` chosen so that `a1 ≥ 0`; `o1` is where
//! the shoulder axis crosses the arm's plane (through the yaw axis, perpendicular to `z1`);
//! `d1`, `a1` are its coordinates along `z0`, `x1`. The elbow and wrist-pitch axes must be
//! parallel to `z1`; `o2`, `o3` are where they cross the plane, `a2 = |o2 − o1|`,
//! `a3 = |o3 − o2|` (> 0) and `x2`, `x3` point along them. The roll axis must be
//! perpendicular to `z1` and lie in the plane; `o4` is the foot of `o3` on it, `z4 = ±w4`
//! pointing to the tool point (`d5 ≥ 0`), `x4 = z1 × z4`, `a4 = (o4 − o3)·x4`. `x5` is the
//! tool's x made perpendicular to `z4`. Offsets are the angles from `x_k` to `x_{k+1}` about
//! `z_k`, directions the signs of `w_k · z_k`; the tool transform is what remains.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::{JointKind, Tree, UrdfModel, dh_frame};
use crate::{Arm, ArmSpec, DhParams, Direction, Joint, Joints, ModelError, MotionLimits};

use super::UrdfOptions;

fn not_family(file: &str, joint: &str, condition: impl Into<String>, value: f64) -> ModelError {
    ModelError::UrdfNotFamily {
        file: file.to_owned(),
        joint: joint.to_owned(),
        condition: condition.into(),
        value,
    }
}

/// Whether a single-DOF joint that is not a mimic: one that the arm or a user drives.
fn is_driven_revolute(tree: &Tree, ji: usize) -> bool {
    let j = &tree.joints[ji];
    matches!(j.kind, JointKind::Revolute | JointKind::Continuous) && j.mimic.is_none()
}

/// The default tool link: down from the root through the only branch that has revolute
/// joints, then through fixed joints while there is exactly one.
fn default_tool(tree: &Tree, file: &str) -> Result<usize, ModelError> {
    let n = tree.links.len();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (ji, j) in tree.joints.iter().enumerate() {
        children[j.parent].push(ji);
    }
    // Links are parents first: a reverse pass fills "has a driven revolute joint below".
    let mut below = vec![false; n];
    for l in (0..n).rev() {
        below[l] = children[l]
            .iter()
            .any(|&ji| is_driven_revolute(tree, ji) || below[tree.joints[ji].child]);
    }
    let mut link = 0;
    loop {
        let arm: Vec<usize> = children[link]
            .iter()
            .copied()
            .filter(|&ji| is_driven_revolute(tree, ji) || below[tree.joints[ji].child])
            .collect();
        let next = match arm.as_slice() {
            [one] => *one,
            [] => {
                let fixed: Vec<usize> = children[link]
                    .iter()
                    .copied()
                    .filter(|&ji| tree.joints[ji].kind == JointKind::Fixed)
                    .collect();
                match fixed.as_slice() {
                    [] => return Ok(link),
                    [one] => *one,
                    many => {
                        return Err(ModelError::UrdfAmbiguousChain {
                            file: file.to_owned(),
                            link: tree.links[link].name.clone(),
                            condition: format!(
                                "the chain ends in {} fixed links ({})",
                                many.len(),
                                names(tree, many)
                            ),
                        });
                    }
                }
            }
            many => {
                return Err(ModelError::UrdfAmbiguousChain {
                    file: file.to_owned(),
                    link: tree.links[link].name.clone(),
                    condition: format!(
                        "the tree branches into {} chains with revolute joints ({})",
                        many.len(),
                        names(tree, many)
                    ),
                });
            }
        };
        link = tree.joints[next].child;
    }
}

fn names(tree: &Tree, joints: &[usize]) -> String {
    joints
        .iter()
        .map(|&ji| format!("{:?}", tree.joints[ji].name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Joints from the root down to `link`.
fn path_to(tree: &Tree, link: usize) -> Vec<usize> {
    let mut path = Vec::new();
    let mut l = link;
    while let Some(ji) = tree.links[l].parent_joint {
        path.push(ji);
        l = tree.joints[ji].parent;
        if path.len() > tree.joints.len() {
            break; // unreachable on a validated tree
        }
    }
    path.reverse();
    path
}

/// The signed angle from `a` to `b` about `n` (all unit, `a`, `b` perpendicular to `n`).
fn angle(a: &Vector3<f64>, b: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
    let t = n.dot(&a.cross(b)).atan2(a.dot(b));
    if t.abs() < 1e-15 { 0.0 } else { t }
}

fn orthogonal(v: &Vector3<f64>, to: &Vector3<f64>) -> Vector3<f64> {
    (v - v.dot(to) * to).normalize()
}

fn snap(x: f64) -> f64 {
    if x.abs() < 1e-15 { 0.0 } else { x }
}

/// An isometry with tiny translations and rotations set exactly to zero, so that identity
/// mounts and tools are recognised.
fn clean(t: Isometry3<f64>) -> Isometry3<f64> {
    let v = t.translation.vector.map(snap);
    let r = if t.rotation.angle() < 1e-15 {
        UnitQuaternion::identity()
    } else {
        t.rotation
    };
    Isometry3::from_parts(Translation3::from(v), r)
}

#[allow(clippy::too_many_lines)] // the derivation reads best as one sequence
pub(super) fn derive(
    mut tree: Tree,
    robot_name: &str,
    file: &str,
    options: &UrdfOptions,
) -> Result<UrdfModel, ModelError> {
    let tol = if options.tolerance.is_finite() && options.tolerance > 0.0 {
        options.tolerance
    } else {
        1e-9
    };
    let tool_link = match &options.tool_link {
        Some(name) => tree
            .links
            .iter()
            .position(|l| &l.name == name)
            .ok_or_else(|| ModelError::UrdfUnknownLink {
                file: file.to_owned(),
                link: name.clone(),
            })?,
        None => default_tool(&tree, file)?,
    };
    let path = path_to(&tree, tool_link);
    let mut arm_joints = Vec::new();
    for &ji in &path {
        let j = &tree.joints[ji];
        match j.kind {
            JointKind::Fixed => {}
            JointKind::Revolute | JointKind::Continuous => {
                if j.mimic.is_some() {
                    return Err(not_family(
                        file,
                        &j.name,
                        "a mimic joint in the arm's chain (the family's joints are independent)",
                        0.0,
                    ));
                }
                arm_joints.push(ji);
            }
            k => {
                return Err(not_family(
                    file,
                    &j.name,
                    format!(
                        "a {} joint in the arm's chain (the family has only revolute joints)",
                        k.name()
                    ),
                    0.0,
                ));
            }
        }
    }
    let Ok(arm_joints) = <[usize; 5]>::try_from(arm_joints.as_slice()) else {
        return Err(ModelError::UrdfJointCount {
            file: file.to_owned(),
            root: tree.links[0].name.clone(),
            tool: tree.links[tool_link].name.clone(),
            count: arm_joints.len(),
            joints: arm_joints
                .iter()
                .map(|&ji| tree.joints[ji].name.clone())
                .collect(),
        });
    };
    for (k, &ji) in arm_joints.iter().enumerate() {
        tree.joints[ji].arm_joint = Some(k);
    }
    let name = |k: usize| tree.joints[arm_joints[k]].name.as_str();

    // Every link at the zero configuration.
    let zero = vec![0.0; tree.joints.len()];
    let root_from_link = chain(&tree, &zero);
    let joint_frame = |k: usize| {
        let j = &tree.joints[arm_joints[k]];
        root_from_link[j.parent] * j.parent_from_joint
    };
    let frames: [Isometry3<f64>; 5] = std::array::from_fn(joint_frame);
    let w: [Vector3<f64>; 5] =
        std::array::from_fn(|k| frames[k].rotation * tree.joints[arm_joints[k]].axis.into_inner());
    let c: [Vector3<f64>; 5] = std::array::from_fn(|k| frames[k].translation.vector);

    // Frame 0.
    let z0 = if w[0].z >= 0.0 { w[0] } else { -w[0] };
    let o0 = c[0] - c[0].dot(&z0) * z0;
    let reference = if Vector3::x().dot(&z0).abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let x0 = orthogonal(&reference, &z0);
    // Frame 1: the shoulder.
    let dev = w[1].dot(&z0);
    if dev.abs() > tol {
        return Err(not_family(
            file,
            name(1),
            format!(
                "the shoulder axis must be perpendicular to the yaw axis of {:?}",
                name(0)
            ),
            dev,
        ));
    }
    let mut z1 = orthogonal(&w[1], &z0);
    let o1 = c[1] - (c[1] - o0).dot(&z1) * z1;
    let mut x1 = z0.cross(&z1);
    let mut a1 = (o1 - o0).dot(&x1);
    if a1 < -tol {
        z1 = -z1;
        x1 = -x1;
        a1 = -a1;
    }
    let d1 = (o1 - o0).dot(&z0);
    // Frames 2 and 3: elbow and wrist pitch, parallel to the shoulder.
    for (k, wk) in w.iter().enumerate().take(4).skip(2) {
        let dev = wk.cross(&z1).norm();
        if dev > tol {
            return Err(not_family(
                file,
                name(k),
                format!(
                    "the axis must be parallel to the shoulder axis of {:?}",
                    name(1)
                ),
                dev,
            ));
        }
    }
    let foot = |p: &Vector3<f64>| p - (p - o1).dot(&z1) * z1;
    let o2 = foot(&c[2]);
    let o3 = foot(&c[3]);
    let a2 = (o2 - o1).norm();
    if a2 <= tol {
        return Err(not_family(
            file,
            name(2),
            format!(
                "the axis must be apart from the shoulder axis of {:?} (a2 > 0)",
                name(1)
            ),
            a2,
        ));
    }
    let a3 = (o3 - o2).norm();
    if a3 <= tol {
        return Err(not_family(
            file,
            name(3),
            format!(
                "the axis must be apart from the elbow axis of {:?} (a3 > 0)",
                name(2)
            ),
            a3,
        ));
    }
    let x2 = (o2 - o1) / a2;
    let x3 = (o3 - o2) / a3;
    // Frame 4: the roll axis, in the arm's plane, perpendicular to the pitch axes.
    let dev = w[4].dot(&z1);
    if dev.abs() > tol {
        return Err(not_family(
            file,
            name(4),
            "the roll axis must be perpendicular to the pitch axes",
            dev,
        ));
    }
    let lateral = (c[4] - o1).dot(&z1);
    if lateral.abs() > tol {
        return Err(not_family(
            file,
            name(4),
            "the roll axis must lie in the arm's plane (through the yaw axis, perpendicular to \
             the pitch axes), it is offset across it",
            lateral,
        ));
    }
    let tool0 = root_from_link[tool_link];
    let mut z4 = orthogonal(&w[4], &z1);
    let c4 = c[4] - lateral * z1;
    let o4 = c4 + (o3 - c4).dot(&z4) * z4;
    let mut d5 = (tool0.translation.vector - o4).dot(&z4);
    if d5 < -tol {
        z4 = -z4;
        d5 = -d5;
    }
    let x4 = z1.cross(&z4);
    let a4 = (o4 - o3).dot(&x4);
    // Frame 5: x along the tool's x (or y) across the roll axis.
    let tool_r = tool0.rotation.to_rotation_matrix();
    let tx = tool_r.matrix().column(0).into_owned();
    let ty = tool_r.matrix().column(1).into_owned();
    let x5 = if (tx - tx.dot(&z4) * z4).norm() > 1e-6 {
        orthogonal(&tx, &z4)
    } else {
        orthogonal(&ty, &z4)
    };
    let z = [z0, z1, z1, z1, z4];
    let offsets = [
        angle(&x0, &x1, &z0),
        angle(&x1, &x2, &z1),
        angle(&x2, &x3, &z1),
        angle(&x3, &x4, &z1),
        angle(&x4, &x5, &z4),
    ];
    let joints: [Joint; 5] = std::array::from_fn(|k| {
        let j = &tree.joints[arm_joints[k]];
        Joint {
            name: j.name.clone(),
            offset: offsets[k],
            direction: if w[k].dot(&z[k]) > 0.0 {
                Direction::Positive
            } else {
                Direction::Negative
            },
            lower: j.lower,
            upper: j.upper,
            weight: 1.0,
        }
    });
    let home: [f64; 5] = std::array::from_fn(|k| {
        let j = &joints[k];
        if j.lower <= 0.0 && 0.0 <= j.upper {
            0.0
        } else if j.lower.is_finite() && j.upper.is_finite() {
            0.5 * (j.lower + j.upper)
        } else if j.lower.is_finite() {
            j.lower
        } else {
            j.upper
        }
    });
    let y0 = z0.cross(&x0);
    let mount = clean(Isometry3::from_parts(
        Translation3::from(o0),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[x0, y0, z0]),
        )),
    ));
    let mut spec = ArmSpec {
        name: if robot_name.trim().is_empty() {
            "URDF arm".to_owned()
        } else {
            robot_name.to_owned()
        },
        dh: DhParams {
            d1: snap(d1),
            a1: snap(a1),
            a2,
            a3,
            a4: snap(a4),
            d5: snap(d5),
        },
        joints,
        mount,
        tool: Isometry3::identity(),
        symmetric_tool: false,
        home,
        motion: motion_limits(&tree, &arm_joints),
    };
    let flange = Arm::new(spec.clone())?.link_frames(&Joints::zeros()).links[4];
    spec.tool = clean(flange.inverse() * tool0);
    let arm = Arm::new(spec)?;

    // The derived model must be the chain: check on a few configurations.
    let scale = 1.0 + arm.scale();
    for case in 0..6 {
        let q = Joints::from_fn(|i, _| 2.5 * (1.3 * f64::from(case) + 0.7 * i as f64 + 0.4).sin());
        let mut values = zero.clone();
        for (k, &ji) in arm_joints.iter().enumerate() {
            values[ji] = q[k];
        }
        let reference = chain(&tree, &values)[tool_link];
        let analytic = arm.fk(&q);
        let dp = (reference.translation.vector - analytic.translation.vector).norm() / scale;
        let dr = reference.rotation.angle_to(&analytic.rotation);
        if dp.max(dr) > 10.0 * tol + 1e-12 {
            return Err(not_family(
                file,
                name(4),
                "the derived model disagrees with the URDF chain (a structure the checks missed)",
                dp.max(dr),
            ));
        }
    }

    // Each link's DH frame and fixed transform, at the zero configuration.
    let frames0 = arm.link_frames(&Joints::zeros());
    for (l, root_from_this) in root_from_link.iter().enumerate() {
        let p = path_to(&tree, l);
        let dh = p
            .iter()
            .filter(|&&ji| tree.joints[ji].arm_joint.is_some())
            .count();
        let after_last_arm = p
            .iter()
            .rposition(|&ji| tree.joints[ji].arm_joint.is_some())
            .map_or(0, |i| i + 1);
        let moving = p[after_last_arm..]
            .iter()
            .copied()
            .filter(|&ji| tree.joints[ji].kind != JointKind::Fixed)
            .collect();
        let link = &mut tree.links[l];
        link.dh_frame = dh;
        link.dh_frame_from_link = clean(dh_frame(&frames0, dh).inverse() * root_from_this);
        link.moving_joints = moving;
    }
    Ok(UrdfModel {
        arm,
        name: robot_name.to_owned(),
        source: None,
        links: tree.links,
        joints: tree.joints,
        arm_joints,
        tool_link,
    })
}

/// The URDF's velocity and acceleration limits where given (finite, > 0), the defaults of
/// [`MotionLimits`] elsewhere.
fn motion_limits(tree: &Tree, arm_joints: &[usize; 5]) -> MotionLimits {
    let mut m = MotionLimits::default();
    for (k, &ji) in arm_joints.iter().enumerate() {
        let j = &tree.joints[ji];
        if j.velocity.is_finite() && j.velocity > 0.0 && j.velocity <= 1e6 {
            m.velocity[k] = j.velocity;
        }
        if j.acceleration.is_finite() && j.acceleration > 0.0 && j.acceleration <= 1e6 {
            m.acceleration[k] = j.acceleration;
        }
    }
    m
}

/// `root_from_link` for every link of the tree (links are parents first).
fn chain(tree: &Tree, values: &[f64]) -> Vec<Isometry3<f64>> {
    let mut out = vec![Isometry3::identity(); tree.links.len()];
    for (i, link) in tree.links.iter().enumerate() {
        if let Some(ji) = link.parent_joint {
            let j = &tree.joints[ji];
            out[i] = out[j.parent] * j.parent_from_child(values.get(ji).copied().unwrap_or(0.0));
        }
    }
    out
}
