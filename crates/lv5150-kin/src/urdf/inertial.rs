//! Reading a link's `<inertial>` (urdf-rs) into validated [`Inertial`] data.

use crate::dynamics::{Inertial, MAX_MASS, physical_problem, tensor};
use crate::error::ModelError;
use crate::error::UrdfError;

/// The validated `<inertial>` of link `l` of `file`.
///
/// # Errors
/// [`UrdfError::BadValue`](crate::UrdfError::BadValue) for a mass or an origin that is not a finite number (or a
/// negative mass), [`UrdfError::BadInertia`](crate::UrdfError::BadInertia) for a tensor that is not of a rigid body.
pub(crate) fn parse(l: &urdf_rs::Link) -> Result<Inertial, ModelError> {
    let i = &l.inertial;
    let element = || format!("link {:?} inertial", l.name);
    let mass = i.mass.value;
    if !(mass.is_finite() && (0.0..=MAX_MASS).contains(&mass)) {
        return Err(ModelError::from(UrdfError::BadValue {
            element: element(),
            field: "mass",
            value: mass,
            condition: format!("must be a finite number in [0, {MAX_MASS:e}] kg"),
        }));
    }
    let link_from_inertial = super::pose(&element, &i.origin)?;
    let t = &i.inertia;
    let inertia = tensor(t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz);
    let out = Inertial {
        mass,
        link_from_inertial,
        inertia,
    };
    // A point mass (zero tensor): files use them for frames and small parts.
    if inertia.iter().all(|&v| v == 0.0) {
        return Ok(out);
    }
    match physical_problem(mass, &inertia) {
        None => Ok(out),
        Some(condition) => Err(ModelError::from(UrdfError::BadInertia {
            link: l.name.clone(),
            inertia: [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
            condition,
        })),
    }
}
