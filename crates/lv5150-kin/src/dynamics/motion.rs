//! Torques along a planned move, and the first sample where one exceeds its joint's limit.

use super::Dynamics;
use crate::arm::Joints;
use crate::trajectory::Trajectory;

/// A joint torque beyond its effort limit at a sample of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EffortViolation {
    /// The joint (0 to 4).
    pub joint: usize,
    /// Time of the sample from the start of the move (s).
    pub t: f64,
    /// The torque needed (N·m).
    pub torque: f64,
    /// The joint's effort limit (N·m).
    pub limit: f64,
}

impl Dynamics {
    /// The joint torques (N·m) at every sample of `trajectory`, by inverse dynamics.
    #[must_use]
    pub fn trajectory_torques(&self, trajectory: &Trajectory) -> Vec<Joints> {
        trajectory
            .iter()
            .map(|s| self.inverse_dynamics(&s.q, &s.qd, &s.qdd))
            .collect()
    }

    /// The first sample of `torques` (from [`Dynamics::trajectory_torques`], at the times of
    /// `trajectory`) whose torque exceeds a joint's effort limit in magnitude, the joint of
    /// the largest excess (relative to its limit) at that sample; `None` when every torque is
    /// within its limit.
    #[must_use]
    pub fn effort_violation(
        &self,
        trajectory: &Trajectory,
        torques: &[Joints],
    ) -> Option<EffortViolation> {
        for (s, tau) in trajectory.iter().zip(torques) {
            let worst = (0..5)
                .filter(|&k| tau[k].abs() > self.effort[k])
                .max_by(|&a, &b| {
                    let ra = tau[a].abs() / self.effort[a];
                    let rb = tau[b].abs() / self.effort[b];
                    ra.total_cmp(&rb)
                });
            if let Some(joint) = worst {
                return Some(EffortViolation {
                    joint,
                    t: s.t,
                    torque: tau[joint],
                    limit: self.effort[joint],
                });
            }
        }
        None
    }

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
