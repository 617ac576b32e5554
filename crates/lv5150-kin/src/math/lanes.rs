//! `sin_cos` written once for a scalar `f64` and for a vector of lanes ([`F64x4`]), with
//! the same operations in the same order and no fused multiply-add, so that a lane gives
//! the bits the scalar call gives: the batch kernels equal the one-pose calls to the bit.
//!
//! The method is the classic one (Cody–Waite reduction by π/2 in three parts, then the
//! minimax polynomials of Cephes' `sin` and `cos` on [−π/4, π/4]), branch-free: the quadrant
//! is found with float operations only, so that it vectorises on plain SSE2. Within
//! [`MAX_ANGLE`] it is within an ulp or two of libm's; past it (and for NaN and infinities),
//! the scalar call is libm's and a vector of lanes is sent to the scalar path by its caller.

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::f64x4::F64x4;

/// The largest |angle| (rad) the polynomial path takes: the reduction's product of the
/// quadrant by the first part of π/2 (24 significant bits) stays exact far beyond it.
pub(crate) const MAX_ANGLE: f64 = 1e5;

/// A float or a vector of floats, with masks for comparisons.
pub(crate) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison.
    type Mask: Copy;
    fn splat(v: f64) -> Self;
    fn abs(self) -> Self;
    fn eq(self, other: Self) -> Self::Mask;
    fn lt(self, other: Self) -> Self::Mask;
    fn le(self, other: Self) -> Self::Mask;
    fn sign_negative(self) -> Self::Mask;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn xor(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
}

impl Lane for f64 {
    type Mask = bool;
    #[inline]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline]
    fn sign_negative(self) -> bool {
        self.is_sign_negative()
    }
    #[inline]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline]
    fn xor(a: bool, b: bool) -> bool {
        a ^ b
    }
    #[inline]
    fn select(mask: bool, yes: Self, no: Self) -> Self {
        if mask { yes } else { no }
    }
}

impl Lane for F64x4 {
    type Mask = F64x4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4::splat(v)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64x4::abs(self)
    }
    #[inline(always)]
    fn eq(self, other: Self) -> F64x4 {
        self.simd_eq(other)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> F64x4 {
        self.simd_lt(other)
    }
    #[inline(always)]
    fn le(self, other: Self) -> F64x4 {
        self.simd_le(other)
    }
    #[inline(always)]
    fn sign_negative(self) -> F64x4 {
        self.is_sign_negative()
    }
    #[inline(always)]
    fn and(a: F64x4, b: F64x4) -> F64x4 {
        a & b
    }
    #[inline(always)]
    fn or(a: F64x4, b: F64x4) -> F64x4 {
        a | b
    }
    #[inline(always)]
    fn xor(a: F64x4, b: F64x4) -> F64x4 {
        a ^ b
    }
    #[inline(always)]
    fn select(mask: F64x4, yes: Self, no: Self) -> Self {
        mask.select(yes, no)
    }
}

/// Rounds a value in `[0, 2^51)` to the nearest integer (ties to even) by the magic-number
/// addition: exact, and two plain additions on every target.
#[inline(always)]
fn round_small<L: Lane>(z: L) -> L {
    let magic = L::splat(6_755_399_441_055_744.0); // 1.5 · 2^52
    (z + magic) - magic
}

/// `(sin x, cos x)` for |x| ≤ [`MAX_ANGLE`] (see the module documentation).
#[inline(always)]
#[allow(clippy::excessive_precision)] // the constants as published, rounded by the compiler
pub(crate) fn sin_cos_poly<L: Lane>(x: L) -> (L, L) {
    // π/2 in three parts: the first two with trailing zero bits, so y·part is exact.
    const DP1: f64 = 7.853_981_554_508_209_228_515_625E-1 * 2.0;
    const DP2: f64 = 7.946_627_356_147_928_367_14E-9 * 2.0;
    const DP3: f64 = 3.061_616_997_868_382_943_07E-17 * 2.0;
    const S: [f64; 6] = [
        -1.666_666_666_666_663_072_95E-1,
        8.333_333_333_322_118_588_78E-3,
        -1.984_126_982_958_953_859_96E-4,
        2.755_731_362_138_572_452_13E-6,
        -2.505_074_776_285_780_728_66E-8,
        1.589_623_015_765_465_680_60E-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_659_292_18E-2,
        -1.388_888_888_887_305_641_16E-3,
        2.480_158_728_885_170_453_48E-5,
        -2.755_731_417_929_673_881_12E-7,
        2.087_570_084_197_473_167_78E-9,
        -1.135_853_652_138_768_173_00E-11,
    ];
    let xa = x.abs();
    let y = round_small(xa * L::splat(std::f64::consts::FRAC_2_PI));
    let r = ((xa - y * L::splat(DP1)) - y * L::splat(DP2)) - y * L::splat(DP3);
    // The quadrant y mod 4 with float operations: ⌊y/4⌋ is y/4 − 3/8 rounded (no ties).
    let m = y - L::splat(4.0) * round_small(y * L::splat(0.25) - L::splat(0.375));
    let r2 = r * r;
    let horner = |k: &[f64; 6]| {
        let mut p = L::splat(k[5]);
        for &c in k[..5].iter().rev() {
            p = p * r2 + L::splat(c);
        }
        p
    };
    let s = r + r * r2 * horner(&S);
    let c = (L::splat(1.0) - L::splat(0.5) * r2) + r2 * r2 * horner(&C);
    let one = m.eq(L::splat(1.0));
    let swap = L::or(one, m.eq(L::splat(3.0)));
    let sin_negative = L::xor(L::splat(2.0).le(m), x.lt(L::splat(0.0)));
    let cos_negative = L::or(one, m.eq(L::splat(2.0)));
    let sin = L::select(swap, c, s);
    let cos = L::select(swap, s, c);
    (
        L::select(sin_negative, -sin, sin),
        L::select(cos_negative, -cos, cos),
    )
}

/// `(sin x, cos x)` of one angle: the polynomial within [`MAX_ANGLE`], libm's beyond (and
/// for NaN and infinities). The closed-form FK's trig, so that the batch kernels equal it.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= MAX_ANGLE {
        sin_cos_poly(x)
    } else {
        libm::sincos(x)
    }
}

/// `atan2(y, x)` for finite `y`, `x` (see the module documentation): Cephes' rational
/// approximation of `atan` on [0, 1] after the swap to the first octant, with libm's values
/// at zeros and signed zeros.
#[inline(always)]
#[allow(clippy::excessive_precision)] // the constants as published, rounded by the compiler
pub(crate) fn atan2_poly<L: Lane>(y: L, x: L) -> L {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const MORE_BITS: f64 = 6.123_233_995_736_765_886_130E-17;
    const P: [f64; 5] = [
        -6.485_021_904_942_025_371_773E1,
        -1.228_866_684_490_136_173_410E2,
        -7.500_855_792_314_704_667_340E1,
        -1.615_753_718_733_365_076_637E1,
        -8.750_608_600_031_904_122_785E-1,
    ];
    const Q: [f64; 5] = [
        1.945_506_571_482_613_964_425E2,
        4.853_903_996_359_136_964_868E2,
        4.328_810_604_912_902_668_951E2,
        1.650_270_098_316_988_542_046E2,
        2.485_846_490_142_306_297_962E1,
    ];
    let (xa, ya) = (x.abs(), y.abs());
    let swap = xa.lt(ya);
    let (num, den) = (L::select(swap, xa, ya), L::select(swap, ya, xa));
    let zero = L::splat(0.0);
    let both_zero = L::and(num.eq(zero), den.eq(zero));
    // t in [0, 1]; 0/0 gives NaN, replaced below.
    let t = num / den;
    let medium = L::splat(0.66).le(t);
    let one = L::splat(1.0);
    let z = L::select(medium, (t - one) / (t + one), t);
    let zz = z * z;
    let mut px = L::splat(P[4]);
    for &c in P[..4].iter().rev() {
        px = px * zz + L::splat(c);
    }
    let mut qx = zz + L::splat(Q[4]);
    for &c in Q[..4].iter().rev() {
        qx = qx * zz + L::splat(c);
    }
    let offset = L::select(medium, L::splat(FRAC_PI_4 + 0.5 * MORE_BITS), zero);
    let mut re = (px / qx) * (z * zz) + z;
    re = re + offset;
    re = L::select(swap, L::splat(FRAC_PI_2) - re, re);
    re = L::select(both_zero, zero, re);
    re = L::select(x.sign_negative(), L::splat(PI) - re, re);
    L::select(y.sign_negative(), -re, re)
}

/// `atan2(y, x)`: the polynomial for finite values (the closed-form IK's, so that the SIMD
/// lanes equal it), libm's for infinities and NaN.
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    if y.is_finite() && x.is_finite() {
        atan2_poly(y, x)
    } else {
        libm::atan2(y, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_two_ulps_of_libm_and_lanes_equal_the_scalar() {
        let mut worst: f64 = 0.0;
        let n = 200_000_u32;
        for i in 0..n {
            // Dense near zero and the quadrant edges, then out to MAX_ANGLE.
            let t = f64::from(i) / f64::from(n);
            let x = if i % 2 == 0 {
                8.0 * t - 4.0
            } else {
                MAX_ANGLE * (2.0 * t - 1.0)
            };
            for x in [x, x * std::f64::consts::FRAC_PI_4, -x] {
                let (s, c) = sin_cos(x);
                let (ls, lc) = libm::sincos(x);
                worst = worst.max((s - ls).abs()).max((c - lc).abs());
                let (vs, vc) = sin_cos_poly(F64x4::new([x, -x, 0.5 * x, x + 1.0]));
                let v = [x, -x, 0.5 * x, x + 1.0];
                for (l, &x) in v.iter().enumerate() {
                    let (es, ec) = sin_cos(x);
                    assert_eq!(vs.to_array()[l].to_bits(), es.to_bits(), "sin {x}");
                    assert_eq!(vc.to_array()[l].to_bits(), ec.to_bits(), "cos {x}");
                }
            }
        }
        assert!(worst <= 2.5e-16, "{worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn atan2_within_two_ulps_of_libm_and_lanes_equal_the_scalar() {
        let n = 100_000_u32;
        let mut worst: f64 = 0.0;
        for i in 0..n {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            let r = [1.0, 1e-9, 3e4][(i % 3) as usize];
            let (y, x) = (r * a.sin(), r * a.cos());
            let got = atan2(y, x);
            let want = libm::atan2(y, x);
            // In ulps of the result.
            worst =
                worst.max((got - want).abs() / (f64::EPSILON * want.abs().max(f64::MIN_POSITIVE)));
            let v = atan2_poly(F64x4::new([y, -y, x, y]), F64x4::new([x, x, -y, -x])).to_array();
            for (l, (yy, xx)) in [(y, x), (-y, x), (x, -y), (y, -x)].into_iter().enumerate() {
                assert_eq!(v[l].to_bits(), atan2(yy, xx).to_bits(), "{yy} {xx}");
            }
        }
        assert!(worst <= 2.0, "{worst} ulps");
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (0.0, 0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (-1.0, -0.0),
            (0.0, -0.0),
        ] {
            assert_eq!(
                atan2(y, x).to_bits(),
                libm::atan2(y, x).to_bits(),
                "atan2({y}, {x})"
            );
        }
    }
}
