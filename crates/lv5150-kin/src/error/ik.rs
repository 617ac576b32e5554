//! [`IkError`]: why a pose could not be solved.

use super::{Q, Sig, beyond, decimals_apart};
use crate::format::Deg;
use crate::vocabulary::CollidingPair;
use crate::vocabulary::JointSet;

/// Why a pose could not be solved, or why the input was refused.
///
/// ```
/// use lv5150_kin::{Arm, IkError, Xyzpr};
/// use nalgebra::Vector3;
///
/// let arm = Arm::lab_volt_5150();
/// // One metre away: the Lab-Volt reaches about half a metre.
/// let far = Xyzpr::new(Vector3::new(1.0, 0.0, 0.3), 0.0, 0.0);
/// let err = arm.ik_xyzpr(&far, &arm.home()).unwrap_err();
/// let IkError::OutOfReach { distance } = err else { panic!("{err}") };
/// assert!(distance > 0.4 && distance < 0.6);
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// The target pose is not a finite proper rigid transform.
    #[error("invalid target pose: {reason}")]
    InvalidPose {
        /// What is wrong with it (which element, which value, which tolerance).
        reason: String,
    },
    /// The current configuration has a value that is NaN, infinite or absurdly large.
    #[error(
        "invalid current configuration: {q} is {} rad (must be finite, |q| <= {})", Sig(*value), Sig(*max), q = Q(*.joint)
    )]
    InvalidCurrent {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// The value given (rad).
        value: f64,
        /// The largest magnitude accepted (rad).
        max: f64,
    },
    /// The tool point cannot be reached with this orientation: the wrist point is outside the
    /// annulus the upper arm and forearm can span.
    #[error("target out of reach by {} mm", Sig(distance * 1e3))]
    OutOfReach {
        /// Distance from the wrist point to the reachable region (m).
        distance: f64,
    },
    /// The orientation cannot be taken by a 5-DOF arm at this position: the approach vector
    /// must lie in the vertical plane through the base axis and the tool point.
    #[error(
        "orientation not reachable by a 5-DOF arm: the approach vector is {:.4} deg out of the arm's plane (use nearest_reachable or ik_nearest)",
        angle.to_degrees()
    )]
    OrientationUnreachable {
        /// Angle between the approach vector and the arm's plane (rad).
        angle: f64,
    },
    /// No candidate reproduces the target within the tolerances, although the position is
    /// within reach and the orientation in the arm's plane (numerically hopeless input).
    #[error(
        "no candidate reproduces the target: best residuals {position_error:e} m and {rotation_error:e} rad"
    )]
    NoExactSolution {
        /// Smallest position residual among the candidates (m).
        position_error: f64,
        /// Smallest rotation residual among the candidates (rad).
        rotation_error: f64,
    },
    /// Exact solutions within the limits exist, but each collides.
    #[error("{} solution(s) within the limits, all blocked by collisions: {}", blocked.len(), describe_blocked(blocked))]
    Collision {
        /// For each blocked solution, its candidate index and the pairs that collide.
        blocked: Vec<(usize, Vec<CollidingPair>)>,
    },
    /// Exact solutions exist, but each has a joint outside its limits.
    #[error("{} exact solution(s), all outside the joint limits: {}", violations.len(), describe_violations(violations))]
    OutsideLimits {
        /// For each exact solution, which joints are out of range.
        violations: Vec<LimitViolation>,
    },
}

/// One exact solution that violates joint limits, as reported by [`IkError::OutsideLimits`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LimitViolation {
    /// Index of the candidate (0 to 7) in [`crate::Candidates`] order.
    pub candidate: usize,
    /// The joints outside their limits.
    pub joints: JointSet,
    /// The joint values of the solution (rad).
    pub q: [f64; 5],
    /// The arm's lower joint limits (rad).
    pub lower: [f64; 5],
    /// The arm's upper joint limits (rad).
    pub upper: [f64; 5],
}

fn describe_blocked(blocked: &[(usize, Vec<CollidingPair>)]) -> String {
    blocked
        .iter()
        .map(|(c, pairs)| {
            let pairs: Vec<String> = pairs
                .iter()
                .map(|p| format!("{} with {} ({:.1} mm)", p.a, p.b, p.distance * 1e3))
                .collect();
            format!("candidate {c}: {}", pairs.join(", "))
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn describe_violations(violations: &[LimitViolation]) -> String {
    violations
        .iter()
        .map(|v| {
            let joints: Vec<String> = v
                .joints
                .iter()
                .map(|j| {
                    let (q, lo, hi) = (v.q[j], v.lower[j], v.upper[j]);
                    let d = decimals_apart(q.to_degrees(), lo.to_degrees(), hi.to_degrees(), 2);
                    let by = beyond(q, lo, hi);
                    let by = if by.is_empty() {
                        by
                    } else {
                        format!(" ({by})")
                    };
                    format!(
                        "{} = {:.d$} not in [{:.d$}, {:.d$}]{by}",
                        Q(j),
                        Deg(q),
                        Deg(lo),
                        Deg(hi)
                    )
                })
                .collect();
            format!("candidate {}: {}", v.candidate, joints.join(", "))
        })
        .collect::<Vec<_>>()
        .join("; ")
}
