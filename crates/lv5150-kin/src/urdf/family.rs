//! Deriving the arm's model from a URDF tree: the chain and tool link (`select.rs`), the
//! family's DH model nearest it (`dh_fit.rs`), the file's own chain and the fit between the
//! two, and each link's DH frame.

use nalgebra::Isometry3;

use super::dh_fit::{clean, fit_family, not_family};
use super::{JointKind, Tree, UrdfModel, UrdfOptions, dh_frame, select};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::chain::{ChainFit, SerialChain, UrdfFit};
use crate::error::ModelError;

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
        roll_zero: 0.0,
    });
    // The task space's roll measured from the file's zero pose.
    let roll_zero = Arm::new(spec.clone())?.fk_xyzpr(&Joints::zeros()).roll;
    if let Some(c) = &mut spec.chain {
        c.roll_zero = roll_zero;
    }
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
        warnings: Vec::new(),
    })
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
