//! A rigid body: mass, centre of mass and inertia about it, and lumping bodies together.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use super::Payload;
use super::inertial::{Inertial, MAX_MASS, physical_problem};
use crate::error::ModelError;

/// Mass, centre of mass and inertia of a rigid body, in the frame of the body it rides on.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RigidBody {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, in the frame's axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// `m (|d|² 1 − d dᵀ)`: the inertia a point mass `m` at `d` adds about the origin.
#[inline]
pub(crate) fn point_inertia(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    m * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

impl RigidBody {
    /// No mass, no inertia.
    #[must_use]
    pub fn massless() -> RigidBody {
        RigidBody {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// A link's inertial data, in the link frame.
    #[must_use]
    pub fn from_inertial(i: &Inertial) -> RigidBody {
        RigidBody {
            mass: i.mass,
            com: i.com(),
            inertia: i.inertia_in_link(),
        }
    }

    /// A payload as a body in the tool frame.
    ///
    /// # Errors
    /// [`ModelError::BadInertia`] when it is not physical (see [`RigidBody::check`]).
    pub fn from_payload(p: &Payload) -> Result<RigidBody, ModelError> {
        let body = RigidBody {
            mass: p.mass,
            com: p.com,
            inertia: p.inertia,
        };
        body.check("payload")?;
        Ok(body)
    }

    /// Whether it is physical: a finite mass `>= 0` (at most [`MAX_MASS`]), a
    /// finite centre of mass within [`crate::arm::MAX_LENGTH`], an inertia that is zero (a point
    /// mass) or a rigid body's (positive definite, triangle inequality).
    ///
    /// # Errors
    /// [`ModelError::BadInertia`] naming `what` and the condition.
    pub fn check(&self, what: &str) -> Result<(), ModelError> {
        let bad = |condition: String| ModelError::BadInertia {
            what: what.to_owned(),
            condition,
        };
        if !(self.mass.is_finite() && (0.0..=MAX_MASS).contains(&self.mass)) {
            return Err(bad(format!(
                "mass {} must be a finite number >= 0 kg",
                self.mass
            )));
        }
        if !self
            .com
            .iter()
            .all(|v| v.is_finite() && v.abs() <= crate::arm::MAX_LENGTH)
        {
            return Err(bad(format!(
                "centre of mass {:?} must be finite, within {} m",
                self.com.as_slice(),
                crate::arm::MAX_LENGTH
            )));
        }
        if self.inertia.iter().all(|&v| v == 0.0) {
            return Ok(());
        }
        if (self.inertia - self.inertia.transpose()).amax() > 1e-12 * self.inertia.amax() {
            return Err(bad("the inertia tensor must be symmetric".into()));
        }
        match physical_problem(self.mass, &self.inertia) {
            None => Ok(()),
            Some(condition) => Err(bad(condition)),
        }
    }

    /// Whether its numbers are finite and bounded (a mass within [`MAX_MASS`] in magnitude,
    /// a centre of mass within [`crate::arm::MAX_LENGTH`]), whatever the tensor's physics: the
    /// check of a model that says it rests on doubtful inertias.
    ///
    /// # Errors
    /// [`ModelError::BadInertia`] naming `what` and the number.
    pub fn check_finite(&self, what: &str) -> Result<(), ModelError> {
        let ok = self.mass.is_finite()
            && self.mass.abs() <= MAX_MASS
            && self
                .com
                .iter()
                .all(|v| v.is_finite() && v.abs() <= crate::arm::MAX_LENGTH)
            && self
                .inertia
                .iter()
                .all(|v| v.is_finite() && v.abs() <= MAX_MASS);
        if ok {
            return Ok(());
        }
        Err(ModelError::BadInertia {
            what: what.to_owned(),
            condition: "mass, centre of mass and inertia must be finite and bounded".into(),
        })
    }

    /// The body in another frame: `self` given in frame `b`, `a_from_b` maps b to a.
    #[must_use]
    pub fn transformed(&self, a_from_b: &Isometry3<f64>) -> RigidBody {
        let r = a_from_b.rotation.to_rotation_matrix();
        RigidBody {
            mass: self.mass,
            com: (a_from_b * Point3::from(self.com)).coords,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// The two bodies (in the same frame) as one rigid body.
    #[must_use]
    pub fn lumped(&self, other: &RigidBody) -> RigidBody {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return RigidBody {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let inertia = self.inertia
            + point_inertia(self.mass, &(self.com - com))
            + other.inertia
            + point_inertia(other.mass, &(other.com - com));
        RigidBody { mass, com, inertia }
    }
}
