//! The viewer's state and its logic, independent of any window or GUI toolkit (so the browser
//! build shares it): joints, target, IK candidates, the move animation, the camera.
//!
//! This file holds [`AppState`] itself, its construction (the built-in arm, or a URDF
//! model's) and the FK/IK mode; the rest of its logic is in the parts:
//!
//! - `target`: the IK target as a person enters it, and solving it ([`TargetInput`], [`IkView`]);
//! - `moves`: a planned move and its playback ([`Animation`], [`MoveKind`]);
//! - `view`: the scene to draw and the camera (zoom, fit);
//! - `readouts`: what the panels read off the state (warnings, manipulability, torques);
//! - `teleop`: Teleop mode, the core's tracker following a target once a frame ([`Teleop`]);
//! - `recording`: Teleop mode's recording of the commands as CSV ([`TeleopRecording`]).

mod moves;
mod readouts;
mod recording;
mod target;
mod teleop;
mod view;

pub use moves::{Animation, MoveKind};
pub use recording::{
    MAX_RECORDED_ROWS, RECORDING_CSV_HEADER, RecordedRow, TeleopRecording, unused_path, utc_stamp,
};
pub use target::{IkView, TargetInput, within_limits_representative};
pub use teleop::{Jog, MAX_TELEOP_DT_S, TRAIL_SECONDS, Teleop, TrailPoint};
pub use view::TELEOP_TARGET_TRAIL_COLOR;

use lv5150_kin::{Arm, Joints, joints_from_deg, joints_to_deg, paper};
use nalgebra::Isometry3;

use super::arm_scene::{ArmVisuals, SceneOptions, default_camera_distance, default_camera_target};
use super::mesh_source::MeshSource;
use super::reach::overlay::ReachOverlay;
use super::urdf_visuals::{GeometrySet, LoadSummary, visuals_from_model};
use crate::camera::{OrbitCamera, ViewPreset};
use crate::error::VizError;

/// Which way the arm is being set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// By joint values.
    Fk,
    /// By a target pose.
    Ik,
    /// By a target the arm follows at its joint speeds (the core's tracker, once a frame).
    Teleop,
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
    /// What the loaded file says that loads but is doubtful (the loader's warnings, e.g. a
    /// link whose inertia is not a rigid body's), a sentence each; shown with the warnings.
    pub model_warnings: Vec<String>,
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
    /// A message for the person (what was opened or saved, progress); shown at the panel's
    /// foot.
    pub status: String,
    /// What went wrong and the person must see: a robot that could not be opened, a move
    /// refused. Shown in a banner over the 3D view until dismissed or replaced (a robot
    /// opened starts without one). Set by [`AppState::post_error`].
    pub error: Option<String>,
    /// The reachability overlay (`app/reach/overlay.rs`); a new arm starts without a map.
    pub reach: ReachOverlay,
    /// Teleop mode's target, tracker, trail and recording.
    pub teleop: Teleop,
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
        let teleop = Teleop::new(&arm, &home);
        let mut state = Self {
            visuals,
            collision_visuals: None,
            show_collision: false,
            model_source: "built-in Lab-Volt 5150 (primitive visuals)".into(),
            model_warnings: Vec::new(),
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
            error: None,
            reach: ReachOverlay::new(&arm),
            teleop,
            manipulability_home,
            arm,
        };
        state.solve();
        Ok(state)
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
        source: &mut dyn MeshSource,
    ) -> Result<LoadSummary, VizError> {
        let (visuals, mut report) = visuals_from_model(model, GeometrySet::Visual, source)?;
        let (collision, collision_report) =
            visuals_from_model(model, GeometrySet::Collision, source)?;
        // The summary lists what is not drawn of both sets, each entry saying which.
        report.skipped.extend(collision_report.skipped);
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
        next.model_warnings = model.warnings.iter().map(ToString::to_string).collect();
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

    /// Shows `message` in the banner over the 3D view (the window's and the page's), in place
    /// of an earlier one; the status line says it too.
    pub fn post_error(&mut self, message: impl Into<String>) {
        let message: String = message.into();
        self.status.clone_from(&message);
        self.error = Some(message);
    }

    /// Says why a robot could not be opened (`why`, a sentence such as the loader's error),
    /// and that the robot shown is still the previous one.
    pub fn post_load_error(&mut self, why: &str) {
        let why = why.trim().trim_end_matches('.');
        let why = if why.is_empty() {
            "the robot could not be opened"
        } else {
            why
        };
        self.post_error(format!(
            "{why}. Still showing the previous robot, {}.",
            self.robot_name
        ));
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

    /// Switches to FK, IK or Teleop. Into IK, the target starts at the shown pose, so that
    /// the arm stays where it is (the current configuration is then the chosen solution);
    /// into Teleop, the tracker starts at the current configuration, its target at the tool.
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
        if mode == Mode::Teleop {
            self.restart_teleop();
        }
        self.solve();
    }
}
