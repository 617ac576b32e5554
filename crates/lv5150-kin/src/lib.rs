#![doc = include_str!("../README.md")]

mod arm;
mod batch;
mod chain;
#[cfg(feature = "collision")]
mod collision;
pub mod dynamics;
mod error;
mod fk;
mod ik;
pub mod interrupt;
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

pub use arm::{
    Arm, ArmSpec, DhParams, Direction, Joint, JointSet, MAX_JOINT_MAGNITUDE, MAX_LENGTH,
    MAX_WEIGHT, MIN_LINK, MotionLimits, joints_from_deg, joints_to_deg,
};
pub use batch::{BATCH_CHUNK, JOINTS_LEN, POSE_LEN, SimdLevel, force_baseline_simd, simd_level};
pub use chain::{ChainFit, SerialChain, UrdfFit};
#[cfg(feature = "collision")]
pub use collision::{
    CollisionModel, CollisionReport, CollisionSpec, HULL_DIRECTIONS, HULL_POINT_BUDGET, LinkShape,
    MAX_MESH_BYTES, MAX_MESH_TRIANGLES, MAX_SHAPES, Obstacle, PairSet, Shape, hull_support_points,
    stl_points,
};
pub use dynamics::{Dynamics, Payload, RigidBody};
pub use error::{IkError, LimitViolation, ModelError, PlanError, UrdfError, decimals_apart};
pub use fk::{LinkFrames, reference};
pub use ik::{
    Branch, Candidate, CandidateStatus, Candidates, CollidingPair, Elbow, IkOptions,
    LIMIT_CLAMP_TOLERANCE, LIMIT_TOLERANCE, PLANE_TOLERANCE, POSITION_TOLERANCE, REFINED_TOLERANCE,
    ROTATION_TOLERANCE, Shoulder, Sign, Solution,
};
pub use pose::{MAX_COORDINATE, ORTHONORMAL_TOLERANCE, Target, Xyzpr};
pub use reach::{MAX_PITCHES, MAX_VOXELS, ReachGrid, ReachabilityMap};
pub use tracker::{HoldReason, TrackState, TrackStatus, TrackStep, Tracker, TrackerOptions};
pub use trajectory::{
    COLLISION_STEP_RAD, CartesianOptions, MAX_SAMPLES, Profile, Sample, Trajectory,
};

/// Joint values of the five joints, base to wrist roll (rad).
pub type Joints = nalgebra::Vector5<f64>;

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
