//! The joints of a candidate on lanes reduced to the limits nearest `current` (by whole
//! turns), as `ik::kernel::reduce`, with the rounding bands that make a lane uncertain.

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use std::f64::consts::{PI, TAU};

use super::{V, splat};
use crate::arm::LIMIT_TOLERANCE;

/// Round half away from zero (as `f64::round`) for |z| < 2^51.
#[inline(always)]
fn round_away(z: V) -> V {
    let magic = splat(6_755_399_441_055_744.0);
    let w = z.abs() + splat(0.5);
    let r = (w + magic) - magic;
    let f = r - r.simd_gt(w).select(splat(1.0), splat(0.0));
    z.simd_lt(splat(0.0)).select(-f, f)
}

/// Ceiling for 0 ≤ w < 2^51.
#[inline(always)]
fn ceil_pos(w: V) -> V {
    let magic = splat(6_755_399_441_055_744.0);
    let r = (w + magic) - magic;
    r + r.simd_lt(w).select(splat(1.0), splat(0.0))
}

/// `ik::kernel::reduce` on lanes (period 2π): the value, whether it is within the limits,
/// and whether a bound is within the rounding band (the lane is uncertain).
#[inline(always)]
pub(super) fn reduce(v: V, current: V, lo: f64, hi: f64) -> (V, V, V) {
    let period = splat(TAU);
    let all = splat(f64::from_bits(u64::MAX));
    let d = current - v;
    // Most values are within half a turn of `current` and within the limits: the other
    // branches are computed only when a lane needs them (the same values either way).
    let close = d.abs().simd_le(splat(PI));
    let k = if close.all() {
        splat(0.0)
    } else {
        close.select(splat(0.0), round_away(d / period))
    };
    let nearest = v + k * period;
    let (lo_t, hi_t) = (splat(lo - LIMIT_TOLERANCE), splat(hi + LIMIT_TOLERANCE));
    let above = nearest.simd_gt(hi_t);
    let below = nearest.simd_lt(lo_t);
    let band = splat(1e-10);
    let near = |x: V, b: V| (x - b).abs().simd_lt(band);
    let unsure = near(nearest, lo_t) | near(nearest, hi_t);
    if !(above | below).any() {
        return (nearest, all, unsure);
    }
    let down = nearest - ceil_pos((nearest - hi_t) / period) * period;
    let up = nearest + ceil_pos((lo_t - nearest) / period) * period;
    let down_ok = down.simd_ge(lo_t);
    let up_ok = up.simd_le(hi_t);
    let value = above.select(
        down_ok.select(down.min(hi_t), nearest),
        below.select(up_ok.select(up.max(lo_t), nearest), nearest),
    );
    let within = above.select(down_ok, below.select(up_ok, all));
    let uncertain = unsure
        | above.select(near(down, lo_t), splat(0.0))
        | below.select(near(up, hi_t), splat(0.0));
    (value, within, uncertain)
}

/// The distance from `x` to the nearest bound of `[lo, hi]`, modulo whole turns.
#[inline(always)]
pub(super) fn to_limit(x: V, lo: f64, hi: f64) -> V {
    let wrap = |d: V| d - splat(TAU) * round_away(d / splat(TAU));
    wrap(splat(lo) - x).abs().min(wrap(splat(hi) - x).abs())
}
