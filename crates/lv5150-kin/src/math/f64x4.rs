//! Four `f64` lanes as a plain array, every operation written lane by lane.
//!
//! LLVM's vectoriser turns each of these into one vector instruction of the features the
//! code is compiled with: a pair of SSE2 operations in the baseline x86-64 build, one
//! 256-bit AVX operation in the AVX2 build of [`crate::batch::dispatch`] (which a type fixed at
//! compile time, such as `wide`'s, cannot give at run time), NEON pairs on aarch64, simd128 on
//! wasm32 when enabled. Every operation is the IEEE one of each lane (min and max as SSE's:
//! `a < b ? a : b`, the second operand when either is NaN), so a lane gives the bits of the
//! scalar operations. A mask is a vector whose lanes are all ones (true) or all zeros.

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, Div, Mul, Neg, Not, Sub,
};

/// Four `f64` lanes (also a mask of four lanes).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct F64x4([f64; 4]);

/// The all-ones lane of a mask.
const TRUE: u64 = u64::MAX;

#[inline(always)]
fn mask(b: bool) -> f64 {
    f64::from_bits(if b { TRUE } else { 0 })
}

impl F64x4 {
    /// The lanes of `v`.
    #[inline(always)]
    pub(crate) const fn new(v: [f64; 4]) -> F64x4 {
        F64x4(v)
    }

    /// `v` in every lane.
    #[inline(always)]
    pub(crate) const fn splat(v: f64) -> F64x4 {
        F64x4([v; 4])
    }

    /// The lanes.
    #[inline(always)]
    pub(crate) const fn to_array(self) -> [f64; 4] {
        self.0
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> F64x4 {
        let a = self.0;
        F64x4([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }

    #[inline(always)]
    fn zip(self, other: F64x4, f: impl Fn(f64, f64) -> f64) -> F64x4 {
        let (a, b) = (self.0, other.0);
        F64x4([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }

    #[inline(always)]
    fn bits(self, other: F64x4, f: impl Fn(u64, u64) -> u64) -> F64x4 {
        self.zip(other, |a, b| f64::from_bits(f(a.to_bits(), b.to_bits())))
    }

    /// |x| of every lane.
    #[inline(always)]
    pub(crate) fn abs(self) -> F64x4 {
        self.map(f64::abs)
    }

    /// The square root of every lane.
    #[inline(always)]
    pub(crate) fn sqrt(self) -> F64x4 {
        self.map(f64::sqrt)
    }

    /// `a < b ? a : b` a lane.
    #[inline(always)]
    pub(crate) fn min(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| if a < b { a } else { b })
    }

    /// `a > b ? a : b` a lane.
    #[inline(always)]
    pub(crate) fn max(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| if a > b { a } else { b })
    }

    /// The mask of `a == b`.
    #[inline(always)]
    pub(crate) fn simd_eq(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| mask(a == b))
    }

    /// The mask of `a < b`.
    #[inline(always)]
    pub(crate) fn simd_lt(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| mask(a < b))
    }

    /// The mask of `a <= b`.
    #[inline(always)]
    pub(crate) fn simd_le(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| mask(a <= b))
    }

    /// The mask of `a > b`.
    #[inline(always)]
    pub(crate) fn simd_gt(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| mask(a > b))
    }

    /// The mask of `a >= b`.
    #[inline(always)]
    pub(crate) fn simd_ge(self, other: F64x4) -> F64x4 {
        self.zip(other, |a, b| mask(a >= b))
    }

    /// The mask of the lanes whose sign bit is set.
    #[inline(always)]
    pub(crate) fn is_sign_negative(self) -> F64x4 {
        self.map(|a| mask(a.is_sign_negative()))
    }

    /// Of a mask: `yes` where it is set, `no` elsewhere.
    #[inline(always)]
    pub(crate) fn select(self, yes: F64x4, no: F64x4) -> F64x4 {
        (self & yes) | (!self & no)
    }

    /// Of a mask: whether a lane is set.
    #[inline(always)]
    pub(crate) fn any(self) -> bool {
        let a = self.0;
        (a[0].to_bits() | a[1].to_bits() | a[2].to_bits() | a[3].to_bits()) >> 63 != 0
    }

    /// Of a mask: whether every lane is set.
    #[inline(always)]
    pub(crate) fn all(self) -> bool {
        let a = self.0;
        (a[0].to_bits() & a[1].to_bits() & a[2].to_bits() & a[3].to_bits()) >> 63 != 0
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, other: F64x4) -> F64x4 {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

macro_rules! bit_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, other: F64x4) -> F64x4 {
                self.bits(other, |a, b| a $op b)
            }
        }
    };
}

bit_op!(BitAnd, bitand, &);
bit_op!(BitOr, bitor, |);
bit_op!(BitXor, bitxor, ^);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        self.map(|a| -a)
    }
}

impl Not for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn not(self) -> F64x4 {
        self.map(|a| f64::from_bits(!a.to_bits()))
    }
}

impl AddAssign for F64x4 {
    #[inline(always)]
    fn add_assign(&mut self, other: F64x4) {
        *self = *self + other;
    }
}

impl BitOrAssign for F64x4 {
    #[inline(always)]
    fn bitor_assign(&mut self, other: F64x4) {
        *self = *self | other;
    }
}

impl BitAndAssign for F64x4 {
    #[inline(always)]
    fn bitand_assign(&mut self, other: F64x4) {
        *self = *self & other;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F64x4::new([1.5, -0.0, f64::NAN, -3.0]);
        let b = F64x4::new([2.0, 0.0, 1.0, f64::NAN]);
        let bits = |v: F64x4| v.to_array().map(f64::to_bits);
        assert_eq!(bits(a.min(b)), bits(F64x4::new([1.5, 0.0, 1.0, f64::NAN])));
        assert_eq!(bits(a.max(b)), bits(F64x4::new([2.0, 0.0, 1.0, f64::NAN])));
        assert_eq!(
            bits(-a),
            [1.5f64, -0.0, f64::NAN, -3.0].map(|v| (-v).to_bits())
        );
        let lt = a.simd_lt(b);
        assert!(lt.any() && !lt.all());
        assert_eq!(
            bits(lt.select(a, b)),
            bits(F64x4::new([1.5, 0.0, 1.0, f64::NAN]))
        );
        assert!((!F64x4::splat(0.0)).all());
        assert_eq!(bits(a.is_sign_negative()), [0, u64::MAX, 0, u64::MAX]);
        assert_eq!(
            (a * b + a / b).to_array()[0].to_bits(),
            (1.5f64 * 2.0 + 1.5 / 2.0).to_bits()
        );
    }
}
