//! A planned move of the arm and its playback ([`Animation`]), and the state's part in it:
//! planning the move to the selected candidate, starting it, advancing it frame by frame.

use lv5150_kin::{Arm, CandidateStatus, CartesianOptions, Joints, Profile, joints_to_deg};
use nalgebra::Point3;

use super::{AppState, Mode};

/// How a move goes from the current configuration to the chosen one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MoveKind {
    /// Joint interpolation (the core's trapezoidal profile within the motion limits).
    Joint,
    /// A straight line of the tool point (the core's Cartesian planner).
    Line,
}

/// A planned move: time-stamped configurations and their joint torques, played back at an
/// adjustable speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// `(t_s, q)` samples in time order, the first at 0.
    pub samples: Vec<(f64, Joints)>,
    /// The joint torques (N·m) at each sample, by inverse dynamics; empty when the arm has
    /// no dynamics model.
    pub tau: Vec<Joints>,
    /// Wall-clock time since the start (s).
    pub elapsed_s: f64,
    /// Playback speed: 1 plays the plan in real time, 2 twice as fast.
    pub speed_factor: f64,
}

/// Duration of the fallback move when the planner refuses a joint move (s).
const FALLBACK_DURATION_S: f64 = 2.0;

impl Animation {
    /// Plans a move with the core's trajectory module (falls back to a quintic joint
    /// interpolation of 2 s if the planner refuses, e.g. a start outside the limits);
    /// `Err` explains a Cartesian line that cannot be followed. A move over the effort
    /// limits is planned (the viewer warns and shows where, see
    /// [`crate::app::torque::numbers::first_over_limit`]).
    ///
    /// # Errors
    /// The planner's message when a straight line is asked for and cannot be planned.
    pub fn plan(arm: &Arm, from: &Joints, to: &Joints, kind: MoveKind) -> Result<Self, String> {
        let planner = arm.with_effort_check(false);
        let planned = match kind {
            MoveKind::Joint => planner
                .plan_joint(from, to, Profile::Trapezoidal, 60.0)
                .map_err(|e| e.to_string()),
            MoveKind::Line => {
                let goal = arm.fk(to);
                planner
                    .plan_line(from, &goal, &CartesianOptions::default())
                    .map_err(|e| e.to_string())
            }
        };
        let (samples, tau) = match (planned, kind) {
            (Ok(trajectory), _) => (
                trajectory.iter().map(|s| (s.t, s.q)).collect(),
                arm.dynamics()
                    .map(|d| d.trajectory_torques(&trajectory))
                    .unwrap_or_default(),
            ),
            (Err(why), MoveKind::Line) => return Err(why),
            (Err(_), MoveKind::Joint) => quintic_fallback(arm, from, to),
        };
        Ok(Self {
            samples,
            tau,
            elapsed_s: 0.0,
            speed_factor: 1.0,
        })
    }

    /// The plan's duration (s, at speed 1).
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.0)
    }

    /// The time reached in the plan (s at speed 1): wall-clock time × speed.
    #[must_use]
    pub fn plan_time_s(&self) -> f64 {
        (self.elapsed_s * self.speed_factor).min(self.duration_s())
    }

    /// The index after the current time and the weight of the sample before it.
    fn bracket(&self) -> (usize, f64) {
        let t = self.elapsed_s * self.speed_factor;
        let i = self.samples.partition_point(|s| s.0 <= t);
        let s = match (self.samples.get(i.wrapping_sub(1)), self.samples.get(i)) {
            (Some(a), Some(b)) if b.0 > a.0 => ((t - a.0) / (b.0 - a.0)).clamp(0.0, 1.0),
            _ => 0.0,
        };
        (i, s)
    }

    /// `values` (one per sample) at the current time, linear between samples.
    fn interpolate(&self, values: &[Joints]) -> Option<Joints> {
        let (i, s) = self.bracket();
        match (values.get(i.wrapping_sub(1)), values.get(i)) {
            (Some(a), Some(b)) => Some(a + (b - a) * s),
            (Some(a), None) => Some(*a),
            (None, b) => b.copied(),
        }
    }

    /// The configuration at the current time (linear between samples).
    #[must_use]
    pub fn current(&self) -> Joints {
        let (i, s) = self.bracket();
        match (self.samples.get(i.wrapping_sub(1)), self.samples.get(i)) {
            (Some(a), Some(b)) => a.1 + (b.1 - a.1) * s,
            (Some(a), None) => a.1,
            (None, Some(b)) => b.1,
            (None, None) => Joints::zeros(),
        }
    }

    /// The joint torques at the current time (N·m), `None` without a dynamics model.
    #[must_use]
    pub fn current_tau(&self) -> Option<Joints> {
        self.interpolate(&self.tau)
    }

    /// The last configuration.
    #[must_use]
    pub fn end(&self) -> Option<Joints> {
        self.samples.last().map(|s| s.1)
    }

    /// Whether the move is over.
    #[must_use]
    pub fn finished(&self) -> bool {
        self.elapsed_s * self.speed_factor >= self.duration_s()
    }

    /// Tool points along the plan, at most `max_points` of them.
    #[must_use]
    pub fn tool_path(&self, arm: &Arm, max_points: usize) -> Vec<Point3<f64>> {
        let step = (self.samples.len() / max_points.max(2)).max(1);
        let mut points: Vec<Point3<f64>> = self
            .samples
            .iter()
            .step_by(step)
            .map(|s| Point3::from(arm.fk(&s.1).translation.vector))
            .collect();
        if let Some(last) = self.samples.last() {
            points.push(Point3::from(arm.fk(&last.1).translation.vector));
        }
        points
    }
}

/// A quintic joint interpolation over [`FALLBACK_DURATION_S`] (61 samples) and its torques
/// by inverse dynamics (`s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` and its derivatives).
fn quintic_fallback(arm: &Arm, from: &Joints, to: &Joints) -> (Vec<(f64, Joints)>, Vec<Joints>) {
    let delta = to - from;
    let duration = FALLBACK_DURATION_S;
    let mut samples = Vec::with_capacity(61);
    let mut tau = Vec::new();
    for k in 0..=60 {
        let u = f64::from(k) / 60.0;
        let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let ds = 30.0 * u * u * (1.0 - u) * (1.0 - u) / duration;
        let dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u * u) / (duration * duration);
        let q = from + delta * s;
        samples.push((duration * u, q));
        if let Some(d) = arm.dynamics() {
            tau.push(d.inverse_dynamics(&q, &(delta * ds), &(delta * dds)));
        }
    }
    (samples, tau)
}

impl AppState {
    /// Plans the move to the selected candidate anew (after a change of target, pick or
    /// move kind).
    pub fn replan(&mut self) {
        let refused = self.selected_outside_limits();
        self.plan = self.selected_q().map(|to| match refused {
            Some(why) => Err(why),
            None => Animation::plan(&self.arm, &self.q(), &to, self.move_kind),
        });
    }

    /// Why no move may go to the selected candidate: it is outside the joint limits (the
    /// arm would pass through its stops, or its base).
    fn selected_outside_limits(&self) -> Option<String> {
        let i = self.selected()?;
        let c = self.ik.as_ref()?.candidates.candidates.get(i)?;
        match &c.status {
            CandidateStatus::OutsideLimits { .. } => Some(format!(
                "candidate {i} is {}: a move there is refused",
                AppState::describe_status(&c.status)
            )),
            _ => None,
        }
    }

    /// Starts the move from the current configuration to the selected candidate.
    pub fn start_move(&mut self) {
        match &self.plan {
            Some(Ok(plan)) => {
                let mut animation = plan.clone();
                animation.elapsed_s = 0.0;
                animation.speed_factor = self.speed_factor;
                self.animation = Some(animation);
            }
            Some(Err(why)) => self.post_error(format!("Cannot move: {why}")),
            None => self.post_error("Nothing to move to: no candidate is a solution."),
        }
    }

    /// Advances the animation by `dt_s` seconds; at its end the arm is at the target and the
    /// target is solved anew from there. Returns whether something moved.
    pub fn advance(&mut self, dt_s: f64) -> bool {
        if self.mode == Mode::Teleop && self.animation.is_none() {
            return self.teleop_tick(dt_s); // the tracker's tick (`teleop.rs`)
        }
        let Some(animation) = &mut self.animation else {
            return false;
        };
        // Clock time, however slow the frames: only a non-finite or negative step is
        // refused (a frame never lasts a minute while a move plays).
        animation.elapsed_s += if dt_s.is_finite() {
            dt_s.clamp(0.0, 60.0)
        } else {
            0.0
        };
        animation.speed_factor = self.speed_factor;
        if animation.finished() {
            let end = animation.end();
            self.animation = None;
            if let Some(end) = end {
                let end = super::within_limits_representative(&self.arm, &end);
                self.joints_deg = joints_to_deg(&end);
            }
            self.picked = None;
            self.solve();
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use lv5150_kin::Arm;

    use crate::app::state::{AppState, Mode};

    #[test]
    fn animation_ends_at_the_chosen_candidate() {
        let Ok(mut state) = AppState::new(Arm::lab_volt_5150()) else {
            return;
        };
        state.mode = Mode::Ik;
        state.load_table2(3);
        let Some(to) = state.selected_q() else {
            panic!("case 3 is reachable");
        };
        state.start_move();
        for _ in 0..1000 {
            state.advance(0.02);
        }
        assert!(state.animation.is_none());
        assert!((state.q() - to).amax() < 1e-9);
    }
}
