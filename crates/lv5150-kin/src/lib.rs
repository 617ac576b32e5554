#![doc = include_str!("../README.md")]

mod arm;
pub mod batch;
mod chain;
#[cfg(feature = "collision")]
mod collision;
mod dynamics;
mod error;
mod fk;
pub mod format;
mod ik;
pub mod interrupt;
mod math;
#[cfg(any(feature = "urdf", feature = "collision"))]
pub mod mesh_file;
#[cfg(feature = "mjcf")]
pub mod mjcf;
pub mod paper;
mod pose;
mod reach;
mod tracker;
mod trajectory;
#[cfg(feature = "urdf")]
pub mod urdf;
mod vocabulary;

pub use arm::{
    Arm, ArmSpec, DhParams, Direction, Joint, Joints, MotionLimits, joints_from_deg, joints_to_deg,
};
pub use chain::{ChainFit, SerialChain, UrdfFit};
#[cfg(feature = "collision")]
pub use collision::{
    CollisionModel, CollisionReport, CollisionSpec, LinkShape, Obstacle, PairSet, Shape,
    hull_support_points, stl_points,
};
pub use dynamics::{Dynamics, Inertial, LAB_VOLT_MASS_SOURCES, Payload, RigidBody};
pub use error::{IkError, LimitViolation, ModelError, PlanError, UrdfError, decimals_apart};
pub use fk::{LinkFrames, reference};
pub use ik::{Candidate, CandidateStatus, Candidates, IkOptions, Solution};
pub use pose::{Target, Xyzpr};
pub use reach::{ReachGrid, ReachabilityMap};
pub use tracker::{HoldReason, TrackState, TrackStatus, TrackStep, Tracker, TrackerOptions};
pub use trajectory::{CartesianOptions, EffortViolation, Profile, Sample, Trajectory};
pub use vocabulary::{Branch, CollidingPair, Elbow, JointSet, Shoulder, Sign};

/// The bounds the crate checks its input against and the tolerances of its answers, one
/// module to find them in.
pub mod limits {
    pub use crate::arm::{LIMIT_TOLERANCE, MAX_JOINT_MAGNITUDE, MAX_LENGTH, MAX_WEIGHT, MIN_LINK};
    #[cfg(feature = "collision")]
    pub use crate::collision::{HULL_DIRECTIONS, HULL_POINT_BUDGET, MAX_SHAPES};
    pub use crate::dynamics::{MAX_MASS, STANDARD_GRAVITY, TRIANGLE_TOLERANCE};
    pub use crate::ik::{
        LIMIT_CLAMP_TOLERANCE, PLANE_TOLERANCE, POSITION_TOLERANCE, REFINED_TOLERANCE,
        ROTATION_TOLERANCE,
    };
    pub use crate::pose::{MAX_COORDINATE, ORTHONORMAL_TOLERANCE};
    pub use crate::reach::{MAX_PITCHES, MAX_VOXELS};
    pub use crate::trajectory::{COLLISION_STEP_RAD, MAX_SAMPLES};
}

/// The Rust examples of the workspace's README, run as doctests so it stays true (inside the
/// repository only: `build.rs`).
#[cfg(all(doctest, lv5150_repo_docs))]
#[doc = include_str!("../../../README.md")]
pub struct WorkspaceReadme;

/// The Rust examples of the URDF guide, compiled as doctests.
#[cfg(all(doctest, lv5150_repo_docs, feature = "urdf"))]
#[doc = include_str!("../../../docs/urdf.md")]
pub struct UrdfGuide;

/// The Rust examples of the core crate's guide, run as doctests.
#[cfg(all(doctest, lv5150_repo_docs))]
#[doc = include_str!("../../../docs/rust.md")]
pub struct RustGuide;
