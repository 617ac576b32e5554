//! Cartesian moves: a path of tool poses sampled along its length, each sample solved by IK
//! against the previous sample's solution, with every check.

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};

use super::path::{Arc, Line, Path, ROTATION_LENGTH_M_PER_RAD, Waypoints};
use super::time_law::TimeLaw;
use super::{MAX_SAMPLES, Profile, Sample, Trajectory, check_positive};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::PlanError;
use crate::interrupt::interrupted;
use crate::pose::{Target, Xyzpr};
use crate::vocabulary::Branch;

/// Options of a Cartesian move. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
            .all(|v| v.is_finite() && v.abs() <= crate::pose::MAX_COORDINATE)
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
        // Between the previous sample and this one, no joint moves more than
        // COLLISION_STEP_RAD unchecked (the previous sample was checked already).
        if let Some(hit) = self.first_collision(previous, &solution.q, false)? {
            return Err(PlanError::Collision {
                index,
                time,
                position: self.fk_frame(&hit.q).translation.vector,
                pair: hit.pair,
            });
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
        let branch = self
            .candidates_checked(&start_frame, start)
            .best()
            .map(|s| s.branch)
            .ok_or_else(|| PlanError::InvalidInput {
                reason: "the start configuration is not a solution of its own pose".into(),
            })?;
        let first = Solved {
            u: 0.0,
            q: *start,
            position: start_frame.translation.vector,
        };
        let ctx = PathContext {
            path,
            law: &law,
            branch,
            options,
        };
        let solved = self.solve_path(&ctx, first, intervals)?;
        let samples = timed_samples(&solved, &law, length);
        self.check_velocities(&samples, &solved)?;
        self.checked_effort(Trajectory {
            samples,
            path_points: solved.iter().map(|s| s.position).collect(),
        })
    }

    /// Solves the path's samples in order, `intervals` of equal length, halving an interval
    /// (up to 6 times) while the midpoint between two solved samples leaves the path by more
    /// than the tolerance.
    fn solve_path(
        &self,
        ctx: &PathContext<'_>,
        first: Solved,
        intervals: usize,
    ) -> Result<Vec<Solved>, PlanError> {
        let (path, options) = (ctx.path, ctx.options);
        let length = path.length();
        let du = length / intervals as f64;
        let mut solved = vec![first];
        for k in 1..=intervals {
            let u_end = if k == intervals {
                length
            } else {
                k as f64 * du
            };
            let mut stack = vec![u_end];
            let mut depth = 0usize;
            while let Some(u) = stack.pop() {
                if interrupted() {
                    return Err(PlanError::Interrupted);
                }
                let prev = solved[solved.len() - 1];
                let index = solved.len();
                let next = self.solve_sample(ctx, u, index, &prev.q)?;
                let mid_u = 0.5 * (prev.u + u);
                let mid_q = 0.5 * (prev.q + next.q);
                let deviation = (self.fk_frame(&mid_q).translation.vector
                    - path.pose(mid_u).translation.vector)
                    .norm();
                if deviation > options.tolerance {
                    if depth >= 6 {
                        return Err(PlanError::Tolerance {
                            index: index - 1,
                            time: ctx.law.time_at(mid_u / length.max(f64::MIN_POSITIVE)),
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
        Ok(solved)
    }

    /// [`PlanError::JointVelocity`] at the first sample where a joint moves faster than its
    /// limit (with 1 % slack for the finite-difference estimate).
    fn check_velocities(&self, samples: &[Sample], solved: &[Solved]) -> Result<(), PlanError> {
        let limits = &self.spec().motion;
        for (index, s) in samples.iter().enumerate() {
            for joint in 0..5 {
                let velocity = s.qd[joint].abs();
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
        Ok(())
    }
}

/// The solved samples timed by the law along the path, with velocities and accelerations by
/// central finite differences; the path starts and ends at rest.
fn timed_samples(solved: &[Solved], law: &TimeLaw, length: f64) -> Vec<Sample> {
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
    let mut samples: Vec<Sample> = solved
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let dt = times[b] - times[a];
            let at_rest = i == 0 || i + 1 == n || dt <= 0.0;
            Sample {
                t: times[i],
                q: s.q,
                qd: if at_rest {
                    Joints::zeros()
                } else {
                    (solved[b].q - solved[a].q) / dt
                },
                qdd: Joints::zeros(),
            }
        })
        .collect();
    for i in 1..n.saturating_sub(1) {
        let dt = samples[i + 1].t - samples[i - 1].t;
        if dt > 0.0 {
            samples[i].qdd = (samples[i + 1].qd - samples[i - 1].qd) / dt;
        }
    }
    samples
}
