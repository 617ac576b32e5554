//! Reading a link's `<inertial>` (urdf-rs) into [`Inertial`] data: its numbers must be
//! finite; whether they are a rigid body's is a warning ([`super::UrdfWarning::Inertia`]),
//! not an error, since kinematics does not need them.

use nalgebra::Matrix3;

use crate::dynamics::{Inertial, MAX_MASS};
use crate::error::ModelError;
use crate::error::UrdfError;

/// The `<inertial>` of link `l` of `file`.
///
/// # Errors
/// [`UrdfError::BadValue`](crate::UrdfError::BadValue) for a mass, a tensor element or an
/// origin that is not a finite number (or a mass beyond [`MAX_MASS`] in magnitude).
pub(crate) fn parse(l: &urdf_rs::Link) -> Result<Inertial, ModelError> {
    let i = &l.inertial;
    let element = || format!("link {:?} inertial", l.name);
    let mass = i.mass.value;
    if !(mass.is_finite() && mass.abs() <= MAX_MASS) {
        return Err(ModelError::from(UrdfError::BadValue {
            element: element(),
            field: "mass",
            value: mass,
            condition: format!("must be a finite number of at most {MAX_MASS:e} kg"),
        }));
    }
    let link_from_inertial = super::pose(&element, &i.origin)?;
    let t = &i.inertia;
    let six = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
    for (field, value) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
        .into_iter()
        .zip(six)
    {
        if !(value.is_finite() && value.abs() <= MAX_MASS) {
            return Err(ModelError::from(UrdfError::BadValue {
                element: element(),
                field,
                value,
                condition: format!("must be a finite number of at most {MAX_MASS:e} kg·m²"),
            }));
        }
    }
    Ok(Inertial {
        mass,
        link_from_inertial,
        inertia: tensor(t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz),
    })
}

/// The tensor of the six URDF numbers.
#[must_use]
fn tensor(ixx: f64, ixy: f64, ixz: f64, iyy: f64, iyz: f64, izz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}
