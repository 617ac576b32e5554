//! One collision sweep between two configurations, used by both planners.

use std::f64::consts::PI;

use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::PlanError;
use crate::vocabulary::CollidingPair;

/// Largest joint change between two collision checks along a move (rad): 0.5°, so that no
/// point of the Lab-Volt (at most 0.56 m from any joint axis) moves more than 5 mm unchecked.
pub const COLLISION_STEP_RAD: f64 = 0.5 * PI / 180.0;

/// Most checks of one sweep (a joint move over the whole range of a continuous joint of
/// 10⁴ rad needs about this many).
#[cfg(feature = "collision")]
const MAX_CHECKS: usize = 1_000_000;

/// The first colliding configuration of a sweep.
pub(super) struct Hit {
    /// Where on the segment, from 0 (`from`) to 1 (`to`).
    pub fraction: f64,
    /// The configuration there.
    pub q: Joints,
    /// The first colliding pair there.
    pub pair: CollidingPair,
}

impl Arm {
    /// The first collision on the straight joint-space segment from `from` to `to`, checked
    /// so that no joint moves more than [`COLLISION_STEP_RAD`] between checks (`from` itself
    /// only when `check_from`); `None` without a collision model or a collision.
    ///
    /// # Errors
    /// [`PlanError::Interrupted`] when the hook of [`crate::interrupt`] asks to stop.
    #[cfg_attr(
        not(feature = "collision"),
        allow(clippy::unused_self, clippy::unnecessary_wraps)
    )]
    pub(super) fn first_collision(
        &self,
        from: &Joints,
        to: &Joints,
        check_from: bool,
    ) -> Result<Option<Hit>, PlanError> {
        #[cfg(not(feature = "collision"))]
        {
            let _ = (from, to, check_from);
            Ok(None)
        }
        #[cfg(feature = "collision")]
        self.sweep(from, to, check_from)
    }

    #[cfg(feature = "collision")]
    fn sweep(
        &self,
        from: &Joints,
        to: &Joints,
        check_from: bool,
    ) -> Result<Option<Hit>, PlanError> {
        let Some(model) = self.collision() else {
            return Ok(None);
        };
        let delta = to - from;
        // The quotient is finite and at most MAX_CHECKS after the clamp.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let checks = ((delta.amax() / COLLISION_STEP_RAD).ceil() as usize).clamp(1, MAX_CHECKS);
        for c in usize::from(!check_from)..=checks {
            if c % 64 == 0 && crate::interrupt::interrupted() {
                return Err(PlanError::Interrupted);
            }
            let fraction = c as f64 / checks as f64;
            let q = from + delta * fraction;
            if let Some(pair) = model.check(self, &q).colliding.into_iter().next() {
                return Ok(Some(Hit { fraction, q, pair }));
            }
        }
        Ok(None)
    }
}
