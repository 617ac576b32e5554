//! [`Arm::new`]: every field of an [`ArmSpec`] checked, in the order of the spec, before
//! the arm is built.

use std::f64::consts::PI;

use nalgebra::{Isometry3, IsometryMatrix3, Vector3};

use super::{
    Arm, ArmSpec, DhParams, MAX_JOINT_MAGNITUDE, MAX_LENGTH, MAX_WEIGHT, MIN_LINK, MotionLimits,
};
use crate::error::ModelError;

fn check_finite(field: impl FnOnce() -> String, value: f64, max: f64) -> Result<(), ModelError> {
    if value.is_finite() && value.abs() <= max {
        Ok(())
    } else {
        Err(ModelError::NotFinite {
            field: field(),
            value,
            max,
        })
    }
}

pub(crate) fn check_rigid(which: &'static str, t: &Isometry3<f64>) -> Result<(), ModelError> {
    let v = t.translation.vector;
    let q = t.rotation.quaternion();
    if !(v.iter().all(|x| x.is_finite() && x.abs() <= MAX_LENGTH)) {
        return Err(ModelError::InvalidTransform {
            which,
            reason: format!("translation {v:?} is not finite or exceeds {MAX_LENGTH} m"),
        });
    }
    let norm = q.norm();
    if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
        return Err(ModelError::InvalidTransform {
            which,
            reason: format!("rotation quaternion has norm {norm}, not 1"),
        });
    }
    Ok(())
}

/// A file's chain: a finite fit, rigid frames, unit axes.
fn check_chain(fit: &crate::chain::ChainFit) -> Result<(), ModelError> {
    for (name, v) in [
        ("position_m", fit.fit.position_m),
        ("rotation_rad", fit.fit.rotation_rad),
    ] {
        check_finite(|| format!("chain.fit.{name}"), v, MAX_LENGTH)?;
    }
    check_serial_chain(&fit.chain)
}

/// A chain's frames rigid and its axes unit vectors (a file's chain, a dynamics model's).
pub(crate) fn check_serial_chain(chain: &crate::chain::SerialChain) -> Result<(), ModelError> {
    for f in &chain.frames {
        check_rigid("chain frame", f)?;
    }
    for a in &chain.axes {
        let n = a.norm();
        if !(n.is_finite() && (n - 1.0).abs() <= 1e-9) {
            return Err(ModelError::InvalidTransform {
                which: "chain axis",
                reason: format!("axis {:?} is not a unit vector", a.into_inner()),
            });
        }
    }
    Ok(())
}

fn non_identity(t: &Isometry3<f64>) -> Option<IsometryMatrix3<f64>> {
    let m = IsometryMatrix3::from_parts(t.translation, t.rotation.to_rotation_matrix());
    if m.translation.vector == Vector3::zeros() && m.rotation.matrix().is_identity(0.0) {
        None
    } else {
        Some(m)
    }
}

impl Arm {
    /// Validates `spec` and builds the arm.
    ///
    /// # Errors
    /// [`ModelError`] naming the first field that is not finite, a link length that is not
    /// positive, limits that are not an interval, a negative weight, a home configuration
    /// outside the limits, or a mount or tool transform that is not rigid.
    pub fn new(spec: ArmSpec) -> Result<Arm, ModelError> {
        check_dh(&spec.dh)?;
        check_joints(&spec)?;
        check_motion(&spec.motion)?;
        check_rigid("mount", &spec.mount)?;
        check_rigid("tool", &spec.tool)?;
        if let Some(fit) = &spec.chain {
            check_chain(fit)?;
        }
        if spec.symmetric_tool {
            check_symmetric_tool(&spec.tool)?;
        }
        let dh = &spec.dh;
        let signs = spec.joints.clone().map(|j| j.direction.sign());
        let offsets = spec.joints.clone().map(|j| j.offset);
        let scale = dh.a2 + dh.a3 + dh.a1.abs() + dh.a4.abs() + dh.d5.abs() + dh.d1.abs();
        Ok(Arm {
            #[cfg(feature = "collision")]
            collision: None,
            dynamics: None,
            effort_check: true,
            root_from_base: non_identity(&spec.mount),
            flange_from_tool: non_identity(&spec.tool),
            signs,
            offsets,
            scale,
            spec,
        })
    }
}

/// The DH lengths: finite, and a2, a3 at least [`MIN_LINK`].
fn check_dh(dh: &DhParams) -> Result<(), ModelError> {
    for (name, v) in [
        ("d1", dh.d1),
        ("a1", dh.a1),
        ("a2", dh.a2),
        ("a3", dh.a3),
        ("a4", dh.a4),
        ("d5", dh.d5),
    ] {
        check_finite(|| format!("dh.{name}"), v, MAX_LENGTH)?;
    }
    for (name, v) in [("a2", dh.a2), ("a3", dh.a3)] {
        // Below a micron the two-link solve divides by rounding, not by a length.
        if v < MIN_LINK {
            return Err(ModelError::NonPositiveLength {
                field: format!("dh.{name}"),
                value: v,
            });
        }
    }
    Ok(())
}

/// Each joint: a name, a finite offset, limits that are an interval, a bounded weight, and
/// its home value within the limits.
fn check_joints(spec: &ArmSpec) -> Result<(), ModelError> {
    for (i, j) in spec.joints.iter().enumerate() {
        if j.name.trim().is_empty() {
            return Err(ModelError::EmptyJointName { joint: i });
        }
        check_finite(|| format!("joints[{i}].offset"), j.offset, 2.0 * PI)?;
        for (which, v) in [("lower", j.lower), ("upper", j.upper)] {
            if !v.is_infinite() {
                check_finite(|| format!("joints[{i}].{which}"), v, MAX_JOINT_MAGNITUDE)?;
            }
        }
        if j.lower.is_nan() || j.upper.is_nan() || j.lower >= j.upper {
            return Err(ModelError::InvalidLimits {
                joint: i,
                name: j.name.clone(),
                lower: j.lower,
                upper: j.upper,
            });
        }
        // Bounded so that a sum of weighted displacements cannot overflow.
        if !(j.weight.is_finite() && (0.0..=MAX_WEIGHT).contains(&j.weight)) {
            return Err(ModelError::InvalidWeight {
                joint: i,
                name: j.name.clone(),
                value: j.weight,
            });
        }
        let h = spec.home[i];
        check_finite(|| format!("home[{i}]"), h, MAX_JOINT_MAGNITUDE)?;
        if !(h >= j.lower && h <= j.upper) {
            return Err(ModelError::HomeOutsideLimits {
                joint: i,
                name: j.name.clone(),
                value: h,
                lower: j.lower,
                upper: j.upper,
            });
        }
    }
    Ok(())
}

/// Speed and acceleration limits: finite, positive, at most 1e6.
fn check_motion(motion: &MotionLimits) -> Result<(), ModelError> {
    for i in 0..5 {
        for (which, v) in [
            ("velocity", motion.velocity[i]),
            ("acceleration", motion.acceleration[i]),
        ] {
            check_finite(|| format!("motion.{which}[{i}]"), v, 1e6)?;
            if v <= 0.0 {
                return Err(ModelError::NonPositiveLength {
                    field: format!("motion.{which}[{i}]"),
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// A tool symmetric under a half turn of roll sits on the roll axis.
fn check_symmetric_tool(tool: &Isometry3<f64>) -> Result<(), ModelError> {
    let z = tool.rotation * Vector3::z();
    let v = tool.translation.vector;
    if (z - Vector3::z()).amax() > 1e-9 || v.x.abs() > 1e-12 || v.y.abs() > 1e-12 {
        return Err(ModelError::InvalidTransform {
            which: "tool",
            reason: "a tool symmetric under a half turn of roll must sit on the roll axis \
                     (tool z along flange z, no offset across it)"
                .into(),
        });
    }
    Ok(())
}
