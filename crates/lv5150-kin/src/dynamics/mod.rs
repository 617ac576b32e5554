//! Rigid-body dynamics of the arm's [`SerialChain`]: joint torques along a move, gravity
//! compensation, the mass matrix, forward dynamics and the static torques of a tool wrench.
//!
//! The model has one rigid body per joint `k`, expressed in the frame after joint `k`'s
//! rotation ([`SerialChain::joint_frames`]). Built from a URDF ([`Dynamics::from_model`]),
//! body `k` lumps every link rigid on that joint (and the gripper's links, at given values);
//! links fixed to the base carry no torque and are left out. A payload at the tool
//! ([`Dynamics::with_payload`]) is lumped into the last body; gravity is a vector in the root
//! frame ([`Dynamics::with_gravity`], default [`STANDARD_GRAVITY`] along −z).
//!
//! The algorithms ([`Dynamics::inverse_dynamics`] by recursive Newton–Euler,
//! [`Dynamics::mass_matrix`] by composite rigid bodies, [`Dynamics::forward_dynamics`]) work
//! on fixed-size arrays and never allocate.
//!
//! ```
//! use lv5150_kin::Arm;
//!
//! let arm = Arm::lab_volt_5150();
//! let dynamics = arm.dynamics().expect("the preset carries an estimate");
//! let q = lv5150_kin::joints_from_deg([0.0, 30.0, -60.0, 0.0, 0.0]);
//! let g = dynamics.gravity_torques(&q);
//! // The shoulder holds the whole arm stretched forward: the largest torque.
//! assert!(g[1].abs() > g[2].abs() && g[1].abs() > 1.0);
//! // With no motion, inverse dynamics is the gravity torque.
//! let z = lv5150_kin::Joints::zeros();
//! assert!((dynamics.inverse_dynamics(&q, &z, &z) - g).amax() < 1e-12);
//! ```

mod body;
mod crba;
mod estimate;
mod forward;
pub(crate) mod inertial;
mod local;
mod motion;
mod rnea;

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};

use crate::arm::Arm;
use crate::chain::SerialChain;
use crate::error::ModelError;

pub use body::RigidBody;
pub use estimate::LAB_VOLT_MASS_SOURCES;
pub use inertial::{Inertial, MAX_MASS, TRIANGLE_TOLERANCE};

/// Standard gravity (m/s²), the default magnitude.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// A mass carried at the tool: mass, centre of mass and inertia in the tool frame.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the tool frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass in the tool frame's axes (kg·m²); zero for a point
    /// mass.
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// A point mass (kg) at `com` in the tool frame (m).
    #[must_use]
    pub fn point(mass: f64, com: Vector3<f64>) -> Payload {
        Payload {
            mass,
            com,
            inertia: Matrix3::zeros(),
        }
    }
}

/// The dynamics model of an arm: its chain, one rigid body per joint, gravity, the joints'
/// effort limits. Deserialising validates the bodies and the payload as
/// [`Dynamics::new`] and [`Dynamics::with_payload`] do.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "Stored"))]
pub struct Dynamics {
    chain: SerialChain,
    /// The links' bodies, without the payload.
    links: [RigidBody; 5],
    payload: Option<Payload>,
    /// `links` with the payload lumped into the last body: what the algorithms use.
    bodies: [RigidBody; 5],
    gravity: Vector3<f64>,
    /// `null` in JSON where there is no limit.
    #[cfg_attr(feature = "serde", serde(with = "no_limit_as_null"))]
    effort: [f64; 5],
    massless_links: Vec<String>,
    sources: Vec<String>,
    /// Links whose `<inertial>` is not a rigid body's, lumped into the bodies as given.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    doubtful: Vec<String>,
    /// `bodies` on the joint-aligned chain, what the algorithms run on.
    #[cfg_attr(feature = "serde", serde(skip))]
    local: local::Local,
}

/// What a serialised [`Dynamics`] holds (the derived bodies are recomputed).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct Stored {
    chain: SerialChain,
    links: [RigidBody; 5],
    payload: Option<Payload>,
    gravity: Vector3<f64>,
    #[serde(with = "no_limit_as_null")]
    effort: [f64; 5],
    massless_links: Vec<String>,
    sources: Vec<String>,
    #[serde(default)]
    doubtful: Vec<String>,
}

/// Effort limits with `+inf` (no limit) as `null`, which JSON can carry.
#[cfg(feature = "serde")]
mod no_limit_as_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(effort: &[f64; 5], s: S) -> Result<S::Ok, S::Error> {
        effort.map(|e| e.is_finite().then_some(e)).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 5], D::Error> {
        Ok(<[Option<f64>; 5]>::deserialize(d)?.map(|e| e.unwrap_or(f64::INFINITY)))
    }
}

#[cfg(feature = "serde")]
impl TryFrom<Stored> for Dynamics {
    type Error = ModelError;
    fn try_from(s: Stored) -> Result<Dynamics, ModelError> {
        // As a chain built by a loader: rigid frames (a unit rotation), unit axes.
        crate::arm::check_serial_chain(&s.chain)?;
        let mut d = if s.doubtful.is_empty() {
            Dynamics::new(s.chain, s.links, s.effort)?
        } else {
            // A model that says it rests on doubtful inertias: its bodies need only be finite.
            for (k, b) in s.links.iter().enumerate() {
                b.check_finite(&format!("body {k}"))?;
            }
            let massless = std::array::from_fn(|_| RigidBody::massless());
            let mut d = Dynamics::new(s.chain, massless, s.effort)?;
            d.links = s.links;
            d.doubtful = s.doubtful;
            d.refresh();
            d
        };
        d = d.with_gravity(s.gravity)?;
        if let Some(p) = s.payload {
            d = d.with_payload(p)?;
        }
        d.massless_links = s.massless_links;
        d.sources = s.sources;
        Ok(d)
    }
}

impl Dynamics {
    /// A model of `chain` with the given bodies (each in the frame after its joint's
    /// rotation), effort limits (N·m, `+inf` for none) and default gravity.
    ///
    /// # Errors
    /// [`ModelError::BadInertia`] for a body that is not physical (see [`RigidBody::check`]),
    /// or an effort limit that is not `> 0`.
    pub fn new(
        chain: SerialChain,
        bodies: [RigidBody; 5],
        effort: [f64; 5],
    ) -> Result<Dynamics, ModelError> {
        for (k, b) in bodies.iter().enumerate() {
            b.check(&format!("body {k}"))?;
        }
        if let Some(k) = effort.iter().position(|e| e.is_nan() || *e <= 0.0) {
            return Err(ModelError::BadInertia {
                what: format!("the effort limit of q{}", k + 1),
                condition: format!("{} must be > 0 (+inf for none)", effort[k]),
            });
        }
        let mut d = Dynamics::massless(chain);
        d.links = bodies;
        d.effort = effort;
        d.sources = Vec::new();
        d.refresh();
        Ok(d)
    }

    /// A model of `chain` with the given link bodies, effort limits, the links that had no
    /// mass, where the numbers come from, and the links whose doubtful inertias the bodies
    /// lump (for loaders; not checked).
    #[cfg(feature = "urdf")]
    pub(crate) fn from_parts(
        chain: SerialChain,
        links: [RigidBody; 5],
        effort: [f64; 5],
        massless_links: Vec<String>,
        sources: Vec<String>,
        doubtful: Vec<String>,
    ) -> Dynamics {
        let mut d = Dynamics::massless(chain);
        d.links = links;
        d.effort = effort;
        d.massless_links = massless_links;
        d.sources = sources;
        d.doubtful = doubtful;
        d.refresh();
        d
    }

    /// The same model with a payload at the tool (replacing any previous one).
    ///
    /// # Errors
    /// [`ModelError::BadInertia`] when the payload is not physical: a negative or non-finite
    /// mass, a non-finite centre of mass, an inertia that is not positive semi-definite.
    pub fn with_payload(&self, payload: Payload) -> Result<Dynamics, ModelError> {
        RigidBody::from_payload(&payload)?;
        let mut out = self.clone();
        out.payload = Some(payload);
        out.refresh();
        Ok(out)
    }

    /// The same model without a payload.
    #[must_use]
    pub fn without_payload(&self) -> Dynamics {
        let mut out = self.clone();
        out.payload = None;
        out.refresh();
        out
    }

    /// The same model with another gravity vector (m/s², root frame): `[0, 0, -9.8]` on a
    /// table, `[0, 0, 9.8]` hanging from a ceiling, along ±x or ±y on a wall.
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] when a component is not finite or above 1000 m/s².
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Result<Dynamics, ModelError> {
        for (i, &v) in gravity.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= 1e3) {
                return Err(ModelError::NotFinite {
                    field: format!("gravity[{i}]"),
                    value: v,
                    max: 1e3,
                });
            }
        }
        let mut out = self.clone();
        out.gravity = gravity;
        Ok(out)
    }

    /// The chain the dynamics run on.
    #[must_use]
    pub fn chain(&self) -> &SerialChain {
        &self.chain
    }

    /// The bodies the algorithms use (payload included), each in the frame after its
    /// joint's rotation.
    #[must_use]
    pub fn bodies(&self) -> &[RigidBody; 5] {
        &self.bodies
    }

    /// The payload, if any.
    #[must_use]
    pub fn payload(&self) -> Option<&Payload> {
        self.payload.as_ref()
    }

    /// Gravity in the root frame (m/s²).
    #[must_use]
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The joints' effort limits (N·m; `+inf` where the model gives none).
    #[must_use]
    pub fn effort_limits(&self) -> [f64; 5] {
        self.effort
    }

    /// Links on the moving joints that have no `<inertial>` (or a zero one): massless here.
    #[must_use]
    pub fn massless_links(&self) -> &[String] {
        &self.massless_links
    }

    /// Where the numbers come from, sentences for a person.
    #[must_use]
    pub fn sources(&self) -> &[String] {
        &self.sources
    }

    /// The links whose `<inertial>` is not a rigid body's (see
    /// [`UrdfWarning::Inertia`](crate::urdf::UrdfWarning::Inertia)) and which the bodies lump
    /// as the file gives them: every torque, mass matrix and acceleration of this model rests
    /// on them. Empty for a model of rigid bodies.
    #[must_use]
    pub fn doubtful_links(&self) -> &[String] {
        &self.doubtful
    }

    /// The model, when it rests on no doubtful inertia: the strict door for callers that
    /// must not compute torques from numbers that are not a rigid body's.
    ///
    /// # Errors
    /// [`ModelError::BadInertia`] naming the [`Dynamics::doubtful_links`].
    pub fn strict(&self) -> Result<&Dynamics, ModelError> {
        if self.doubtful.is_empty() {
            return Ok(self);
        }
        Err(ModelError::BadInertia {
            what: format!("the dynamics model (links {:?})", self.doubtful),
            condition: "rests on inertias that are not a rigid body's, used as the file gives them"
                .into(),
        })
    }

    /// Total mass of the moving bodies, payload included (kg).
    #[must_use]
    pub fn moving_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}

impl Arm {
    /// The arm's dynamics model: from the URDF's `<inertial>` for an arm loaded from a file,
    /// the documented estimate for the Lab-Volt preset, `None` for an arm given by its DH
    /// table alone (build one with [`Dynamics::new`] and attach it with
    /// [`Arm::with_dynamics`]).
    #[must_use]
    pub fn dynamics(&self) -> Option<&Dynamics> {
        self.dynamics.as_deref()
    }

    /// The same arm with a dynamics model (on the arm's own chain, [`Arm::chain`]).
    #[must_use]
    pub fn with_dynamics(&self, dynamics: Dynamics) -> Arm {
        let mut out = self.clone();
        out.dynamics = Some(Arc::new(dynamics));
        out
    }

    /// The same arm without a dynamics model (the planners then check no effort).
    #[must_use]
    pub fn without_dynamics(&self) -> Arm {
        let mut out = self.clone();
        out.dynamics = None;
        out
    }

    /// The same arm carrying a payload at the tool; an arm without a dynamics model gets a
    /// massless one, so that the payload alone is modelled.
    ///
    /// # Errors
    /// As [`Dynamics::with_payload`].
    pub fn with_payload(&self, payload: Payload) -> Result<Arm, ModelError> {
        let base = match self.dynamics() {
            Some(d) => d.clone(),
            None => Dynamics::massless(self.chain()),
        };
        Ok(self.with_dynamics(base.with_payload(payload)?))
    }
}

impl Dynamics {
    /// A model of `chain` with no mass anywhere and no effort limits.
    #[must_use]
    pub fn massless(chain: SerialChain) -> Dynamics {
        let bodies: [RigidBody; 5] = std::array::from_fn(|_| RigidBody::massless());
        let local = local::Local::new(&chain, &bodies);
        Dynamics {
            chain,
            links: bodies.clone(),
            payload: None,
            bodies,
            gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
            effort: [f64::INFINITY; 5],
            massless_links: Vec::new(),
            sources: vec!["no masses given".into()],
            doubtful: Vec::new(),
            local,
        }
    }

    /// Recomputes the bodies (links and payload) and their joint-aligned form.
    fn refresh(&mut self) {
        self.bodies.clone_from(&self.links);
        if let Some(p) = &self.payload {
            let body = RigidBody {
                mass: p.mass,
                com: p.com,
                inertia: p.inertia,
            };
            self.bodies[4] = self.links[4].lumped(&body.transformed(&self.chain.frames[5]));
        }
        self.local = local::Local::new(&self.chain, &self.bodies);
    }
}
