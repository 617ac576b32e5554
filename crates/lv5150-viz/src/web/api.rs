//! The script API of [`WebViewer`] (`window.lv5150` in `web/main.js`): DOM input, poses,
//! targets, modes and views, and the configuration a link carries. Every value is checked;
//! a bad one is a JS `Error` naming the value and what was expected.

use wasm_bindgen::prelude::*;

use super::entry::WebViewer;
use super::js::js_error;
use super::link::{joints_outside_limits, view_by_name};
use crate::app::state::{Mode, TargetInput};

/// Largest joint angle or target coordinate the JS API takes (deg, mm): beyond any arm.
const MAX_API_MAGNITUDE: f64 = 1.0e5;

/// The names of the five target values, as `setTarget` takes them.
const TARGET_NAMES: [&str; 5] = ["x (mm)", "y (mm)", "z (mm)", "pitch (deg)", "roll (deg)"];

#[wasm_bindgen]
impl WebViewer {
    /// The pointer moved to (`x`, `y`) CSS pixels in the canvas.
    pub fn pointer_move(&mut self, x: f32, y: f32) {
        self.input.pointer_moved(x, y);
    }

    /// A button went down or up (`button` as in DOM events), at `time_s` (the event's
    /// `timeStamp` in seconds, on the clock of the frames' times; optional).
    pub fn pointer_button(
        &mut self,
        x: f32,
        y: f32,
        button: u16,
        pressed: bool,
        time_s: Option<f64>,
    ) {
        self.input.pointer_button(x, y, button, pressed, time_s);
    }

    /// The pointer left the canvas.
    pub fn pointer_leave(&mut self) {
        self.input.pointer_gone();
    }

    /// A finger: `phase` 0 start, 1 move, 2 end, 3 cancel.
    pub fn touch(&mut self, id: u32, phase: u8, x: f32, y: f32) {
        self.input.touch(id, phase, x, y);
    }

    /// A wheel turn (`mode` as `WheelEvent.deltaMode`).
    pub fn wheel(&mut self, dx: f32, dy: f32, mode: u32) {
        self.input.wheel(dx, dy, mode);
    }

    /// The modifier keys now: 1 shift, 2 ctrl, 4 alt, 8 meta.
    pub fn modifiers(&mut self, bits: u8) {
        self.input.set_modifiers(bits);
    }

    /// A key by its DOM name; returns whether the viewer uses it (then the page prevents the
    /// browser's default). The browser's zoom keys are never the viewer's.
    pub fn key(&mut self, name: &str, pressed: bool, repeat: bool) -> bool {
        self.input.key(name, pressed, repeat)
    }

    /// Text pasted from the clipboard.
    pub fn paste(&mut self, text: &str) {
        self.input.paste(text);
    }

    /// The page gained or lost the focus.
    pub fn focus(&mut self, focused: bool) {
        self.input.focus(focused);
    }

    /// FK mode at these five joint angles (deg).
    ///
    /// # Errors
    /// Unless there are five finite angles, each within its joint's limits.
    pub fn set_joints(&mut self, joints_deg: &[f64]) -> Result<(), JsValue> {
        let q: [f64; 5] = joints_deg.try_into().map_err(|_| {
            js_error(format!(
                "setJoints: expected 5 angles (deg), got {}",
                joints_deg.len()
            ))
        })?;
        if let Some((i, bad)) = q
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && v.abs() <= MAX_API_MAGNITUDE))
        {
            return Err(js_error(format!(
                "setJoints: q{} = {bad} is not a usable angle (deg)",
                i + 1
            )));
        }
        if let Some(why) = joints_outside_limits(&self.state.arm, &q) {
            return Err(js_error(format!("setJoints: {why}")));
        }
        self.state.animation = None;
        self.state.mode = Mode::Fk;
        self.state.joints_deg = q;
        self.state.picked = None;
        self.state.solve();
        Ok(())
    }

    /// IK mode with this target: tool point (mm), pitch and roll (deg).
    ///
    /// # Errors
    /// Unless all five are finite and within ±100 000; the message names the one that is
    /// not (a missing one arrives as `NaN`).
    pub fn set_target(
        &mut self,
        x_mm: f64,
        y_mm: f64,
        z_mm: f64,
        pitch_deg: f64,
        roll_deg: f64,
    ) -> Result<(), JsValue> {
        let values = [x_mm, y_mm, z_mm, pitch_deg, roll_deg];
        if let Some((name, bad)) = TARGET_NAMES
            .iter()
            .zip(values)
            .find(|(_, v)| !(v.is_finite() && v.abs() <= MAX_API_MAGNITUDE))
        {
            return Err(js_error(format!(
                "setTarget: {name} is {bad}, not a usable value; expected five numbers: \
                 x, y, z (mm), pitch, roll (deg)"
            )));
        }
        self.state.animation = None;
        self.state.mode = Mode::Ik;
        self.state.set_target(TargetInput {
            xyz_mm: [x_mm, y_mm, z_mm],
            pitch_deg,
            roll_deg,
        });
        Ok(())
    }

    /// The gripper opening (mm, 0 to 50).
    ///
    /// # Errors
    /// Outside 0 to 50 or not a number.
    pub fn set_gripper(&mut self, mm: f64) -> Result<(), JsValue> {
        if !(0.0..=50.0).contains(&mm) {
            return Err(js_error(format!(
                "setGripper: {mm} mm is not within 0 to 50"
            )));
        }
        self.state.gripper_mm = mm;
        Ok(())
    }

    /// `fk`, `ik` or `teleop` (which starts the tracker at the arm's configuration).
    ///
    /// # Errors
    /// For another name.
    pub fn set_mode(&mut self, mode: &str) -> Result<(), JsValue> {
        let mode = match mode.to_ascii_lowercase().as_str() {
            "fk" => Mode::Fk,
            "ik" => Mode::Ik,
            "teleop" => {
                self.state.set_mode(Mode::Teleop);
                return Ok(());
            }
            other => {
                return Err(js_error(format!(
                    "setMode: `{other}`: expected fk, ik or teleop"
                )));
            }
        };
        self.state.animation = None;
        self.state.mode = mode;
        self.state.solve();
        Ok(())
    }

    /// `front`, `side`, `top` or `iso`.
    ///
    /// # Errors
    /// For another name.
    pub fn set_view(&mut self, view: &str) -> Result<(), JsValue> {
        let view = view_by_name("setView:", view).map_err(js_error)?;
        self.state.camera.set_view(view);
        self.state.fit_pending = true;
        Ok(())
    }

    /// Frames the arm in the view (as the fit button and a double-click).
    pub fn fit(&mut self) {
        self.state.fit_pending = true;
    }

    /// Shows the collision geometry instead of the visuals (for an arm from a file).
    pub fn set_collision(&mut self, on: bool) {
        self.state.show_collision = on;
    }

    /// Loads the paper's Table 2 case 1 to 4.
    ///
    /// # Errors
    /// For anything but a whole number from 1 to 4.
    pub fn table2(&mut self, case: f64) -> Result<(), JsValue> {
        let Some(case) = (1..=4_u8).find(|&c| (f64::from(c) - case).abs() < f64::EPSILON) else {
            return Err(js_error(format!(
                "table2: {case} is not a case of the paper's Table 2: expected 1, 2, 3 or 4"
            )));
        };
        self.state.load_table2(usize::from(case));
        Ok(())
    }

    /// Starts the move to the selected candidate (IK mode); returns whether it started.
    pub fn start_move(&mut self) -> bool {
        self.state.start_move();
        self.state.animation.is_some()
    }

    /// Shows a message in the viewer's status line (the page's progress); a file the page
    /// could not open ("cannot open …", e.g. a failed `?urdf=`) goes to the banner over the
    /// 3D view, saying that the previous robot stays.
    pub fn set_status(&mut self, message: &str) {
        let message: String = message.chars().take(500).collect();
        if message.starts_with("cannot open") {
            self.state.post_load_error(&message);
        } else {
            self.state.status = message;
        }
    }
}
