//! Target poses: validation of what a user passes in, and the 5-DOF task space
//! (position, pitch, roll) that Lab-Volt users command in.

use nalgebra::{
    Isometry3, IsometryMatrix3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3,
};

use crate::error::IkError;

/// Largest deviation from orthonormality accepted in a rotation given as a matrix:
/// `max |RᵀR − I|` elementwise. Within it the rotation is projected onto the nearest proper
/// rotation; beyond it the pose is refused with [`IkError::InvalidPose`]. 1e-5 accepts a
/// rotation written with six decimals (each element off by up to 5e-7) or cast to float32.
pub const ORTHONORMAL_TOLERANCE: f64 = 1e-5;

/// Largest magnitude of a target coordinate (m): far beyond any arm, small enough that no
/// intermediate value of the solver overflows.
pub const MAX_COORDINATE: f64 = 1e6;

/// Something that can be a target pose (`base_from_tool`): an [`Isometry3`], an
/// [`IsometryMatrix3`], or a homogeneous [`Matrix4`]. Validation happens here, so the solver
/// sees only finite, proper rigid transforms.
pub trait Target {
    /// The pose as a validated rotation-matrix isometry.
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] when a value is not finite, the last row of a matrix is not
    /// `(0, 0, 0, 1)`, or the rotation is not orthonormal with determinant +1 (within
    /// [`ORTHONORMAL_TOLERANCE`]).
    fn to_frame(&self) -> Result<IsometryMatrix3<f64>, IkError>;
}

pub(crate) fn check_position(p: &Vector3<f64>) -> Result<(), IkError> {
    for (i, v) in p.iter().enumerate() {
        if !v.is_finite() || v.abs() > MAX_COORDINATE {
            return Err(IkError::InvalidPose {
                reason: format!(
                    "position[{i}] = {v} is not finite or exceeds {MAX_COORDINATE:e} m"
                ),
            });
        }
    }
    Ok(())
}

/// Checks a rotation matrix and, when it is orthonormal only within the tolerance, returns
/// the nearest proper rotation.
pub(crate) fn checked_rotation(r: &Matrix3<f64>) -> Result<Rotation3<f64>, IkError> {
    if let Some((i, v)) = r.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(IkError::InvalidPose {
            reason: format!("rotation element ({}, {}) is {v}", i % 3, i / 3),
        });
    }
    let err = (r.transpose() * r - Matrix3::identity()).amax();
    if err > ORTHONORMAL_TOLERANCE {
        return Err(IkError::InvalidPose {
            reason: format!(
                "rotation is not orthonormal: max |RᵀR − I| = {err:.3e} > {ORTHONORMAL_TOLERANCE:e}"
            ),
        });
    }
    let det = r.determinant();
    if det <= 0.0 {
        return Err(IkError::InvalidPose {
            reason: format!("rotation has determinant {det:.6} (a reflection, not a rotation)"),
        });
    }
    if err <= 4.0 * f64::EPSILON {
        Ok(Rotation3::from_matrix_unchecked(*r))
    } else {
        // Nearest rotation in the Frobenius sense, through a quaternion.
        let q = UnitQuaternion::from_matrix_eps(r, f64::EPSILON, 64, UnitQuaternion::identity());
        Ok(q.to_rotation_matrix())
    }
}

impl Target for IsometryMatrix3<f64> {
    fn to_frame(&self) -> Result<IsometryMatrix3<f64>, IkError> {
        check_position(&self.translation.vector)?;
        let r = checked_rotation(self.rotation.matrix())?;
        Ok(IsometryMatrix3::from_parts(self.translation, r))
    }
}

impl Target for Isometry3<f64> {
    fn to_frame(&self) -> Result<IsometryMatrix3<f64>, IkError> {
        check_position(&self.translation.vector)?;
        let q = self.rotation.quaternion();
        let norm = q.norm();
        if !norm.is_finite() || (norm - 1.0).abs() > ORTHONORMAL_TOLERANCE {
            return Err(IkError::InvalidPose {
                reason: format!("rotation quaternion has norm {norm}, not 1"),
            });
        }
        let unit = UnitQuaternion::new_normalize(*q);
        Ok(IsometryMatrix3::from_parts(
            self.translation,
            unit.to_rotation_matrix(),
        ))
    }
}

impl Target for Matrix4<f64> {
    fn to_frame(&self) -> Result<IsometryMatrix3<f64>, IkError> {
        let last = self.fixed_view::<1, 4>(3, 0);
        let expected = [0.0, 0.0, 0.0, 1.0];
        for (j, (v, e)) in last.iter().zip(expected).enumerate() {
            if !(v.is_finite() && (v - e).abs() <= ORTHONORMAL_TOLERANCE) {
                return Err(IkError::InvalidPose {
                    reason: format!(
                        "element (3, {j}) of the homogeneous matrix is {v}, expected {e}"
                    ),
                });
            }
        }
        let p: Vector3<f64> = self.fixed_view::<3, 1>(0, 3).into_owned();
        check_position(&p)?;
        let r = checked_rotation(&self.fixed_view::<3, 3>(0, 0).into_owned())?;
        Ok(IsometryMatrix3::from_parts(Translation3::from(p), r))
    }
}

impl<T: Target + ?Sized> Target for &T {
    fn to_frame(&self) -> Result<IsometryMatrix3<f64>, IkError> {
        (**self).to_frame()
    }
}

/// A pose in the 5-DOF task space: the tool point, the pitch of the approach vector and the
/// roll about it. This is what a Lab-Volt user commands.
///
/// - `position`: the tool point (the tool frame's origin: DH frame 5's for the Lab-Volt,
///   the tool link's for a URDF arm) in the root frame (m).
/// - `pitch`: the angle of the approach vector (DH frame 5's z axis) above the horizontal, in
///   the arm's vertical plane, positive up: `−π/2` points straight down, `0` straight out
///   from the base axis, beyond `±π/2` back over the arm (rad).
/// - `roll`: rotation about the approach vector (rad); for the Lab-Volt it equals θ5 when the
///   arm faces the target.
///
/// The plane is the vertical plane through the base axis and the flange (on the roll axis;
/// for a tool point off that axis, a little beside the tool point); "horizontal" and
/// "vertical" are those of the arm's base frame (its mount), not of the root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Xyzpr {
    /// Tool point in the root frame (m).
    pub position: Vector3<f64>,
    /// Approach angle above the horizontal (rad).
    pub pitch: f64,
    /// Roll about the approach vector (rad).
    pub roll: f64,
}

impl Xyzpr {
    /// A task-space pose (SI units).
    #[must_use]
    pub fn new(position: Vector3<f64>, pitch: f64, roll: f64) -> Self {
        Xyzpr {
            position,
            pitch,
            roll,
        }
    }

    /// From the units a person reads: millimetres and degrees.
    #[must_use]
    pub fn from_mm_deg(xyz_mm: [f64; 3], pitch_deg: f64, roll_deg: f64) -> Self {
        Xyzpr {
            position: Vector3::from(xyz_mm) * 1e-3,
            pitch: pitch_deg.to_radians(),
            roll: roll_deg.to_radians(),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), IkError> {
        check_position(&self.position)?;
        for (name, v) in [("pitch", self.pitch), ("roll", self.roll)] {
            if !v.is_finite() || v.abs() > crate::arm::MAX_JOINT_MAGNITUDE {
                return Err(IkError::InvalidPose {
                    reason: format!("{name} = {v} rad is not finite or absurdly large"),
                });
            }
        }
        Ok(())
    }
}

/// The rotation (columns n, o, a) of a tool with approach pitch `pitch` and roll `roll` in the
/// vertical plane with horizontal direction `(c1, s1)`.
pub(crate) fn rotation_from_pitch_roll(c1: f64, s1: f64, pitch: f64, roll: f64) -> Matrix3<f64> {
    let (sp, cp) = pitch.sin_cos();
    let (sr, cr) = roll.sin_cos();
    // x4 = (−c1 sinP, −s1 sinP, cosP), y4 = (s1, −c1, 0), a = (c1 cosP, s1 cosP, sinP).
    let x4 = Vector3::new(-c1 * sp, -s1 * sp, cp);
    let y4 = Vector3::new(s1, -c1, 0.0);
    let a = Vector3::new(c1 * cp, s1 * cp, sp);
    let n = x4 * cr + y4 * sr;
    let o = y4 * cr - x4 * sr;
    Matrix3::from_columns(&[n, o, a])
}

/// Pitch and roll of rotation `r` in the vertical plane with horizontal direction `(c1, s1)`.
pub(crate) fn pitch_roll_of_rotation(r: &Matrix3<f64>, c1: f64, s1: f64) -> (f64, f64) {
    let n = r.column(0);
    let a = r.column(2);
    let pitch = a.z.atan2(a.x * c1 + a.y * s1);
    let (sp, cp) = pitch.sin_cos();
    let x4 = Vector3::new(-c1 * sp, -s1 * sp, cp);
    let y4 = Vector3::new(s1, -c1, 0.0);
    let roll = n.dot(&y4).atan2(n.dot(&x4));
    (pitch, roll)
}
