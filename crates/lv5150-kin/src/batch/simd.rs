//! FK across poses, four at a time: the closed form of [`crate::fk`] on lanes of `F64x4`
//! (structure of arrays), with the `sin_cos` of [`crate::math::lanes`] that the scalar FK uses too,
//! so that every row equals [`Arm::fk_matrix`] to the bit.
//!
//! The lanes are [`F64x4`]: one 256-bit AVX register a vector in the AVX2 build that
//! [`super::dispatch`] runs on a CPU with AVX2 and FMA, otherwise pairs of SSE2 registers on
//! x86-64, NEON on aarch64, simd128 on wasm32 when enabled. Every group of four rows whose angles are
//! not all finite and moderate (|θ| ≤ [`MAX_ANGLE`]) goes through the scalar
//! [`Arm::fk_matrix`] instead, as do the last rows of a buffer that do not fill a group, and
//! every arm whose FK is a file's chain (see [`Arm::fk_batch`]).

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use crate::math::f64x4::F64x4;
use nalgebra::Matrix3;

use super::dispatch::{self, Kernel};
use super::{JOINTS_LEN, POSE_LEN};
use crate::arm::Arm;
use crate::math::lanes::{MAX_ANGLE, sin_cos_poly};

/// Rows a vector holds.
pub(crate) const LANES: usize = 4;

/// `[d1, a1, a2, a3, a4, d5]` of an arm, splatted.
pub(super) fn dh_lanes(arm: &Arm) -> [F64x4; 6] {
    let dh = arm.dh();
    [dh.d1, dh.a1, dh.a2, dh.a3, dh.a4, dh.d5].map(F64x4::splat)
}

/// A 3 × 3 matrix of lanes, row-major.
pub(super) type M3 = [[F64x4; 3]; 3];
/// A 3-vector of lanes.
pub(super) type V3 = [F64x4; 3];

/// The constant rotation and translation of a mount or a tool, splatted.
#[derive(Clone, Copy)]
struct Fixed {
    r: M3,
    t: V3,
}

impl Fixed {
    fn of(m: &nalgebra::IsometryMatrix3<f64>) -> Fixed {
        let r: &Matrix3<f64> = m.rotation.matrix();
        Fixed {
            r: std::array::from_fn(|i| std::array::from_fn(|j| F64x4::splat(r[(i, j)]))),
            t: std::array::from_fn(|i| F64x4::splat(m.translation.vector[i])),
        }
    }
}

#[inline(always)]
fn mat_mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

#[inline(always)]
fn mat_vec(a: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// [`crate::fk::Trig`] on lanes.
#[derive(Clone, Copy)]
pub(super) struct TrigLanes {
    pub c1: F64x4,
    pub s1: F64x4,
    pub c2: F64x4,
    pub s2: F64x4,
    pub c23: F64x4,
    pub s23: F64x4,
    pub c234: F64x4,
    pub s234: F64x4,
    pub c5: F64x4,
    pub s5: F64x4,
}

/// `crate::fk::flange_from_trig` on lanes, the same operations in the same order; `dh` is
/// `[d1, a1, a2, a3, a4, d5]` splatted.
#[inline(always)]
pub(super) fn flange_lanes(dh: &[F64x4; 6], t: &TrigLanes) -> (M3, V3) {
    let TrigLanes {
        c1,
        s1,
        c2,
        s2,
        c23,
        s23,
        c234,
        s234,
        c5,
        s5,
    } = *t;
    let [d1, a1, a2, a3, a4, d5] = *dh;
    let radial = a1 + a2 * c2 + a3 * c23 + a4 * c234 + d5 * s234;
    let height = d1 + a2 * s2 + a3 * s23 + a4 * s234 - d5 * c234;
    let r: M3 = [
        [
            c1 * c5 * c234 + s1 * s5,
            s1 * c5 - c1 * s5 * c234,
            c1 * s234,
        ],
        [
            s1 * c5 * c234 - c1 * s5,
            -(s1 * s5 * c234) - c1 * c5,
            s1 * s234,
        ],
        [c5 * s234, -(s5 * s234), -c234],
    ];
    (r, [c1 * radial, s1 * radial, height])
}

/// The per-arm constants of the kernel.
pub(super) struct FkKernel<'a> {
    arm: &'a Arm,
    signs: [F64x4; 5],
    offsets: [F64x4; 5],
    dh: [F64x4; 6],
    mount: Option<Fixed>,
    tool: Option<Fixed>,
}

impl<'a> FkKernel<'a> {
    /// The kernel of a closed-form arm (the caller sends arms with a file's chain elsewhere).
    pub(super) fn new(arm: &'a Arm) -> FkKernel<'a> {
        FkKernel {
            arm,
            signs: arm.signs.map(F64x4::splat),
            offsets: arm.offsets.map(F64x4::splat),
            dh: dh_lanes(arm),
            mount: arm.root_from_base.as_ref().map(Fixed::of),
            tool: arm.flange_from_tool.as_ref().map(Fixed::of),
        }
    }

    /// FK of the joint rows of `q` into the pose rows of `out` (as many rows in each), on the
    /// instructions [`dispatch::simd_level`] chooses.
    pub(super) fn rows(&self, q: &[f64], out: &mut [f64]) {
        dispatch::run(FkRows {
            kernel: self,
            q,
            out,
        });
    }

    #[inline(always)]
    fn rows_on_lanes(&self, q: &[f64], out: &mut [f64]) {
        let mut groups = q.chunks_exact(LANES * JOINTS_LEN);
        let mut outs = out.chunks_exact_mut(LANES * POSE_LEN);
        for (qg, og) in (&mut groups).zip(&mut outs) {
            if !self.group(qg, og) {
                for (qr, or) in qg
                    .chunks_exact(JOINTS_LEN)
                    .zip(og.chunks_exact_mut(POSE_LEN))
                {
                    super::fk_row(self.arm, qr, or);
                }
            }
        }
        for (qr, or) in groups
            .remainder()
            .chunks_exact(JOINTS_LEN)
            .zip(outs.into_remainder().chunks_exact_mut(POSE_LEN))
        {
            super::fk_row(self.arm, qr, or);
        }
    }

    /// Four rows at once; `false` (nothing written) when a lane's angle is not moderate.
    #[inline(always)]
    fn group(&self, q: &[f64], out: &mut [f64]) -> bool {
        let th: [F64x4; 5] = std::array::from_fn(|j| {
            let v = F64x4::new(std::array::from_fn(|l| q[l * JOINTS_LEN + j]));
            self.signs[j] * v + self.offsets[j]
        });
        let limit = F64x4::splat(MAX_ANGLE);
        // NaN compares false, so it fails too.
        if !th.iter().all(|t| t.abs().simd_le(limit).all()) {
            return false;
        }
        let (s1, c1) = sin_cos_poly(th[0]);
        let (s2, c2) = sin_cos_poly(th[1]);
        let (s3, c3) = sin_cos_poly(th[2]);
        let (s4, c4) = sin_cos_poly(th[3]);
        let (s5, c5) = sin_cos_poly(th[4]);
        let c23 = c2 * c3 - s2 * s3;
        let s23 = s2 * c3 + c2 * s3;
        let trig = TrigLanes {
            c1,
            s1,
            c2,
            s2,
            c23,
            s23,
            c234: c23 * c4 - s23 * s4,
            s234: s23 * c4 + c23 * s4,
            c5,
            s5,
        };
        let (mut r, mut p) = flange_lanes(&self.dh, &trig);
        if let Some(m) = &self.mount {
            let mp = mat_vec(&m.r, &p);
            p = std::array::from_fn(|i| mp[i] + m.t[i]);
            r = mat_mul(&m.r, &r);
        }
        if let Some(t) = &self.tool {
            let rt = mat_vec(&r, &t.t);
            p = std::array::from_fn(|i| p[i] + rt[i]);
            r = mat_mul(&r, &t.r);
        }
        let r = r.map(|row| row.map(F64x4::to_array));
        let p = p.map(F64x4::to_array);
        for (l, o) in out.chunks_exact_mut(POSE_LEN).enumerate() {
            o.copy_from_slice(&[
                r[0][0][l], r[0][1][l], r[0][2][l], p[0][l], //
                r[1][0][l], r[1][1][l], r[1][2][l], p[1][l], //
                r[2][0][l], r[2][1][l], r[2][2][l], p[2][l], //
                0.0, 0.0, 0.0, 1.0,
            ]);
        }
        true
    }
}

/// A call of [`FkKernel::rows`], for [`dispatch::run`].
struct FkRows<'k, 'a> {
    kernel: &'k FkKernel<'a>,
    q: &'k [f64],
    out: &'k mut [f64],
}

impl Kernel for FkRows<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.kernel.rows_on_lanes(self.q, self.out);
    }
}
