//! Closed-form inverse kinematics: the paper's eight candidates, their classification, and
//! the choice of the feasible one with the least joint displacement (the paper's Fig. 3).
//!
//! - `candidate`: what a candidate is (status, errors) and the choice among them (its branch
//!   is in `crate::vocabulary`);
//! - `closed_form`: eqs. (28)–(40), one helper per equation group, over the eight branches;
//! - `kernel`: what the closed form stands on (the flange in the base frame, the facing
//!   direction, the reduction to the limits, `Mode` and `Seeding`);
//! - `limits`: refits at a joint limit, and solutions put back on a limit they overshoot by
//!   rounding;
//! - `solve`: the entry points (`ik`, `ik_candidates`, the dispatch `candidates_mode`) and the
//!   collision marks;
//! - `task`: the nearest reachable pose and the 5-DOF task space (xyzpr);
//! - `refine`: the same candidates made exact to a URDF's own chain.

mod candidate;
mod closed_form;
mod kernel;
mod limits;
mod refine;
mod solve;
mod task;

pub use candidate::{Candidate, CandidateStatus, Candidates, IkOptions, Solution};
pub(crate) use kernel::{Mode, Reduced, Seeding, check_current};

/// A candidate is a solution when FK of its joints reproduces the target position within this
/// distance (m).
pub const POSITION_TOLERANCE: f64 = 1e-9;
/// ... and the target orientation within this angle (rad).
pub const ROTATION_TOLERANCE: f64 = 1e-9;
/// An exact solution with a joint at most this far outside a limit (rad) is accepted with
/// that joint clamped onto the limit: real files write limits rounded (Interbotix and SO-100
/// waists and rolls at ±3.14158, 1.3e-5 short of π) and put the zero pose exactly on a limit,
/// and a pose a hair off then needs a joint a hair outside. A tenth of a milliradian: far
/// below a hobby servo's resolution (a 4096-step servo turns 1.5e-3 rad a step). The
/// solution's `position_error` and `rotation_error` are then the residual of the clamped
/// joints, at most this angle times the lever arm (a few 1e-5 m on a half-metre arm),
/// instead of [`POSITION_TOLERANCE`] and [`ROTATION_TOLERANCE`].
pub const LIMIT_CLAMP_TOLERANCE: f64 = 1e-4;
/// The largest position (m) and rotation (rad) error of a solution refined on a file's own
/// chain (an arm the family fits only within a tolerance).
pub const REFINED_TOLERANCE: f64 = 1e-10;
/// The largest angle (rad) between a target's approach and the arm's plane that [`Arm::ik`](crate::Arm::ik)
/// and [`Arm::ik_candidates`](crate::Arm::ik_candidates) solve, by turning the approach into the plane (reported in
/// [`Candidates::plane_angle`]): ten times [`crate::pose::ORTHONORMAL_TOLERANCE`], the rounding a
/// rotation may carry at the door, so that poses rounded to float32 or to six decimals
/// solve. Farther off, the pose is [`IkError::OrientationUnreachable`](crate::IkError::OrientationUnreachable); [`Arm::ik_nearest`](crate::Arm::ik_nearest)
/// solves any orientation.
pub const PLANE_TOLERANCE: f64 = 10.0 * crate::pose::ORTHONORMAL_TOLERANCE;
