//! Motion: joint-space moves with synchronised profiles, and Cartesian moves (a straight line,
//! a circular arc, task-space waypoints) solved sample by sample with branch continuity.
//!
//! Every joint move is a straight line in joint space, `q(t) = q0 + (q1 − q0)·s(t)`, with one
//! normalised profile `s` for all joints, so the joints start and stop together. The profile
//! respects every joint's [`crate::MotionLimits`].
//!
//! A Cartesian move is a path of poses `T(u)`, `u` the arc length of the tool point, timed by
//! a trapezoidal speed profile along `u`, sampled every `step` metres, and solved by IK with
//! each sample selected against the previous sample's solution. The plan stops with a
//! [`PlanError`] that says where (sample index, time, tool position) and why.

use std::f64::consts::PI;
use std::fmt::Write as _;

use nalgebra::{IsometryMatrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::ik::check_current;
use crate::pose::Target;
use crate::{Arm, Branch, IkError, Joints, Xyzpr};

/// Why a motion could not be planned. Sample indices count from 0 at the start; times are in
/// seconds from the start; positions are the tool point's target in the root frame (m).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A joint's torque along the move exceeds its effort limit (`<limit effort>` of the URDF),
    /// with the arm's dynamics model; see [`Arm::with_effort_check`] to only report it.
    #[error(
        "sample {index} (t = {time:.3} s): joint {joint} ({name}) needs {torque:.3} N·m, more than its effort limit of {limit:.3} N·m"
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
        "{which} configuration: joint {joint} = {value:.4} rad is outside [{lower:.4}, {upper:.4}] rad"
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
        "sample {index} (t = {time:.3} s, at {}): joint {joint} jumps by {:.3} deg (limit {:.3} deg per sample)",
        mm(position), step.to_degrees(), limit.to_degrees()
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
        "sample {index} (t = {time:.3} s, at {}): joint {joint} at {velocity:.3} rad/s exceeds its limit {limit:.3} rad/s",
        mm(position)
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
        pair: crate::CollidingPair,
    },
    /// The three points of an arc are collinear or coincide.
    #[error("the arc's three points do not define a circle (collinear or coincident)")]
    DegenerateArc,
}

fn mm(p: &Vector3<f64>) -> String {
    format!("({:.2}, {:.2}, {:.2}) mm", p.x * 1e3, p.y * 1e3, p.z * 1e3)
}

/// The shape of a joint move's speed over time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Profile {
    /// Constant acceleration, cruise at the speed limit, constant deceleration (a triangle
    /// when the move is too short to reach the speed limit).
    #[default]
    Trapezoidal,
    /// `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`: zero velocity and acceleration at both ends.
    Quintic,
}

/// The most samples a planned move may have: a million (about 130 MB of samples; 16 minutes
/// at 1 kHz). Beyond, planning is refused before any work, so memory stays bounded.
pub const MAX_SAMPLES: usize = 1_000_000;

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time from the start (s).
    pub t: f64,
    /// Joint values (rad).
    pub q: Joints,
    /// Joint velocities (rad/s).
    pub qd: Joints,
    /// Joint accelerations (rad/s²).
    pub qdd: Joints,
}

/// A planned motion: samples in time order, the first at `t = 0`, the last at `duration`.
///
/// ```
/// use lv5150_kin::{Arm, Profile, joints_from_deg};
///
/// let arm = Arm::lab_volt_5150();
/// let goal = joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
/// let move_ = arm.plan_joint(&arm.home(), &goal, Profile::Trapezoidal, 50.0)?;
/// assert!((move_.samples().last().unwrap().q - goal).amax() < 1e-12);
/// println!("{} samples over {:.2} s", move_.samples().len(), move_.duration());
/// # Ok::<(), lv5150_kin::PlanError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    samples: Vec<Sample>,
    /// Target tool point of each sample for Cartesian moves (m); empty for joint moves.
    path_points: Vec<Vector3<f64>>,
}

impl Trajectory {
    /// The samples, in time order.
    #[must_use]
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Iterates the samples.
    pub fn iter(&self) -> std::slice::Iter<'_, Sample> {
        self.samples.iter()
    }

    /// Total duration (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// For a Cartesian move, the target tool point of each sample (m); empty for joint moves.
    #[must_use]
    pub fn path_points(&self) -> &[Vector3<f64>] {
        &self.path_points
    }

    /// CSV for people and spreadsheets: `t_s`, `q1_deg`…`q5_deg`, `qd1_deg_s`…`qd5_deg_s`,
    /// and the tool point `x_mm`, `y_mm`, `z_mm` by FK of `arm`.
    #[must_use]
    pub fn to_csv(&self, arm: &Arm) -> String {
        let mut out = String::from("t_s");
        for i in 1..=5 {
            let _ = write!(out, ",q{i}_deg");
        }
        for i in 1..=5 {
            let _ = write!(out, ",qd{i}_deg_s");
        }
        out.push_str(",x_mm,y_mm,z_mm\n");
        for s in &self.samples {
            let _ = write!(out, "{:.6}", s.t);
            for v in s.q.iter().chain(s.qd.iter()) {
                let _ = write!(out, ",{:.6}", v.to_degrees());
            }
            let p = arm.fk_frame(&s.q).translation.vector * 1e3;
            let _ = writeln!(out, ",{:.4},{:.4},{:.4}", p.x, p.y, p.z);
        }
        out
    }

    /// JSON for programs: `{"duration_s": …, "samples": [{"t_s", "q_deg", "qd_deg_s",
    /// "qdd_deg_s2", "tool_mm"}]}`.
    #[must_use]
    pub fn to_json(&self, arm: &Arm) -> String {
        let deg = |v: &Joints| -> Vec<f64> { v.iter().map(|x| x.to_degrees()).collect() };
        let samples: Vec<serde_json::Value> = self
            .samples
            .iter()
            .map(|s| {
                let p = arm.fk_frame(&s.q).translation.vector * 1e3;
                serde_json::json!({
                    "t_s": s.t,
                    "q_deg": deg(&s.q),
                    "qd_deg_s": deg(&s.qd),
                    "qdd_deg_s2": deg(&s.qdd),
                    "tool_mm": [p.x, p.y, p.z],
                })
            })
            .collect();
        serde_json::json!({ "duration_s": self.duration(), "samples": samples }).to_string()
    }
}

impl<'a> IntoIterator for &'a Trajectory {
    type Item = &'a Sample;
    type IntoIter = std::slice::Iter<'a, Sample>;
    fn into_iter(self) -> Self::IntoIter {
        self.samples.iter()
    }
}

/// A normalised time law: position `s` in [0, 1] over duration `T`.
#[derive(Debug, Clone, Copy)]
struct TimeLaw {
    profile: Profile,
    /// Total duration (s).
    duration: f64,
    /// For the trapezoid: peak speed (1/s) and acceleration (1/s²).
    v: f64,
    a: f64,
}

impl TimeLaw {
    /// The fastest law for a unit distance under speed `v` and acceleration `a`.
    fn fastest(profile: Profile, v: f64, a: f64) -> TimeLaw {
        match profile {
            Profile::Trapezoidal => {
                if v * v / a <= 1.0 {
                    TimeLaw {
                        profile,
                        duration: 1.0 / v + v / a,
                        v,
                        a,
                    }
                } else {
                    // Triangle: never reaches v.
                    let vp = a.sqrt();
                    TimeLaw {
                        profile,
                        duration: 2.0 / vp,
                        v: vp,
                        a,
                    }
                }
            }
            Profile::Quintic => {
                // Peak speed 15/(8T), peak acceleration 10/(√3·T²).
                let t = (15.0 / (8.0 * v)).max((10.0 / (3f64.sqrt() * a)).sqrt());
                TimeLaw {
                    profile,
                    duration: t,
                    v: 15.0 / (8.0 * t),
                    a: 10.0 / (3f64.sqrt() * t * t),
                }
            }
        }
    }

    /// `(s, ṡ, s̈)` at time `t`.
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.duration);
        match self.profile {
            Profile::Trapezoidal => {
                let (v, a, big_t) = (self.v, self.a, self.duration);
                let ta = v / a;
                if t < ta {
                    (0.5 * a * t * t, a * t, a)
                } else if t <= big_t - ta {
                    (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
                } else {
                    let r = big_t - t;
                    (1.0 - 0.5 * a * r * r, a * r, -a)
                }
            }
            Profile::Quintic => {
                let big_t = self.duration;
                let tau = t / big_t;
                let (t2, t3) = (tau * tau, tau * tau * tau);
                let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
                let sd = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / big_t;
                let sdd = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (big_t * big_t);
                (s, sd, sdd)
            }
        }
    }

    /// The time at which the law reaches `s` (for the quintic, by bisection).
    fn time_at_fraction(&self, s: f64) -> f64 {
        match self.profile {
            Profile::Trapezoidal => self.time_at(s),
            Profile::Quintic => {
                let (mut lo, mut hi) = (0.0, self.duration);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if self.eval(mid).0 < s {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                hi
            }
        }
    }

    /// The time at which the trapezoid reaches `s` (inverse of `eval`).
    fn time_at(&self, s: f64) -> f64 {
        let (v, a, big_t) = (self.v, self.a, self.duration);
        let sa = 0.5 * v * v / a;
        let s = s.clamp(0.0, 1.0);
        if s <= sa {
            (2.0 * s / a).sqrt()
        } else if s <= 1.0 - sa {
            v / a + (s - sa) / v
        } else {
            big_t - (2.0 * (1.0 - s) / a).sqrt()
        }
    }
}

fn check_positive(name: &str, v: f64) -> Result<(), PlanError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidInput {
            reason: format!("{name} must be finite and > 0, got {v:e}"),
        })
    }
}

/// Options of a Cartesian move. SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CartesianOptions {
    /// Cruise speed of the tool point (m/s).
    pub speed: f64,
    /// Acceleration of the tool point along the path (m/s²).
    pub acceleration: f64,
    /// Distance between samples along the path (m).
    pub step: f64,
    /// Largest distance the tool point may leave the path between two samples (m), checked
    /// at the midpoints; a segment that exceeds it is refined, up to 6 halvings.
    pub tolerance: f64,
    /// Largest change of any joint between two samples (rad): a bigger jump means the IK left
    /// the branch or crossed a singularity.
    pub max_joint_step: f64,
    /// Smallest manipulability ([`Arm::manipulability`]) accepted at a sample.
    pub min_manipulability: f64,
}

impl Default for CartesianOptions {
    /// 50 mm/s, 100 mm/s², a sample every 1 mm, 0.1 mm tolerance, 5° per sample, and a
    /// manipulability floor of 1e-6 (the Lab-Volt's is about 1e-3 to 1e-2 in its workspace).
    fn default() -> Self {
        CartesianOptions {
            speed: 0.05,
            acceleration: 0.1,
            step: 1e-3,
            tolerance: 1e-4,
            max_joint_step: 5f64.to_radians(),
            min_manipulability: 1e-6,
        }
    }
}

impl CartesianOptions {
    fn validate(&self) -> Result<(), PlanError> {
        check_positive("speed", self.speed)?;
        check_positive("acceleration", self.acceleration)?;
        check_positive("step", self.step)?;
        check_positive("tolerance", self.tolerance)?;
        check_positive("max_joint_step", self.max_joint_step)?;
        if !(self.min_manipulability.is_finite() && self.min_manipulability >= 0.0) {
            return Err(PlanError::InvalidInput {
                reason: format!(
                    "min_manipulability must be finite and >= 0, got {}",
                    self.min_manipulability
                ),
            });
        }
        Ok(())
    }
}

/// A path of tool poses parametrised by arc length `u ∈ [0, length]`.
trait Path {
    fn length(&self) -> f64;
    fn pose(&self, u: f64) -> IsometryMatrix3<f64>;
}

struct Line {
    from: IsometryMatrix3<f64>,
    to: IsometryMatrix3<f64>,
    q_from: UnitQuaternion<f64>,
    q_to: UnitQuaternion<f64>,
    length: f64,
}

/// Largest joint change between two collision checks along a move (rad): 0.5°, so that no
/// point of the Lab-Volt (at most 0.56 m from any joint axis) moves more than 5 mm unchecked.
pub const COLLISION_STEP_RAD: f64 = 0.5 * PI / 180.0;

/// Cap of the normalised speed and acceleration limits of a joint move (1/s, 1/s²).
const NORMALISED_LIMIT_CAP: f64 = 1e300;

/// Equivalent length of a pure rotation (m per rad), so that a move that only turns the tool
/// is timed and sampled too.
const ROTATION_LENGTH_M_PER_RAD: f64 = 0.05;

impl Line {
    fn new(from: IsometryMatrix3<f64>, to: IsometryMatrix3<f64>) -> Line {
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

struct Arc {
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
    fn new(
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

struct Waypoints {
    /// Task-space poses, the start first.
    points: Vec<Xyzpr>,
    /// Cumulative length at each point (m).
    at: Vec<f64>,
    yaw_hint: Joints,
    arm: Arm,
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

/// What every sample of one Cartesian plan shares.
#[derive(Clone, Copy)]
struct PathContext<'a> {
    path: &'a dyn Path,
    law: &'a TimeLaw,
    branch: Branch,
    options: &'a CartesianOptions,
}

/// A solved sample of a Cartesian path.
#[derive(Clone, Copy)]
struct Solved {
    u: f64,
    q: Joints,
    position: Vector3<f64>,
}

impl Arm {
    fn check_within_limits(&self, which: &'static str, q: &Joints) -> Result<(), PlanError> {
        check_current(q).map_err(|e| PlanError::InvalidInput {
            reason: format!("{which}: {e}"),
        })?;
        for (joint, j) in self.joints().iter().enumerate() {
            if !j.within_limits(q[joint]) {
                return Err(PlanError::OutsideLimits {
                    which,
                    joint,
                    value: q[joint],
                    lower: j.lower,
                    upper: j.upper,
                });
            }
        }
        Ok(())
    }

    /// A joint-space move from `start` to `goal`: a straight line in joint space with one
    /// profile for all joints, as fast as the arm's [`crate::MotionLimits`] allow, sampled
    /// at `rate_hz` (the last sample is exactly at the goal).
    ///
    /// # Errors
    /// [`PlanError::InvalidInput`] for values that are not finite or a rate that is not
    /// positive; [`PlanError::OutsideLimits`] when start or goal leaves the joint limits.
    pub fn plan_joint(
        &self,
        start: &Joints,
        goal: &Joints,
        profile: Profile,
        rate_hz: f64,
    ) -> Result<Trajectory, PlanError> {
        check_positive("rate_hz", rate_hz)?;
        if rate_hz > 1e5 {
            return Err(PlanError::InvalidInput {
                reason: format!("rate_hz = {rate_hz} is above the supported 100 kHz"),
            });
        }
        self.check_within_limits("start", start)?;
        self.check_within_limits("goal", goal)?;
        let delta = goal - start;
        let limits = &self.spec().motion;
        // Normalised limits: the tightest joint sets the pace of s.
        let mut v = f64::INFINITY;
        let mut a = f64::INFINITY;
        for i in 0..5 {
            let d = delta[i].abs();
            if d > 0.0 {
                v = v.min(limits.velocity[i] / d);
                a = a.min(limits.acceleration[i] / d);
            }
        }
        if !v.is_finite() {
            let s = Sample {
                t: 0.0,
                q: *start,
                qd: Joints::zeros(),
                qdd: Joints::zeros(),
            };
            return Ok(Trajectory {
                samples: vec![s],
                path_points: Vec::new(),
            });
        }
        // A displacement below ~1e-300 rad divides the limits into infinities; capped, the
        // time law stays finite (and slower than the limits allow, by nothing measurable).
        let (v, a) = (v.min(NORMALISED_LIMIT_CAP), a.min(NORMALISED_LIMIT_CAP));
        let law = TimeLaw::fastest(profile, v, a);
        let dt = 1.0 / rate_hz;
        if !dt.is_finite() {
            return Err(PlanError::InvalidInput {
                reason: format!("rate_hz = {rate_hz:e}: the sample period is not finite"),
            });
        }
        // At least one interval, so that the first sample is the start and the last the goal
        // even when the move is shorter than a sample period by hundreds of orders.
        let n = (law.duration / dt).ceil().max(1.0);
        if n > MAX_SAMPLES as f64 {
            return Err(PlanError::InvalidInput {
                reason: format!(
                    "{n:.3e} samples, more than the {MAX_SAMPLES} accepted: lower the rate or \
                     shorten the move"
                ),
            });
        }
        // n is at most MAX_SAMPLES here, so the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = n as usize;
        let samples: Vec<Sample> = (0..=n)
            .map(|k| {
                let t = (k as f64 * dt).min(law.duration);
                let (s, sd, sdd) = law.eval(t);
                let q = if k == n { *goal } else { start + delta * s };
                Sample {
                    t,
                    q,
                    qd: delta * sd,
                    qdd: delta * sdd,
                }
            })
            .collect();
        if let Some(model) = self.collision() {
            // Check so that no joint moves more than COLLISION_STEP_RAD between checks.
            let d_max = delta.amax();
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let checks = ((d_max / COLLISION_STEP_RAD).ceil() as usize).clamp(1, 1_000_000);
            for c in 0..=checks {
                let s = c as f64 / checks as f64;
                let q = start + delta * s;
                let report = model.check(self, &q);
                if let Some(pair) = report.colliding.into_iter().next() {
                    let time = law.time_at_fraction(s);
                    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                    let index = ((time / dt).ceil() as usize).min(n);
                    return Err(PlanError::Collision {
                        index,
                        time,
                        position: self.fk_frame(&q).translation.vector,
                        pair,
                    });
                }
            }
        }
        self.checked_effort(Trajectory {
            samples,
            path_points: Vec::new(),
        })
    }

    /// A straight line of the tool point from FK of `start` to `goal`, the orientation
    /// interpolated by slerp and brought to the nearest orientation the arm can take.
    ///
    /// ```
    /// use lv5150_kin::{Arm, CartesianOptions, Xyzpr};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let start = arm.ik_xyzpr(&Xyzpr::from_mm_deg([200.0, -100.0, 80.0], -90.0, 0.0), &arm.home())?.q;
    /// let goal = arm.pose_from_xyzpr(&Xyzpr::from_mm_deg([200.0, 100.0, 80.0], -90.0, 0.0), &start)?;
    /// let line = arm.plan_line(&start, &goal, &CartesianOptions::default()).unwrap();
    /// assert!(line.samples().len() > 200);
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// See [`PlanError`]: the first sample that is out of reach, flips branch, jumps, is near
    /// a singularity or moves a joint too fast, with its index, time and position.
    pub fn plan_line(
        &self,
        start: &Joints,
        goal: &impl Target,
        options: &CartesianOptions,
    ) -> Result<Trajectory, PlanError> {
        options.validate()?;
        self.check_within_limits("start", start)?;
        let goal = goal.to_frame().map_err(|e| PlanError::InvalidInput {
            reason: format!("goal: {e}"),
        })?;
        let from = self.fk_frame(start);
        self.plan_path(start, &Line::new(from, goal), options)
    }

    /// A circular arc of the tool point from FK of `start` through `via` to `goal`'s
    /// position, the orientation interpolated by slerp from start to goal.
    ///
    /// # Errors
    /// [`PlanError::DegenerateArc`] for collinear points; otherwise as [`Arm::plan_line`].
    pub fn plan_arc(
        &self,
        start: &Joints,
        via: &Point3<f64>,
        goal: &impl Target,
        options: &CartesianOptions,
    ) -> Result<Trajectory, PlanError> {
        options.validate()?;
        self.check_within_limits("start", start)?;
        if !via
            .coords
            .iter()
            .all(|v| v.is_finite() && v.abs() <= crate::MAX_COORDINATE)
        {
            return Err(PlanError::InvalidInput {
                reason: format!("via point {via} is not finite"),
            });
        }
        let goal = goal.to_frame().map_err(|e| PlanError::InvalidInput {
            reason: format!("goal: {e}"),
        })?;
        let from = self.fk_frame(start);
        let arc = Arc::new(&from, &via.coords, &goal)?;
        self.plan_path(start, &arc, options)
    }

    /// Task-space waypoints (position, pitch, roll) from FK of `start`, each segment linear
    /// in x, y, z, pitch and roll.
    ///
    /// # Errors
    /// [`PlanError::InvalidInput`] for an empty list or a waypoint that is not finite;
    /// otherwise as [`Arm::plan_line`].
    pub fn plan_waypoints(
        &self,
        start: &Joints,
        waypoints: &[Xyzpr],
        options: &CartesianOptions,
    ) -> Result<Trajectory, PlanError> {
        options.validate()?;
        self.check_within_limits("start", start)?;
        if waypoints.is_empty() {
            return Err(PlanError::InvalidInput {
                reason: "no waypoints".into(),
            });
        }
        let mut points = vec![self.fk_xyzpr(start)];
        for (i, w) in waypoints.iter().enumerate() {
            w.validate().map_err(|e| PlanError::InvalidInput {
                reason: format!("waypoint {i}: {e}"),
            })?;
            // Keep pitch and roll continuous with the previous waypoint (no 2π jumps).
            let prev = points[points.len() - 1];
            let unwrap = |a: f64, b: f64| b + ((a - b) / (2.0 * PI)).round() * 2.0 * PI;
            points.push(Xyzpr {
                position: w.position,
                pitch: unwrap(prev.pitch, w.pitch),
                roll: unwrap(prev.roll, w.roll),
            });
        }
        let mut at = vec![0.0];
        for pair in points.windows(2) {
            let d = (pair[1].position - pair[0].position).norm();
            let turn = (pair[1].pitch - pair[0].pitch)
                .abs()
                .max((pair[1].roll - pair[0].roll).abs());
            at.push(at[at.len() - 1] + d.max(turn * ROTATION_LENGTH_M_PER_RAD));
        }
        let path = Waypoints {
            points,
            at,
            yaw_hint: *start,
            arm: self.clone(),
        };
        self.plan_path(start, &path, options)
    }

    /// Solves one sample against the previous solution, with every check.
    fn solve_sample(
        &self,
        ctx: &PathContext<'_>,
        u: f64,
        index: usize,
        previous: &Joints,
    ) -> Result<Solved, PlanError> {
        let PathContext {
            path,
            law,
            branch,
            options,
        } = *ctx;
        let length = path.length();
        let time = if length > 0.0 {
            law.time_at(u / length)
        } else {
            0.0
        };
        let pose = path.pose(u);
        let position = pose.translation.vector;
        let (reachable, _) = self.nearest_reachable_any(&pose, previous);
        let all = self.candidates_mode(&reachable, previous, crate::ik::Mode::Choose);
        let solution = all.best().ok_or_else(|| PlanError::Unreachable {
            index,
            time,
            position,
            source: all.failure(),
        })?;
        let to = solution.branch;
        if to.shoulder != branch.shoulder || to.elbow() != branch.elbow() {
            return Err(PlanError::BranchFlip {
                index,
                time,
                position,
                from: branch,
                to,
            });
        }
        for joint in 0..5 {
            let step = (solution.q[joint] - previous[joint]).abs();
            if step > options.max_joint_step {
                return Err(PlanError::JointJump {
                    index,
                    time,
                    position,
                    joint,
                    step,
                    limit: options.max_joint_step,
                });
            }
        }
        if let Some(model) = self.collision() {
            // Between the previous sample and this one, no joint moves more than
            // COLLISION_STEP_RAD unchecked.
            let delta = solution.q - previous;
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let checks = ((delta.amax() / COLLISION_STEP_RAD).ceil() as usize).clamp(1, 10_000);
            for c in 1..=checks {
                let q = previous + delta * (c as f64 / checks as f64);
                if let Some(pair) = model.check(self, &q).colliding.into_iter().next() {
                    return Err(PlanError::Collision {
                        index,
                        time,
                        position: self.fk_frame(&q).translation.vector,
                        pair,
                    });
                }
            }
        }
        let manipulability = self.manipulability(&solution.q);
        if manipulability < options.min_manipulability {
            return Err(PlanError::NearSingular {
                index,
                time,
                position,
                manipulability,
                threshold: options.min_manipulability,
            });
        }
        Ok(Solved {
            u,
            q: solution.q,
            position,
        })
    }

    #[allow(clippy::too_many_lines)] // sampling, refinement and timing read best together
    fn plan_path(
        &self,
        start: &Joints,
        path: &dyn Path,
        options: &CartesianOptions,
    ) -> Result<Trajectory, PlanError> {
        let length = path.length();
        if !length.is_finite() {
            return Err(PlanError::InvalidInput {
                reason: "the path length is not finite".into(),
            });
        }
        let intervals = (length / options.step).ceil().max(1.0);
        if intervals > MAX_SAMPLES as f64 {
            return Err(PlanError::InvalidInput {
                reason: format!(
                    "{intervals:.3e} samples, more than the {MAX_SAMPLES} accepted: use a \
                     larger step"
                ),
            });
        }
        // intervals is at most MAX_SAMPLES here, so the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let intervals = intervals as usize;
        let law = if length > 0.0 {
            TimeLaw::fastest(
                Profile::Trapezoidal,
                options.speed / length,
                options.acceleration / length,
            )
        } else {
            TimeLaw::fastest(Profile::Trapezoidal, 1.0, 1.0)
        };
        // The branch of the start configuration, as IK labels it at the start pose.
        let start_frame = self.fk_frame(start);
        let start_branch = self
            .candidates_checked(&start_frame, start)
            .best()
            .map(|s| s.branch)
            .ok_or_else(|| PlanError::InvalidInput {
                reason: "the start configuration is not a solution of its own pose".into(),
            })?;
        let mut solved = vec![Solved {
            u: 0.0,
            q: *start,
            position: start_frame.translation.vector,
        }];
        let ctx = PathContext {
            path,
            law: &law,
            branch: start_branch,
            options,
        };
        let du = length / intervals as f64;
        for k in 1..=intervals {
            let u_end = if k == intervals {
                length
            } else {
                k as f64 * du
            };
            // Solve the next sample, halving the interval while the midpoint leaves the path.
            let mut stack = vec![u_end];
            let mut depth = 0usize;
            while let Some(u) = stack.pop() {
                let prev = solved[solved.len() - 1];
                let index = solved.len();
                let next = self.solve_sample(&ctx, u, index, &prev.q)?;
                let mid_u = 0.5 * (prev.u + u);
                let mid_q = 0.5 * (prev.q + next.q);
                let deviation = (self.fk_frame(&mid_q).translation.vector
                    - path.pose(mid_u).translation.vector)
                    .norm();
                if deviation > options.tolerance {
                    if depth >= 6 {
                        return Err(PlanError::Tolerance {
                            index: index - 1,
                            time: law.time_at(mid_u / length.max(f64::MIN_POSITIVE)),
                            position: prev.position,
                            deviation,
                            tolerance: options.tolerance,
                        });
                    }
                    depth += 1;
                    stack.push(u);
                    stack.push(mid_u);
                    continue;
                }
                solved.push(next);
                if stack.is_empty() {
                    depth = 0;
                }
            }
        }
        // Times, and velocities and accelerations by finite differences.
        let times: Vec<f64> = solved
            .iter()
            .map(|s| {
                if length > 0.0 {
                    law.time_at(s.u / length)
                } else {
                    0.0
                }
            })
            .collect();
        let n = solved.len();
        let mut samples: Vec<Sample> = Vec::with_capacity(n);
        for i in 0..n {
            let qd = if n < 2 {
                Joints::zeros()
            } else {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                let dt = times[b] - times[a];
                if dt > 0.0 {
                    (solved[b].q - solved[a].q) / dt
                } else {
                    Joints::zeros()
                }
            };
            samples.push(Sample {
                t: times[i],
                q: solved[i].q,
                qd,
                qdd: Joints::zeros(),
            });
        }
        // The path starts and ends at rest.
        if let Some(first) = samples.first_mut() {
            first.qd = Joints::zeros();
        }
        if let Some(last) = samples.last_mut() {
            last.qd = Joints::zeros();
        }
        for i in 1..n.saturating_sub(1) {
            let dt = samples[i + 1].t - samples[i - 1].t;
            if dt > 0.0 {
                samples[i].qdd = (samples[i + 1].qd - samples[i - 1].qd) / dt;
            }
        }
        let limits = &self.spec().motion;
        for (index, s) in samples.iter().enumerate() {
            for joint in 0..5 {
                let velocity = s.qd[joint].abs();
                // 1 % slack for the finite-difference estimate.
                if velocity > limits.velocity[joint] * 1.01 {
                    return Err(PlanError::JointVelocity {
                        index,
                        time: s.t,
                        position: solved[index].position,
                        joint,
                        velocity,
                        limit: limits.velocity[joint],
                    });
                }
            }
        }
        self.checked_effort(Trajectory {
            samples,
            path_points: solved.iter().map(|s| s.position).collect(),
        })
    }

    /// The trajectory, or [`PlanError::EffortExceeded`] at the first sample whose torque
    /// (by the arm's dynamics model, when it has one) exceeds a joint's effort limit, unless
    /// the check is off ([`Arm::with_effort_check`]).
    fn checked_effort(&self, trajectory: Trajectory) -> Result<Trajectory, PlanError> {
        let Some(d) = self.dynamics().filter(|_| self.effort_check) else {
            return Ok(trajectory);
        };
        if d.effort_limits().iter().all(|e| e.is_infinite()) {
            return Ok(trajectory);
        }
        let torques = d.trajectory_torques(&trajectory);
        match d.effort_violation(&trajectory, &torques) {
            None => Ok(trajectory),
            Some(v) => Err(PlanError::EffortExceeded {
                index: trajectory
                    .samples()
                    .iter()
                    .position(|s| s.t.to_bits() == v.t.to_bits())
                    .unwrap_or(0),
                time: v.t,
                joint: v.joint,
                name: self.joints()[v.joint].name.clone(),
                torque: v.torque,
                limit: v.limit,
            }),
        }
    }

    /// The same arm with the effort check of the planners on (the default) or off: off, a
    /// move over a joint's effort limit is planned, and [`crate::Dynamics::effort_violation`]
    /// of its torques says where (only a warning).
    #[must_use]
    pub fn with_effort_check(&self, check: bool) -> Arm {
        let mut arm = self.clone();
        arm.effort_check = check;
        arm
    }

    /// Whether the planners refuse moves over the effort limits.
    #[must_use]
    pub fn effort_check(&self) -> bool {
        self.effort_check
    }
}
