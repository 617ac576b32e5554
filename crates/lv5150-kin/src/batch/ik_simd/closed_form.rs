//! The closed form's equation groups on lanes, one helper each as in `ik/closed_form.rs`:
//! θ1 and θ5 of a shoulder (eqs. 28, 30–32), θ234 of the approach (eq. 35), the wrist point
//! and θ3 (eqs. 37–39), θ2 (eq. 40). The same operations in the same order as the scalar
//! helpers, so that every lane has their bits.

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use std::f64::consts::PI;

use super::{V, len2, splat};
use crate::batch::simd::{M3, V3};
use crate::ik::ROTATION_TOLERANCE;
use crate::math::lanes::atan2_poly;

/// Column `j` of a matrix of lanes.
#[inline(always)]
pub(super) fn column(r: &M3, j: usize) -> V3 {
    [r[0][j], r[1][j], r[2][j]]
}

/// θ1 and θ5 of one shoulder, with their cosines and sines.
#[derive(Clone, Copy)]
pub(super) struct ShoulderLanes {
    pub(super) c1: V,
    pub(super) s1: V,
    pub(super) theta1: V,
    pub(super) c5: V,
    pub(super) s5: V,
    pub(super) theta5: V,
}

impl ShoulderLanes {
    /// The front shoulder (eqs. 28, 30–32) of the flange `(r, p)`: facing the tool point,
    /// which must be clear of the base axis, with the approach in the arm's plane and θ5
    /// defined; `uncertain` gets the lanes where that does not hold (the scalar path's).
    #[inline(always)]
    pub(super) fn front(r: &M3, p: &V3, scale: f64, uncertain: &mut V) -> ShoulderLanes {
        let ph = len2(p[0], p[1]);
        *uncertain |= ph.simd_lt(splat(2e-6 * scale));
        let (c1, s1) = (p[0] / ph, p[1] / ph);
        let theta1 = atan2_poly(s1, c1);
        // Off the plane: the scalar path turns the approach into it (or fails).
        let (n, o, a) = (column(r, 0), column(r, 1), column(r, 2));
        let off_plane = ((a[1] * p[0] - a[0] * p[1]) / ph).abs();
        *uncertain |= !off_plane.simd_le(splat(0.5 * ROTATION_TOLERANCE));
        let s5 = n[0] * s1 - n[1] * c1;
        let c5 = o[0] * s1 - o[1] * c1;
        let h5 = len2(s5, c5);
        *uncertain |= !h5.simd_gt(splat(1e-9));
        let (c5, s5) = (c5 / h5, s5 / h5);
        ShoulderLanes {
            c1,
            s1,
            theta1,
            c5,
            s5,
            theta5: atan2_poly(s5, c5),
        }
    }

    /// Shoulder 0 (this one, the front) or 1 (the back: half a turn away).
    #[inline(always)]
    pub(super) fn of(&self, shoulder: usize) -> ShoulderLanes {
        if shoulder == 0 {
            return *self;
        }
        let (zero, pi, minus) = (splat(0.0), splat(PI), splat(-1.0));
        let back = |t: V| t.simd_gt(zero).select(t - pi, t + pi);
        ShoulderLanes {
            c1: minus * self.c1,
            s1: minus * self.s1,
            theta1: back(self.theta1),
            c5: minus * self.c5,
            s5: minus * self.s5,
            theta5: back(self.theta5),
        }
    }
}

/// θ234 of the approach vector `a` (eq. 35 without the division of eq. 34): `(C234, |S234|,
/// |θ234|)`.
#[inline(always)]
pub(super) fn approach_pitch(a: &V3) -> (V, V, V) {
    let h234 = len2(a[0], a[1]);
    let norm234 = len2(h234, a[2]);
    let (c234, s234_abs) = (-a[2] / norm234, h234 / norm234);
    (c234, s234_abs, atan2_poly(s234_abs, c234))
}

/// θ234 for one sign of S234.
#[derive(Clone, Copy)]
pub(super) struct PitchLanes {
    pub(super) c234: V,
    pub(super) s234: V,
    pub(super) phi: V,
}

/// The wrist point in the arm's plane and the terms of θ3 (eqs. 37–39).
#[derive(Clone, Copy)]
pub(super) struct WristLanes {
    pub(super) x: V,
    pub(super) z: V,
    pub(super) rw: V,
    pub(super) c3: V,
    pub(super) s3_abs: V,
    pub(super) theta3_abs: V,
}

impl WristLanes {
    /// The wrist point of the flange at `radial`, `height` in the shoulder's plane, and θ3's
    /// terms (clamped to the stretched or folded elbow out of reach; the FK residual then
    /// rejects the candidate). `dh` is `[d1, a1, a2, a3, a4, d5]`, `l` is `(a2 + a3, |a2 − a3|)`.
    #[inline(always)]
    pub(super) fn solve(dh: &[V; 6], l: (V, V), radial: V, height: V, pitch: &PitchLanes) -> Self {
        let [_, _, _, _, a4, d5] = *dh;
        let (l_sum, l_diff) = l;
        let zero = splat(0.0);
        let x = radial - d5 * pitch.s234 - a4 * pitch.c234;
        let z = height + d5 * pitch.c234 - a4 * pitch.s234;
        let rw = len2(x, z);
        let big_a = ((l_sum - rw) * (l_sum + rw)).max(zero);
        let big_b = ((rw - l_diff) * (rw + l_diff)).max(zero);
        let sum = big_a + big_b;
        let (ra, rb) = (big_a.sqrt(), big_b.sqrt());
        WristLanes {
            x,
            z,
            rw,
            c3: (big_b - big_a) / sum,
            s3_abs: splat(2.0) * ra * rb / sum,
            theta3_abs: splat(2.0) * atan2_poly(ra, rb),
        }
    }

    /// θ2 that puts the elbow of `(c3, s3)` on the line to the wrist point (eq. 40):
    /// `(c2, s2, θ2)`. The wrist on the shoulder axis is the scalar path's (uncertain).
    #[inline(always)]
    pub(super) fn shoulder(&self, a2: V, a3: V, s3: V) -> (V, V, V) {
        let (bx, bz) = (a2 + a3 * self.c3, a3 * s3);
        let hb = len2(bx, bz);
        let (ca, sa) = (self.x / self.rw, self.z / self.rw);
        let (cb, sb) = (bx / hb, bz / hb);
        let c2 = ca * cb + sa * sb;
        let s2 = sa * cb - ca * sb;
        (c2, s2, atan2_poly(s2, c2))
    }
}
