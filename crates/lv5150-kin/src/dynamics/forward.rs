//! Forward dynamics: the accelerations that torques give.

use super::Dynamics;
use crate::arm::Joints;

impl Dynamics {
    /// The accelerations (rad/s²) that torques `tau` (N·m) give at `q`, `qd`:
    /// `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))`. `None` when `M(q)` is singular (a joint that
    /// moves no mass, as in a model without masses).
    #[must_use]
    pub fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints) -> Option<Joints> {
        let bias = self.rnea(q, qd, &Joints::zeros(), &self.gravity);
        let chol = self.mass_matrix(q).cholesky()?;
        let qdd = chol.solve(&(tau - bias));
        qdd.iter().all(|v| v.is_finite()).then_some(qdd)
    }
}
