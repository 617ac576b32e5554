//! Numbers and poses of a URDF element, checked: finite, bounded, positive where they must be.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::arm::{MAX_JOINT_MAGNITUDE, MAX_LENGTH};
use crate::error::{ModelError, UrdfError};

/// A refused value of `element`.
pub(super) fn bad(element: String, field: &'static str, value: f64, condition: &str) -> ModelError {
    ModelError::from(UrdfError::BadValue {
        element,
        field,
        value,
        condition: condition.to_owned(),
    })
}

pub(super) fn check_values(
    element: &dyn Fn() -> String,
    field: &'static str,
    values: &[f64],
    max: f64,
    positive: bool,
) -> Result<(), ModelError> {
    for &v in values {
        if !v.is_finite() {
            return Err(bad(element(), field, v, "must be a finite number"));
        }
        if v.abs() > max {
            return Err(bad(
                element(),
                field,
                v,
                &format!("must be at most {max:e} in magnitude"),
            ));
        }
        if positive && v <= 0.0 {
            return Err(bad(element(), field, v, "must be positive"));
        }
    }
    Ok(())
}

pub(crate) fn pose(
    element: &dyn Fn() -> String,
    p: &urdf_rs::Pose,
) -> Result<Isometry3<f64>, ModelError> {
    check_values(element, "origin xyz", &p.xyz.0, MAX_LENGTH, false)?;
    check_values(element, "origin rpy", &p.rpy.0, MAX_JOINT_MAGNITUDE, false)?;
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    ))
}
