//! IK across poses, four at a time: the closed form of `ik::kernel` (eqs. 28–40, the eight
//! branches, the FK residual of each, the joints reduced to the limits nearest `current`,
//! the least weighted displacement) on lanes of `F64x4`.
//!
//! The lanes follow the common case only. A lane goes to the scalar [`Arm::ik_with`] when
//! its pose or current configuration is not valid, or when the scalar path could take a
//! special case or a decision could go either way by rounding: the tool point within twice
//! the base-axis threshold, an approach off the arm's plane by more than half the rotation
//! tolerance, θ5 undefined, the wrist point near the shoulder axis, an FK residual within
//! a factor 4 of the tolerance, an exact candidate's joint within 1e-10 rad of a limit or
//! outside a limit by less than 1e-5 rad (the refit at a limit), two solutions' displacements
//! within 1e-12. Elsewhere the lanes make the same choice as the scalar path, with the same
//! joints to the bit: the same operations in the same order, and the `atan2` of
//! [`super::lanes`] that the scalar kernel uses too.
//!
//! Arms whose FK is a file's chain (refined by Levenberg–Marquardt/Gauss–Newton on it), arms
//! with a symmetric tool (the half-turned roll) and calls that check collisions stay scalar.

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

use super::f64x4::F64x4;
use nalgebra::{IsometryMatrix3, Matrix4};

use super::dispatch::{self, Kernel};
use super::lanes::atan2_poly;
use super::simd::{LANES, M3, TrigLanes, V3, dh_lanes, flange_lanes};
use super::{JOINTS_LEN, POSE_LEN};
use crate::Joints;
use crate::arm::Arm;
use crate::ik::{
    IkOptions, LIMIT_TOLERANCE, POSITION_TOLERANCE, ROTATION_TOLERANCE, check_current,
};
use crate::pose::Target;

type V = F64x4;

#[inline(always)]
fn splat(v: f64) -> V {
    V::splat(v)
}

#[inline(always)]
fn len2(x: V, y: V) -> V {
    (x * x + y * y).sqrt()
}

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
fn reduce(v: V, current: V, lo: f64, hi: f64) -> (V, V, V) {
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
fn to_limit(x: V, lo: f64, hi: f64) -> V {
    let wrap = |d: V| d - splat(TAU) * round_away(d / splat(TAU));
    wrap(splat(lo) - x).abs().min(wrap(splat(hi) - x).abs())
}

/// The per-arm constants of the kernel.
pub(crate) struct IkKernel<'a> {
    arm: &'a Arm,
    options: IkOptions,
    dh: [V; 6],
    signs: [f64; 5],
    offsets: [f64; 5],
    weights: [f64; 5],
    lower: [f64; 5],
    upper: [f64; 5],
    tool: Option<V3>,
}

/// What the lanes found for a pose.
#[derive(Clone, Copy)]
enum Found {
    /// The chosen solution's joints.
    Solved([f64; 5]),
    /// No candidate is a solution.
    NoSolution,
    /// Not valid, or a decision the lanes cannot make with certainty: the scalar path's.
    Scalar,
}

/// One pose of a group, as the lanes take it: the flange in the DH base frame and `current`.
pub(crate) struct Lane {
    /// The flange (DH frame 5) in the DH base frame.
    pub(crate) flange: IsometryMatrix3<f64>,
    /// The configuration the choice starts from (valid).
    pub(crate) current: Joints,
}

impl<'a> IkKernel<'a> {
    /// The kernel, or `None` when the arm or the options need the scalar path.
    pub(crate) fn new(arm: &'a Arm, options: IkOptions) -> Option<IkKernel<'a>> {
        #[cfg(feature = "collision")]
        let collisions = options.check_collisions && arm.collision().is_some();
        #[cfg(not(feature = "collision"))]
        let collisions = false;
        if arm.refined().is_some() || arm.spec().symmetric_tool || collisions {
            return None;
        }
        let joints = arm.joints();
        Some(IkKernel {
            arm,
            options,
            dh: dh_lanes(arm),
            signs: arm.signs,
            offsets: arm.offsets,
            weights: std::array::from_fn(|i| joints[i].weight),
            lower: std::array::from_fn(|i| joints[i].lower),
            upper: std::array::from_fn(|i| joints[i].upper),
            tool: arm
                .flange_from_tool
                .map(|t| std::array::from_fn(|i| splat(t.translation.vector[i]))),
        })
    }

    /// IK of the pose rows of `targets` from `current` (one row for all when `shared`) into
    /// `q_out` and `ok`, as [`super::ik_row`] row by row, on the instructions
    /// [`dispatch::simd_level`] chooses.
    pub(super) fn rows(
        &self,
        targets: &[f64],
        current: &[f64],
        shared: bool,
        q_out: &mut [f64],
        ok: &mut [bool],
    ) {
        dispatch::run(IkRows {
            kernel: self,
            targets,
            current,
            shared,
            q_out,
            ok,
        });
    }

    #[inline(always)]
    fn rows_on_lanes(
        &self,
        targets: &[f64],
        current: &[f64],
        shared: bool,
        q_out: &mut [f64],
        ok: &mut [bool],
    ) {
        let cur = |i: usize| {
            if shared {
                current
            } else {
                &current[i * JOINTS_LEN..(i + 1) * JOINTS_LEN]
            }
        };
        let target = |i: usize| &targets[i * POSE_LEN..(i + 1) * POSE_LEN];
        let n = ok.len();
        let groups = n / LANES;
        for g in 0..groups {
            let rows = g * LANES..(g + 1) * LANES;
            let lanes: [Option<Lane>; LANES] = std::array::from_fn(|l| {
                let i = g * LANES + l;
                let frame = Matrix4::from_row_slice(target(i)).to_frame().ok()?;
                let current = Joints::from_column_slice(cur(i));
                check_current(&current).ok()?;
                Some(Lane {
                    flange: self.arm.flange_in_base_frame(&frame),
                    current,
                })
            });
            let solved = self.group(&lanes, false);
            let out = &mut q_out[rows.start * JOINTS_LEN..rows.end * JOINTS_LEN];
            for (l, (o, flag)) in out
                .chunks_exact_mut(JOINTS_LEN)
                .zip(&mut ok[rows])
                .enumerate()
            {
                let i = g * LANES + l;
                match solved[l] {
                    Found::Solved(q) => {
                        o.copy_from_slice(&q);
                        *flag = true;
                    }
                    Found::NoSolution => {
                        o.fill(f64::NAN);
                        *flag = false;
                    }
                    // Not valid, or uncertain: the scalar path decides (and explains).
                    Found::Scalar => {
                        super::ik_row(self.arm, target(i), cur(i), self.options, o, flag);
                    }
                }
            }
        }
        for i in groups * LANES..n {
            let o = &mut q_out[i * JOINTS_LEN..(i + 1) * JOINTS_LEN];
            super::ik_row(self.arm, target(i), cur(i), self.options, o, &mut ok[i]);
        }
    }

    /// Whether each pose of a group has a solution (`Some`), as `candidates_mode(.., Choose)`
    /// has one, or `None` where the scalar path must decide (an uncertain lane, or no pose).
    pub(crate) fn solvable(&self, lanes: &[Option<Lane>; LANES]) -> [Option<bool>; LANES] {
        dispatch::run(Group {
            kernel: self,
            lanes,
            any: true,
        })
        .map(|f| match f {
            Found::Solved(_) => Some(true),
            Found::NoSolution => Some(false),
            Found::Scalar => None,
        })
    }

    /// Solves a group of four poses; with `any`, only whether a solution exists matters (a
    /// near tie between two solutions does not make a lane uncertain).
    #[allow(clippy::too_many_lines)] // one pass over the closed form reads best unbroken
    #[inline(always)]
    fn group(&self, lanes: &[Option<Lane>; LANES], any: bool) -> [Found; LANES] {
        let (mut rs, mut ps, mut cs) =
            ([[[0.0; LANES]; 3]; 3], [[0.0; LANES]; 3], [[0.0; LANES]; 5]);
        for (l, lane) in lanes.iter().enumerate() {
            let Some(lane) = lane else { continue };
            let m = lane.flange.rotation.matrix();
            for i in 0..3 {
                for j in 0..3 {
                    rs[i][j][l] = m[(i, j)];
                }
                ps[i][l] = lane.flange.translation.vector[i];
            }
            for (c, &v) in cs.iter_mut().zip(lane.current.iter()) {
                c[l] = v;
            }
        }
        let r: M3 = rs.map(|row| row.map(V::new));
        let p: V3 = ps.map(V::new);
        let current: [V; 5] = cs.map(V::new);
        let (n, o, a) = (
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        );
        let p_tool = self.tool.map(|t| {
            std::array::from_fn::<V, 3, _>(|i| {
                p[i] + (r[i][0] * t[0] + r[i][1] * t[1] + r[i][2] * t[2])
            })
        });
        let [_, a1, a2, a3, a4, d5] = self.dh;
        let d1 = self.dh[0];
        let scale = self.arm.scale();

        // Facing: from the tool point, clear of the base axis (else uncertain).
        let ph = len2(p[0], p[1]);
        let mut uncertain = ph.simd_lt(splat(2e-6 * scale));
        let (c1, s1) = (p[0] / ph, p[1] / ph);
        let theta1 = atan2_poly(s1, c1);
        // Off the plane: the scalar path turns the approach into it (or fails).
        let off_plane = ((a[1] * p[0] - a[0] * p[1]) / ph).abs();
        uncertain |= !off_plane.simd_le(splat(0.5 * ROTATION_TOLERANCE));
        let s5 = n[0] * s1 - n[1] * c1;
        let c5 = o[0] * s1 - o[1] * c1;
        let h5 = len2(s5, c5);
        uncertain |= !h5.simd_gt(splat(1e-9));
        let (c5, s5) = (c5 / h5, s5 / h5);
        let theta5 = atan2_poly(s5, c5);
        let h234 = len2(a[0], a[1]);
        let norm234 = len2(h234, a[2]);
        let (c234, s234_abs) = (-a[2] / norm234, h234 / norm234);
        let phi_abs = atan2_poly(s234_abs, c234);
        let dh = self.arm.dh();
        let (l_sum, l_diff) = (splat(dh.a2 + dh.a3), splat((dh.a2 - dh.a3).abs()));
        let free_r = 1e-12 * scale;
        let s234_front = a[0] * c1 + a[1] * s1;
        let zero = splat(0.0);
        let pi = splat(PI);

        let mut best_d = splat(f64::INFINITY);
        let mut best_q = [splat(f64::NAN); 5];
        // With `any`: the lanes with a solution no uncertainty touches (so a solution of the
        // scalar path too); once every lane has one, the other candidates cannot change it.
        let mut sure = zero;
        for shoulder in 0..2 {
            if any && sure.all() {
                break;
            }
            let sigma = if shoulder == 0 { 1.0 } else { -1.0 };
            let (c1k, s1k) = (splat(sigma) * c1, splat(sigma) * s1);
            let back = |t: V| t.simd_gt(zero).select(t - pi, t + pi);
            let th1 = if shoulder == 0 { theta1 } else { back(theta1) };
            let (c5k, s5k) = (splat(sigma) * c5, splat(sigma) * s5);
            let th5 = if shoulder == 0 { theta5 } else { back(theta5) };
            let radial = p[0] * c1k + p[1] * s1k - a1;
            let height = p[2] - d1;
            // The sign of S234 that agrees with the approach, then the other one, which is
            // spurious (never chosen, as in `Mode::Choose`) unless the approach is within the
            // rotation tolerance of the arm's axis plane; the order of the candidates does
            // not matter (near ties go to the scalar path).
            let facing = splat(sigma) * s234_front;
            let agreeing = facing.simd_ge(zero).select(splat(1.0), splat(-1.0));
            for wrist in 0..2 {
                let (omega, live) = if wrist == 0 {
                    (agreeing, splat(f64::from_bits(u64::MAX)))
                } else {
                    (-agreeing, facing.abs().simd_le(splat(ROTATION_TOLERANCE)))
                };
                if !live.any() {
                    continue;
                }
                let s234 = omega * s234_abs;
                let phi = omega * phi_abs;
                let x = radial - d5 * s234 - a4 * c234;
                let z = height + d5 * c234 - a4 * s234;
                let rw = len2(x, z);
                uncertain |= live & rw.simd_lt(splat(2.0 * free_r));
                let big_a = ((l_sum - rw) * (l_sum + rw)).max(zero);
                let big_b = ((rw - l_diff) * (rw + l_diff)).max(zero);
                let sum = big_a + big_b;
                let (ra, rb) = (big_a.sqrt(), big_b.sqrt());
                let c3 = (big_b - big_a) / sum;
                let s3_abs = splat(2.0) * ra * rb / sum;
                let th3_abs = splat(2.0) * atan2_poly(ra, rb);
                for elbow in 0..2 {
                    if any && sure.all() {
                        break;
                    }
                    let eps = splat(if elbow == 0 { -1.0 } else { 1.0 });
                    let s3 = eps * s3_abs;
                    let th3 = eps * th3_abs;
                    let (bx, bz) = (a2 + a3 * c3, a3 * s3);
                    let hb = len2(bx, bz);
                    let (ca, sa) = (x / rw, z / rw);
                    let (cb, sb) = (bx / hb, bz / hb);
                    let c2 = ca * cb + sa * sb;
                    let s2 = sa * cb - ca * sb;
                    let th2 = atan2_poly(s2, c2);
                    let th4 = phi - th2 - th3;
                    let trig = TrigLanes {
                        c1: c1k,
                        s1: s1k,
                        c2,
                        s2,
                        c23: c2 * c3 - s2 * s3,
                        s23: s2 * c3 + c2 * s3,
                        c234,
                        s234,
                        c5: c5k,
                        s5: s5k,
                    };
                    let (rc, pc) = flange_lanes(&self.dh, &trig);
                    let dp: V3 = match (&self.tool, &p_tool) {
                        (Some(t), Some(pt)) => std::array::from_fn(|i| {
                            pc[i] + (rc[i][0] * t[0] + rc[i][1] * t[1] + rc[i][2] * t[2]) - pt[i]
                        }),
                        _ => std::array::from_fn(|i| pc[i] - p[i]),
                    };
                    let pe = (dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]).sqrt();
                    let mut fro = zero;
                    for i in 0..3 {
                        for j in 0..3 {
                            let d = rc[i][j] - r[i][j];
                            fro += d * d;
                        }
                    }
                    let xr = fro.sqrt() * splat(0.5 * FRAC_1_SQRT_2);
                    let re = splat(2.0) * xr + xr * xr * xr / splat(3.0);
                    let exact = pe.simd_le(splat(POSITION_TOLERANCE))
                        & xr.simd_lt(splat(1e-3))
                        & re.simd_le(splat(ROTATION_TOLERANCE));
                    let band =
                        |e: V, tol: f64| e.simd_gt(splat(0.25 * tol)) & e.simd_lt(splat(4.0 * tol));
                    uncertain |= live
                        & (band(pe, POSITION_TOLERANCE)
                            | (xr.simd_lt(splat(1e-3)) & band(re, ROTATION_TOLERANCE)));
                    let thetas = [th1, th2, th3, th4, th5];
                    let mut q = [zero; 5];
                    let mut within_all = splat(f64::from_bits(u64::MAX));
                    let mut refit_near = zero;
                    let mut d = zero;
                    for j in 0..5 {
                        let v = splat(self.signs[j]) * (thetas[j] - splat(self.offsets[j]));
                        let (x, within, unsure) =
                            reduce(v, current[j], self.lower[j], self.upper[j]);
                        uncertain |= live & exact & unsure;
                        let outside = !within;
                        if outside.any() {
                            let d = to_limit(x, self.lower[j], self.upper[j]);
                            refit_near |= outside & d.simd_lt(splat(1e-5));
                        }
                        within_all &= within;
                        q[j] = x;
                        d += splat(self.weights[j]) * (x - current[j]).abs();
                    }
                    uncertain |= live & exact & refit_near;
                    let solution = live & exact & within_all;
                    if any {
                        sure |= solution & !uncertain;
                    } else {
                        uncertain |= solution & (d - best_d).abs().simd_lt(splat(1e-12));
                    }
                    let better = solution & d.simd_lt(best_d);
                    best_d = better.select(d, best_d);
                    for j in 0..5 {
                        best_q[j] = better.select(q[j], best_q[j]);
                    }
                }
            }
        }
        let unsure = uncertain.to_array();
        let sure = sure.to_array();
        let found = best_d.simd_lt(splat(f64::INFINITY)).to_array();
        let q = best_q.map(V::to_array);
        std::array::from_fn(|l| {
            if lanes[l].is_none() {
                Found::Scalar
            } else if sure[l].to_bits() != 0 {
                // Only with `any`: a solution exists (not necessarily the one chosen).
                Found::Solved(std::array::from_fn(|j| q[j][l]))
            } else if unsure[l].to_bits() != 0 {
                Found::Scalar
            } else if found[l].to_bits() != 0 {
                Found::Solved(std::array::from_fn(|j| q[j][l]))
            } else {
                Found::NoSolution
            }
        })
    }
}

/// A call of [`IkKernel::rows`], for [`dispatch::run`].
struct IkRows<'k, 'a> {
    kernel: &'k IkKernel<'a>,
    targets: &'k [f64],
    current: &'k [f64],
    shared: bool,
    q_out: &'k mut [f64],
    ok: &'k mut [bool],
}

impl Kernel for IkRows<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let k = self.kernel;
        k.rows_on_lanes(self.targets, self.current, self.shared, self.q_out, self.ok);
    }
}

/// A call of [`IkKernel::group`], for [`dispatch::run`].
struct Group<'k, 'a> {
    kernel: &'k IkKernel<'a>,
    lanes: &'k [Option<Lane>; LANES],
    any: bool,
}

impl Kernel for Group<'_, '_> {
    type Output = [Found; LANES];
    #[inline(always)]
    fn run(self) -> [Found; LANES] {
        self.kernel.group(self.lanes, self.any)
    }
}
