//! The nearest reachable pose of a 5-DOF arm, and its task space: position, pitch, roll.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};

use super::{POSITION_TOLERANCE, Solution, check_current};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::IkError;
use crate::fk::{Trig, flange_from_trig, to_isometry};
use crate::math::len2;
use crate::pose::Xyzpr;
use crate::pose::{Target, pitch_roll_of_rotation, rotation_from_pitch_roll};

impl Arm {
    /// The closest pose this arm can reach exactly, and the angle (rad) the orientation was
    /// turned by: the smallest rotation about the tool point that brings the approach vector
    /// into the vertical plane through the base axis and the tool point. The position is kept.
    ///
    /// ```
    /// use lv5150_kin::Arm;
    /// use nalgebra::{Isometry3, Vector3};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// // A pose at +y with the approach tilted sideways: not reachable by a 5-DOF arm.
    /// let wanted = Isometry3::new(Vector3::new(0.0, 0.3, 0.2), Vector3::new(0.0, 2.5, 0.3));
    /// assert!(arm.ik(&wanted, &arm.home()).is_err());
    /// let (reachable, moved) = arm.nearest_reachable(&wanted)?;
    /// assert!(moved > 0.0);
    /// assert!(arm.ik(&reachable, &arm.home()).is_ok());
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] for a target that is not a finite rigid transform.
    pub fn nearest_reachable(
        &self,
        target: &impl Target,
    ) -> Result<(Isometry3<f64>, f64), IkError> {
        let t = target.to_frame()?;
        let (reachable, angle) = self.nearest_reachable_any(&t, &self.home());
        Ok((to_isometry(&reachable), angle))
    }

    /// The family model's nearest reachable pose (the approach turned into the plane).
    pub(crate) fn nearest_reachable_dh(
        &self,
        target: &IsometryMatrix3<f64>,
    ) -> (IsometryMatrix3<f64>, f64) {
        let f = self.flange_in_base(target);
        let p = f.translation.vector;
        let ph = len2(p.x, p.y);
        if ph <= POSITION_TOLERANCE {
            return (*target, 0.0);
        }
        self.approach_into_plane(target, p.y.atan2(p.x))
    }

    /// The target with its approach turned, about the tool point, into the vertical plane
    /// through the base axis at azimuth `facing` (DH base frame), and the angle turned.
    pub(crate) fn approach_into_plane(
        &self,
        target: &IsometryMatrix3<f64>,
        facing: f64,
    ) -> (IsometryMatrix3<f64>, f64) {
        let f = self.flange_in_base(target);
        let p = f.translation.vector;
        let a = f.rotation.matrix().column(2).into_owned();
        let (s, c) = libm::sincos(facing);
        let normal = Vector3::new(-s, c, 0.0);
        let off = a.dot(&normal);
        let mut projected = a - normal * off;
        if projected.norm() < 1e-12 {
            // Approach perpendicular to the plane: turn it outward, away from the base axis.
            projected = Vector3::new(c, s, 0.0);
        }
        // The rotation about a × projected, with an angle exact for tiny tilts (nalgebra's
        // `rotation_between` uses acos, which rounds tilts below ~1e-8 rad to zero).
        let axis = a.cross(&projected);
        let angle = axis.norm().atan2(a.dot(&projected));
        let fix = match nalgebra::Unit::try_new(axis, 0.0) {
            Some(axis) => Rotation3::from_axis_angle(&axis, angle),
            None => Rotation3::identity(),
        };
        let flange = IsometryMatrix3::from_parts(Translation3::from(p), fix * f.rotation);
        let reachable = self.at_tool(self.in_root(flange));
        (reachable, angle)
    }

    /// [`Arm::ik`] on [`Arm::nearest_reachable`] of the target: for poses a 6-DOF program
    /// produced. Returns the solution, the pose it reaches, and the angle the orientation
    /// was turned by (rad).
    ///
    /// # Errors
    /// As [`Arm::ik`], except [`IkError::OrientationUnreachable`].
    pub fn ik_nearest(
        &self,
        target: &impl Target,
        current: &Joints,
    ) -> Result<(Solution, Isometry3<f64>, f64), IkError> {
        let t = target.to_frame()?;
        check_current(current)?;
        self.ik_nearest_frame(&t, current)
    }

    /// The tool pose (`base_from_tool`) of a task-space pose. When the tool point is on the
    /// base axis the plane is that of `current`'s θ1. For an arm loaded from a URDF the roll
    /// is measured from the file's zero pose ([`Arm::roll_zero`]).
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] / [`IkError::InvalidCurrent`] for values that are not finite.
    pub fn pose_from_xyzpr(
        &self,
        xyzpr: &Xyzpr,
        current: &Joints,
    ) -> Result<Isometry3<f64>, IkError> {
        Ok(to_isometry(&self.frame_from_xyzpr(xyzpr, current)?))
    }

    pub(crate) fn frame_from_xyzpr(
        &self,
        xyzpr: &Xyzpr,
        current: &Joints,
    ) -> Result<IsometryMatrix3<f64>, IkError> {
        xyzpr.validate()?;
        check_current(current)?;
        let p_root = xyzpr.position;
        let tool_point = match &self.root_from_base {
            Some(m) => m.inverse_transform_point(&p_root.into()).coords,
            None => p_root,
        };
        // The position is the tool point's; the plane is the flange's. With a tool point off
        // the roll axis the two differ, so the flange is found by a few fixed-point steps
        // (the offset is small against the distance from the base axis).
        let t = self
            .flange_from_tool
            .map_or_else(Vector3::zeros, |t| t.translation.vector);
        let facing = |f: &Vector3<f64>| {
            let ph = len2(f.x, f.y);
            if ph > POSITION_TOLERANCE {
                (f.x / ph, f.y / ph)
            } else {
                let (s, c) = self.thetas(current)[0].sin_cos();
                (c, s)
            }
        };
        let mut p = tool_point;
        let mut r = Matrix3::identity();
        let roll = xyzpr.roll + self.roll_zero();
        for _ in 0..if t == Vector3::zeros() { 1 } else { 6 } {
            let (c1, s1) = facing(&p);
            r = rotation_from_pitch_roll(c1, s1, xyzpr.pitch, roll);
            p = tool_point - r * t;
        }
        let flange =
            IsometryMatrix3::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(r));
        Ok(self.at_tool(self.in_root(flange)))
    }

    /// Inverse kinematics of a task-space pose (position, pitch, roll), the way Lab-Volt
    /// users command the arm.
    ///
    /// ```
    /// use lv5150_kin::{Arm, Xyzpr};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// // 250 mm forward, 100 mm above the table, gripper pointing down.
    /// let target = Xyzpr::from_mm_deg([250.0, 0.0, 100.0], -90.0, 0.0);
    /// let solution = arm.ik_xyzpr(&target, &arm.home())?;
    /// let reached = arm.fk_xyzpr(&solution.q);
    /// assert!((reached.position - target.position).norm() < 1e-12);
    /// assert!((reached.pitch - target.pitch).abs() < 1e-12);
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Arm::ik`].
    pub fn ik_xyzpr(&self, xyzpr: &Xyzpr, current: &Joints) -> Result<Solution, IkError> {
        self.ik_xyzpr_any(xyzpr, current)
    }

    /// The task-space pose (position, pitch, roll) of joint values `q`. When the tool point is
    /// on the base axis the plane is that of θ1. Pitch is the approach's angle above the
    /// horizontal; roll the turn about the approach, measured for an arm loaded from a URDF
    /// from the file's zero pose ([`Arm::roll_zero`]), so that the file's zero pose reads
    /// roll 0, and within [−π, π].
    #[must_use]
    pub fn fk_xyzpr(&self, q: &Joints) -> Xyzpr {
        let th = self.thetas(q);
        let (r, p) = if self.refined().is_some() {
            let f = self.flange_in_base(&self.fk_frame(q));
            (*f.rotation.matrix(), f.translation.vector)
        } else {
            flange_from_trig(self, &Trig::from_thetas(&th))
        };
        let ph = len2(p.x, p.y);
        let (c1, s1) = if ph > POSITION_TOLERANCE {
            (p.x / ph, p.y / ph)
        } else {
            let (s, c) = th[0].sin_cos();
            (c, s)
        };
        let (pitch, roll) = pitch_roll_of_rotation(&r, c1, s1);
        let zero = self.roll_zero();
        let roll = if zero == 0.0 {
            roll
        } else {
            // Within [−π, π], measured from the file's zero pose.
            let d = roll - zero;
            d - TAU * (d / TAU).round()
        };
        let tool_point = match &self.flange_from_tool {
            Some(t) => p + r * t.translation.vector,
            None => p,
        };
        let position = match &self.root_from_base {
            Some(m) => m.transform_point(&tool_point.into()).coords,
            None => tool_point,
        };
        Xyzpr {
            position,
            pitch,
            roll,
        }
    }
}
