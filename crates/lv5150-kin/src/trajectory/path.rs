//! Paths of tool poses parametrised by arc length: a straight line, a circular arc, and
//! task-space waypoints.

use std::f64::consts::PI;

use nalgebra::{IsometryMatrix3, Translation3, UnitQuaternion, Vector3};

use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::PlanError;
use crate::pose::Xyzpr;

/// A path of tool poses parametrised by arc length `u ∈ [0, length]`.
pub(super) trait Path {
    fn length(&self) -> f64;
    fn pose(&self, u: f64) -> IsometryMatrix3<f64>;
}

pub(super) struct Line {
    from: IsometryMatrix3<f64>,
    to: IsometryMatrix3<f64>,
    q_from: UnitQuaternion<f64>,
    q_to: UnitQuaternion<f64>,
    length: f64,
}

/// Equivalent length of a pure rotation (m per rad), so that a move that only turns the tool
/// is timed and sampled too.
pub(super) const ROTATION_LENGTH_M_PER_RAD: f64 = 0.05;

impl Line {
    pub(super) fn new(from: IsometryMatrix3<f64>, to: IsometryMatrix3<f64>) -> Line {
        let q_from = UnitQuaternion::from_rotation_matrix(&from.rotation);
        let q_to = UnitQuaternion::from_rotation_matrix(&to.rotation);
        let d = (to.translation.vector - from.translation.vector).norm();
        let length = d.max(q_from.angle_to(&q_to) * ROTATION_LENGTH_M_PER_RAD);
        Line {
            from,
            to,
            q_from,
            q_to,
            length,
        }
    }
}

impl Path for Line {
    fn length(&self) -> f64 {
        self.length
    }
    fn pose(&self, u: f64) -> IsometryMatrix3<f64> {
        let s = if self.length > 0.0 {
            u / self.length
        } else {
            1.0
        };
        let p = self
            .from
            .translation
            .vector
            .lerp(&self.to.translation.vector, s);
        let r = self
            .q_from
            .try_slerp(&self.q_to, s, 1e-12)
            .unwrap_or(self.q_to);
        IsometryMatrix3::from_parts(Translation3::from(p), r.to_rotation_matrix())
    }
}

pub(super) struct Arc {
    center: Vector3<f64>,
    radius: f64,
    /// Unit vectors in the arc's plane: start direction and its perpendicular towards the via.
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    sweep: f64,
    q_from: UnitQuaternion<f64>,
    q_to: UnitQuaternion<f64>,
}

impl Arc {
    pub(super) fn new(
        from: &IsometryMatrix3<f64>,
        via: &Vector3<f64>,
        to: &IsometryMatrix3<f64>,
    ) -> Result<Arc, PlanError> {
        let (a, b, c) = (from.translation.vector, *via, to.translation.vector);
        let (ab, ac) = (b - a, c - a);
        let n = ab.cross(&ac);
        let n2 = n.norm_squared();
        let scale = ab.norm().max(ac.norm());
        if n2 <= (1e-9 * scale * scale).powi(2) || scale < 1e-9 {
            return Err(PlanError::DegenerateArc);
        }
        // Circumcentre of the triangle a, b, c.
        let center =
            a + (n.cross(&ab) * ac.norm_squared() + ac.cross(&n) * ab.norm_squared()) / (2.0 * n2);
        let radius = (a - center).norm();
        let e1 = (a - center) / radius;
        let normal = n / n2.sqrt();
        let e2 = normal.cross(&e1);
        let angle_of = |p: Vector3<f64>| {
            let d = p - center;
            let t = d.dot(&e2).atan2(d.dot(&e1));
            if t < 0.0 { t + 2.0 * PI } else { t }
        };
        let sweep = angle_of(c);
        Ok(Arc {
            center,
            radius,
            e1,
            e2,
            sweep,
            q_from: UnitQuaternion::from_rotation_matrix(&from.rotation),
            q_to: UnitQuaternion::from_rotation_matrix(&to.rotation),
        })
    }
}

impl Path for Arc {
    fn length(&self) -> f64 {
        self.radius * self.sweep
    }
    fn pose(&self, u: f64) -> IsometryMatrix3<f64> {
        let s = u / self.length();
        let (st, ct) = (self.sweep * s).sin_cos();
        let p = self.center + (self.e1 * ct + self.e2 * st) * self.radius;
        let r = self
            .q_from
            .try_slerp(&self.q_to, s, 1e-12)
            .unwrap_or(self.q_to);
        IsometryMatrix3::from_parts(Translation3::from(p), r.to_rotation_matrix())
    }
}

pub(super) struct Waypoints {
    /// Task-space poses, the start first.
    pub points: Vec<Xyzpr>,
    /// Cumulative length at each point (m).
    pub at: Vec<f64>,
    /// Joints whose waist angle resolves a pose on the base axis.
    pub yaw_hint: Joints,
    /// The arm, for the task-space conversion.
    pub arm: Arm,
}

impl Path for Waypoints {
    fn length(&self) -> f64 {
        self.at.last().copied().unwrap_or(0.0)
    }
    fn pose(&self, u: f64) -> IsometryMatrix3<f64> {
        let k = self
            .at
            .partition_point(|&x| x <= u)
            .clamp(1, self.points.len() - 1);
        let (u0, u1) = (self.at[k - 1], self.at[k]);
        let s = if u1 > u0 {
            ((u - u0) / (u1 - u0)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let (a, b) = (&self.points[k - 1], &self.points[k]);
        let x = Xyzpr {
            position: a.position.lerp(&b.position, s),
            pitch: a.pitch + (b.pitch - a.pitch) * s,
            roll: a.roll + (b.roll - a.roll) * s,
        };
        // Inputs were validated, so this cannot fail; fall back to the segment start.
        self.arm
            .frame_from_xyzpr(&x, &self.yaw_hint)
            .or_else(|_| self.arm.frame_from_xyzpr(a, &self.yaw_hint))
            .unwrap_or_else(|_| IsometryMatrix3::identity())
    }
}
