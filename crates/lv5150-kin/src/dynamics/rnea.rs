//! Inverse dynamics by recursive Newton–Euler, and the torques it specialises to: gravity,
//! Coriolis and centrifugal, a wrench at the tool.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::Dynamics;
use crate::arm::Joints;
use crate::error::ModelError;

/// The input of largest magnitude (a non-finite one first), e.g. `q̇3 = 1e200 rad/s`.
fn largest_input(q: &Joints, qd: &Joints, qdd: &Joints) -> String {
    let named = [(q, "q", "rad"), (qd, "q̇", "rad/s"), (qdd, "q̈", "rad/s²")];
    let mut best: Option<(f64, String)> = None;
    for (v, name, unit) in named {
        for (k, &x) in v.iter().enumerate() {
            let size = if x.is_finite() {
                x.abs()
            } else {
                f64::INFINITY
            };
            if best.as_ref().is_none_or(|(b, _)| size > *b) {
                best = Some((size, format!("{name}{} = {x:e} {unit}", k + 1)));
            }
        }
    }
    best.map_or_else(String::new, |(_, text)| text)
}

impl Dynamics {
    /// The joint torques (N·m) that give accelerations `qdd` (rad/s²) at `q` (rad) and
    /// velocities `qd` (rad/s), under gravity: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`. Not
    /// checked: inputs so large that the recursion overflows (velocities of about 1e154
    /// rad/s) give NaN or infinite torques; [`Dynamics::try_inverse_dynamics`] says so.
    #[must_use]
    pub fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints) -> Joints {
        self.rnea(q, qd, qdd, &self.gravity)
    }

    /// [`Dynamics::inverse_dynamics`], checked: every torque finite.
    ///
    /// ```
    /// use lv5150_kin::{Arm, Joints, ModelError};
    ///
    /// let d = Arm::lab_volt_5150().dynamics().expect("an estimate").clone();
    /// let (q, z) = (Joints::zeros(), Joints::zeros());
    /// assert!(d.try_inverse_dynamics(&q, &z, &z).is_ok());
    /// let fast = Joints::new(0.0, 1e200, 0.0, 0.0, 0.0);
    /// let err = d.try_inverse_dynamics(&q, &fast, &z).unwrap_err();
    /// assert!(matches!(err, ModelError::TorqueNotFinite { .. }));
    /// assert!(err.to_string().contains("q̇2 = 1e200 rad/s"), "{err}");
    /// ```
    ///
    /// # Errors
    /// [`ModelError::TorqueNotFinite`] naming the first joint whose torque is not finite
    /// and the input of largest magnitude (or a non-finite one), when `q`, `qd` or `qdd` are
    /// so large that the recursion overflows, or not finite.
    pub fn try_inverse_dynamics(
        &self,
        q: &Joints,
        qd: &Joints,
        qdd: &Joints,
    ) -> Result<Joints, ModelError> {
        let tau = self.inverse_dynamics(q, qd, qdd);
        match tau.iter().position(|t| !t.is_finite()) {
            None => Ok(tau),
            Some(joint) => Err(ModelError::TorqueNotFinite {
                joint,
                value: tau[joint],
                input: largest_input(q, qd, qdd),
            }),
        }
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
