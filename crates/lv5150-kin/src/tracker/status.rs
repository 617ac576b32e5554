//! What one tick of a [`Tracker`](super::Tracker) did, and why.

use std::fmt;

use crate::arm::Joints;
use crate::vocabulary::Branch;
use crate::vocabulary::JointSet;

/// The one word for a tick, the most important thing that happened first: a loop logs a
/// change of state, not every tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum TrackState {
    /// The goal reaches the target exactly.
    Exact,
    /// The goal reaches the target's position exactly, with the orientation turned to the
    /// nearest one the arm can take there ([`TrackStatus::projected`] says by how much).
    Projected,
    /// The target was out of reach: the goal is the nearest point of the current branch's
    /// workspace at the target's pitch ([`TrackStatus::clamped`] says how far).
    Clamped,
    /// The target needs joints beyond their limits on this branch: those joints are held at
    /// their limits ([`TrackStatus::at_limits`]) and the others get as close as they can.
    AtLimit,
    /// No new goal: the last command is held ([`TrackStatus::held`] says why).
    Held,
}

impl TrackState {
    /// A short name: `exact`, `projected`, `clamped`, `at_limit`, `held`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            TrackState::Exact => "exact",
            TrackState::Projected => "projected",
            TrackState::Clamped => "clamped",
            TrackState::AtLimit => "at_limit",
            TrackState::Held => "held",
        }
    }
}

impl fmt::Display for TrackState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a tick held the last command.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum HoldReason {
    /// The target is not a finite rigid transform (the door's message).
    InvalidTarget {
        /// What is wrong with it.
        reason: String,
    },
    /// The time step is not a finite positive number (s).
    InvalidStep {
        /// The value given.
        dt: f64,
    },
    /// No branch gives a configuration for this target (a degenerate pose of a refined
    /// file's chain).
    NoSolution,
}

impl fmt::Display for HoldReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HoldReason::InvalidTarget { reason } => write!(f, "invalid target: {reason}"),
            HoldReason::InvalidStep { dt } => {
                write!(f, "invalid time step: dt = {dt} s, must be finite and > 0")
            }
            HoldReason::NoSolution => f.write_str("no configuration for this target"),
        }
    }
}

/// What one tick did: the state, and each adjustment with its size.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackStatus {
    /// The tick in one word.
    pub state: TrackState,
    /// The angle the target's orientation was turned by to one the arm can take (rad).
    pub projected: f64,
    /// How far the target's position was moved onto the reachable workspace (m).
    pub clamped: f64,
    /// The joints held at a limit.
    pub at_limits: JointSet,
    /// The speed (or acceleration) limit shortened this tick's step: the command is on its
    /// way to the goal, not at it.
    pub rate_limited: bool,
    /// The tracker moved to another branch this tick (or unwound a joint by a turn).
    pub branch_changed: bool,
    /// The branch the tracker is on (the wrist sign follows the target's approach).
    pub branch: Branch,
    /// Distance (m) and angle (rad) from the goal's tool pose (by the arm's FK) to the target.
    pub position_error: f64,
    /// See `position_error`.
    pub rotation_error: f64,
    /// Why the last command was held, for [`TrackState::Held`].
    pub held: Option<HoldReason>,
}

impl fmt::Display for TrackStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.state)?;
        if let Some(h) = &self.held {
            write!(f, " ({h})")?;
        }
        if self.clamped > 0.0 {
            write!(f, ", clamped by {:.1} mm", self.clamped * 1e3)?;
        }
        if self.projected > 0.0 {
            write!(
                f,
                ", orientation turned by {:.2}°",
                self.projected.to_degrees()
            )?;
        }
        if !self.at_limits.is_empty() {
            let names: Vec<String> = self
                .at_limits
                .iter()
                .map(|i| format!("q{}", i + 1))
                .collect();
            write!(f, ", at limit: {}", names.join(" "))?;
        }
        if self.rate_limited {
            f.write_str(", rate limited")?;
        }
        if self.branch_changed {
            f.write_str(", branch changed")?;
        }
        Ok(())
    }
}

/// One tick's result: the joint command and what it took.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackStep {
    /// The joint command (rad): at most one rate-limited step from the last.
    pub q: Joints,
    /// The configuration the tracker is heading for (rad); `q` once the rate limit no longer
    /// binds.
    pub goal: Joints,
    /// What happened.
    pub status: TrackStatus,
}
