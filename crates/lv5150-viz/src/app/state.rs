//! The viewer's state and its logic, independent of any window or GUI toolkit (so the browser
//! build shares it): joints, target, IK candidates, the move animation, the camera.

use lv5150_kin::{
    Arm, CandidateStatus, Candidates, CartesianOptions, IkError, Joints, Profile, Xyzpr,
    joints_from_deg, joints_to_deg, paper,
};
use nalgebra::{Isometry3, Point3, Vector3};

use super::arm_scene::{
    self, ArmSceneInput, ArmVisuals, Gripper, SceneOptions, WorkspaceSlice,
    default_camera_distance, default_camera_target,
};
use super::wording;
use crate::{OrbitCamera, Scene, ViewPreset, VizError};

/// Which way the arm is being set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// By joint values.
    Fk,
    /// By a target pose.
    Ik,
}

/// A target as a person enters it: millimetres and degrees, 5-DOF task space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetInput {
    /// Tool point (mm), root frame.
    pub xyz_mm: [f64; 3],
    /// Approach pitch above the horizontal (deg).
    pub pitch_deg: f64,
    /// Roll about the approach (deg).
    pub roll_deg: f64,
}

impl TargetInput {
    /// As the kinematics' type.
    #[must_use]
    pub fn to_xyzpr(&self) -> Xyzpr {
        Xyzpr::from_mm_deg(self.xyz_mm, self.pitch_deg, self.roll_deg)
    }

    /// From the kinematics' type.
    #[must_use]
    pub fn from_xyzpr(x: &Xyzpr) -> Self {
        Self {
            xyz_mm: [x.position.x * 1e3, x.position.y * 1e3, x.position.z * 1e3],
            pitch_deg: x.pitch.to_degrees(),
            roll_deg: x.roll.to_degrees(),
        }
    }
}

/// The result of solving the current target.
#[derive(Clone, Debug)]
pub struct IkView {
    /// The target pose solved for (after any projection).
    pub pose: Isometry3<f64>,
    /// All eight candidates.
    pub candidates: Candidates,
    /// The paper's choice, if any candidate is a solution.
    pub chosen: Option<usize>,
    /// Why there is no solution (or `None`).
    pub failure: Option<String>,
    /// How far the orientation was turned to make it reachable (rad); 0 when not projected.
    pub projected_rad: f64,
}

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
    /// [`super::torques::first_over_limit`]).
    ///
    /// # Errors
    /// The planner's message when a straight line is asked for and cannot be planned.
    pub fn plan(arm: &Arm, from: &Joints, to: &Joints, kind: MoveKind) -> Result<Self, String> {
        let planner = arm.with_effort_check(false);
        let planned = match kind {
            MoveKind::Joint => planner
                .plan_joint(from, to, Profile::Trapezoidal, 60.0)
                .map_err(|e| wording::plan_error(&e)),
            MoveKind::Line => {
                let goal = arm.fk(to);
                planner
                    .plan_line(from, &goal, &CartesianOptions::default())
                    .map_err(|e| wording::plan_error(&e))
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

/// Whether `arm` has the Lab-Volt 5150's kinematics: FK of every Table 2 case as the preset's
/// within 1 µm (the built-in arm, or its URDF).
#[must_use]
pub fn is_lab_volt(arm: &Arm) -> bool {
    let preset = Arm::lab_volt_5150();
    paper::TABLE_2.iter().all(|c| {
        let q = joints_from_deg(c.joints_deg);
        let (a, b) = (arm.fk(&q), preset.fk(&q));
        (a.translation.vector - b.translation.vector).norm() < 1e-6
            && a.rotation.angle_to(&b.rotation) < 1e-6
    })
}

/// The camera zooms out to at most this many times the arm's default framing distance.
pub const MAX_VIEW_DISTANCE_FACTOR: f64 = 6.0;

/// Manipulability below this fraction of the home value is shown as "near a singularity".
pub const SINGULARITY_FRACTION: f64 = 0.1;

/// Everything the viewer shows and edits.
#[derive(Clone, Debug)]
#[allow(
    clippy::struct_excessive_bools,
    reason = "independent switches a person toggles"
)]
pub struct AppState {
    /// The arm.
    pub arm: Arm,
    /// Its visuals.
    pub visuals: ArmVisuals,
    /// The collision geometry's look, when the arm came from a file (shown instead of the
    /// visuals when `show_collision` is on).
    pub collision_visuals: Option<ArmVisuals>,
    /// Show the collision geometry instead of the visuals.
    pub show_collision: bool,
    /// Where the visuals came from (`built-in` or a file).
    pub model_source: String,
    /// The robot's name (the window title and the panel show it).
    pub robot_name: String,
    /// The arm is the Lab-Volt 5150 (built in, or a file with its kinematics): the paper's
    /// Table 2 presets apply.
    pub is_lab_volt: bool,
    /// Opening of the file's gripper joints, 0 closed to 1 open.
    pub gripper_fraction: f64,
    /// The camera should be fitted to the arm at the next frame, when the view's size is
    /// known (after a new arm).
    pub fit_pending: bool,
    /// FK or IK.
    pub mode: Mode,
    /// The arm's configuration (deg), what FK mode edits and what a move starts from.
    pub joints_deg: [f64; 5],
    /// Gripper opening between the fingers (mm).
    pub gripper_mm: f64,
    /// The IK target.
    pub target: TargetInput,
    /// Keep the target's orientation fixed in the world when dragging it (then it may need
    /// projecting into the arm's plane).
    pub keep_world_orientation: bool,
    /// A fixed world rotation for the target, set when `keep_world_orientation` is on.
    pub fixed_target_pose: Option<Isometry3<f64>>,
    /// The solved target.
    pub ik: Option<IkView>,
    /// A candidate the person picked instead of the paper's choice.
    pub picked: Option<usize>,
    /// The move being played.
    pub animation: Option<Animation>,
    /// The planned move to the selected candidate (drawn as the trail), or why it failed.
    pub plan: Option<Result<Animation, String>>,
    /// How moves go.
    pub move_kind: MoveKind,
    /// Playback speed of moves (1 = the arm's motion limits in real time).
    pub speed_factor: f64,
    /// What the scene shows.
    pub options: SceneOptions,
    /// The camera.
    pub camera: OrbitCamera,
    /// A message for the person (errors of file loading, screenshots).
    pub status: String,
    /// The reachability overlay (`app/reach_overlay.rs`); a new arm starts without a map.
    pub reach: super::reach_overlay::ReachOverlay,
    manipulability_home: f64,
}

impl AppState {
    /// The Lab-Volt at home, in FK mode, with primitive visuals.
    ///
    /// # Errors
    /// [`VizError`] if the visuals cannot be built (never for the built-in arm).
    pub fn new(arm: Arm) -> Result<Self, VizError> {
        let visuals = ArmVisuals::primitives(&arm)?;
        let home = arm.home();
        let camera = OrbitCamera::preset(
            ViewPreset::Iso,
            default_camera_target(&arm),
            default_camera_distance(&arm),
        );
        let manipulability_home = arm.manipulability(&home);
        let target = TargetInput::from_xyzpr(&arm.fk_xyzpr(&home));
        let is_lab_volt = is_lab_volt(&arm);
        let mut state = Self {
            visuals,
            collision_visuals: None,
            show_collision: false,
            model_source: "built-in Lab-Volt 5150 (primitive visuals)".into(),
            robot_name: if is_lab_volt {
                "Lab-Volt 5150".into()
            } else {
                "5-DOF arm".into()
            },
            is_lab_volt,
            gripper_fraction: 0.5,
            fit_pending: false,
            mode: Mode::Fk,
            joints_deg: joints_to_deg(&home),
            gripper_mm: 20.0,
            target,
            keep_world_orientation: false,
            fixed_target_pose: None,
            ik: None,
            picked: None,
            animation: None,
            plan: None,
            move_kind: MoveKind::Joint,
            speed_factor: 1.0,
            options: SceneOptions::default(),
            camera,
            status: String::new(),
            reach: super::reach_overlay::ReachOverlay::new(&arm),
            manipulability_home,
            arm,
        };
        state.solve();
        Ok(state)
    }

    /// The arm's configuration (rad).
    #[must_use]
    pub fn q(&self) -> Joints {
        joints_from_deg(self.joints_deg)
    }

    /// The configuration the solid arm shows: the animation's, else the chosen candidate's
    /// in IK mode, else the current one.
    #[must_use]
    pub fn shown_q(&self) -> Joints {
        if let Some(animation) = &self.animation {
            return animation.current();
        }
        if self.mode == Mode::Ik
            && let Some(q) = self.selected_q()
        {
            return q;
        }
        self.q()
    }

    /// The index of the candidate the arm would move to: the picked one, else the choice.
    #[must_use]
    pub fn selected(&self) -> Option<usize> {
        let ik = self.ik.as_ref()?;
        match self.picked {
            Some(i)
                if ik
                    .candidates
                    .candidates
                    .get(i)
                    .is_some_and(|c| c.q.is_some()) =>
            {
                Some(i)
            }
            _ => ik.chosen,
        }
    }

    /// The joint values of [`AppState::selected`].
    #[must_use]
    pub fn selected_q(&self) -> Option<Joints> {
        let i = self.selected()?;
        self.ik.as_ref()?.candidates.candidates.get(i)?.q
    }

    /// Solves the current target from the current configuration, updating [`AppState::ik`].
    pub fn solve(&mut self) {
        let current = self.q();
        match self.solve_inner(&current) {
            Ok(view) => self.ik = Some(view),
            Err(e) => {
                // Only invalid input ends up here (non-finite numbers).
                self.ik = None;
                self.status = format!("cannot solve: {e}");
            }
        }
        self.replan();
    }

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

    /// Switches to FK or IK. Into IK, the target starts at the shown pose, so that the arm
    /// stays where it is (the current configuration is then the chosen solution).
    pub fn set_mode(&mut self, mode: Mode) {
        if mode == self.mode {
            return;
        }
        if let Some(a) = self.animation.take() {
            self.joints_deg = joints_to_deg(&a.current());
        }
        self.mode = mode;
        if mode == Mode::Ik {
            let q = self.q();
            self.target = TargetInput::from_xyzpr(&self.arm.fk_xyzpr(&q));
            self.fixed_target_pose = Some(self.arm.fk(&q));
            self.picked = None;
        }
        self.solve();
    }

    /// Picks candidate `i` instead of the paper's choice (`None` returns to the choice).
    pub fn pick(&mut self, i: Option<usize>) {
        self.picked = i;
        self.replan();
    }

    fn solve_inner(&self, current: &Joints) -> Result<IkView, IkError> {
        let (pose, projected_rad) = match (&self.fixed_target_pose, self.keep_world_orientation) {
            (Some(fixed), true) => {
                let mut wanted = *fixed;
                wanted.translation.vector = self.target.to_xyzpr().position;
                self.arm.nearest_reachable(&wanted)?
            }
            _ => (
                self.arm.pose_from_xyzpr(&self.target.to_xyzpr(), current)?,
                0.0,
            ),
        };
        let candidates = self.arm.ik_candidates(&pose, current)?;
        let best = candidates.best();
        let failure = match best {
            Some(_) => None,
            None => Some(wording::ik_error(&candidates.failure())),
        };
        Ok(IkView {
            pose,
            chosen: best.map(|b| b.index),
            failure,
            candidates,
            projected_rad,
        })
    }

    /// Sets the target and solves it.
    pub fn set_target(&mut self, target: TargetInput) {
        self.target = target;
        self.picked = None;
        self.solve();
    }

    /// Loads a Table 2 case (1 to 4): its joints in FK mode, its pose as the IK target.
    pub fn load_table2(&mut self, case: usize) {
        let Some(c) = paper::TABLE_2.get(case.wrapping_sub(1)) else {
            return;
        };
        if !self.is_lab_volt {
            self.status = "Table 2 is the Lab-Volt 5150's; this arm has other kinematics".into();
            return;
        }
        let q = joints_from_deg(c.joints_deg);
        self.animation = None;
        self.picked = None;
        self.target = TargetInput::from_xyzpr(&self.arm.fk_xyzpr(&q));
        if self.mode == Mode::Fk {
            self.joints_deg = c.joints_deg;
        }
        self.solve();
        self.status = format!("Table 2, case {}", c.case);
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
            Some(Err(why)) => self.status = format!("cannot move: {why}"),
            None => self.status = "nothing to move to".into(),
        }
    }

    /// Advances the animation by `dt_s` seconds; at its end the arm is at the target and the
    /// target is solved anew from there. Returns whether something moved.
    pub fn advance(&mut self, dt_s: f64) -> bool {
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
                self.joints_deg = joints_to_deg(&end);
            }
            self.picked = None;
            self.solve();
        }
        true
    }

    /// Manipulability of the shown configuration, and its ratio to the home value.
    #[must_use]
    pub fn manipulability(&self) -> (f64, f64) {
        let w = self.arm.manipulability(&self.shown_q());
        let ratio = if self.manipulability_home > 0.0 {
            w / self.manipulability_home
        } else {
            1.0
        };
        (w, ratio)
    }

    /// Warnings to show: unreachable target, projected orientation, near a singularity.
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.mode == Mode::Ik
            && let Some(ik) = &self.ik
        {
            {
                if let Some(why) = &ik.failure {
                    out.push(format!("Target not reachable: {why}"));
                }
                if let Some(Err(why)) = &self.plan {
                    out.push(format!("Move cannot be planned: {why}"));
                }
                if let (Some(Ok(plan)), Some(d)) = (&self.plan, self.arm.dynamics())
                    && let Some((k, t, torque, limit)) = super::torques::first_over_limit(
                        &plan.samples,
                        &plan.tau,
                        &d.effort_limits(),
                    )
                {
                    out.push(format!(
                        "The move exceeds an effort limit: at t = {t:.2} s {} needs {} N·m, \
                         its limit is {} N·m",
                        wording::joint_label(k),
                        wording::fixed(torque, 2),
                        wording::fixed(limit, 2)
                    ));
                }
                if ik.projected_rad > 1e-9 {
                    out.push(format!(
                        "Orientation projected into the arm's plane by {:.2}°",
                        ik.projected_rad.to_degrees()
                    ));
                }
            }
        }
        if let super::torques::TorqueBars::Gravity(bars) = self.torque_bars() {
            for bar in bars.iter().filter(|b| b.load == super::torques::Load::Over) {
                out.push(format!(
                    "{} needs {} N·m to hold this pose, over its effort limit of {} N·m",
                    bar.label,
                    wording::fixed(bar.torque_nm, 2),
                    wording::fixed(bar.limit_nm.unwrap_or(f64::NAN), 2)
                ));
            }
        }
        let (w, ratio) = self.manipulability();
        if ratio < SINGULARITY_FRACTION {
            out.push(format!(
                "Near a singularity: manipulability {w:.2e} ({:.1} % of home)",
                ratio * 100.0
            ));
        }
        out
    }

    /// The trail of the planned move (tool points), when there is one.
    #[must_use]
    pub fn trail(&self) -> Vec<Point3<f64>> {
        if let Some(a) = &self.animation {
            return a.tool_path(&self.arm, 96);
        }
        match (self.mode, &self.plan) {
            (Mode::Ik, Some(Ok(plan))) => plan.tool_path(&self.arm, 96),
            _ => Vec::new(),
        }
    }

    /// The scene to draw now.
    #[must_use]
    pub fn scene(&self) -> Scene {
        let q = self.shown_q();
        let trail = self.trail();
        let ik_mode = self.mode == Mode::Ik;
        let ik = self.ik.as_ref().filter(|_| ik_mode);
        let current = self.q();
        let show_current_ghost = ik_mode && (q - current).amax() > 1e-6;
        let (azimuth_rad, pitch_rad) = if ik_mode {
            let t = self.target.to_xyzpr();
            (t.position.y.atan2(t.position.x), t.pitch)
        } else {
            let x = self.arm.fk_xyzpr(&q);
            (x.position.y.atan2(x.position.x), x.pitch)
        };
        let input = ArmSceneInput {
            arm: &self.arm,
            visuals: self.shown_visuals(),
            q: &q,
            gripper: Gripper {
                opening_m: self.gripper_mm * 1e-3,
                fraction: self.gripper_fraction,
            },
            target: ik.map(|v| &v.pose),
            candidates: ik.map(|v| &v.candidates),
            chosen: if self.animation.is_some() {
                None
            } else {
                self.selected()
            },
            ghost_of: show_current_ghost.then_some(&current),
            trail: &trail,
            workspace: Some(WorkspaceSlice {
                azimuth_rad,
                pitch_rad,
            }),
        };
        let mut scene = arm_scene::build_scene(&input, &self.options);
        self.reach.add_to_scene(&mut scene, &self.camera); // the reachability overlay
        scene
    }

    /// Zooms the camera by `factor` (above 1: farther), at most ×1.5 or ÷1.5 a call (one
    /// fast wheel flick), and never farther than [`MAX_VIEW_DISTANCE_FACTOR`] times the
    /// arm's framing distance (so the arm cannot shrink to a few pixels).
    pub fn zoom_view(&mut self, factor: f64) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        self.camera.zoom(factor.clamp(1.0 / 1.5, 1.5));
        let max = MAX_VIEW_DISTANCE_FACTOR * default_camera_distance(&self.arm);
        self.camera.distance_m = self.camera.distance_m.min(max);
    }

    /// Moves the target so that it lies on the ray from the camera through a pixel, at the
    /// depth it had (the drag plane faces the camera). `width`/`height` are the view's size.
    pub fn drag_target_to_pixel(&mut self, pixel: nalgebra::Point2<f64>, width: u32, height: u32) {
        let old = Vector3::from(self.target.xyz_mm) * 1e-3;
        let forward = self.camera.basis_in_world().forward_in_world.into_inner();
        let (origin, direction) = self.camera.ray_through_pixel(&pixel, width, height);
        let denom = direction.dot(&forward);
        if denom.abs() < 1e-9 {
            return;
        }
        let t = (old - origin.coords).dot(&forward) / denom;
        if !(t.is_finite() && t > 0.0) {
            return;
        }
        let p = origin + direction.into_inner() * t;
        let mut target = self.target;
        target.xyz_mm = [p.x * 1e3, p.y * 1e3, p.z * 1e3];
        self.target = target;
        self.picked = None;
        self.solve();
    }

    /// The visuals drawn now: the collision geometry's when asked for and known.
    #[must_use]
    pub fn shown_visuals(&self) -> &ArmVisuals {
        match (&self.collision_visuals, self.show_collision) {
            (Some(c), true) => c,
            _ => &self.visuals,
        }
    }

    /// Whether a gripper control applies (the primitive fingers or the file's gripper joints).
    #[must_use]
    pub fn has_gripper(&self) -> bool {
        let v = self.shown_visuals();
        v.has_primitive_fingers() || !v.gripper_joints.is_empty()
    }

    /// Frames the solid arm in the camera (for a view `aspect` = width / height), keeping
    /// the camera's direction.
    pub fn fit_camera(&mut self, aspect: f64) {
        let mut options = SceneOptions::arm_only_flat();
        options.flat_lighting = false;
        let mut only_arm = self.clone();
        only_arm.options = options;
        only_arm.mode = Mode::Fk;
        only_arm.animation = None;
        if let Some((min, max)) = only_arm.scene().bounds() {
            self.camera.fit_box(&min, &max, aspect);
        }
    }

    /// Replaces the arm by a URDF model's, its visuals (and collision geometry) built from
    /// `source`, keeping the view options, the mode and the camera's direction; the camera
    /// is fitted to the new arm. `name` names the file in messages.
    ///
    /// # Errors
    /// [`VizError`] only if a primitive is refused by the renderer (never for a model the
    /// loader accepted); the state is then unchanged.
    pub fn replace_with_model(
        &mut self,
        model: &lv5150_kin::urdf::UrdfModel,
        name: &str,
        source: &mut dyn super::mesh_source::MeshSource,
    ) -> Result<super::urdf_visuals::LoadSummary, VizError> {
        use super::urdf_visuals::{GeometrySet, LoadSummary, visuals_from_model};
        let (visuals, report) = visuals_from_model(model, GeometrySet::Visual, source)?;
        let (collision, _) = visuals_from_model(model, GeometrySet::Collision, source)?;
        let mut next = AppState::new(model.arm.clone())?;
        next.visuals = visuals;
        next.collision_visuals = Some(collision);
        next.show_collision = self.show_collision;
        if !model.name.trim().is_empty() {
            next.robot_name.clone_from(&model.name);
        }
        let summary = LoadSummary {
            robot: next.robot_name.clone(),
            visuals: report,
        };
        next.model_source = format!("{name} ({})", summary.visuals);
        next.options = self.options;
        next.mode = self.mode;
        next.camera.yaw_rad = self.camera.yaw_rad;
        next.camera.pitch_rad = self.camera.pitch_rad;
        next.fit_camera(16.0 / 9.0);
        next.fit_pending = true;
        if next.mode == Mode::Ik {
            next.solve();
        }
        *self = next;
        Ok(summary)
    }

    /// The status of candidate `i` as a short text with details.
    #[must_use]
    pub fn describe_status(status: &CandidateStatus) -> String {
        match status {
            CandidateStatus::OutOfReach { distance } => {
                format!("out of reach by {:.1} mm", distance * 1e3)
            }
            CandidateStatus::OutsideLimits { joints } => {
                let list: Vec<String> = joints.iter().map(|j| format!("q{}", j + 1)).collect();
                format!("outside limits ({})", list.join(", "))
            }
            other => other.name().replace('_', " "),
        }
    }
}

impl AppState {
    /// The torque bars of what is shown: the move's torques at its current time while a
    /// move plays, else the gravity torques of the shown pose.
    #[must_use]
    pub fn torque_bars(&self) -> super::torques::TorqueBars {
        if let Some(why) = super::torques::no_masses_reason(&self.arm) {
            return super::torques::TorqueBars::NoMasses(why);
        }
        if let Some(animation) = &self.animation
            && let Some(tau) = animation.current_tau()
            && let Some(bars) = super::torques::torque_bars(&self.arm, &tau)
        {
            return super::torques::TorqueBars::Move {
                t_s: animation.plan_time_s(),
                bars,
            };
        }
        let g = self
            .arm
            .dynamics()
            .map_or_else(Joints::zeros, |d| d.gravity_torques(&self.shown_q()));
        match super::torques::torque_bars(&self.arm, &g) {
            Some(bars) => super::torques::TorqueBars::Gravity(bars),
            None => super::torques::TorqueBars::NoMasses("No torques.".into()),
        }
    }

    /// The planned move whose torques the plot shows: the one playing, else the plan to the
    /// selected candidate (IK mode).
    #[must_use]
    pub fn torque_plot_move(&self) -> Option<&Animation> {
        if let Some(a) = &self.animation {
            return Some(a);
        }
        match &self.plan {
            Some(Ok(plan)) if self.mode == Mode::Ik => Some(plan),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn zooming_out_is_bounded() {
        let Ok(mut state) = AppState::new(Arm::lab_volt_5150()) else {
            return;
        };
        let start = state.camera.distance_m;
        state.zoom_view(100.0);
        assert!((state.camera.distance_m - 1.5 * start).abs() < 1e-12);
        for _ in 0..100 {
            state.zoom_view(100.0);
        }
        let max = MAX_VIEW_DISTANCE_FACTOR * default_camera_distance(&state.arm);
        assert!((state.camera.distance_m - max).abs() < 1e-12);
        state.zoom_view(f64::NAN);
        assert!((state.camera.distance_m - max).abs() < 1e-12);
    }

    #[test]
    fn unreachable_target_warns() {
        let Ok(mut state) = AppState::new(Arm::lab_volt_5150()) else {
            return;
        };
        state.mode = Mode::Ik;
        state.set_target(TargetInput {
            xyz_mm: [900.0, 0.0, 100.0],
            pitch_deg: 0.0,
            roll_deg: 0.0,
        });
        assert!(state.warnings().iter().any(|w| w.contains("not reachable")));
    }
}
