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
//! outside a limit by less than twice `LIMIT_CLAMP_TOLERANCE` (the refit at a limit, the
//! clamp onto it), two solutions' displacements
//! within 1e-12. Elsewhere the lanes make the same choice as the scalar path, with the same
//! joints to the bit: the same operations in the same order, and the `atan2` of
//! [`crate::math::lanes`] that the scalar kernel uses too.
//!
//! Arms whose FK is a file's chain (refined by Levenberg–Marquardt/Gauss–Newton on it), arms
//! with a symmetric tool (the half-turned roll) and calls that check collisions stay scalar.

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use std::f64::consts::FRAC_1_SQRT_2;

use nalgebra::{IsometryMatrix3, Matrix4};

use crate::math::f64x4::F64x4;

use super::dispatch::{self, Kernel};
use super::simd::{LANES, TrigLanes, V3, dh_lanes, flange_lanes};
use super::{JOINTS_LEN, POSE_LEN};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::ik::{
    IkOptions, LIMIT_CLAMP_TOLERANCE, POSITION_TOLERANCE, ROTATION_TOLERANCE, check_current,
};
use crate::pose::Target;

mod closed_form;
mod group;
mod reduce;

use closed_form::{PitchLanes, ShoulderLanes, WristLanes, approach_pitch, column};
use group::{BranchLanes, Choice, Poses};
use reduce::{reduce, to_limit};

type V = F64x4;

#[inline(always)]
fn splat(v: f64) -> V {
    V::splat(v)
}

#[inline(always)]
fn len2(x: V, y: V) -> V {
    (x * x + y * y).sqrt()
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
    /// `(a2 + a3, |a2 − a3|)`, the reach of the upper arm and forearm.
    l: (V, V),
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
        let (joints, dh) = (arm.joints(), arm.dh());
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
            l: (splat(dh.a2 + dh.a3), splat((dh.a2 - dh.a3).abs())),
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
                    flange: self.arm.flange_in_base(&frame),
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
    /// near tie between two solutions does not make a lane uncertain, and a lane stops at a
    /// sure solution).
    #[inline(always)]
    fn group(&self, lanes: &[Option<Lane>; LANES], any: bool) -> [Found; LANES] {
        let poses = Poses::gather(lanes, self.tool.as_ref());
        let mut choice = Choice::new();
        let scale = self.arm.scale();
        // Below it, the wrist is on the shoulder axis (θ2 free): the scalar path's.
        let free_r = 1e-12 * scale;
        let front = ShoulderLanes::front(&poses.r, &poses.p, scale, &mut choice.uncertain);
        let a = column(&poses.r, 2);
        let (c234, s234_abs, phi_abs) = approach_pitch(&a);
        // S234 of the approach in the front shoulder's plane.
        let s234_front = a[0] * front.c1 + a[1] * front.s1;
        let [d1, a1, ..] = self.dh;
        let (zero, all) = (splat(0.0), splat(f64::from_bits(u64::MAX)));
        for shoulder in 0..2 {
            if any && choice.sure.all() {
                break;
            }
            let sh = front.of(shoulder);
            let radial = poses.p[0] * sh.c1 + poses.p[1] * sh.s1 - a1;
            let height = poses.p[2] - d1;
            // The sign of S234 that agrees with the approach, then the other one, which is
            // spurious (never chosen, as in `Mode::Choose`) unless the approach is within the
            // rotation tolerance of the arm's axis plane; the order of the candidates does
            // not matter (near ties go to the scalar path).
            let facing = splat(if shoulder == 0 { 1.0 } else { -1.0 }) * s234_front;
            let agreeing = facing.simd_ge(zero).select(splat(1.0), splat(-1.0));
            for wrist in 0..2 {
                let (omega, live) = if wrist == 0 {
                    (agreeing, all)
                } else {
                    (-agreeing, facing.abs().simd_le(splat(ROTATION_TOLERANCE)))
                };
                if !live.any() {
                    continue;
                }
                let pitch = PitchLanes {
                    c234,
                    s234: omega * s234_abs,
                    phi: omega * phi_abs,
                };
                let wp = WristLanes::solve(&self.dh, self.l, radial, height, &pitch);
                choice.uncertain |= live & wp.rw.simd_lt(splat(2.0 * free_r));
                let branch = BranchLanes {
                    shoulder: sh,
                    pitch,
                    wrist: wp,
                    live,
                };
                for elbow in 0..2 {
                    if any && choice.sure.all() {
                        break;
                    }
                    let eps = splat(if elbow == 0 { -1.0 } else { 1.0 });
                    self.candidate(&poses, &branch, eps, &mut choice, any);
                }
            }
        }
        choice.found(lanes)
    }

    /// One candidate (eqs. 39–40 for the elbow sign `eps`): θ2, θ4 = θ234 − θ2 − θ3, checked
    /// by FK, its joints reduced to the limits nearest `current`, offered to the choice.
    #[inline(always)]
    fn candidate(
        &self,
        poses: &Poses,
        branch: &BranchLanes,
        eps: V,
        choice: &mut Choice,
        any: bool,
    ) {
        let (sh, wp, live) = (&branch.shoulder, &branch.wrist, branch.live);
        let (s3, th3) = (eps * wp.s3_abs, eps * wp.theta3_abs);
        let [_, _, a2, a3, _, _] = self.dh;
        let (c2, s2, th2) = wp.shoulder(a2, a3, s3);
        let th4 = branch.pitch.phi - th2 - th3;
        let c3 = wp.c3;
        let trig = TrigLanes {
            c1: sh.c1,
            s1: sh.s1,
            c2,
            s2,
            c23: c2 * c3 - s2 * s3,
            s23: s2 * c3 + c2 * s3,
            c234: branch.pitch.c234,
            s234: branch.pitch.s234,
            c5: sh.c5,
            s5: sh.s5,
        };
        let (exact, band) = self.residual(poses, &trig);
        choice.uncertain |= live & band;
        let thetas = [sh.theta1, th2, th3, th4, sh.theta5];
        let (q, d, within_all, unsure) = self.joints(&thetas, &poses.current);
        choice.uncertain |= live & exact & unsure;
        choice.offer(live & exact & within_all, q, d, any);
    }

    /// The FK residual of a candidate against the pose: whether it is exact (within the
    /// position and rotation tolerances), and whether it is within a factor 4 of either (a
    /// rounding band: uncertain).
    #[inline(always)]
    fn residual(&self, poses: &Poses, trig: &TrigLanes) -> (V, V) {
        let (rc, pc) = flange_lanes(&self.dh, trig);
        let (r, p) = (&poses.r, &poses.p);
        let dp: V3 = match (&self.tool, &poses.p_tool) {
            (Some(t), Some(pt)) => std::array::from_fn(|i| {
                pc[i] + (rc[i][0] * t[0] + rc[i][1] * t[1] + rc[i][2] * t[2]) - pt[i]
            }),
            _ => std::array::from_fn(|i| pc[i] - p[i]),
        };
        let pe = (dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]).sqrt();
        let mut fro = splat(0.0);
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
        let band = |e: V, tol: f64| e.simd_gt(splat(0.25 * tol)) & e.simd_lt(splat(4.0 * tol));
        let unsure =
            band(pe, POSITION_TOLERANCE) | (xr.simd_lt(splat(1e-3)) & band(re, ROTATION_TOLERANCE));
        (exact, unsure)
    }

    /// The joints of DH angles `thetas`, each reduced to the limits nearest `current`: the
    /// joints, the weighted displacement, whether all are within their limits, and whether a
    /// reduction is unsure (a bound within the rounding band, or a joint outside a limit by
    /// less than twice [`LIMIT_CLAMP_TOLERANCE`], where the scalar path refits or clamps at
    /// the limit).
    #[inline(always)]
    fn joints(&self, thetas: &[V; 5], current: &[V; 5]) -> ([V; 5], V, V, V) {
        let mut q = [splat(0.0); 5];
        let mut within_all = splat(f64::from_bits(u64::MAX));
        let (mut unsure_any, mut d) = (splat(0.0), splat(0.0));
        for j in 0..5 {
            let v = splat(self.signs[j]) * (thetas[j] - splat(self.offsets[j]));
            let (x, within, unsure) = reduce(v, current[j], self.lower[j], self.upper[j]);
            unsure_any |= unsure;
            let outside = !within;
            if outside.any() {
                let d = to_limit(x, self.lower[j], self.upper[j]);
                // The scalar path refits at a limit within 1e-6 and clamps onto it within
                // `LIMIT_CLAMP_TOLERANCE`: such lanes are its to decide.
                unsure_any |= outside & d.simd_lt(splat(2.0 * LIMIT_CLAMP_TOLERANCE));
            }
            within_all &= within;
            q[j] = x;
            d += splat(self.weights[j]) * (x - current[j]).abs();
        }
        (q, d, within_all, unsure_any)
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
