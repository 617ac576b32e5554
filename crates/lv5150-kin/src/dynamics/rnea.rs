//! Inverse dynamics by recursive Newton–Euler, and the torques it specialises to: gravity,
//! Coriolis and centrifugal, a wrench at the tool.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::Dynamics;
use crate::arm::Joints;

impl Dynamics {
    /// The joint torques (N·m) that give accelerations `qdd` (rad/s²) at `q` (rad) and
    /// velocities `qd` (rad/s), under gravity: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`.
    #[must_use]
    pub fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints) -> Joints {
        self.rnea(q, qd, qdd, &self.gravity)
    }

    /// The torques (N·m) that hold the arm still at `q` against gravity: `g(q)`.
    #[must_use]
    pub fn gravity_torques(&self, q: &Joints) -> Joints {
        let z = Joints::zeros();
        self.rnea(q, &z, &z, &self.gravity)
    }

    /// The Coriolis and centrifugal torques `C(q, q̇) q̇` (N·m).
    #[must_use]
    pub fn coriolis_torques(&self, q: &Joints, qd: &Joints) -> Joints {
        self.rnea(q, qd, &Joints::zeros(), &Vector3::zeros())
    }

    /// The static joint torques `Jᵀ w` (N·m) with which the tool exerts the wrench `w` on its
    /// surroundings: force (N), then moment about the tool point (N·m), in the root frame.
    /// To hold against a wrench applied to the tool, the joints add `−Jᵀ w` to `g(q)`.
    #[must_use]
    pub fn wrench_torques(&self, q: &Joints, wrench: &Vector6<f64>) -> Joints {
        self.chain.jacobian(q).transpose() * wrench
    }

    /// Recursive Newton–Euler in the joint-aligned frames (every axis z); `gravity` in
    /// the root frame.
    pub(crate) fn rnea(
        &self,
        q: &Joints,
        qd: &Joints,
        qdd: &Joints,
        gravity: &Vector3<f64>,
    ) -> Joints {
        let l = &self.local;
        let mut rot = [Matrix3::zeros(); 5];
        let mut force = [Vector3::zeros(); 5];
        let mut moment = [Vector3::zeros(); 5];
        // Outward: velocities and accelerations of each body's frame (the base accelerates
        // upward against gravity), then the force and moment each body needs.
        let (mut w, mut wd, mut a) = (Vector3::zeros(), Vector3::zeros(), -gravity);
        for k in 0..5 {
            let r = l.rotation(k, q[k]);
            let p = &l.offset[k];
            a = r.tr_mul(&(a + wd.cross(p) + w.cross(&w.cross(p))));
            let w_parent: Vector3<f64> = r.tr_mul(&w);
            w = w_parent + Vector3::new(0.0, 0.0, qd[k]);
            // ω̇ = Rᵀω̇ₚ + z q̈ + (Rᵀωₚ) × z q̇.
            wd = r.tr_mul(&wd) + Vector3::new(w_parent.y * qd[k], -w_parent.x * qd[k], qdd[k]);
            let (m, c, inertia) = (l.mass[k], &l.com[k], &l.inertia[k]);
            let a_com = a + wd.cross(c) + w.cross(&w.cross(c));
            force[k] = a_com * m;
            moment[k] = inertia * wd + w.cross(&(inertia * w)) + c.cross(&force[k]);
            rot[k] = r;
        }
        // Inward: each joint carries its body and everything beyond it.
        let mut tau = Joints::zeros();
        for k in (0..5).rev() {
            if k < 4 {
                let f_child = rot[k + 1] * force[k + 1];
                let n_child = rot[k + 1] * moment[k + 1] + l.offset[k + 1].cross(&f_child);
                force[k] += f_child;
                moment[k] += n_child;
            }
            tau[k] = moment[k].z;
        }
        tau
    }
}
