//! Teleop mode on the page: its script API (`window.lv5150.teleop`, `teleopRecord`,
//! `teleopCsv` in `web/main.js`) and the browser's Gamepad API read into the jog once a
//! frame.

use nalgebra::Vector3;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use super::entry::WebViewer;
use super::js::js_error;
use crate::app::gamepad::PadReading;
use crate::app::state::{AppState, Jog, Mode};

/// Largest target coordinate the API takes (mm): beyond any arm.
const MAX_API_MM: f64 = 1.0e5;

#[wasm_bindgen]
impl WebViewer {
    /// Teleop mode (switched to, from the arm's configuration, when not on) with the
    /// target's position at `x_mm`, `y_mm`, `z_mm` (root frame); its orientation stays. The
    /// arm follows frame by frame at its joint speeds.
    ///
    /// # Errors
    /// Unless all three are finite and within ±100 000; the message names the one that is
    /// not.
    pub fn teleop(&mut self, x_mm: f64, y_mm: f64, z_mm: f64) -> Result<(), JsValue> {
        let values = [x_mm, y_mm, z_mm];
        if let Some((name, bad)) = ["x (mm)", "y (mm)", "z (mm)"]
            .iter()
            .zip(values)
            .find(|(_, v)| !(v.is_finite() && v.abs() <= MAX_API_MM))
        {
            return Err(js_error(format!(
                "teleop: {name} is {bad}, not a usable value; expected three numbers: \
                 x, y, z (mm)"
            )));
        }
        self.state.set_mode(Mode::Teleop);
        self.state
            .set_teleop_position(&(Vector3::new(x_mm, y_mm, z_mm) * 1e-3));
        Ok(())
    }

    /// Starts (`true`) or stops recording Teleop mode's commands (a new recording drops the
    /// last).
    pub fn teleop_record(&mut self, on: bool) {
        self.state.set_recording(on);
    }

    /// Teleop mode's recording as CSV (what the panel's "save CSV" downloads).
    #[must_use]
    pub fn teleop_csv(&self) -> String {
        self.state.teleop.recording.to_csv()
    }

    /// The recording as CSV when the panel's "save CSV" was pressed since the last call,
    /// once (the page downloads it).
    pub fn take_recording_request(&mut self) -> Option<String> {
        std::mem::take(&mut self.recording_requested).then(|| self.teleop_csv())
    }
}

/// Reads the first connected gamepad into the Teleop jog (in Teleop mode); returns whether
/// one is connected (then the page keeps drawing frames to read it). The standard mapping:
/// the left stick moves the target in the view's horizontal plane, the right stick up and
/// down (vertical) and rolls it (horizontal), the d-pad pitches it.
pub(super) fn poll_gamepad(state: &mut AppState) -> bool {
    state.teleop.jog_pad = Jog::default();
    if state.mode != Mode::Teleop {
        return false;
    }
    let Some(pads) = web_sys::window().and_then(|w| w.navigator().get_gamepads().ok()) else {
        return false;
    };
    let Some(pad) = pads
        .iter()
        .filter_map(|p| p.dyn_into::<web_sys::Gamepad>().ok())
        .find(web_sys::Gamepad::connected)
    else {
        return false;
    };
    let axes: Vec<f64> = pad
        .axes()
        .iter()
        .map(|a| a.as_f64().unwrap_or(0.0))
        .collect();
    let buttons: Vec<f64> = pad
        .buttons()
        .iter()
        .map(|b| {
            b.dyn_into::<web_sys::GamepadButton>()
                .map_or(0.0, |b| b.value())
        })
        .collect();
    let axis = |i: usize| axes.get(i).copied().unwrap_or(0.0);
    let button = |i: usize| buttons.get(i).copied().unwrap_or(0.0);
    // The standard mapping's sticks are down-positive.
    let reading = PadReading {
        left: [axis(0), -axis(1)],
        right: [axis(2), -axis(3)],
        dpad_up_down: [button(12), button(13)],
    };
    state.teleop.jog_pad = reading.jog();
    true
}
