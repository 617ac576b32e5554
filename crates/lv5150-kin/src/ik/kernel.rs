//! What the closed form ([`super::closed_form`]) stands on: the flange pose in the DH base
//! frame, the facing direction, the reduction of joint values to the limits nearest
//! `current`, the numeric helpers; and the entry point that picks the closed form or the
//! refinement on a file's chain.

use std::f64::consts::PI;

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};

use crate::arm::Joints;
use crate::arm::LIMIT_TOLERANCE;
use crate::arm::{Arm, MAX_JOINT_MAGNITUDE};
use crate::error::IkError;
use crate::math::len2;
use crate::vocabulary::JointSet;

/// How much of the candidate list a caller needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    /// All eight, each classified (for `ik_candidates`).
    Classify,
    /// Only the candidates that can be chosen (for `ik` and the planners).
    Choose,
}

/// What the closed form gives a candidate just out of the family model's reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Seeding {
    /// No joints: only exact candidates carry joints (the family model's own solve).
    Exact,
    /// The joints of the nearest pose, elbow stretched or folded: a seed for the
    /// refinement on a file's chain.
    Seeds,
}

/// A candidate's joints reduced to the limits nearest `current`
/// ([`Arm::reduce_to_limits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reduced {
    /// The joint values.
    pub q: Joints,
    /// The joints outside their limits.
    pub outside: JointSet,
    /// The weighted displacement from `current`.
    pub displacement: f64,
    /// Whether the roll was turned by a half turn (a symmetric tool).
    pub roll_flipped: bool,
}

/// Reduces `v` by whole periods to the representative within `[lo, hi]` nearest `current`.
/// Returns the value, the number of periods added, and whether it is within the limits; when
/// no representative is, the one nearest `current`.
#[inline]
pub(super) fn reduce(v: f64, period: f64, current: f64, lo: f64, hi: f64) -> (f64, f64, bool) {
    let half = 0.5 * period;
    let d = current - v;
    // Fast path without a call to `round` (a libm call on baseline x86-64): v is almost
    // always within half a period of the current value.
    let k = if d.abs() <= half {
        0.0
    } else {
        (d / period).round()
    };
    let nearest = v + k * period;
    let (lo_t, hi_t) = (lo - LIMIT_TOLERANCE, hi + LIMIT_TOLERANCE);
    // After many turns (a current value far from the limits) `x` can round a hair past
    // the bound it was moved to; it is put back on it.
    if nearest > hi_t {
        let m = ((nearest - hi_t) / period).ceil();
        let x = nearest - m * period;
        if x >= lo_t {
            return (x.min(hi_t), k - m, true);
        }
    } else if nearest < lo_t {
        let m = ((lo_t - nearest) / period).ceil();
        let x = nearest + m * period;
        if x <= hi_t {
            return (x.max(lo_t), k + m, true);
        }
    } else {
        return (nearest, k, true);
    }
    (nearest, k, false)
}

pub(crate) fn check_current(current: &Joints) -> Result<(), IkError> {
    for (joint, &value) in current.iter().enumerate() {
        if !value.is_finite() || value.abs() > MAX_JOINT_MAGNITUDE {
            return Err(IkError::InvalidCurrent {
                joint,
                value,
                max: MAX_JOINT_MAGNITUDE,
            });
        }
    }
    Ok(())
}

impl Arm {
    /// The flange (DH frame 5) pose in the DH base frame for a tool pose in the root frame.
    pub(crate) fn flange_in_base(&self, target: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
        let mut f = match &self.root_from_base {
            Some(m) => m.inverse() * target,
            None => *target,
        };
        if let Some(t) = &self.flange_from_tool {
            f *= t.inverse();
        }
        f
    }

    /// The horizontal direction `(c1, s1)` the arm faces for a flange pose, θ1 of eq. (28).
    ///
    /// From the tool point when it is clear of the base axis; otherwise from whichever of the
    /// wrist point and the approach vector is the better conditioned; when all lie on the
    /// axis θ1 is free and the current θ1 is kept (the flag says so).
    pub(crate) fn facing(
        &self,
        r: &Matrix3<f64>,
        p: &Vector3<f64>,
        current_theta1: f64,
    ) -> (f64, f64, bool) {
        let scale = self.scale;
        let ph = len2(p.x, p.y);
        if ph >= 1e-6 * scale {
            return (p.x / ph, p.y / ph, false);
        }
        let a = r.column(2);
        let w = p - a * self.dh().d5;
        let wh = len2(w.x, w.y);
        let ah = len2(a.x, a.y);
        let (quality, x, y, h) = if wh / scale >= ah {
            (wh / scale, w.x, w.y, wh)
        } else {
            (ah, a.x, a.y, ah)
        };
        let (quality, x, y, h) = if ph / scale >= quality {
            (ph / scale, p.x, p.y, ph)
        } else {
            (quality, x, y, h)
        };
        if quality > 1e-13 {
            (x / h, y / h, false)
        } else {
            let (s, c) = current_theta1.sin_cos();
            (c, s, true)
        }
    }

    /// The joint values of `q` reduced, joint by joint, to the representative within the
    /// limits nearest `current` (by whole turns; half turns of roll for a symmetric tool).
    #[inline]
    pub(crate) fn reduce_to_limits(&self, q: &Joints, current: &Joints) -> Reduced {
        let roll_period = if self.spec().symmetric_tool {
            PI
        } else {
            2.0 * PI
        };
        let mut out = Joints::zeros();
        let mut outside = JointSet::EMPTY;
        let mut displacement = 0.0;
        let mut flipped = false;
        for (i, j) in self.joints().iter().enumerate() {
            let period = if i == 4 { roll_period } else { 2.0 * PI };
            let (x, turns, within) = reduce(q[i], period, current[i], j.lower, j.upper);
            if i == 4 && period < 6.0 {
                flipped = turns.rem_euclid(2.0) != 0.0;
            }
            if !within {
                outside.insert(i);
            }
            out[i] = x;
            displacement += j.weight * (x - current[i]).abs();
        }
        Reduced {
            q: out,
            outside,
            displacement,
            roll_flipped: flipped,
        }
    }
}
