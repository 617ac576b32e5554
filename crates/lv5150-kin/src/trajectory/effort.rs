//! The effort check of planned moves: torques by the arm's dynamics model against the
//! joints' effort limits.

use super::Trajectory;
use crate::arm::Arm;
use crate::error::PlanError;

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
                index: trajectory
                    .samples()
                    .iter()
                    .position(|s| s.t.to_bits() == v.t.to_bits())
                    .unwrap_or(0),
                time: v.t,
                joint: v.joint,
                name: self.joints()[v.joint].name.clone(),
                torque: v.torque,
                limit: v.limit,
            }),
        }
    }

    /// The same arm with the effort check of the planners on (the default) or off: off, a
    /// move over a joint's effort limit is planned, and [`crate::dynamics::Dynamics::effort_violation`]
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
