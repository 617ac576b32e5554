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

use super::{JointKind, Tree, UrdfModel, UrdfOptions, dh_frame, select};
use crate::error::UrdfError;
use crate::{
    Arm, ArmSpec, ChainFit, DhParams, Direction, Joint, Joints, ModelError, MotionLimits,
    SerialChain, UrdfFit,
};

fn not_family(joint: &str, condition: impl Into<String>, value: f64) -> ModelError {
    ModelError::from(UrdfError::NotFamily {
        joint: joint.to_owned(),
        condition: condition.into(),
        value,
    })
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

pub(super) fn derive(
    mut tree: Tree,
    robot_name: &str,
    options: &UrdfOptions,
) -> Result<UrdfModel, ModelError> {
    let tol = if options.tolerance.is_finite() && options.tolerance > 0.0 {
        options.tolerance.min(0.1)
    } else {
        UrdfOptions::DEFAULT_TOLERANCE
    };
    let found = select::find(
        &tree,
        options.base_link.as_deref(),
        options.tool_link.as_deref(),
    )?;
    let arm_joints = found.arm_joints;
    for (k, &ji) in arm_joints.iter().enumerate() {
        tree.joints[ji].arm_joint = Some(k);
    }
    // Every link in the base link's frame at the zero configuration.
    let zero = vec![0.0; tree.joints.len()];
    let root_from_link = chain(&tree, &zero);
    let base_from_root = root_from_link[found.base].inverse();
    let base_from_link: Vec<Isometry3<f64>> =
        root_from_link.iter().map(|t| base_from_root * t).collect();
    let mut spec = fit_family(
        &tree,
        &arm_joints,
        &base_from_link,
        found.tool,
        robot_name,
        tol,
    )?;
    let file_chain = serial_chain(&tree, &arm_joints, &base_from_link, found.tool);
    let fit = measure_fit(&Arm::new(spec.clone())?, &file_chain);
    let scale = 1.0 + Arm::new(spec.clone())?.scale();
    if fit.position_m / scale > 20.0 * tol || fit.rotation_rad > 20.0 * tol {
        return Err(not_family(
            &tree.joints[arm_joints[4]].name,
            "the nearest family model disagrees with the URDF chain by more than the tolerance              allows (a structure the checks missed)",
            fit.position_m.max(fit.rotation_rad),
        ));
    }
    spec.chain = Some(ChainFit {
        chain: file_chain,
        fit,
    });
    let arm = Arm::new(spec)?;
    assign_links(&mut tree, &arm, &base_from_link)?;
    Ok(UrdfModel {
        arm,
        name: robot_name.to_owned(),
        source: None,
        links: tree.links,
        joints: tree.joints,
        arm_joints,
        tool_link: found.tool,
        base_link: found.base,
        base_from_root,
        gripper_joints: found.gripper_joints,
        tool_link_alternatives: found.alternatives,
        missing_meshes: tree.missing,
    })
}

/// The family model nearest the chain: DH parameters, joint offsets and directions, mount
/// and tool, from the joint axes at the zero configuration (see the module documentation).
#[allow(clippy::too_many_lines)] // the derivation reads best as one sequence of frames
fn fit_family(
    tree: &Tree,
    arm_joints: &[usize; 5],
    base_from_link: &[Isometry3<f64>],
    tool_link: usize,
    robot_name: &str,
    tol: f64,
) -> Result<ArmSpec, ModelError> {
    let name = |k: usize| tree.joints[arm_joints[k]].name.as_str();
    let joint_frame = |k: usize| {
        let j = &tree.joints[arm_joints[k]];
        base_from_link[j.parent] * j.parent_from_joint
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
            name(4),
            "the roll axis must be perpendicular to the pitch axes",
            dev,
        ));
    }
    let lateral = (c[4] - o1).dot(&z1);
    if lateral.abs() > tol {
        return Err(not_family(
            name(4),
            "the roll axis must lie in the arm's plane (through the yaw axis, perpendicular to \
             the pitch axes), it is offset across it",
            lateral,
        ));
    }
    let tool0 = base_from_link[tool_link];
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
        motion: motion_limits(tree, arm_joints),
        chain: None,
    };
    let flange = Arm::new(spec.clone())?.link_frames(&Joints::zeros()).links[4];
    spec.tool = clean(flange.inverse() * tool0);
    Ok(spec)
}

/// The file's own chain: the fixed transforms between the arm's joint frames at zero.
fn serial_chain(
    tree: &Tree,
    arm_joints: &[usize; 5],
    base_from_link: &[Isometry3<f64>],
    tool_link: usize,
) -> SerialChain {
    let joint_frame = |k: usize| {
        let j = &tree.joints[arm_joints[k]];
        base_from_link[j.parent] * j.parent_from_joint
    };
    let at: [Isometry3<f64>; 5] = std::array::from_fn(joint_frame);
    let mut frames = [Isometry3::identity(); 6];
    frames[0] = at[0];
    for k in 1..5 {
        frames[k] = at[k - 1].inverse() * at[k];
    }
    frames[5] = at[4].inverse() * base_from_link[tool_link];
    SerialChain {
        frames,
        axes: std::array::from_fn(|k| tree.joints[arm_joints[k]].axis),
    }
}

/// The largest tool-pose difference between the DH model and the file's chain, over the
/// corners of the joint limits and 256 configurations spread within them (an unlimited joint
/// over one turn).
fn measure_fit(arm: &Arm, chain: &SerialChain) -> UrdfFit {
    // A low-discrepancy sequence (fractional parts of multiples of irrational numbers).
    const STEPS: [f64; 5] = [0.618_034, 0.414_214, 0.732_051, 0.236_068, 0.645_751];
    let range: [(f64, f64); 5] = std::array::from_fn(|i| {
        let j = &arm.joints()[i];
        if j.lower.is_finite() && j.upper.is_finite() {
            (j.lower, j.upper)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        }
    });
    let mut fit = UrdfFit {
        position_m: 0.0,
        rotation_rad: 0.0,
    };
    let mut check = |q: &Joints| {
        let a = arm.fk_dh(q);
        let b = chain.fk(q);
        fit.position_m = fit
            .position_m
            .max((a.translation.vector - b.translation.vector).norm());
        fit.rotation_rad = fit.rotation_rad.max(a.rotation.angle_to(&b.rotation));
    };
    for corner in 0..32u32 {
        let q = Joints::from_fn(|i, _| {
            if corner >> i & 1 == 0 {
                range[i].0
            } else {
                range[i].1
            }
        });
        check(&q);
    }
    for n in 0..256u32 {
        let q = Joints::from_fn(|i, _| {
            let u = (f64::from(n) * STEPS[i] + 0.5).fract();
            range[i].0 + u * (range[i].1 - range[i].0)
        });
        check(&q);
    }
    fit
}

/// Each link's DH frame, its fixed transform on it, and the joints that move it past the
/// arm's last joint before it (a finger's), in one pass over the links (parents first).
fn assign_links(
    tree: &mut Tree,
    arm: &Arm,
    base_from_link: &[Isometry3<f64>],
) -> Result<(), ModelError> {
    /// Joints that may move a link past the arm's frame it rides on (fingers of a gripper):
    /// more is no gripper, and would make this pass quadratic.
    const MAX_MOVING: usize = 32;
    let frames0 = arm.link_frames(&Joints::zeros());
    for (l, base_from_this) in base_from_link.iter().enumerate() {
        let (dh, moving) = if let Some(ji) = tree.links[l].parent_joint {
            let j = &tree.joints[ji];
            let parent = &tree.links[j.parent];
            if let Some(k) = j.arm_joint {
                (k + 1, Vec::new())
            } else {
                let mut moving = parent.moving_joints.clone();
                if j.kind != JointKind::Fixed {
                    moving.push(ji);
                }
                if moving.len() > MAX_MOVING {
                    return Err(not_family(
                        &j.name,
                        format!("more than {MAX_MOVING} movable joints past the arm's last joint"),
                        0.0,
                    ));
                }
                (parent.dh_frame, moving)
            }
        } else {
            (0, Vec::new())
        };
        let link = &mut tree.links[l];
        link.dh_frame = dh;
        link.dh_frame_from_link = clean(dh_frame(&frames0, dh).inverse() * base_from_this);
        link.moving_joints = moving;
    }
    Ok(())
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
