//! The chain and its bodies in joint-aligned frames: every joint turning about its own z,
//! so that a joint's rotation costs a sine, a cosine and a few products.
//!
//! With `A_k` a fixed rotation taking z to joint k's axis, body k's frame is turned by `A_k`;
//! the transform from body k−1 to body k becomes `E_k · Rz(q_k)` with
//! `E_k = A_{k−1}ᵀ · rot(F_k) · A_k`, the offset `A_{k−1}ᵀ · t(F_k)`, and each body's centre
//! and inertia are turned by `A_kᵀ`. Torques (about the axes) are unchanged.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::RigidBody;
use crate::chain::SerialChain;

/// The joint-aligned form of a chain and its bodies.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Local {
    /// `E_k`: the rotation from body k−1 (the root for k = 0) to body k at `q_k = 0`.
    pub fixed: [Matrix3<f64>; 5],
    /// The origin of body k in body k−1 (m).
    pub offset: [Vector3<f64>; 5],
    /// Each body's mass (kg).
    pub mass: [f64; 5],
    /// Each body's centre of mass (m).
    pub com: [Vector3<f64>; 5],
    /// Each body's inertia about its centre (kg·m²).
    pub inertia: [Matrix3<f64>; 5],
}

/// A rotation taking z to `axis` (unit).
fn aligning(axis: &Vector3<f64>) -> Matrix3<f64> {
    let z = Vector3::z();
    match Rotation3::rotation_between(&z, axis) {
        Some(r) => r.into_inner(),
        // Antiparallel: a half turn about x.
        None => Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0)),
    }
}

impl Local {
    /// The joint-aligned form of `chain` and `bodies`.
    pub fn new(chain: &SerialChain, bodies: &[RigidBody; 5]) -> Local {
        let align: [Matrix3<f64>; 5] = std::array::from_fn(|k| {
            let a = chain.axes[k].into_inner();
            if (a - Vector3::z()).amax() == 0.0 {
                Matrix3::identity()
            } else {
                aligning(&a)
            }
        });
        let before = |k: usize| {
            if k == 0 {
                Matrix3::identity()
            } else {
                align[k - 1]
            }
        };
        Local {
            fixed: std::array::from_fn(|k| {
                before(k).transpose()
                    * chain.frames[k].rotation.to_rotation_matrix().matrix()
                    * align[k]
            }),
            offset: std::array::from_fn(|k| {
                before(k).transpose() * chain.frames[k].translation.vector
            }),
            mass: std::array::from_fn(|k| bodies[k].mass),
            com: std::array::from_fn(|k| align[k].transpose() * bodies[k].com),
            inertia: std::array::from_fn(|k| align[k].transpose() * bodies[k].inertia * align[k]),
        }
    }

    /// The rotation from body k−1 to body k at joint value `q` (rad): `E_k · Rz(q)`.
    #[inline]
    pub fn rotation(&self, k: usize, q: f64) -> Matrix3<f64> {
        let (s, c) = q.sin_cos();
        let e = &self.fixed[k];
        let (x, y) = (e.column(0), e.column(1));
        Matrix3::from_columns(&[x * c + y * s, y * c - x * s, e.column(2).into_owned()])
    }
}
