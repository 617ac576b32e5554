//! Torques against the joints' effort limits, as fractions for a viewer's bars.

use super::Dynamics;
use crate::arm::Joints;

impl Dynamics {
    /// Each torque as a fraction of its joint's effort limit (0 where there is none), for
    /// bars in a viewer: `|τ_k| / limit_k`.
    #[must_use]
    pub fn effort_fractions(&self, tau: &Joints) -> [f64; 5] {
        std::array::from_fn(|k| {
            if self.effort[k].is_finite() {
                tau[k].abs() / self.effort[k]
            } else {
                0.0
            }
        })
    }
}
