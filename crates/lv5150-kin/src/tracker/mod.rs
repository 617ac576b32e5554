//! A streaming solver for teleoperation: one joint command a tick for any target, with
//! bounded steps and bounded work.
//!
//! Each [`Tracker::step`]:
//! 1. checks the target and the time step (a NaN or non-rigid target holds the last command);
//! 2. turns the target's approach into the arm's vertical plane, the nearest orientation a
//!    5-DOF arm can take at that position (closed form);
//! 3. solves the closed form from the last command and takes the current branch's solution,
//!    each joint the turn nearest the last command; out of reach, the target is first moved
//!    onto the branch's workspace at its pitch (closed form); a joint past its limit is held
//!    there while the others get as close as a few fixed least-squares steps bring them;
//! 4. changes branch only when the current one cannot serve the target (it misses by more
//!    than [`TrackerOptions::switch_distance`] / [`TrackerOptions::switch_angle`] for
//!    [`TrackerOptions::branch_patience`] ticks while another reaches it exactly), or when
//!    staying needs [`TrackerOptions::switch_margin`] more joint motion than the nearest
//!    exact solution (the tool point crossing the base axis);
//! 5. for an arm whose FK is a file's chain (refined), makes the goal exact on that chain;
//! 6. steps from the last command towards the goal within the joint speed (and acceleration)
//!    limits.
//!
//! No step searches: the work of a tick is a fixed number of closed-form solves and
//! least-squares steps, whatever the target.

mod offer;
mod options;
mod pitch;
mod rate;
mod status;

use nalgebra::{IsometryMatrix3, Rotation3, Vector3};

pub use options::TrackerOptions;
pub use status::{HoldReason, TrackState, TrackStatus, TrackStep};

use self::offer::{Context, Offer, clamp_to_limits, continuous, same_arm};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::{IkError, ModelError};
use crate::ik::{
    Mode, POSITION_TOLERANCE, REFINED_TOLERANCE, ROTATION_TOLERANCE, Seeding, check_current,
};
use crate::math::rotation_angle;
use crate::pose::Target;
use crate::vocabulary::Branch;
use crate::vocabulary::JointSet;

/// A stateful streaming solver: from a start configuration, one joint command per tick
/// towards each target it is given, never more than the speed limits allow, never jumping
/// between branches.
///
/// It holds no arm: each call takes the [`Arm`] it was made for (as
/// [`CollisionModel::check`](crate::CollisionModel) does), so one arm can serve several
/// trackers.
///
/// ```
/// use lv5150_kin::{Arm, Tracker, TrackerOptions, TrackState};
/// use nalgebra::{Isometry3, Vector3};
///
/// let arm = Arm::lab_volt_5150();
/// let mut tracker = Tracker::new(&arm, &arm.home(), TrackerOptions::for_arm(&arm))?;
/// // A target a little way from home, reachable: a few ticks of 1/60 s get there exactly.
/// let target = arm.fk(&lv5150_kin::joints_from_deg([5.0, 85.0, -92.0, -80.0, 10.0]));
/// let mut step = tracker.step(&arm, &target, 1.0 / 60.0);
/// for _ in 0..600 {
///     step = tracker.step(&arm, &target, 1.0 / 60.0);
/// }
/// assert_eq!(step.status.state, TrackState::Exact);
/// assert!(!step.status.rate_limited);
/// // Far out of reach: a command all the same, the target clamped onto the workspace.
/// let far = Isometry3::translation(3.0, 0.0, 0.2) * target.rotation;
/// let step = tracker.step(&arm, &far, 1.0 / 60.0);
/// assert_eq!(step.status.state, TrackState::Clamped);
/// assert!(step.status.clamped > 2.0);
/// # Ok::<(), lv5150_kin::ModelError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Tracker {
    options: TrackerOptions,
    q: Joints,
    velocity: Joints,
    branch: Branch,
    /// On the way to a branch just chosen (until the rate limit stops binding).
    transition: bool,
    /// Ticks in a row the current branch has failed to serve the target.
    pending: u32,
}

impl Tracker {
    /// A tracker at `start` (rad), on the branch of `start`.
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] for a start value that is not finite (or absurdly large),
    /// and the errors of [`TrackerOptions::validate`].
    pub fn new(arm: &Arm, start: &Joints, options: TrackerOptions) -> Result<Tracker, ModelError> {
        options.validate()?;
        check_start(start)?;
        Ok(Tracker {
            options,
            q: *start,
            velocity: Joints::zeros(),
            branch: branch_of(arm, start),
            transition: false,
            pending: 0,
        })
    }

    /// Starts again from `q` (rad), at rest, on its branch.
    ///
    /// # Errors
    /// As [`Tracker::new`].
    pub fn reset(&mut self, arm: &Arm, q: &Joints) -> Result<(), ModelError> {
        check_start(q)?;
        *self = Tracker::new(arm, q, self.options)?;
        Ok(())
    }

    /// The last command (rad).
    #[must_use]
    pub fn command(&self) -> Joints {
        self.q
    }

    /// The options in force.
    #[must_use]
    pub fn options(&self) -> &TrackerOptions {
        &self.options
    }

    /// The branch the tracker is on.
    #[must_use]
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// One tick of `dt` seconds towards `target` (`root_from_tool`): the next joint command
    /// and what it took. Never fails: a target that is not a finite rigid transform, or a
    /// `dt` that is not finite and positive, holds the last command with a status saying why.
    pub fn step(&mut self, arm: &Arm, target: &impl Target, dt: f64) -> TrackStep {
        let target = match target.to_frame() {
            Ok(t) => t,
            Err(e) => return self.hold(arm, invalid_target(&e)),
        };
        let (projected, angle) = arm.nearest_reachable_dh(&target);
        self.tick(arm, &target, &projected, angle, false, dt)
    }

    /// One tick towards a position only (root frame, m): the orientation is free. The tool
    /// keeps the last command's roll and the pitch nearest its pitch at which the position is
    /// within reach.
    pub fn step_position(&mut self, arm: &Arm, position: &Vector3<f64>, dt: f64) -> TrackStep {
        if let Err(e) = crate::pose::check_position(position) {
            return self.hold(arm, invalid_target(&e));
        }
        let target = pitch::position_target(arm, position, &self.q, self.branch.shoulder);
        // A refined arm's chain turns a little otherwise than the family model at the same
        // joints: the turn from the target built for where the arm is to the one built for
        // the position is applied to the chain's own orientation, so that the position the
        // arm is at keeps the joints it is at.
        let on_chain = if arm.refined().is_some() {
            let at = arm.fk_frame(&self.q);
            let here =
                pitch::position_target(arm, &at.translation.vector, &self.q, self.branch.shoulder);
            let turn = target.rotation * here.rotation.inverse();
            IsometryMatrix3::from_parts(target.translation, turn * at.rotation)
        } else {
            target
        };
        self.tick(arm, &on_chain, &target, 0.0, true, dt)
    }

    /// The goal of `projected` (the target as the arm can take it), refined and rate limited.
    fn tick(
        &mut self,
        arm: &Arm,
        target: &IsometryMatrix3<f64>,
        projected: &IsometryMatrix3<f64>,
        angle: f64,
        position_only: bool,
        dt: f64,
    ) -> TrackStep {
        if !(dt.is_finite() && dt > 0.0) {
            return self.hold(arm, HoldReason::InvalidStep { dt });
        }
        let dt = dt.min(self.options.max_dt);
        let context = Context {
            arm,
            original: target,
            turned: angle,
            position_only,
            prev: &self.q,
            branch: self.branch,
            transition: self.transition,
        };
        let (mine, nearest) = context.gather(projected);
        let Some((offer, changed)) = self.decide(arm, projected, mine, nearest, position_only)
        else {
            return self.hold(arm, HoldReason::NoSolution);
        };
        let (q, velocity, rate_limited) =
            rate::step_towards(arm, &self.options, &self.q, &self.velocity, &offer.q, dt);
        if changed {
            self.branch = offer.branch;
            self.transition = true;
        }
        if !rate_limited {
            self.transition = false;
        }
        self.q = q;
        self.velocity = velocity;
        let mut status = status_of(arm, target, &offer, angle, position_only);
        status.rate_limited = rate_limited;
        status.branch_changed = changed;
        status.branch = self.branch;
        TrackStep {
            q,
            goal: offer.q,
            status,
        }
    }

    /// The current branch's offer, or the nearest exact one when the current branch cannot
    /// serve the target (see the module documentation). The flag says the branch changes.
    fn decide(
        &mut self,
        arm: &Arm,
        target: &IsometryMatrix3<f64>,
        mine: Option<Offer>,
        nearest: Option<Offer>,
        position_only: bool,
    ) -> Option<(Offer, bool)> {
        let (mine, nearest) = match (mine, nearest) {
            (Some(m), Some(n)) => (m, n),
            (Some(m), None) => {
                self.pending = 0;
                return Some((m, false));
            }
            (None, n) => return n.map(|n| (n, !same_arm(n.branch, self.branch))),
        };
        // Staying needs far more motion than an exact solution elsewhere (not while on the
        // way to a branch just chosen, which would undo it).
        if !self.transition && mine.displacement > nearest.displacement + self.options.switch_margin
        {
            self.pending = 0;
            return Some((nearest, true));
        }
        if mine.clamped == 0.0 && mine.at_limits.is_empty() {
            self.pending = 0;
            return Some((mine, false));
        }
        let (dp, dr) = errors(arm, target, &arm.fk_frame(&mine.q));
        let misses =
            dp > self.options.switch_distance || (!position_only && dr > self.options.switch_angle);
        self.pending = if misses { self.pending + 1 } else { 0 };
        if self.pending >= self.options.branch_patience {
            self.pending = 0;
            return Some((nearest, true));
        }
        Some((mine, false))
    }

    /// A tick without a usable target (a dropped packet, a bad row of a file): the last
    /// command again, at rest, with the reason in the status.
    pub fn hold(&mut self, arm: &Arm, reason: HoldReason) -> TrackStep {
        self.velocity = Joints::zeros();
        TrackStep {
            q: self.q,
            goal: self.q,
            status: TrackStatus {
                state: TrackState::Held,
                projected: 0.0,
                clamped: 0.0,
                at_limits: JointSet::EMPTY,
                rate_limited: false,
                branch_changed: false,
                branch: self.branch,
                position_error: f64::NAN,
                rotation_error: f64::NAN,
                held: Some(reason),
            },
        }
        .with_arm(arm)
    }
}

impl TrackStep {
    /// Joints held at a limit by the command itself are reported too.
    fn with_arm(mut self, arm: &Arm) -> TrackStep {
        let (_, at) = clamp_to_limits(arm, &self.q);
        self.status.at_limits = at;
        self
    }
}

fn invalid_target(e: &IkError) -> HoldReason {
    HoldReason::InvalidTarget {
        reason: e.to_string(),
    }
}

fn check_start(q: &Joints) -> Result<(), ModelError> {
    check_current(q).map_err(|e| match e {
        IkError::InvalidCurrent { joint, value, max } => ModelError::NotFinite {
            field: format!("start[{joint}]"),
            value,
            max,
        },
        other => ModelError::NotFinite {
            field: other.to_string(),
            value: f64::NAN,
            max: crate::arm::MAX_JOINT_MAGNITUDE,
        },
    })
}

/// The branch of configuration `q`: that of the candidate of its own pose nearest it.
fn branch_of(arm: &Arm, q: &Joints) -> Branch {
    let all = arm.closed_form(&arm.fk_dh_frame(q), q, Mode::Classify, Seeding::Exact, None);
    all.candidates
        .iter()
        .filter_map(|c| {
            let cq = continuous(arm, &c.q?, q);
            Some(((cq - q).amax(), c.branch))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(Branch::of_index(0), |(_, b)| b)
}

/// The status of a goal: its errors by the arm's FK, and its state.
fn status_of(
    arm: &Arm,
    target: &IsometryMatrix3<f64>,
    offer: &Offer,
    angle: f64,
    position_only: bool,
) -> TrackStatus {
    let (position_error, rotation_error) = errors(arm, target, &arm.fk_frame(&offer.q));
    let tolerance = if arm.refined().is_some() {
        REFINED_TOLERANCE
    } else {
        POSITION_TOLERANCE
    };
    let exact = position_error <= tolerance
        && (position_only || rotation_error <= tolerance.max(ROTATION_TOLERANCE));
    let state = if offer.clamped > 0.0 {
        TrackState::Clamped
    } else if !offer.at_limits.is_empty() {
        TrackState::AtLimit
    } else if exact {
        TrackState::Exact
    } else {
        TrackState::Projected
    };
    TrackStatus {
        state,
        projected: if state == TrackState::Projected {
            rotation_error.max(angle)
        } else {
            angle
        },
        clamped: offer.clamped,
        at_limits: offer.at_limits,
        rate_limited: false,
        branch_changed: false,
        branch: offer.branch,
        position_error,
        rotation_error: if position_only { 0.0 } else { rotation_error },
        held: None,
    }
}

/// Distance (m) and angle (rad) from tool pose `b` to `a`; for a symmetric tool, a half turn
/// of roll is the same grasp.
fn errors(arm: &Arm, a: &IsometryMatrix3<f64>, b: &IsometryMatrix3<f64>) -> (f64, f64) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let angle = rotation_angle(a.rotation.matrix(), b.rotation.matrix());
    if !arm.spec().symmetric_tool {
        return (dp, angle);
    }
    // The roll axis is the flange's z; in the tool frame, the tool's rotation undone.
    let axis = match &arm.flange_from_tool {
        Some(t) => t.rotation.inverse() * Vector3::z_axis(),
        None => Vector3::z_axis(),
    };
    let flipped = b.rotation * Rotation3::from_axis_angle(&axis, std::f64::consts::PI);
    (
        dp,
        angle.min(rotation_angle(a.rotation.matrix(), flipped.matrix())),
    )
}
