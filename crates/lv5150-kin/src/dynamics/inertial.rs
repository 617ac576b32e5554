//! A link's inertial data (a URDF `<inertial>`): mass, centre of mass and inertia tensor,
//! and the test of a physical rigid body.
//!
//! A link without `<inertial>` has a zero mass and a zero tensor: such a link is
//! massless ([`Inertial::is_massless`]), which the dynamics model lists once. A zero tensor
//! with a mass is a point mass. Anything else must be a physical rigid body: a finite mass
//! `> 0`, a symmetric tensor about the centre of mass that is positive definite and whose principal moments satisfy the triangle
//! inequality (`I1 + I2 ≥ I3`, to a relative [`TRIANGLE_TOLERANCE`] for the rounding of files).

use nalgebra::{Isometry3, Matrix3, Vector3};

/// Relative slack of the triangle inequality (`I1 + I2 ≥ I3 − tol·(I1 + I2 + I3)`): a thin
/// rod or a flat plate sits on the equality, and files round their tensors.
pub const TRIANGLE_TOLERANCE: f64 = 1e-6;

/// Largest mass accepted (kg): a number beyond it is a typo, not an arm.
pub const MAX_MASS: f64 = 1e6;

/// A link's inertial data, in the link's frame.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Inertial {
    /// Mass (kg), `>= 0`.
    pub mass: f64,
    /// `link_from_inertial`: the centre of mass and the axes the tensor is given in.
    pub link_from_inertial: Isometry3<f64>,
    /// The inertia tensor about the centre of mass in the inertial frame's axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// No mass and no inertia (a link without `<inertial>`, or a frame).
    #[must_use]
    pub fn is_massless(&self) -> bool {
        self.mass == 0.0 && self.inertia.iter().all(|&v| v == 0.0)
    }

    /// The centre of mass in the link frame (m).
    #[must_use]
    pub fn com(&self) -> Vector3<f64> {
        self.link_from_inertial.translation.vector
    }

    /// The inertia tensor about the centre of mass in the link frame's axes (kg·m²).
    #[must_use]
    pub fn inertia_in_link(&self) -> Matrix3<f64> {
        let r = self.link_from_inertial.rotation.to_rotation_matrix();
        r.matrix() * self.inertia * r.matrix().transpose()
    }
}

/// Why a mass and a tensor about the centre of mass are not a rigid body, or `None`.
#[must_use]
pub(crate) fn physical_problem(mass: f64, inertia: &Matrix3<f64>) -> Option<String> {
    if !(mass.is_finite() && mass > 0.0 && mass <= MAX_MASS) {
        return Some(format!(
            "mass {mass} must be a finite number in (0, {MAX_MASS:e}] kg"
        ));
    }
    if !inertia.iter().all(|v| v.is_finite()) {
        return Some("the inertia tensor must be finite".into());
    }
    let moments = inertia.symmetric_eigenvalues();
    let (min, max) = (moments.min(), moments.max());
    let sum = moments.sum();
    if min.is_nan() || min <= 0.0 || max <= 0.0 {
        return Some(format!(
            "the inertia tensor is not positive definite (principal moments {:.3e}, {:.3e}, {:.3e} kg·m²)",
            moments[0], moments[1], moments[2]
        ));
    }
    if sum - 2.0 * max < -TRIANGLE_TOLERANCE * sum {
        return Some(format!(
            "the principal moments {:.3e}, {:.3e}, {:.3e} kg·m² violate the triangle inequality (the largest exceeds the sum of the others)",
            moments[0], moments[1], moments[2]
        ));
    }
    None
}
