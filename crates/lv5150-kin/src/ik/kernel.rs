//! The closed form: eqs. (28)–(40) of the paper over the eight branches, each candidate's
//! residual by FK, and its joints reduced to the limits nearest `current`.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};

use super::{
    Branch, Candidate, CandidateStatus, Candidates, LIMIT_TOLERANCE, PLANE_TOLERANCE,
    POSITION_TOLERANCE, ROTATION_TOLERANCE,
};
use crate::fk::{Trig, flange_from_trig};
use crate::{Arm, IkError, JointSet, Joints, MAX_JOINT_MAGNITUDE};

/// How much of the candidate list a caller needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    /// All eight, each classified (for `ik_candidates`).
    Classify,
    /// Only the candidates that can be chosen (for `ik` and the planners).
    Choose,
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

/// Angle of the rotation between two rotation matrices, precise for small angles:
/// `‖R1 − R2‖_F = 2√2·sin(θ/2)`.
#[inline]
pub(super) fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let x = (a - b).norm() * (0.5 * FRAC_1_SQRT_2);
    if x < 1e-3 {
        // 2·asin(x) = 2x + x³/3 + O(x⁵): relative error below 1e-13 here, and no libm call.
        2.0 * x + x * x * x / 3.0
    } else {
        2.0 * libm::asin(x.min(1.0))
    }
}

/// `atan2(y, x)`: the branch-free rational approximation that the SIMD lanes of the batch
/// kernel use too (within two ulps of libm's), so that `ik_batch` equals `ik` to the bit.
#[inline]
pub(super) fn atan2(y: f64, x: f64) -> f64 {
    crate::batch::lanes::atan2(y, x)
}

/// `sqrt(x² + y²)` without `hypot`'s overflow care, which costs a libm call: every input here
/// is bounded by [`crate::MAX_COORDINATE`] or is a unit-vector component.
#[inline]
pub(super) fn len2(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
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
    pub(crate) fn flange_in_base_frame(
        &self,
        target: &IsometryMatrix3<f64>,
    ) -> IsometryMatrix3<f64> {
        self.flange_in_base(target)
    }

    /// The flange (DH frame 5) pose in the DH base frame for a tool pose in the root frame.
    pub(super) fn flange_in_base(&self, target: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
        let mut f = match &self.mount_m {
            Some(m) => m.inverse() * target,
            None => *target,
        };
        if let Some(t) = &self.tool_m {
            f *= t.inverse();
        }
        f
    }

    /// The horizontal direction `(c1, s1)` the arm faces for a flange pose, θ1 of eq. (28).
    ///
    /// From the tool point when it is clear of the base axis; otherwise from whichever of the
    /// wrist point and the approach vector is the better conditioned; when all lie on the
    /// axis θ1 is free and the current θ1 is kept (the flag says so).
    pub(super) fn facing(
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

    /// The candidates, all eight classified (`Classify`) or only those that can be chosen
    /// (`Choose`: the spurious wrist branches stay `NotASolution` without `q`). For an arm
    /// the family fits only within a tolerance, the closed form seeds a refinement on the
    /// file's chain.
    pub(crate) fn candidates_mode(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
    ) -> Candidates {
        if let Some(chain) = self.refined() {
            return self.candidates_refined(chain, target, current, mode);
        }
        let all = self.closed_form(target, current, mode, false, None);
        if all.plane_angle > ROTATION_TOLERANCE && all.plane_angle <= PLANE_TOLERANCE {
            // Off the plane by no more than rounding at the door allows: solve the pose
            // turned into it, and report by how much.
            let (projected, angle) = self.nearest_reachable_dh(target);
            let mut again = self.closed_form(&projected, current, mode, false, None);
            again.plane_angle = angle;
            return again;
        }
        all
    }

    /// The joint values of `q` reduced, joint by joint, to the representative within the
    /// limits nearest `current` (by whole turns; half turns of roll for a symmetric tool):
    /// the values, the joints outside their limits, the weighted displacement, and whether
    /// the roll was turned by a half turn.
    #[inline]
    pub(crate) fn reduce_to_limits(
        &self,
        q: &Joints,
        current: &Joints,
    ) -> (Joints, JointSet, f64, bool) {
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
        (out, outside, displacement, flipped)
    }

    /// The closed form: the eight candidates of the DH model. With `seeds`, candidates just
    /// out of reach keep the joints of the nearest pose (a seed for refinement); `theta1`
    /// replaces the facing direction found from the target (a seed's).
    #[allow(clippy::too_many_lines)] // one pass over the closed form reads best unbroken
    pub(crate) fn closed_form(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
        seeds: bool,
        theta1: Option<f64>,
    ) -> Candidates {
        let f = self.flange_in_base(target);
        let r = f.rotation.matrix();
        let p = f.translation.vector;
        let (n, o, a) = (r.column(0), r.column(1), r.column(2));
        let dh = *self.dh();
        let cur_th = self.thetas(current);
        let tool_t = self.tool_m.map(|t| t.translation.vector);
        let p_tool = tool_t.map(|t| p + r * t);

        let (c1, s1, theta1_free) = match theta1 {
            Some(t) => {
                let (s, c) = libm::sincos(t);
                (c, s, false)
            }
            None => self.facing(r, &p, cur_th[0]),
        };
        let theta1 = atan2(s1, c1);

        // The plane through the base axis and the tool point, and the approach's angle to it.
        let ph = len2(p.x, p.y);
        let plane_angle = if ph > POSITION_TOLERANCE {
            libm::asin(((a.y * p.x - a.x * p.y) / ph).abs().min(1.0))
        } else {
            0.0
        };

        // θ5 for the front shoulder (eqs. 30–32); the back one is θ5 + π.
        let s5 = n.x * s1 - n.y * c1;
        let c5 = o.x * s1 - o.y * c1;
        let h5 = len2(s5, c5);
        let (c5, s5) = if h5 > 0.0 {
            (c5 / h5, s5 / h5)
        } else {
            (1.0, 0.0)
        };
        let theta5 = atan2(s5, c5);

        // θ234: C234 = −a_z, S234 = ±|a_xy| (eq. 35 without the division of eq. 34).
        let h234 = len2(a.x, a.y);
        let norm234 = len2(h234, a.z);
        let (c234, s234_abs) = (-a.z / norm234, h234 / norm234);
        let phi_abs = atan2(s234_abs, c234);

        let (l_sum, l_diff) = (dh.a2 + dh.a3, (dh.a2 - dh.a3).abs());
        let free_r = 1e-12 * self.scale;
        let joints = self.joints();

        // FK residual of a candidate's angles against the target.
        let errors = |trig: &Trig| {
            let (rc, pc) = flange_from_trig(self, trig);
            let position_error = match (tool_t, p_tool) {
                (Some(t), Some(pt)) => (pc + rc * t - pt).norm(),
                _ => (pc - p).norm(),
            };
            (position_error, rotation_angle(&rc, r))
        };
        // DH angles to joint values reduced to the limits nearest `current`: the values, the
        // joints outside their limits, the weighted displacement, and a half-turned roll.
        let to_joints = |thetas: &[f64; 5]| {
            let q = Joints::from_fn(|i, _| joints[i].q_of_theta(thetas[i]));
            self.reduce_to_limits(&q, current)
        };

        let mut out: [Candidate; 8] = std::array::from_fn(|index| Candidate {
            index,
            branch: Branch::of_index(index),
            q: None,
            status: CandidateStatus::NotASolution,
            position_error: f64::NAN,
            rotation_error: f64::NAN,
            displacement: f64::NAN,
            roll_flipped: false,
        });
        // S234 of the approach vector in the front shoulder's plane: the wrist sign that
        // agrees with it (eq. 35 has two; only one reproduces the approach).
        let s234_front = a.x * c1 + a.y * s1;

        for shoulder in 0..2 {
            let sigma = if shoulder == 0 { 1.0 } else { -1.0 };
            let (c1k, s1k) = (sigma * c1, sigma * s1);
            let th1 = if shoulder == 0 {
                theta1
            } else if theta1 > 0.0 {
                theta1 - PI
            } else {
                theta1 + PI
            };
            let (c5k, s5k) = (sigma * c5, sigma * s5);
            let th5 = if shoulder == 0 {
                theta5
            } else if theta5 > 0.0 {
                theta5 - PI
            } else {
                theta5 + PI
            };
            let radial = p.x * c1k + p.y * s1k - dh.a1;
            let height = p.z - dh.d1;
            for wrist in 0..2 {
                let omega = if wrist == 0 { -1.0 } else { 1.0 };
                if mode == Mode::Choose && omega * sigma * s234_front < -ROTATION_TOLERANCE {
                    // The spurious sign of S234: its approach is the target's mirrored about
                    // the vertical, more than the rotation tolerance away, so it can never be
                    // chosen. Skipped when only the choice is wanted; classified otherwise.
                    continue;
                }
                let s234 = omega * s234_abs;
                let phi = omega * phi_abs;
                // The wrist point (on the pitch axis) in the arm's plane, eqs. (37)–(39).
                let x = radial - dh.d5 * s234 - dh.a4 * c234;
                let z = height + dh.d5 * c234 - dh.a4 * s234;
                let rw = len2(x, z);
                // tan²(θ3/2) = A / B: the law of cosines in a form exact at both boundaries.
                let big_a = (l_sum - rw) * (l_sum + rw);
                let big_b = (rw - l_diff) * (rw + l_diff);
                let gap = if big_a < 0.0 {
                    rw - l_sum
                } else if big_b < 0.0 {
                    l_diff - rw
                } else {
                    0.0
                };
                let (big_a, big_b) = (big_a.max(0.0), big_b.max(0.0));
                let sum = big_a + big_b;
                let (ra, rb) = (big_a.sqrt(), big_b.sqrt());
                let c3 = (big_b - big_a) / sum;
                let s3_abs = 2.0 * ra * rb / sum;
                let th3_abs = 2.0 * atan2(ra, rb);
                for elbow in 0..2 {
                    let eps = if elbow == 0 { -1.0 } else { 1.0 };
                    let index = shoulder * 4 + wrist * 2 + elbow;
                    let s3 = eps * s3_abs;
                    let th3 = eps * th3_abs;
                    let (c2, s2, th2) = if rw < free_r {
                        // Wrist on the shoulder axis (a folded elbow with a2 = a3): θ2 free.
                        let (s, c) = cur_th[1].sin_cos();
                        (c, s, cur_th[1])
                    } else {
                        let (bx, bz) = (dh.a2 + dh.a3 * c3, dh.a3 * s3);
                        let hb = len2(bx, bz);
                        let (ca, sa) = (x / rw, z / rw);
                        let (cb, sb) = (bx / hb, bz / hb);
                        let c2 = ca * cb + sa * sb;
                        let s2 = sa * cb - ca * sb;
                        (c2, s2, atan2(s2, c2))
                    };
                    let th4 = phi - th2 - th3;
                    let trig = Trig {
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
                    let (mut position_error, mut rotation_error) = errors(&trig);
                    let exact = position_error <= POSITION_TOLERANCE
                        && rotation_error <= ROTATION_TOLERANCE;
                    let cand = &mut out[index];
                    cand.index = index;
                    cand.branch = Branch::of_index(index);
                    let thetas = [th1, th2, th3, th4, th5];
                    if gap > 0.0 && !exact {
                        cand.status = CandidateStatus::OutOfReach { distance: gap };
                        if seeds {
                            // Just out of reach of the family model: the elbow stretched or
                            // folded. Each elbow branch seeds from its own side of it, so that
                            // both reach the file's solutions when the file reaches the pose.
                            let bent = if big_a <= 0.0 { 0.02 } else { PI - 0.02 };
                            let mut th = thetas;
                            th[2] = eps * bent;
                            th[3] = phi - th[1] - th[2];
                            cand.q = Some(to_joints(&th).0);
                        }
                        continue;
                    }
                    let (mut q, mut outside, mut displacement, mut flipped) = to_joints(&thetas);
                    // Other DH angles for the same target: kept when they are exact and
                    // within the limits.
                    let within = |th: &[f64; 5]| {
                        let (q2, outside2, displacement2, flipped2) = to_joints(th);
                        let (pe, re) = errors(&Trig::from_thetas(th));
                        (outside2.is_empty()
                            && pe <= POSITION_TOLERANCE
                            && re <= ROTATION_TOLERANCE)
                            .then_some(((q2, outside2, displacement2, flipped2), (pe, re)))
                    };
                    if exact
                        && !outside.is_empty()
                        && let Some(th) = self.refit_at_limit(&thetas, &q, outside, x, z, phi)
                        && let Some((joints_of, errors_of)) = within(&th)
                    {
                        (q, outside, displacement, flipped) = joints_of;
                        (position_error, rotation_error) = errors_of;
                    }
                    if exact && !outside.is_empty() && rw < free_r {
                        // The wrist on the shoulder axis: θ2 is free and was taken from
                        // `current`. When that puts joint 2 or 4 outside its limits, the
                        // nearest θ2 that does not is on a bound of one of them.
                        let mut best: Option<(Joints, f64, bool, f64, f64)> = None;
                        for (i, bound) in [
                            (1, joints[1].lower),
                            (1, joints[1].upper),
                            (3, joints[3].lower),
                            (3, joints[3].upper),
                        ] {
                            if !bound.is_finite() {
                                continue;
                            }
                            let at = joints[i].theta(bound);
                            let mut th = thetas;
                            th[1] = if i == 1 { at } else { phi - th3 - at };
                            th[3] = phi - th[1] - th3;
                            let (q2, outside2, displacement2, flipped2) = to_joints(&th);
                            let (pe, re) = errors(&Trig::from_thetas(&th));
                            if outside2.is_empty()
                                && pe <= POSITION_TOLERANCE
                                && re <= ROTATION_TOLERANCE
                                && best.is_none_or(|b| displacement2 < b.1)
                            {
                                best = Some((q2, displacement2, flipped2, pe, re));
                            }
                        }
                        if let Some((q2, displacement2, flipped2, pe, re)) = best {
                            (q, outside, displacement, flipped) =
                                (q2, JointSet::EMPTY, displacement2, flipped2);
                            (position_error, rotation_error) = (pe, re);
                        }
                    }
                    if exact
                        && theta1_free
                        && outside.contains(4)
                        && let Some(th) = self.turn_roll_into_limits(&thetas, &q, c234)
                        && let Some((joints_of, errors_of)) = within(&th)
                    {
                        (q, outside, displacement, flipped) = joints_of;
                        (position_error, rotation_error) = errors_of;
                    }
                    cand.roll_flipped = flipped;
                    cand.q = Some(q);
                    cand.position_error = position_error;
                    cand.rotation_error = rotation_error;
                    cand.displacement = displacement;
                    cand.status = if !exact {
                        CandidateStatus::NotASolution
                    } else if outside.is_empty() {
                        CandidateStatus::Solution
                    } else {
                        CandidateStatus::OutsideLimits { joints: outside }
                    };
                }
            }
        }
        Candidates {
            candidates: out,
            plane_angle,
            collisions: Default::default(),
            lower: std::array::from_fn(|i| joints[i].lower),
            upper: std::array::from_fn(|i| joints[i].upper),
        }
    }
}
