//! Solutions put back on a joint limit they overshoot by rounding: pitch joints near a
//! stretched or folded elbow, the roll when the waist is free on the base axis, and any joint
//! within [`LIMIT_CLAMP_TOLERANCE`] outside a limit, clamped onto it.

use std::f64::consts::PI;

use super::LIMIT_CLAMP_TOLERANCE;
use crate::arm::Arm;
use crate::arm::Joints;
use crate::arm::LIMIT_TOLERANCE;
use crate::math::lanes::atan2;
use crate::vocabulary::JointSet;

/// Largest excess over a limit (rad) of a pitch joint of an exact solution that is put back
/// on the limit and refitted (see `refit_at_limit`): well above the √ε ≈ 1.5e-8 to which a
/// stretched or folded elbow determines the pitch joints.
const REFIT_SLACK: f64 = 1e-6;

/// An exact solution's joints clamped onto the limits they overshoot by at most
/// [`LIMIT_CLAMP_TOLERANCE`]: the joints, the turn of each joint that took it there (rad,
/// at most the tolerance: add it, times the joint's direction, to the DH angles for the
/// residual), the weighted displacement, and whether the roll is half-turned.
pub(crate) struct Clamped {
    pub q: Joints,
    pub turned: Joints,
    pub displacement: f64,
    pub flipped: bool,
}

impl Arm {
    /// The joints `q` (reduced to the limits nearest `current`, with `outside` outside them
    /// and the roll half-turned when `flipped`) with each joint of `outside` clamped onto the
    /// bound it is within [`LIMIT_CLAMP_TOLERANCE`] of, modulo whole turns (half turns of
    /// roll for a symmetric tool), the bound nearest `current` when both are; `None` when a
    /// joint is farther from both.
    pub(crate) fn clamp_onto_limits(
        &self,
        q: &Joints,
        outside: JointSet,
        current: &Joints,
        flipped: bool,
    ) -> Option<Clamped> {
        let mut out = Clamped {
            q: *q,
            turned: Joints::zeros(),
            displacement: 0.0,
            flipped,
        };
        for i in outside.iter() {
            let j = &self.joints()[i];
            let period = if i == 4 && self.spec().symmetric_tool {
                PI
            } else {
                2.0 * PI
            };
            let wrap = |d: f64| d - period * (d / period).round();
            let mut best: Option<(f64, f64)> = None;
            for bound in [j.lower, j.upper] {
                let d = wrap(bound - q[i]);
                let far = (bound - current[i]).abs();
                if bound.is_finite()
                    && d.abs() <= LIMIT_CLAMP_TOLERANCE
                    && best.is_none_or(|(b, _)| far < (b - current[i]).abs())
                {
                    best = Some((bound, d));
                }
            }
            let (bound, d) = best?;
            if period < 6.0 && ((bound - q[i] - d) / PI).round().rem_euclid(2.0) != 0.0 {
                out.flipped = !out.flipped;
            }
            out.q[i] = bound;
            out.turned[i] = d;
        }
        out.displacement = self
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| j.weight * (out.q[i] - current[i]).abs())
            .sum();
        Some(out)
    }

    /// Near a stretched or folded elbow the pitch joints of an exact solution are determined
    /// only to about √ε (the residual is quadratic in their error there), so a solution with
    /// a pitch joint exactly at its limit can come out just beyond it. When only pitch joints
    /// (2, 3, 4) are outside their limits, each by at most [`REFIT_SLACK`], returns the DH
    /// angles with those joints on their limits and the others solved again: for one, the
    /// other two for the same wrist point `(x, z)` (in the arm's plane, from the shoulder
    /// axis) and θ234 = `phi`; for two, the third for θ234. The caller keeps them only if FK
    /// still reproduces the target.
    pub(super) fn refit_at_limit(
        &self,
        thetas: &[f64; 5],
        q: &Joints,
        outside: JointSet,
        x: f64,
        z: f64,
        phi: f64,
    ) -> Option<[f64; 5]> {
        let (a2, a3) = (self.dh().a2, self.dh().a3);
        let mut th = *thetas;
        let mut on_limit = [false; 3];
        for i in outside.iter() {
            if !(1..=3).contains(&i) {
                return None;
            }
            let j = &self.joints()[i];
            // The limit nearest a representative of q[i] (the value reported is the one
            // nearest `current` when none is within the limits).
            let wrap = |d: f64| d - 2.0 * PI * (d / (2.0 * PI)).round();
            let (to_lower, to_upper) = (wrap(j.lower - q[i]), wrap(j.upper - q[i]));
            let delta = if to_lower.abs() <= to_upper.abs() {
                to_lower
            } else {
                to_upper
            };
            if delta.is_nan() || delta.abs() > REFIT_SLACK {
                return None;
            }
            th[i] += j.direction.sign() * delta;
            on_limit[i - 1] = true;
        }
        match on_limit {
            [true, false, false] => {
                // θ2 given: the forearm points from the elbow to the wrist point.
                let (s2, c2) = libm::sincos(th[1]);
                let th23 = atan2(z - a2 * s2, x - a2 * c2);
                th[2] = th23 - th[1];
                th[3] = phi - th23;
            }
            [false, true, false] => {
                // θ3 given: θ2 as in the closed form.
                let (s3, c3) = libm::sincos(th[2]);
                th[1] = atan2(z, x) - atan2(a3 * s3, a2 + a3 * c3);
                th[3] = phi - th[1] - th[2];
            }
            [false, false, true] => {
                // θ4 given, so θ23 = θ234 − θ4: the upper arm points from the shoulder to the
                // elbow.
                let th23 = phi - th[3];
                let (s23, c23) = libm::sincos(th23);
                th[1] = atan2(z - a3 * s23, x - a3 * c23);
                th[2] = th23 - th[1];
            }
            // Two on their limits: the third keeps θ234.
            [true, true, false] => th[3] = phi - th[1] - th[2],
            [true, false, true] => th[2] = phi - th[1] - th[3],
            [false, true, true] => th[1] = phi - th[2] - th[3],
            // All three on their limits: nothing is left to solve.
            _ => {}
        }
        Some(th)
    }

    /// With the tool point, the wrist and the approach all on the base axis, only θ1 − θ5
    /// (approach down, C234 = 1) or θ1 + θ5 (up) is fixed by the target: returns the DH
    /// angles with the roll on the bound of its limits nearest `q[4]` and θ1 turned to keep
    /// the orientation. The caller keeps them only if FK still reproduces the target.
    pub(super) fn turn_roll_into_limits(
        &self,
        thetas: &[f64; 5],
        q: &Joints,
        c234: f64,
    ) -> Option<[f64; 5]> {
        let j = &self.joints()[4];
        let wrap = |d: f64| d - 2.0 * PI * (d / (2.0 * PI)).round();
        let (to_lower, to_upper) = (wrap(j.lower - q[4]), wrap(j.upper - q[4]));
        let to_inside = |d: f64| if d.is_finite() { d } else { f64::INFINITY };
        let delta = if to_inside(to_lower).abs() <= to_inside(to_upper).abs() {
            // Just inside the bound, so rounding keeps it within.
            to_lower + 0.5 * LIMIT_TOLERANCE
        } else {
            to_upper - 0.5 * LIMIT_TOLERANCE
        };
        if !delta.is_finite() {
            return None;
        }
        let d5 = j.direction.sign() * delta;
        let mut th = *thetas;
        th[4] += d5;
        th[0] += c234.signum() * d5;
        Some(th)
    }
}
