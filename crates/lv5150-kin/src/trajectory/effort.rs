//! The effort check of planned moves: torques by the arm's dynamics model along a move, and
//! the first sample where one exceeds its joint's effort limit.

use super::Trajectory;
use crate::arm::{Arm, Joints};
use crate::dynamics::Dynamics;
use crate::error::PlanError;

/// A joint torque beyond its effort limit at a sample of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EffortViolation {
    /// The sample's index in the move's samples.
    pub index: usize,
    /// The joint (0 to 4).
    pub joint: usize,
    /// Time of the sample from the start of the move (s).
    pub t: f64,
    /// The torque needed (N·m).
    pub torque: f64,
    /// The joint's effort limit (N·m).
    pub limit: f64,
}

/// The message of a violation, as every front end prints it: `at t = 0.500 s q2 needs
/// 3.210 N·m, more than its effort limit of 2.000 N·m`.
///
/// ```
/// let v = lv5150_kin::EffortViolation { index: 5, joint: 1, t: 0.5, torque: -3.21, limit: 2.0 };
/// assert_eq!(v.to_string(), "at t = 0.500 s q2 needs -3.210 N·m, more than its effort limit of 2.000 N·m");
/// ```
impl std::fmt::Display for EffortViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "at t = {:.3} s q{} needs {:.3} N·m, more than its effort limit of {:.3} N·m",
            self.t,
            self.joint + 1,
            self.torque,
            self.limit
        )
    }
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
        let effort = self.effort_limits();
        for (index, (s, tau)) in trajectory.iter().zip(torques).enumerate() {
            let worst = (0..5)
                .filter(|&k| tau[k].abs() > effort[k])
                .max_by(|&a, &b| {
                    let ra = tau[a].abs() / effort[a];
                    let rb = tau[b].abs() / effort[b];
                    ra.total_cmp(&rb)
                });
            if let Some(joint) = worst {
                return Some(EffortViolation {
                    index,
                    joint,
                    t: s.t,
                    torque: tau[joint],
                    limit: effort[joint],
                });
            }
        }
        None
    }
}

impl Arm {
    /// The trajectory, or [`PlanError::EffortExceeded`] at the first sample whose torque
    /// (by the arm's dynamics model, when it has one) exceeds a joint's effort limit, unless
    /// the check is off ([`Arm::with_effort_check`]).
    pub(super) fn checked_effort(&self, trajectory: Trajectory) -> Result<Trajectory, PlanError> {
        let Some(d) = self.dynamics().filter(|_| self.effort_check) else {
            return Ok(trajectory);
        };
        if d.effort_limits().iter().all(|e| e.is_infinite()) {
            return Ok(trajectory);
        }
        let torques = d.trajectory_torques(&trajectory);
        match d.effort_violation(&trajectory, &torques) {
            None => Ok(trajectory),
            Some(v) => Err(PlanError::EffortExceeded {
                index: v.index,
                time: v.t,
                joint: v.joint,
                name: self.joints()[v.joint].name.clone(),
                torque: v.torque,
                limit: v.limit,
            }),
        }
    }

    /// The same arm with the effort check of the planners on (the default) or off: off, a
    /// move over a joint's effort limit is planned, and [`Dynamics::effort_violation`]
    /// of its torques says where (only a warning).
    #[must_use]
    pub fn with_effort_check(&self, check: bool) -> Arm {
        let mut arm = self.clone();
        arm.effort_check = check;
        arm
    }

    /// Whether the planners refuse moves over the effort limits.
    #[must_use]
    pub fn effort_check(&self) -> bool {
        self.effort_check
    }
}
