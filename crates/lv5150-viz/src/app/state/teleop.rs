//! Teleop mode: a 6-D target moved by a drag, keys or a gamepad ([`Jog`]), which the core's
//! [`Tracker`] follows once a frame with the frame's time step, so that the arm moves at
//! its joint speeds and never jumps; the trail of the target and of the tool over the last
//! seconds; the recording of the commands (`recording`).

use std::collections::VecDeque;

use lv5150_kin::{Arm, Joints, TrackStep, Tracker, TrackerOptions, joints_to_deg};
use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3};

use super::recording::TeleopRecording;
use super::{AppState, Mode};

/// How long the trail of the target and the tool reaches back (s).
pub const TRAIL_SECONDS: f64 = 4.0;
/// At most this many trail points are kept, whatever the frame rate.
const MAX_TRAIL_POINTS: usize = 2048;
/// A longer frame moves the target as if it lasted this long (s): a stalled window never
/// throws the target far (the tracker bounds its own step likewise).
pub const MAX_TELEOP_DT_S: f64 = 0.1;

/// What the keys or a gamepad ask of the target this frame, each value from −1 to 1 (full
/// speed).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jog {
    /// Along the view's right, away from the viewer (both horizontal) and up.
    pub right_forward_up: [f64; 3],
    /// Pitch the approach up (+) or down, roll about the approach (+ counterclockwise seen
    /// from behind the tool).
    pub pitch_roll: [f64; 2],
}

impl Jog {
    /// No motion asked for.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.right_forward_up
            .iter()
            .chain(&self.pitch_roll)
            .all(|v| *v == 0.0)
    }

    /// The sum of two jogs, each value within −1 to 1 (a non-finite value counts as 0).
    #[must_use]
    pub fn plus(&self, other: &Jog) -> Jog {
        let add = |a: f64, b: f64| {
            let s = a + b;
            if s.is_finite() {
                s.clamp(-1.0, 1.0)
            } else {
                0.0
            }
        };
        Jog {
            right_forward_up: std::array::from_fn(|i| {
                add(self.right_forward_up[i], other.right_forward_up[i])
            }),
            pitch_roll: std::array::from_fn(|i| add(self.pitch_roll[i], other.pitch_roll[i])),
        }
    }
}

/// One point of the trail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrailPoint {
    /// Teleop time (s).
    pub t_s: f64,
    /// Where the target was (root frame, m).
    pub target: Point3<f64>,
    /// Where the tool was (root frame, m).
    pub tool: Point3<f64>,
}

/// Teleop mode's state.
#[derive(Clone, Debug)]
pub struct Teleop {
    /// The tracker, or why there is none (the arm's speed limits are not usable).
    tracker: Result<Tracker, String>,
    /// The target (`root_from_tool`).
    pub target: Isometry3<f64>,
    /// The last tick, once there was one.
    pub last: Option<TrackStep>,
    /// What the keys ask for (set by the panel each frame).
    pub jog_keys: Jog,
    /// What a gamepad asks for (set by the front end each frame).
    pub jog_pad: Jog,
    /// Target speed at full jog (mm/s).
    pub speed_mm_s: f64,
    /// Target turn rate at full jog (deg/s).
    pub turn_deg_s: f64,
    /// The last [`TRAIL_SECONDS`] of target and tool positions.
    pub trail: VecDeque<TrailPoint>,
    /// Time spent in Teleop mode (s): the sum of the ticks' steps.
    pub time_s: f64,
    /// The recording of the commands.
    pub recording: TeleopRecording,
    /// The last tick moved the arm.
    moved: bool,
}

impl Teleop {
    /// At `q` (rad), the target at the tool, with the arm's speed limits.
    #[must_use]
    pub fn new(arm: &Arm, q: &Joints) -> Self {
        Self {
            tracker: Tracker::new(arm, q, TrackerOptions::for_arm(arm))
                .map_err(|e| format!("cannot track with this arm: {e}")),
            target: arm.fk(q),
            last: None,
            jog_keys: Jog::default(),
            jog_pad: Jog::default(),
            speed_mm_s: 100.0,
            turn_deg_s: 45.0,
            trail: VecDeque::new(),
            time_s: 0.0,
            recording: TeleopRecording::default(),
            moved: false,
        }
    }

    /// Starts again at `q`, the target at the tool; the speeds and the recording stay.
    pub fn restart(&mut self, arm: &Arm, q: &Joints) {
        let mut next = Teleop::new(arm, q);
        next.speed_mm_s = self.speed_mm_s;
        next.turn_deg_s = self.turn_deg_s;
        next.time_s = self.time_s;
        next.recording = std::mem::take(&mut self.recording);
        *self = next;
    }

    /// Why there is no tracker, if there is none.
    #[must_use]
    pub fn error(&self) -> Option<&str> {
        self.tracker.as_ref().err().map(String::as_str)
    }

    /// The keys' and the gamepad's jog together.
    #[must_use]
    pub fn jog(&self) -> Jog {
        self.jog_keys.plus(&self.jog_pad)
    }

    /// Whether the next frame is needed soon: a jog is held, or the arm is still on its way.
    #[must_use]
    pub fn wants_frames(&self) -> bool {
        !self.jog().is_zero()
            || self.moved
            || self.last.as_ref().is_some_and(|s| s.status.rate_limited)
    }

    /// The trail's target and tool points, oldest first.
    #[must_use]
    pub fn trail_points(&self) -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
        self.trail.iter().map(|p| (p.target, p.tool)).unzip()
    }

    /// The status line: the tracker's last status (state, clamped by, orientation turned
    /// by, joints at a limit, rate limited, branch changed).
    #[must_use]
    pub fn status_text(&self) -> String {
        match (&self.tracker, &self.last) {
            (Err(e), _) => format!("Teleop: {e}"),
            (Ok(_), None) => "Teleop: following the target".to_owned(),
            (Ok(_), Some(step)) => format!("Teleop: {}", step.status),
        }
    }
}

/// How far from the root the target may go (m): half as far again as the arm reaches.
fn target_bound(arm: &Arm) -> f64 {
    let dh = arm.dh();
    1.5 * (dh.a2.abs() + dh.a3.abs() + dh.d5.abs()) + dh.d1.abs() + 0.1
}

/// `p` moved onto the ball of [`target_bound`] when outside it (a non-finite `p`: `None`).
fn bounded(arm: &Arm, p: Vector3<f64>) -> Option<Vector3<f64>> {
    if !p.iter().all(|v| v.is_finite()) {
        return None;
    }
    let r = target_bound(arm);
    let n = p.norm();
    Some(if n > r { p * (r / n) } else { p })
}

impl AppState {
    /// One Teleop frame of `dt_s` seconds: the target moved by the jog, one tracker tick
    /// towards it, the arm set to the command; returns whether more frames are needed soon.
    /// A zero (or non-finite) step does nothing.
    pub(super) fn teleop_tick(&mut self, dt_s: f64) -> bool {
        let dt = if dt_s.is_finite() {
            dt_s.clamp(0.0, MAX_TELEOP_DT_S)
        } else {
            0.0
        };
        if dt <= 0.0 {
            return self.teleop.wants_frames();
        }
        self.jog_target(dt);
        let q = self.q();
        let teleop = &mut self.teleop;
        let Ok(tracker) = teleop.tracker.as_mut() else {
            return false;
        };
        // The joints were set from outside (home, the page's setJoints): start from there.
        if (tracker.command() - q).amax() > 1e-9 && tracker.reset(&self.arm, &q).is_err() {
            return false;
        }
        let step = tracker.step(&self.arm, &teleop.target, dt);
        teleop.time_s += dt;
        teleop.moved = (step.q - q).amax() > 1e-12;
        if !teleop.recording.push(teleop.time_s, &step.q, &step.status) {
            self.status = "Teleop: the recording is full and has stopped".into();
        }
        let now = teleop.time_s;
        teleop.trail.push_back(TrailPoint {
            t_s: now,
            target: Point3::from(teleop.target.translation.vector),
            tool: Point3::from(self.arm.fk(&step.q).translation.vector),
        });
        while teleop
            .trail
            .front()
            .is_some_and(|p| p.t_s < now - TRAIL_SECONDS)
            || teleop.trail.len() > MAX_TRAIL_POINTS
        {
            teleop.trail.pop_front();
        }
        self.joints_deg = joints_to_deg(&step.q);
        teleop.last = Some(step);
        teleop.wants_frames()
    }

    /// Moves the Teleop target by this frame's jog: along the view's horizontal right and
    /// forward and the world's up at [`Teleop::speed_mm_s`], its approach pitched and rolled
    /// at [`Teleop::turn_deg_s`].
    fn jog_target(&mut self, dt: f64) {
        let jog = self.teleop.jog();
        if jog.is_zero() {
            return;
        }
        let right = self.camera.basis_in_world().right_in_world.into_inner();
        let up = Vector3::z();
        let forward = up.cross(&right);
        let [r, f, u] = jog.right_forward_up;
        let step = (right * r + forward * f + up * u) * (self.teleop.speed_mm_s * 1e-3 * dt);
        let target = &mut self.teleop.target;
        if let Some(p) = bounded(&self.arm, target.translation.vector + step) {
            target.translation.vector = p;
        }
        let turn = self.teleop.turn_deg_s.to_radians() * dt;
        let [pitch, roll] = jog.pitch_roll;
        let approach = target.rotation * Vector3::z();
        // The horizontal axis that tilts the approach upwards (the tool's x when vertical).
        let axis = Unit::try_new(approach.cross(&up), 1e-6)
            .unwrap_or_else(|| Unit::new_normalize(target.rotation * Vector3::x()));
        target.rotation = UnitQuaternion::from_axis_angle(&axis, pitch * turn)
            * target.rotation
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll * turn);
        target.rotation.renormalize();
    }

    /// Puts the Teleop target's position at `p` (root frame, m; held within half as far
    /// again as the arm reaches); ignored unless finite.
    pub fn set_teleop_position(&mut self, p: &Vector3<f64>) {
        if let Some(p) = bounded(&self.arm, *p) {
            self.teleop.target.translation.vector = p;
        }
    }

    /// Teleop mode starts again from the arm's current configuration.
    pub fn restart_teleop(&mut self) {
        let q = self.q();
        self.teleop.restart(&self.arm, &q);
    }

    /// Starts or stops recording the commands.
    pub fn set_recording(&mut self, on: bool) {
        if on {
            let now = self.teleop.time_s;
            self.teleop.recording.start(now);
        } else {
            self.teleop.recording.stop();
        }
    }

    /// Whether Teleop mode is on and needs the next frame soon.
    #[must_use]
    pub fn teleop_wants_frames(&self) -> bool {
        self.mode == Mode::Teleop && self.teleop.wants_frames()
    }
}
