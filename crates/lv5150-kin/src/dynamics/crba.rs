//! The joint-space mass matrix by the composite-rigid-body algorithm.

use nalgebra::{Matrix3, Matrix5, Vector3};

use super::Dynamics;
use super::body::point_inertia;
use crate::Joints;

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
        let axis = |k: usize| world[k].column(2).into_owned();
        let mut m = Matrix5::zeros();
        // The composite of bodies i..=4 in the root frame: mass, centre, inertia about it.
        let (mut mc, mut cc, mut ic) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for i in (0..5).rev() {
            let mass = l.mass[i];
            let c = origin[i] + world[i] * l.com[i];
            let total = mc + mass;
            let centre = if total > 0.0 {
                (cc * mc + c * mass) / total
            } else {
                cc
            };
            ic += point_inertia(mc, &(cc - centre))
                + world[i] * l.inertia[i] * world[i].transpose()
                + point_inertia(mass, &(c - centre));
            (mc, cc) = (total, centre);
            // The force and moment (about the centre) of a unit acceleration of joint i.
            let z = axis(i);
            let f = z.cross(&(cc - origin[i])) * mc;
            let n = ic * z;
            for j in 0..=i {
                let nj = n + (cc - origin[j]).cross(&f);
                m[(i, j)] = axis(j).dot(&nj);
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
