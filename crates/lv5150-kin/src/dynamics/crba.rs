//! The joint-space mass matrix by the composite-rigid-body algorithm.

use nalgebra::{Matrix3, Matrix5, Point3, Vector3};

use super::Dynamics;
use super::body::point_inertia;
use crate::Joints;

impl Dynamics {
    /// The mass matrix `M(q)` (kg·m²): symmetric, positive definite when every joint moves
    /// some mass, `½ q̇ᵀ M q̇` the kinetic energy.
    #[must_use]
    pub fn mass_matrix(&self, q: &Joints) -> Matrix5<f64> {
        let frames = self.chain.joint_frames(q);
        let mut m = Matrix5::zeros();
        // The composite of bodies i..=4 in the root frame: mass, centre, inertia about it.
        let (mut mc, mut cc, mut ic) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for i in (0..5).rev() {
            let b = &self.bodies[i];
            let r = frames[i].rotation.to_rotation_matrix();
            let c = (frames[i] * Point3::from(b.com)).coords;
            let total = mc + b.mass;
            let centre = if total > 0.0 {
                (cc * mc + c * b.mass) / total
            } else {
                cc
            };
            ic += point_inertia(mc, &(cc - centre))
                + r.matrix() * b.inertia * r.matrix().transpose()
                + point_inertia(b.mass, &(c - centre));
            (mc, cc) = (total, centre);
            // The force and moment (about the centre) of a unit acceleration of joint i.
            let z = frames[i].rotation * self.chain.axes[i].into_inner();
            let f = mc * z.cross(&(cc - frames[i].translation.vector));
            let n = ic * z;
            for j in 0..=i {
                let zj = frames[j].rotation * self.chain.axes[j].into_inner();
                let nj = n + (cc - frames[j].translation.vector).cross(&f);
                m[(i, j)] = zj.dot(&nj);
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
