//! Joint-space moves: one synchronised profile for all joints.

use super::time_law::TimeLaw;
use super::{MAX_SAMPLES, Profile, Sample, Trajectory, check_positive};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::PlanError;

/// Cap of the normalised speed and acceleration limits of a joint move (1/s, 1/s²).
const NORMALISED_LIMIT_CAP: f64 = 1e300;

impl Arm {
    /// A joint-space move from `start` to `goal`: a straight line in joint space with one
    /// profile for all joints, as fast as the arm's [`crate::MotionLimits`] allow, sampled
    /// at `rate_hz` (the last sample is exactly at the goal).
    ///
    /// # Errors
    /// [`PlanError::InvalidInput`] for values that are not finite or a rate that is not
    /// positive; [`PlanError::OutsideLimits`] when start or goal leaves the joint limits.
    pub fn plan_joint(
        &self,
        start: &Joints,
        goal: &Joints,
        profile: Profile,
        rate_hz: f64,
    ) -> Result<Trajectory, PlanError> {
        check_positive("rate_hz", rate_hz)?;
        if rate_hz > 1e5 {
            return Err(PlanError::InvalidInput {
                reason: format!("rate_hz = {rate_hz} is above the supported 100 kHz"),
            });
        }
        self.check_within_limits("start", start)?;
        self.check_within_limits("goal", goal)?;
        let delta = goal - start;
        let limits = &self.spec().motion;
        // Normalised limits: the tightest joint sets the pace of s.
        let mut v = f64::INFINITY;
        let mut a = f64::INFINITY;
        for i in 0..5 {
            let d = delta[i].abs();
            if d > 0.0 {
                v = v.min(limits.velocity[i] / d);
                a = a.min(limits.acceleration[i] / d);
            }
        }
        if !v.is_finite() {
            let s = Sample {
                t: 0.0,
                q: *start,
                qd: Joints::zeros(),
                qdd: Joints::zeros(),
            };
            return Ok(Trajectory {
                samples: vec![s],
                path_points: Vec::new(),
            });
        }
        // A displacement below ~1e-300 rad divides the limits into infinities; capped, the
        // time law stays finite (and slower than the limits allow, by nothing measurable).
        let (v, a) = (v.min(NORMALISED_LIMIT_CAP), a.min(NORMALISED_LIMIT_CAP));
        let law = TimeLaw::fastest(profile, v, a);
        let dt = 1.0 / rate_hz;
        if !dt.is_finite() {
            return Err(PlanError::InvalidInput {
                reason: format!("rate_hz = {rate_hz:e}: the sample period is not finite"),
            });
        }
        // At least one interval, so that the first sample is the start and the last the goal
        // even when the move is shorter than a sample period by hundreds of orders.
        let n = (law.duration / dt).ceil().max(1.0);
        if n > MAX_SAMPLES as f64 {
            return Err(PlanError::InvalidInput {
                reason: format!(
                    "{n:.3e} samples, more than the {MAX_SAMPLES} accepted: lower the rate or \
                     shorten the move"
                ),
            });
        }
        // n is at most MAX_SAMPLES here, so the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = n as usize;
        let samples: Vec<Sample> = (0..=n)
            .map(|k| {
                let t = (k as f64 * dt).min(law.duration);
                let (s, sd, sdd) = law.eval(t);
                let q = if k == n { *goal } else { start + delta * s };
                Sample {
                    t,
                    q,
                    qd: delta * sd,
                    qdd: delta * sdd,
                }
            })
            .collect();
        if let Some(hit) = self.first_collision(start, goal, true)? {
            let time = law.time_at_fraction(hit.fraction);
            // time / dt is finite and at most n after the min.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let index = ((time / dt).ceil() as usize).min(n);
            return Err(PlanError::Collision {
                index,
                time,
                position: self.fk_frame(&hit.q).translation.vector,
                pair: hit.pair,
            });
        }
        self.checked_effort(Trajectory {
            samples,
            path_points: Vec::new(),
        })
    }
}
