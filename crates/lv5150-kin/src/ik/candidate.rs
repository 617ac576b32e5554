//! What a candidate is: its branch, its status and errors, and the choice among the eight.

use super::PLANE_TOLERANCE;
use crate::arm::Joints;
use crate::error::{IkError, LimitViolation};
use crate::vocabulary::JointSet;
use crate::vocabulary::{Branch, CollidingPair};

/// What a candidate turned out to be.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// [`REFINED_TOLERANCE`](super::REFINED_TOLERANCE); `position_error` and `rotation_error` say by how much.
    NotConverged,
}

impl CandidateStatus {
    /// A short name: `solution`, `not_a_solution`, `out_of_reach`, `outside_limits`,
    /// `collision`, `not_converged` (one of [`CandidateStatus::NAMES`]).
    #[must_use]
    pub fn name(&self) -> &'static str {
        Self::NAMES[self.code()]
    }

    /// The names of the statuses by code ([`CandidateStatus::code`]), as batch results give
    /// them.
    pub const NAMES: [&'static str; 6] = [
        "solution",
        "not_a_solution",
        "out_of_reach",
        "outside_limits",
        "collision",
        "not_converged",
    ];

    /// The status's code: its place in [`CandidateStatus::NAMES`].
    #[must_use]
    pub fn code(&self) -> usize {
        match self {
            CandidateStatus::Solution => 0,
            CandidateStatus::NotASolution => 1,
            CandidateStatus::OutOfReach { .. } => 2,
            CandidateStatus::OutsideLimits { .. } => 3,
            CandidateStatus::Collision { .. } => 4,
            CandidateStatus::NotConverged => 5,
        }
    }
}

/// One of the eight candidates of the paper's algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// The joints of an exact solution clamped onto a limit they overshot by at most
    /// [`LIMIT_CLAMP_TOLERANCE`](super::LIMIT_CLAMP_TOLERANCE) (empty for a solution exact to
    /// the tolerances): the errors above are then the clamped joints' residual.
    #[cfg_attr(feature = "serde", serde(default))]
    pub clamped: JointSet,
}

impl Candidate {
    /// Whether this candidate is a feasible solution.
    #[must_use]
    pub fn is_solution(&self) -> bool {
        self.status == CandidateStatus::Solution
    }
}

/// The chosen solution.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// See [`Candidate::clamped`]: the joints put onto a limit, whose residual the errors
    /// above report.
    #[cfg_attr(feature = "serde", serde(default))]
    pub clamped: JointSet,
}

/// All eight candidates for a target, and what the choice needs to explain itself.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Candidates {
    /// The candidates in the fixed order of [`Branch::of_index`].
    pub candidates: [Candidate; 8],
    /// Angle between the target's approach vector and the vertical plane through the base
    /// axis and the tool point (rad): zero when a 5-DOF arm can take the orientation. Up to
    /// [`PLANE_TOLERANCE`] the candidates are those of the target turned into the plane by
    /// this angle (their errors are measured against that pose).
    pub plane_angle: f64,
    /// For each candidate with status [`CandidateStatus::Collision`], the colliding pairs.
    pub(super) collisions: [Vec<CollidingPair>; 8],
    pub(super) lower: [f64; 5],
    pub(super) upper: [f64; 5],
}

/// Options of one IK call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IkOptions {
    /// Reject solutions that collide, when the arm has a collision model attached
    /// ([`Arm::with_collision`](crate::Arm::with_collision)). On by default; checking has a cost.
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
    pub fn collisions(&self, index: usize) -> &[CollidingPair] {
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
                clamped: c.clamped,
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
        let blocked: Vec<(usize, Vec<CollidingPair>)> = self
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

#[cfg(test)]
mod names {
    use super::CandidateStatus;
    use crate::vocabulary::{Elbow, Shoulder, Sign};

    #[test]
    fn each_status_has_its_code_s_name_and_branches_their_labels() {
        let all = [
            CandidateStatus::Solution,
            CandidateStatus::NotASolution,
            CandidateStatus::OutOfReach { distance: 0.1 },
            CandidateStatus::NotConverged,
        ];
        for status in all {
            assert_eq!(CandidateStatus::NAMES[status.code()], status.name());
        }
        assert_eq!(CandidateStatus::NotConverged.name(), "not_converged");
        assert_eq!(CandidateStatus::OutOfReach { distance: 0.1 }.code(), 2);
        assert_eq!(
            [
                Shoulder::Back.name(),
                Sign::Positive.name(),
                Sign::Negative.symbol()
            ],
            ["back", "positive", "-"]
        );
        assert_eq!(Elbow::Down.name(), "down");
    }
}
