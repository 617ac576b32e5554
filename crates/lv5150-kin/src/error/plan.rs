//! [`PlanError`]: why a motion could not be planned.

use nalgebra::Vector3;

use super::{IkError, Q, rad_outside};
use crate::format::Deg;
use crate::vocabulary::{Branch, CollidingPair};

/// Why a motion could not be planned. Sample indices count from 0 at the start; times are in
/// seconds from the start; positions are the tool point's target in the root frame (m).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A joint's torque along the move exceeds its effort limit (`<limit effort>` of the URDF),
    /// with the arm's dynamics model; see [`crate::Arm::with_effort_check`] to only report it.
    #[error(
        "sample {index} (t = {time:.3} s): {q} ({name}) needs {torque:.3} N·m, more than its effort limit of {limit:.3} N·m", q = Q(*.joint)
    )]
    EffortExceeded {
        /// Sample index.
        index: usize,
        /// Time (s).
        time: f64,
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Its name.
        name: String,
        /// The torque needed (N·m, signed).
        torque: f64,
        /// Its effort limit (N·m).
        limit: f64,
    },
    /// An argument is not finite, not positive where it must be, or out of range.
    #[error("invalid plan input: {reason}")]
    InvalidInput {
        /// What is wrong.
        reason: String,
    },
    /// The start or goal configuration is outside the joint limits.
    #[error(
        "{which} configuration: {q} = {}", rad_outside(*value, *lower, *upper, 4), q = Q(*.joint)
    )]
    OutsideLimits {
        /// `start` or `goal`.
        which: &'static str,
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Its value (rad).
        value: f64,
        /// Lower limit (rad).
        lower: f64,
        /// Upper limit (rad).
        upper: f64,
    },
    /// A sample has no feasible IK solution.
    #[error(
        "sample {index} (t = {time:.3} s, at {}) cannot be solved: {source}",
        mm(position)
    )]
    Unreachable {
        /// Sample index.
        index: usize,
        /// Time (s).
        time: f64,
        /// Target tool point (m).
        position: Vector3<f64>,
        /// Why IK failed.
        source: IkError,
    },
    /// The nearest solution of a sample is on another shoulder or elbow branch than the start.
    #[error(
        "sample {index} (t = {time:.3} s, at {}): the arm would flip from {from:?}/{:?} to {to:?}/{:?}",
        mm(position), from.elbow(), to.elbow()
    )]
    BranchFlip {
        /// Sample index.
        index: usize,
        /// Time (s).
        time: f64,
        /// Target tool point (m).
        position: Vector3<f64>,
        /// Branch at the start.
        from: Branch,
        /// Branch the sample would need.
        to: Branch,
    },
    /// A joint would move more than the allowed step between two samples.
    #[error(
        "sample {index} (t = {time:.3} s, at {}): {q} jumps by {:.3} (limit {:.3} per sample)",
        mm(position), Deg(*step), Deg(*limit), q = Q(*.joint)
    )]
    JointJump {
        /// Sample index.
        index: usize,
        /// Time (s).
        time: f64,
        /// Target tool point (m).
        position: Vector3<f64>,
        /// Index of the joint.
        joint: usize,
        /// The change between the samples (rad).
        step: f64,
        /// The bound (rad).
        limit: f64,
    },
    /// A sample is near a singularity (manipulability below the threshold).
    #[error(
        "sample {index} (t = {time:.3} s, at {}): near a singularity, manipulability {manipulability:.3e} < {threshold:.3e}",
        mm(position)
    )]
    NearSingular {
        /// Sample index.
        index: usize,
        /// Time (s).
        time: f64,
        /// Target tool point (m).
        position: Vector3<f64>,
        /// Manipulability of the sample's solution.
        manipulability: f64,
        /// The threshold.
        threshold: f64,
    },
    /// A joint would move faster than its velocity limit.
    #[error(
        "sample {index} (t = {time:.3} s, at {}): {q} would turn at {:.1}/s, over its limit of {:.1}/s",
        mm(position), Deg(*velocity), Deg(*limit), q = Q(*.joint)
    )]
    JointVelocity {
        /// Sample index.
        index: usize,
        /// Time (s).
        time: f64,
        /// Target tool point (m).
        position: Vector3<f64>,
        /// Index of the joint.
        joint: usize,
        /// Its speed (rad/s).
        velocity: f64,
        /// The limit (rad/s).
        limit: f64,
    },
    /// Between two samples the tool leaves the path by more than the tolerance even after
    /// refining.
    #[error(
        "between samples {index} and {} (t = {time:.3} s, at {}): the tool leaves the path by {:.4} mm (tolerance {:.4} mm)",
        index + 1, mm(position), deviation * 1e3, tolerance * 1e3
    )]
    Tolerance {
        /// Sample index before the deviation.
        index: usize,
        /// Time (s).
        time: f64,
        /// Target tool point (m).
        position: Vector3<f64>,
        /// Deviation at the midpoint (m).
        deviation: f64,
        /// The tolerance (m).
        tolerance: f64,
    },
    /// The arm collides with itself, the table or an obstacle (a collision model is
    /// attached to the arm).
    #[error(
        "sample {index} (t = {time:.3} s, at {}): {} collides with {} (distance {:.1} mm)",
        mm(position), pair.a, pair.b, pair.distance * 1e3
    )]
    Collision {
        /// Sample index (for a joint move, the sample at or after the colliding instant).
        index: usize,
        /// Time of the first colliding check (s).
        time: f64,
        /// Tool point there (m).
        position: Vector3<f64>,
        /// The first colliding pair.
        pair: CollidingPair,
    },
    /// The three points of an arc are collinear or coincide.
    #[error("the arc's three points do not define a circle (collinear or coincident)")]
    DegenerateArc,
    /// The hook of [`crate::interrupt::with_interrupt`] asked to stop (Ctrl-C from Python).
    #[error("planning was interrupted")]
    Interrupted,
}

fn mm(p: &Vector3<f64>) -> String {
    format!("({:.2}, {:.2}, {:.2}) mm", p.x * 1e3, p.y * 1e3, p.z * 1e3)
}
