//! The joint-space mass matrix by the composite-rigid-body algorithm.

use nalgebra::{Matrix3, Matrix5, Vector3};

use super::Dynamics;
use super::body::point_inertia;
use crate::arm::Joints;

impl Dynamics {
    /// The mass matrix `M(q)` (kg·m²): symmetric, positive definite when every joint moves
    /// some mass, `½ q̇ᵀ M q̇` the kinetic energy.
    #[must_use]
    pub fn mass_matrix(&self, q: &Joints) -> Matrix5<f64> {
        let l = &self.local;
        // Each body's frame in the root: rotation (its z the joint axis) and origin.
        let mut world = [Matrix3::identity(); 5];
        let mut origin = [Vector3::zeros(); 5];
        let (mut r, mut o) = (Matrix3::identity(), Vector3::zeros());
        for k in 0..5 {
            o += r * l.offset[k];
            r *= l.rotation(k, q[k]);
            (world[k], origin[k]) = (r, o);
        }
        let axis: [Vector3<f64>; 5] = std::array::from_fn(|k| world[k].column(2).into_owned());
        // `z_j × o_j`: with it, the torque on joint j of a force F and a moment N_O about the
        // root is `z_j·N_O − F·(z_j × o_j)`.
        let arm_of: [Vector3<f64>; 5] = std::array::from_fn(|k| axis[k].cross(&origin[k]));
        let mut m = Matrix5::zeros();
        // The composite of bodies i..=4 about the root: mass, first moment, inertia.
        let (mut mc, mut h, mut io) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for i in (0..5).rev() {
            let mass = l.mass[i];
            let c = origin[i] + world[i] * l.com[i];
            io += world[i] * l.inertia[i] * world[i].transpose() + point_inertia(mass, &c);
            mc += mass;
            h += c * mass;
            // The force and the moment about the root of a unit acceleration of joint i.
            let z = axis[i];
            let f = z.cross(&(h - origin[i] * mc));
            let n = io * z - h.cross(&arm_of[i]);
            for j in 0..=i {
                m[(i, j)] = axis[j].dot(&n) - f.dot(&arm_of[j]);
                m[(j, i)] = m[(i, j)];
            }
        }
        m
    }

    /// The kinetic energy `½ q̇ᵀ M(q) q̇` (J).
    #[must_use]
    pub fn kinetic_energy(&self, q: &Joints, qd: &Joints) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }
}
