//! What a [`Tracker`](super::Tracker) may do in one tick: joint speeds and accelerations, and
//! when it may leave the branch it is on.

use crate::arm::{Arm, MAX_JOINT_MAGNITUDE};
use crate::error::ModelError;

/// The limits and thresholds of a [`Tracker`](super::Tracker). All in SI units and radians.
///
/// ```
/// use lv5150_kin::{Arm, TrackerOptions};
///
/// let arm = Arm::lab_volt_5150();
/// let mut options = TrackerOptions::for_arm(&arm);
/// options.max_velocity = [1.0; 5]; // rad/s, every joint
/// options.max_acceleration = Some([4.0; 5]);
/// assert!(options.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackerOptions {
    /// Largest joint speed (rad/s), > 0: a tick moves joint `i` by at most
    /// `max_velocity[i] · dt`. All joints are scaled by one factor, so the command moves on a
    /// straight line in joint space towards the goal.
    pub max_velocity: [f64; 5],
    /// Largest joint acceleration (rad/s²), > 0, or `None` for none: the joint speed changes by
    /// at most `max_acceleration[i] · dt` a tick, and each joint brakes in time to stop at its
    /// goal.
    pub max_acceleration: Option<[f64; 5]>,
    /// A longer tick is treated as this long (s), so that a stalled loop never makes a large
    /// step when it resumes. Default 0.1 s.
    pub max_dt: f64,
    /// Ticks in a row that the current branch must fail to serve the target before the
    /// tracker moves to another branch (a one-tick glitch never changes branch). Default 3.
    pub branch_patience: u32,
    /// The current branch "fails to serve" when its best command misses the target by more
    /// than this distance (m)... Default 0.01 m.
    pub switch_distance: f64,
    /// ... or by more than this angle (rad). Default 0.35 rad (20°).
    pub switch_angle: f64,
    /// Both branches exact: the tracker changes branch at once when staying needs this much
    /// more weighted joint displacement (rad) than the other (the tool point crossing the base
    /// axis). Default 1 rad: a far branch that is only marginally nearer never wins.
    pub switch_margin: f64,
}

impl TrackerOptions {
    /// The arm's own motion limits (for a URDF arm, its `<limit velocity>` where the file
    /// gives one), no acceleration limit, and the default thresholds.
    #[must_use]
    pub fn for_arm(arm: &Arm) -> TrackerOptions {
        TrackerOptions {
            max_velocity: arm.spec().motion.velocity,
            max_acceleration: None,
            max_dt: 0.1,
            branch_patience: 3,
            switch_distance: 0.01,
            switch_angle: 0.35,
            switch_margin: 1.0,
        }
    }

    /// Checks every value: speeds, accelerations, `max_dt` and the thresholds finite and
    /// positive.
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] or [`ModelError::NonPositiveLength`] naming the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (i, &v) in self.max_velocity.iter().enumerate() {
            positive(&format!("max_velocity[{i}]"), v)?;
        }
        if let Some(a) = &self.max_acceleration {
            for (i, &v) in a.iter().enumerate() {
                positive(&format!("max_acceleration[{i}]"), v)?;
            }
        }
        positive("max_dt", self.max_dt)?;
        positive("switch_distance", self.switch_distance)?;
        positive("switch_angle", self.switch_angle)?;
        positive("switch_margin", self.switch_margin)?;
        Ok(())
    }
}

fn positive(field: &str, value: f64) -> Result<(), ModelError> {
    if !value.is_finite() || value.abs() > MAX_JOINT_MAGNITUDE {
        return Err(ModelError::NotFinite {
            field: field.to_owned(),
            value,
            max: MAX_JOINT_MAGNITUDE,
        });
    }
    if value <= 0.0 {
        return Err(ModelError::NonPositiveLength {
            field: field.to_owned(),
            value,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_values_by_name() {
        let arm = Arm::lab_volt_5150();
        let mut o = TrackerOptions::for_arm(&arm);
        o.max_velocity[3] = 0.0;
        let e = o.validate().unwrap_err().to_string();
        assert!(e.contains("max_velocity[3]"), "{e}");
        let mut o = TrackerOptions::for_arm(&arm);
        o.max_acceleration = Some([1.0, 1.0, f64::NAN, 1.0, 1.0]);
        let e = o.validate().unwrap_err().to_string();
        assert!(e.contains("max_acceleration[2]"), "{e}");
        let mut o = TrackerOptions::for_arm(&arm);
        o.max_dt = -1.0;
        assert!(o.validate().unwrap_err().to_string().contains("max_dt"));
    }

    #[test]
    fn takes_the_arms_speeds() {
        let arm = Arm::lab_volt_5150();
        let o = TrackerOptions::for_arm(&arm);
        assert!(
            o.max_velocity
                .iter()
                .zip(arm.spec().motion.velocity)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert!(o.validate().is_ok());
    }
}
