//! Closed-form inverse kinematics: the paper's eight candidates, their classification, and
//! the choice of the feasible one with the least joint displacement (the paper's Fig. 3).

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use nalgebra::{Isometry3, IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::fk::{Trig, flange_from_trig, to_isometry};
use crate::pose::{Target, pitch_roll_of_rotation, rotation_from_pitch_roll};
use crate::{Arm, IkError, JointSet, Joints, LimitViolation, MAX_JOINT_MAGNITUDE, Xyzpr};

/// A candidate is a solution when FK of its joints reproduces the target position within this
/// distance (m).
pub const POSITION_TOLERANCE: f64 = 1e-9;
/// ... and the target orientation within this angle (rad).
pub const ROTATION_TOLERANCE: f64 = 1e-9;
/// A joint value this close outside a limit (rad) counts as at the limit: rounding of a
/// solution computed exactly at a limit must not lose it.
pub const LIMIT_TOLERANCE: f64 = 1e-9;
/// The largest position (m) and rotation (rad) error of a solution refined on a file's own
/// chain (an arm the family fits only within a tolerance).
pub const REFINED_TOLERANCE: f64 = 1e-10;
/// The largest angle (rad) between a target's approach and the arm's plane that [`Arm::ik`]
/// and [`Arm::ik_candidates`] solve, by turning the approach into the plane (reported in
/// [`Candidates::plane_angle`]): ten times [`crate::ORTHONORMAL_TOLERANCE`], the rounding a
/// rotation may carry at the door, so that poses rounded to float32 or to six decimals
/// solve. Farther off, the pose is [`IkError::OrientationUnreachable`]; [`Arm::ik_nearest`]
/// solves any orientation.
pub const PLANE_TOLERANCE: f64 = 10.0 * crate::ORTHONORMAL_TOLERANCE;
/// Largest excess over a limit (rad) of a pitch joint of an exact solution that is put back
/// on the limit and refitted (see `refit_at_limit`): well above the √ε ≈ 1.5e-8 to which a
/// stretched or folded elbow determines the pitch joints.
const REFIT_SLACK: f64 = 1e-6;

/// Which way the arm faces the target: θ1 = atan2(Py, Px) (eq. 28) or θ1 + π (eq. 29).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Shoulder {
    /// θ1 points at the tool point: the arm reaches forward.
    Front,
    /// θ1 + π: the arm reaches back over its own shoulder.
    Back,
}

/// The sign chosen for S234 in eq. (35), or for S3 in eq. (40).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Sign {
    /// The root taken with `−` (the paper's first sign of `∓`).
    Negative,
    /// The root taken with `+`.
    Positive,
}

/// Whether the elbow lies above or below the line from the shoulder axis to the wrist axis,
/// as a person sees it from the side the arm reaches to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Elbow {
    /// Elbow above the shoulder–wrist line.
    Up,
    /// Elbow below it.
    Down,
}

/// The branch of a candidate: its place among the eight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Branch {
    /// θ1 or θ1 + π.
    pub shoulder: Shoulder,
    /// Sign of S234 (eq. 35).
    pub wrist: Sign,
    /// Sign of S3 (eq. 40).
    pub elbow_sign: Sign,
}

impl Branch {
    /// The branch of candidate `index` (0 to 7): `index = 4·shoulder + 2·wrist + elbow`, with
    /// shoulder `Front` = 0, and for each sign `Negative` = 0 (the paper's `∓` order).
    #[must_use]
    pub fn of_index(index: usize) -> Branch {
        let sign = |b: bool| if b { Sign::Positive } else { Sign::Negative };
        Branch {
            shoulder: if index & 4 == 0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            wrist: sign(index & 2 != 0),
            elbow_sign: sign(index & 1 != 0),
        }
    }

    /// The position of this branch in the fixed order (0 to 7).
    #[must_use]
    pub fn index(self) -> usize {
        usize::from(self.shoulder == Shoulder::Back) * 4
            + usize::from(self.wrist == Sign::Positive) * 2
            + usize::from(self.elbow_sign == Sign::Positive)
    }

    /// Elbow up or down: with the arm facing the target (`Front`), a negative S3 folds the
    /// forearm down from a raised upper arm, so the elbow is up; reaching back, it is the
    /// other way round.
    #[must_use]
    pub fn elbow(self) -> Elbow {
        match (self.shoulder, self.elbow_sign) {
            (Shoulder::Front, Sign::Negative) | (Shoulder::Back, Sign::Positive) => Elbow::Up,
            _ => Elbow::Down,
        }
    }
}

/// What a candidate turned out to be.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum CandidateStatus {
    /// FK of the joints reproduces the target and every joint is within its limits.
    Solution,
    /// FK of the joints does not reproduce the target: a spurious sign of S234 (for each θ1
    /// only one sign agrees with the approach vector), or an orientation the arm cannot take.
    NotASolution,
    /// The wrist point of this branch is outside the reach of the upper arm and forearm
    /// (|C3| > 1 in eq. 39).
    OutOfReach {
        /// Distance from the wrist point to the reachable annulus (m).
        distance: f64,
    },
    /// An exact solution with these joints outside their limits.
    OutsideLimits {
        /// The joints outside their limits.
        joints: JointSet,
    },
    /// An exact solution within the limits that collides: the pairs are in
    /// [`Candidates::collisions`].
    Collision {
        /// How many pairs collide.
        pairs: usize,
    },
    /// For an arm the family fits only within a tolerance: the closed-form seed of this
    /// branch, refined on the file's own chain, did not reproduce the target within
    /// [`REFINED_TOLERANCE`]; `position_error` and `rotation_error` say by how much.
    NotConverged,
}

impl CandidateStatus {
    /// A short name: `solution`, `not_a_solution`, `out_of_reach`, `outside_limits`,
    /// `collision`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            CandidateStatus::Solution => "solution",
            CandidateStatus::NotASolution => "not_a_solution",
            CandidateStatus::OutOfReach { .. } => "out_of_reach",
            CandidateStatus::OutsideLimits { .. } => "outside_limits",
            CandidateStatus::Collision { .. } => "collision",
            CandidateStatus::NotConverged => "not_converged",
        }
    }
}

/// One of the eight candidates of the paper's algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Position in the fixed order (0 to 7), see [`Branch::of_index`].
    pub index: usize,
    /// The branch labels.
    pub branch: Branch,
    /// Joint values (rad), each moved by whole turns to the representative within its limits
    /// nearest the current configuration; `None` when the branch is out of reach.
    pub q: Option<Joints>,
    /// What the candidate is.
    pub status: CandidateStatus,
    /// Distance from FK's tool point to the target's (m); NaN when `q` is `None`.
    pub position_error: f64,
    /// Angle of the rotation from FK's orientation to the target's (rad); NaN when `q` is
    /// `None`.
    pub rotation_error: f64,
    /// Weighted sum of absolute joint displacements from the current configuration (rad);
    /// NaN when `q` is `None`.
    pub displacement: f64,
    /// The roll joint was moved by a half turn (a symmetric tool): the pose reached is the
    /// target turned by π about its approach vector, the same grasp.
    pub roll_flipped: bool,
}

impl Candidate {
    /// Whether this candidate is a feasible solution.
    #[must_use]
    pub fn is_solution(&self) -> bool {
        self.status == CandidateStatus::Solution
    }
}

/// The chosen solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Joint values (rad).
    pub q: Joints,
    /// Which of the eight candidates it is.
    pub index: usize,
    /// Its branch.
    pub branch: Branch,
    /// Weighted joint displacement from the current configuration (rad).
    pub displacement: f64,
    /// FK residual, position (m).
    pub position_error: f64,
    /// FK residual, rotation (rad).
    pub rotation_error: f64,
    /// See [`Candidate::roll_flipped`].
    pub roll_flipped: bool,
}

/// All eight candidates for a target, and what the choice needs to explain itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidates {
    /// The candidates in the fixed order of [`Branch::of_index`].
    pub candidates: [Candidate; 8],
    /// Angle between the target's approach vector and the vertical plane through the base
    /// axis and the tool point (rad): zero when a 5-DOF arm can take the orientation. Up to
    /// [`PLANE_TOLERANCE`] the candidates are those of the target turned into the plane by
    /// this angle (their errors are measured against that pose).
    pub plane_angle: f64,
    /// For each candidate with status [`CandidateStatus::Collision`], the colliding pairs.
    collisions: [Vec<crate::CollidingPair>; 8],
    lower: [f64; 5],
    upper: [f64; 5],
}

/// Options of one IK call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IkOptions {
    /// Reject solutions that collide, when the arm has a collision model attached
    /// ([`Arm::with_collision`]). On by default; checking has a cost.
    pub check_collisions: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            check_collisions: true,
        }
    }
}

impl Candidates {
    /// The pairs that collide for candidate `index` (empty unless its status is
    /// [`CandidateStatus::Collision`]).
    #[must_use]
    pub fn collisions(&self, index: usize) -> &[crate::CollidingPair] {
        self.collisions.get(index).map_or(&[], Vec::as_slice)
    }

    /// The candidates that are solutions.
    pub fn solutions(&self) -> impl Iterator<Item = &Candidate> {
        self.candidates.iter().filter(|c| c.is_solution())
    }

    /// The paper's choice: the solution with the least weighted displacement, ties broken by
    /// the fixed order; `None` when no candidate is a solution.
    #[must_use]
    pub fn best(&self) -> Option<Solution> {
        let mut best: Option<&Candidate> = None;
        for c in self.solutions() {
            if best.is_none_or(|b| c.displacement < b.displacement) {
                best = Some(c);
            }
        }
        best.and_then(|c| {
            Some(Solution {
                q: c.q?,
                index: c.index,
                branch: c.branch,
                displacement: c.displacement,
                position_error: c.position_error,
                rotation_error: c.rotation_error,
                roll_flipped: c.roll_flipped,
            })
        })
    }

    /// Why no candidate is a solution: every exact one outside the limits, an orientation
    /// out of the arm's plane, or the position out of reach.
    #[must_use]
    pub fn failure(&self) -> IkError {
        let violations: Vec<LimitViolation> = self
            .candidates
            .iter()
            .filter_map(|c| match (c.status, c.q) {
                (CandidateStatus::OutsideLimits { joints }, Some(q)) => Some(LimitViolation {
                    candidate: c.index,
                    joints,
                    q: q.into(),
                    lower: self.lower,
                    upper: self.upper,
                }),
                _ => None,
            })
            .collect();
        let blocked: Vec<(usize, Vec<crate::CollidingPair>)> = self
            .candidates
            .iter()
            .filter(|c| matches!(c.status, CandidateStatus::Collision { .. }))
            .map(|c| (c.index, self.collisions[c.index].clone()))
            .collect();
        if !blocked.is_empty() {
            return IkError::Collision { blocked };
        }
        if !violations.is_empty() {
            return IkError::OutsideLimits { violations };
        }
        if self.plane_angle > PLANE_TOLERANCE {
            return IkError::OrientationUnreachable {
                angle: self.plane_angle,
            };
        }
        let distance = self
            .candidates
            .iter()
            .filter_map(|c| match c.status {
                CandidateStatus::OutOfReach { distance } => Some(distance),
                _ => None,
            })
            .fold(f64::INFINITY, f64::min);
        if distance.is_finite() {
            return IkError::OutOfReach { distance };
        }
        let (position_error, rotation_error) = self
            .candidates
            .iter()
            .filter(|c| c.q.is_some())
            .map(|c| (c.position_error, c.rotation_error))
            .fold((f64::INFINITY, f64::INFINITY), |(p, r), (a, b)| {
                (p.min(a), r.min(b))
            });
        IkError::NoExactSolution {
            position_error,
            rotation_error,
        }
    }
}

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
fn reduce(v: f64, period: f64, current: f64, lo: f64, hi: f64) -> (f64, f64, bool) {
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
fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let x = (a - b).norm() * (0.5 * FRAC_1_SQRT_2);
    if x < 1e-3 {
        // 2·asin(x) = 2x + x³/3 + O(x⁵): relative error below 1e-13 here, and no libm call.
        2.0 * x + x * x * x / 3.0
    } else {
        2.0 * libm::asin(x.min(1.0))
    }
}

/// `atan2(y, x)` from the pure-Rust libm (musl's, within 1 ulp): it inlines and skips the
/// floating-point environment save and restore of the system libm, the solver's largest cost.
#[inline]
fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// `sqrt(x² + y²)` without `hypot`'s overflow care, which costs a libm call: every input here
/// is bounded by [`crate::MAX_COORDINATE`] or is a unit-vector component.
#[inline]
fn len2(x: f64, y: f64) -> f64 {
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
    fn flange_in_base(&self, target: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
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
    fn facing(&self, r: &Matrix3<f64>, p: &Vector3<f64>, current_theta1: f64) -> (f64, f64, bool) {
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

    /// The paper's eight candidates for `target` (`base_from_tool`), each classified, with
    /// joint values reduced to the limits nearest `current`.
    ///
    /// The order is fixed (see [`Branch::of_index`]): shoulder θ1 then θ1 + π (eqs. 28–29);
    /// within each, the two signs of S234 (eq. 35); within each, the two signs of S3
    /// (eq. 40). θ234 comes from the approach vector (`S234 = ±|a_xy|`, `C234 = −a_z`), never
    /// by dividing by C5 (eq. 34 fails at θ5 = ±90°); θ2 follows uniquely from eqs. (37)–(38).
    /// For a reachable pose at most four candidates are solutions; the others are recognised
    /// by FK and marked.
    ///
    /// ```
    /// use lv5150_kin::{Arm, CandidateStatus, joints_from_deg};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let q = joints_from_deg([64.65, 25.09, -103.5, 78.4, 0.0]); // Table 2, case 2
    /// let all = arm.ik_candidates(&arm.fk(&q), &arm.home())?;
    /// assert_eq!(all.candidates.len(), 8);
    /// assert!(all.solutions().any(|c| (c.q.unwrap() - q).amax() < 1e-9));
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] or [`IkError::InvalidCurrent`] for input that is not finite,
    /// not a rigid transform, or absurdly large. A pose that cannot be reached is no error
    /// here: its candidates say why.
    pub fn ik_candidates(
        &self,
        target: &impl Target,
        current: &Joints,
    ) -> Result<Candidates, IkError> {
        self.ik_candidates_with(target, current, IkOptions::default())
    }

    /// [`Arm::ik_candidates`] with options: with a collision model attached and
    /// `check_collisions`, every solution is checked and those that collide get the status
    /// [`CandidateStatus::Collision`].
    ///
    /// # Errors
    /// As [`Arm::ik_candidates`].
    pub fn ik_candidates_with(
        &self,
        target: &impl Target,
        current: &Joints,
        options: IkOptions,
    ) -> Result<Candidates, IkError> {
        let target = target.to_frame()?;
        check_current(current)?;
        let mut all = self.candidates_checked(&target, current);
        if options.check_collisions {
            self.mark_collisions(&mut all, false);
        }
        Ok(all)
    }

    /// Checks the solutions against the attached collision model, nearest first; with
    /// `until_free`, stops at the first that is free (enough for the choice).
    pub(crate) fn mark_collisions(&self, all: &mut Candidates, until_free: bool) {
        let Some(model) = self.collision.as_deref() else {
            return;
        };
        let mut order: Vec<usize> = all.solutions().map(|c| c.index).collect();
        order.sort_by(|&a, &b| {
            all.candidates[a]
                .displacement
                .total_cmp(&all.candidates[b].displacement)
                .then(a.cmp(&b))
        });
        for index in order {
            let Some(q) = all.candidates[index].q else {
                continue;
            };
            let report = model.check(self, &q);
            if report.is_colliding() {
                all.candidates[index].status = CandidateStatus::Collision {
                    pairs: report.colliding.len(),
                };
                all.collisions[index] = report.colliding;
            } else if until_free {
                return;
            }
        }
    }

    /// Near a stretched or folded elbow the pitch joints of an exact solution are determined
    /// only to about √ε (the residual is quadratic in their error there), so a solution with
    /// a pitch joint exactly at its limit can come out just beyond it. When only pitch joints
    /// (2, 3, 4) are outside their limits, each by at most [`REFIT_SLACK`], returns the DH
    /// angles with those joints on their limits and the others solved again: for one, the
    /// other two for the same wrist point `(x, z)` (in the arm's plane, from the shoulder
    /// axis) and θ234 = `phi`; for two, the third for θ234. The caller keeps them only if FK
    /// still reproduces the target.
    fn refit_at_limit(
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
    fn turn_roll_into_limits(&self, thetas: &[f64; 5], q: &Joints, c234: f64) -> Option<[f64; 5]> {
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

    /// [`Arm::ik_candidates`] on a validated target.
    pub(crate) fn candidates_checked(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
    ) -> Candidates {
        self.candidates_mode(target, current, Mode::Classify)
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
                    if exact
                        && !outside.is_empty()
                        && let Some(th) = self.refit_at_limit(&thetas, &q, outside, x, z, phi)
                    {
                        let (q2, outside2, displacement2, flipped2) = to_joints(&th);
                        let (pe, re) = errors(&Trig::from_thetas(&th));
                        if outside2.is_empty()
                            && pe <= POSITION_TOLERANCE
                            && re <= ROTATION_TOLERANCE
                        {
                            (q, outside, displacement, flipped) =
                                (q2, outside2, displacement2, flipped2);
                            (position_error, rotation_error) = (pe, re);
                        }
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
                    {
                        let (q2, outside2, displacement2, flipped2) = to_joints(&th);
                        let (pe, re) = errors(&Trig::from_thetas(&th));
                        if outside2.is_empty()
                            && pe <= POSITION_TOLERANCE
                            && re <= ROTATION_TOLERANCE
                        {
                            (q, outside, displacement, flipped) =
                                (q2, outside2, displacement2, flipped2);
                            (position_error, rotation_error) = (pe, re);
                        }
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

    /// Inverse kinematics, the paper's choice (Fig. 3): among the eight candidates, the
    /// solution within the joint limits with the least weighted sum of absolute joint
    /// displacements from `current`; ties go to the earlier candidate.
    ///
    /// ```
    /// use lv5150_kin::{Arm, joints_from_deg};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let target = arm.fk(&joints_from_deg([45.0, 19.12, -81.12, 62.01, 0.0]));
    /// let solution = arm.ik(&target, &arm.home())?;
    /// assert!((arm.fk(&solution.q).translation.vector - target.translation.vector).norm() < 1e-12);
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] / [`IkError::InvalidCurrent`] for bad input;
    /// [`IkError::OutOfReach`] (by how much), [`IkError::OrientationUnreachable`] (the angle
    /// out of the arm's plane), or [`IkError::OutsideLimits`] (which joints of which solution)
    /// when nothing qualifies.
    pub fn ik(&self, target: &impl Target, current: &Joints) -> Result<Solution, IkError> {
        self.ik_with(target, current, IkOptions::default())
    }

    /// [`Arm::ik`] with options, for example without the collision check.
    ///
    /// # Errors
    /// As [`Arm::ik`], and [`IkError::Collision`] when every solution within the limits
    /// collides (with the pairs that block each).
    pub fn ik_with(
        &self,
        target: &impl Target,
        current: &Joints,
        options: IkOptions,
    ) -> Result<Solution, IkError> {
        let target = target.to_frame()?;
        check_current(current)?;
        self.choose(&target, current, options)
    }

    /// Candidates, the collision check as far as the choice needs it, and the choice.
    pub(crate) fn choose(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        options: IkOptions,
    ) -> Result<Solution, IkError> {
        let mut all = self.candidates_mode(target, current, Mode::Choose);
        if options.check_collisions {
            self.mark_collisions(&mut all, true);
        }
        all.best().ok_or_else(|| all.failure())
    }

    /// The closest pose this arm can reach exactly, and the angle (rad) the orientation was
    /// turned by: the smallest rotation about the tool point that brings the approach vector
    /// into the vertical plane through the base axis and the tool point. The position is kept.
    ///
    /// ```
    /// use lv5150_kin::Arm;
    /// use nalgebra::{Isometry3, Vector3};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// // A pose at +y with the approach tilted sideways: not reachable by a 5-DOF arm.
    /// let wanted = Isometry3::new(Vector3::new(0.0, 0.3, 0.2), Vector3::new(0.0, 2.5, 0.3));
    /// assert!(arm.ik(&wanted, &arm.home()).is_err());
    /// let (reachable, moved) = arm.nearest_reachable(&wanted)?;
    /// assert!(moved > 0.0);
    /// assert!(arm.ik(&reachable, &arm.home()).is_ok());
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] for a target that is not a finite rigid transform.
    pub fn nearest_reachable(
        &self,
        target: &impl Target,
    ) -> Result<(Isometry3<f64>, f64), IkError> {
        let t = target.to_frame()?;
        let (reachable, angle) = self.nearest_reachable_any(&t, &self.home());
        Ok((to_isometry(&reachable), angle))
    }

    /// The family model's nearest reachable pose (the approach turned into the plane).
    pub(crate) fn nearest_reachable_dh(
        &self,
        target: &IsometryMatrix3<f64>,
    ) -> (IsometryMatrix3<f64>, f64) {
        let f = self.flange_in_base(target);
        let p = f.translation.vector;
        let ph = len2(p.x, p.y);
        if ph <= POSITION_TOLERANCE {
            return (*target, 0.0);
        }
        self.approach_into_plane(target, p.y.atan2(p.x))
    }

    /// The target with its approach turned, about the tool point, into the vertical plane
    /// through the base axis at azimuth `facing` (DH base frame), and the angle turned.
    pub(crate) fn approach_into_plane(
        &self,
        target: &IsometryMatrix3<f64>,
        facing: f64,
    ) -> (IsometryMatrix3<f64>, f64) {
        let f = self.flange_in_base(target);
        let p = f.translation.vector;
        let a = f.rotation.matrix().column(2).into_owned();
        let (s, c) = libm::sincos(facing);
        let normal = Vector3::new(-s, c, 0.0);
        let off = a.dot(&normal);
        let mut projected = a - normal * off;
        if projected.norm() < 1e-12 {
            // Approach perpendicular to the plane: turn it outward, away from the base axis.
            projected = Vector3::new(c, s, 0.0);
        }
        // The rotation about a × projected, with an angle exact for tiny tilts (nalgebra's
        // `rotation_between` uses acos, which rounds tilts below ~1e-8 rad to zero).
        let axis = a.cross(&projected);
        let angle = axis.norm().atan2(a.dot(&projected));
        let fix = match nalgebra::Unit::try_new(axis, 0.0) {
            Some(axis) => Rotation3::from_axis_angle(&axis, angle),
            None => Rotation3::identity(),
        };
        let mut flange = IsometryMatrix3::from_parts(Translation3::from(p), fix * f.rotation);
        if let Some(m) = &self.mount_m {
            flange = m * flange;
        }
        let reachable = match &self.tool_m {
            Some(t) => flange * t,
            None => flange,
        };
        (reachable, angle)
    }

    /// [`Arm::ik`] on [`Arm::nearest_reachable`] of the target: for poses a 6-DOF program
    /// produced. Returns the solution, the pose it reaches, and the angle the orientation
    /// was turned by (rad).
    ///
    /// # Errors
    /// As [`Arm::ik`], except [`IkError::OrientationUnreachable`].
    pub fn ik_nearest(
        &self,
        target: &impl Target,
        current: &Joints,
    ) -> Result<(Solution, Isometry3<f64>, f64), IkError> {
        let t = target.to_frame()?;
        check_current(current)?;
        self.ik_nearest_frame(&t, current)
    }

    /// The tool pose (`base_from_tool`) of a task-space pose. When the tool point is on the
    /// base axis the plane is that of `current`'s θ1.
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] / [`IkError::InvalidCurrent`] for values that are not finite.
    pub fn pose_from_xyzpr(
        &self,
        xyzpr: &Xyzpr,
        current: &Joints,
    ) -> Result<Isometry3<f64>, IkError> {
        Ok(to_isometry(&self.frame_from_xyzpr(xyzpr, current)?))
    }

    pub(crate) fn frame_from_xyzpr(
        &self,
        xyzpr: &Xyzpr,
        current: &Joints,
    ) -> Result<IsometryMatrix3<f64>, IkError> {
        xyzpr.validate()?;
        check_current(current)?;
        let p_root = xyzpr.position;
        let p = match &self.mount_m {
            Some(m) => m.inverse_transform_point(&p_root.into()).coords,
            None => p_root,
        };
        let ph = len2(p.x, p.y);
        let (c1, s1) = if ph > POSITION_TOLERANCE {
            (p.x / ph, p.y / ph)
        } else {
            let (s, c) = self.thetas(current)[0].sin_cos();
            (c, s)
        };
        let r = rotation_from_pitch_roll(c1, s1, xyzpr.pitch, xyzpr.roll);
        let mut flange =
            IsometryMatrix3::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(r));
        if let Some(m) = &self.mount_m {
            flange = m * flange;
        }
        Ok(match &self.tool_m {
            Some(t) => flange * t,
            None => flange,
        })
    }

    /// Inverse kinematics of a task-space pose (position, pitch, roll), the way Lab-Volt
    /// users command the arm.
    ///
    /// ```
    /// use lv5150_kin::{Arm, Xyzpr};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// // 250 mm forward, 100 mm above the table, gripper pointing down.
    /// let target = Xyzpr::from_mm_deg([250.0, 0.0, 100.0], -90.0, 0.0);
    /// let solution = arm.ik_xyzpr(&target, &arm.home())?;
    /// let reached = arm.fk_xyzpr(&solution.q);
    /// assert!((reached.position - target.position).norm() < 1e-12);
    /// assert!((reached.pitch - target.pitch).abs() < 1e-12);
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Arm::ik`].
    pub fn ik_xyzpr(&self, xyzpr: &Xyzpr, current: &Joints) -> Result<Solution, IkError> {
        self.ik_xyzpr_any(xyzpr, current)
    }

    /// The task-space pose (position, pitch, roll) of joint values `q`. When the tool point is
    /// on the base axis the plane is that of θ1.
    #[must_use]
    pub fn fk_xyzpr(&self, q: &Joints) -> Xyzpr {
        let th = self.thetas(q);
        let (r, p) = if self.refined().is_some() {
            let f = self.flange_in_base(&self.fk_frame(q));
            (*f.rotation.matrix(), f.translation.vector)
        } else {
            flange_from_trig(self, &Trig::from_thetas(&th))
        };
        let ph = len2(p.x, p.y);
        let (c1, s1) = if ph > POSITION_TOLERANCE {
            (p.x / ph, p.y / ph)
        } else {
            let (s, c) = th[0].sin_cos();
            (c, s)
        };
        let (pitch, roll) = pitch_roll_of_rotation(&r, c1, s1);
        let position = match &self.mount_m {
            Some(m) => m.transform_point(&p.into()).coords,
            None => p,
        };
        Xyzpr {
            position,
            pitch,
            roll,
        }
    }
}
