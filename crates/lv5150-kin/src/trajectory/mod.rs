//! Motion: joint-space moves with synchronised profiles, and Cartesian moves (a straight line,
//! a circular arc, task-space waypoints) solved sample by sample with branch continuity.
//!
//! Every joint move is a straight line in joint space, `q(t) = q0 + (q1 − q0)·s(t)`, with one
//! normalised profile `s` for all joints, so the joints start and stop together. The profile
//! respects every joint's [`crate::MotionLimits`].
//!
//! A Cartesian move is a path of poses `T(u)`, `u` the arc length of the tool point, timed by
//! a trapezoidal speed profile along `u`, sampled every `step` metres, and solved by IK with
//! each sample selected against the previous sample's solution. The plan stops with a
//! [`PlanError`] that says where (sample index, time, tool position) and why.

mod cartesian;
mod effort;
mod joint;
mod path;
mod sweep;
mod time_law;

use nalgebra::Vector3;

use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::PlanError;
use crate::ik::check_current;

pub use cartesian::CartesianOptions;
pub use effort::EffortViolation;
pub use sweep::COLLISION_STEP_RAD;

/// The shape of a joint move's speed over time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Profile {
    /// Constant acceleration, cruise at the speed limit, constant deceleration (a triangle
    /// when the move is too short to reach the speed limit).
    #[default]
    Trapezoidal,
    /// `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`: zero velocity and acceleration at both ends.
    Quintic,
}

/// The most samples a planned move may have: a million (about 130 MB of samples; 16 minutes
/// at 1 kHz). Beyond, planning is refused before any work, so memory stays bounded.
pub const MAX_SAMPLES: usize = 1_000_000;

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Time from the start (s).
    pub t: f64,
    /// Joint values (rad).
    pub q: Joints,
    /// Joint velocities (rad/s).
    pub qd: Joints,
    /// Joint accelerations (rad/s²).
    pub qdd: Joints,
}

/// A planned motion: samples in time order, the first at `t = 0`, the last at `duration`.
///
/// ```
/// use lv5150_kin::{Arm, Profile, joints_from_deg};
///
/// let arm = Arm::lab_volt_5150();
/// let goal = joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
/// let move_ = arm.plan_joint(&arm.home(), &goal, Profile::Trapezoidal, 50.0)?;
/// assert!((move_.samples().last().unwrap().q - goal).amax() < 1e-12);
/// println!("{} samples over {:.2} s", move_.samples().len(), move_.duration());
/// # Ok::<(), lv5150_kin::PlanError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Trajectory {
    samples: Vec<Sample>,
    /// Target tool point of each sample for Cartesian moves (m); empty for joint moves.
    path_points: Vec<Vector3<f64>>,
}

impl Trajectory {
    /// The samples, in time order.
    #[must_use]
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Iterates the samples.
    pub fn iter(&self) -> std::slice::Iter<'_, Sample> {
        self.samples.iter()
    }

    /// Total duration (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// For a Cartesian move, the target tool point of each sample (m); empty for joint moves.
    #[must_use]
    pub fn path_points(&self) -> &[Vector3<f64>] {
        &self.path_points
    }
}

impl<'a> IntoIterator for &'a Trajectory {
    type Item = &'a Sample;
    type IntoIter = std::slice::Iter<'a, Sample>;
    fn into_iter(self) -> Self::IntoIter {
        self.samples.iter()
    }
}

fn check_positive(name: &str, v: f64) -> Result<(), PlanError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidInput {
            reason: format!("{name} must be finite and > 0, got {v:e}"),
        })
    }
}

impl Arm {
    pub(super) fn check_within_limits(
        &self,
        which: &'static str,
        q: &Joints,
    ) -> Result<(), PlanError> {
        check_current(q).map_err(|e| PlanError::InvalidInput {
            reason: format!("{which}: {e}"),
        })?;
        for (joint, j) in self.joints().iter().enumerate() {
            if !j.within_limits(q[joint]) {
                return Err(PlanError::OutsideLimits {
                    which,
                    joint,
                    value: q[joint],
                    lower: j.lower,
                    upper: j.upper,
                });
            }
        }
        Ok(())
    }
}
