//! [`ModelError`]: why an arm description was refused.

use super::{Q, Sig, UrdfError, rad_outside};

/// Why an arm model (its DH lengths, joints, transforms, or a file describing it) was refused.
///
/// ```
/// use lv5150_kin::{Arm, ModelError};
///
/// let mut spec = Arm::lab_volt_5150().spec().clone();
/// spec.joints[2].lower = 1.0;
/// spec.joints[2].upper = -1.0;
/// let err = Arm::new(spec).unwrap_err();
/// assert!(matches!(err, ModelError::InvalidLimits { joint: 2, .. }));
/// assert!(err.to_string().contains("elbow"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter is NaN or infinite, or larger than the model allows.
    #[error("{field} must be a finite number of at most {max:e} in magnitude, got {}", Sig(*value))]
    NotFinite {
        /// The parameter, e.g. `dh.a2` or `joints[3].offset`.
        field: String,
        /// The value given.
        value: f64,
        /// The largest magnitude accepted.
        max: f64,
    },
    /// A length or a motion limit that must be positive is zero, negative, or (for `a2`,
    /// `a3`) shorter than [`crate::limits::MIN_LINK`].
    #[error("{field} must be positive (a2 and a3 at least a micron), got {value:e}")]
    NonPositiveLength {
        /// The parameter, e.g. `dh.a3`.
        field: String,
        /// The value given (m).
        value: f64,
    },
    /// A joint's limits are not an interval `lower < upper`.
    #[error(
        "{q} ({name}): limits must satisfy lower < upper, got [{lower}, {upper}] rad", q = Q(*.joint)
    )]
    InvalidLimits {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Name of the joint.
        name: String,
        /// Lower limit given (rad).
        lower: f64,
        /// Upper limit given (rad).
        upper: f64,
    },
    /// A joint's displacement weight is negative, not finite, or above [`crate::limits::MAX_WEIGHT`].
    #[error(
        "{q} ({name}): the displacement weight must be from 0 to 1e6, got {value:e}", q = Q(*.joint)
    )]
    InvalidWeight {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Name of the joint.
        name: String,
        /// The weight given.
        value: f64,
    },
    /// The home configuration lies outside the joint limits.
    #[error(
        "{q} ({name}): home value {}", rad_outside(*value, *lower, *upper, 4), q = Q(*.joint)
    )]
    HomeOutsideLimits {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Name of the joint.
        name: String,
        /// Home value (rad).
        value: f64,
        /// Lower limit (rad).
        lower: f64,
        /// Upper limit (rad).
        upper: f64,
    },
    /// A fixed transform (mount or tool) is not a proper rigid transform.
    #[error("the {which} transform is invalid: {reason}")]
    InvalidTransform {
        /// `mount` or `tool`.
        which: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A joint name is empty.
    #[error(
        "{q} has an empty name", q = Q(*.joint)
    )]
    EmptyJointName {
        /// Index of the joint, 0 to 4.
        joint: usize,
    },
    /// A collision shape or obstacle is not usable.
    #[error("collision body {body:?}: {reason}")]
    InvalidCollisionShape {
        /// The link or obstacle.
        body: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A URDF was refused: the file (or `the URDF text`), and what is wrong in it.
    #[error("{file}: {error}")]
    Urdf {
        /// The file (or `the URDF text`).
        file: String,
        /// What is wrong with it.
        error: UrdfError,
    },
    /// A caller's buffer of a batch call has the wrong length.
    #[error("{buffer} has {len} values, expected {expected}")]
    BufferLength {
        /// The buffer, e.g. `q_out`.
        buffer: &'static str,
        /// Its length.
        len: usize,
        /// The length the call needs.
        expected: usize,
    },
    /// A voxel grid (of a reachability map) that cannot be computed.
    #[error("invalid voxel grid: {reason}")]
    InvalidGrid {
        /// What is wrong, with the values.
        reason: String,
    },
    /// A rigid body given in code (a payload, a body of a dynamics model) is not physical.
    #[error("{what} is refused: {condition}")]
    BadInertia {
        /// What it is, e.g. `payload`.
        what: String,
        /// The condition it fails.
        condition: String,
    },
    /// A mesh file (STL, Collada, OBJ) cannot be read or is outside the bounds of
    /// [`crate::mesh_file`].
    #[error("mesh {file}: {reason}")]
    MeshFile {
        /// The file (or the name it was given).
        file: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A torque of [`crate::Dynamics::try_inverse_dynamics`] is not finite: the inputs are
    /// so large that their products overflow (velocities of about 1e154 rad/s square to
    /// infinity).
    #[error(
        "inverse dynamics: the torque of {q} is {} (not finite): the largest input, {input}, is too large", Sig(*value), q = Q(*.joint)
    )]
    TorqueNotFinite {
        /// Index of the joint whose torque is not finite, 0 to 4.
        joint: usize,
        /// The torque (NaN or infinite).
        value: f64,
        /// The input of largest magnitude, e.g. `q̇3 = 1e200 rad/s`.
        input: String,
    },
    /// A result too large for the memory the allocator can give (a reachability block of
    /// [`crate::limits::MAX_VOXELS`] voxels needs 4 GiB): what it is, how many values and bytes.
    #[error(
        "{what} of {count} values ({bytes} bytes) cannot be allocated: split it into smaller blocks"
    )]
    OutOfMemory {
        /// What was to be allocated, e.g. `reachability block`.
        what: &'static str,
        /// How many values.
        count: usize,
        /// How many bytes they take (`u64::MAX` when that overflows).
        bytes: u64,
    },
    /// The hook of [`crate::interrupt::with_interrupt`] asked to stop (Ctrl-C from Python)
    /// while the model was being built.
    #[error("building the model was interrupted")]
    Interrupted,
}

/// What a URDF error says before the file is known: the loader's stages report errors
/// without the file's name, and the entry points attach it once ([`ModelError::in_file`]).
impl From<UrdfError> for ModelError {
    fn from(error: UrdfError) -> Self {
        ModelError::Urdf {
            file: UrdfError::TEXT.to_owned(),
            error,
        }
    }
}

impl ModelError {
    /// The same error with `file` as the URDF it is about (other errors are unchanged).
    #[must_use]
    pub fn in_file(self, file: &str) -> ModelError {
        match self {
            ModelError::Urdf { error, .. } => ModelError::Urdf {
                file: file.to_owned(),
                error,
            },
            other => other,
        }
    }
}
