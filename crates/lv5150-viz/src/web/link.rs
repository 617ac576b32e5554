//! What a link (`?joints_deg=…`, `?target=…`, `?view=…`) asks for, checked against the arm
//! and put into the state; what cannot be used is named, never applied silently.

use lv5150_kin::Arm;
use wasm_bindgen::prelude::*;

use super::config::WebConfig;
use super::entry::WebViewer;
use super::js::console_warn;
use crate::app::state::{AppState, Mode, TargetInput};
use crate::camera::ViewPreset;

/// Slack on a joint limit (deg): a value typed as the limit itself is within it.
const LIMIT_SLACK_DEG: f64 = 1e-9;

/// Why `joints_deg` cannot be the arm's configuration: a joint outside its limits, named as
/// the panel names it (`q1` to `q5`) with the value and the limits.
pub(super) fn joints_outside_limits(arm: &Arm, joints_deg: &[f64; 5]) -> Option<String> {
    arm.joints()
        .iter()
        .zip(joints_deg)
        .enumerate()
        .find_map(|(i, (joint, &v))| {
            let (lo, hi) = (joint.lower.to_degrees(), joint.upper.to_degrees());
            (!(lo - LIMIT_SLACK_DEG..=hi + LIMIT_SLACK_DEG).contains(&v)).then(|| {
                format!(
                    "q{} = {v}° is outside its limits, {lo:.1}° to {hi:.1}°",
                    i + 1
                )
            })
        })
}

/// A view preset by name, with a message that names `what` (not a command-line option).
pub(super) fn view_by_name(what: &str, name: &str) -> Result<ViewPreset, String> {
    crate::app::args::parse_view(name)
        .map_err(|_| format!("{what} `{name}`: expected front, side, top or iso"))
}

/// Puts what a link asked for into `state`; what cannot be used is named in the status line
/// and on the console.
pub(super) fn apply_config(state: &mut AppState, config: &WebConfig) {
    let mut problems = config.problems.clone();
    if let Some(view) = config.view {
        state.camera.set_view(view);
    }
    if let Some(mm) = config.gripper_mm {
        state.gripper_mm = mm;
    }
    if let Some(q) = config.joints_deg {
        if let Some(why) = joints_outside_limits(&state.arm, &q) {
            problems.push(format!("joints_deg: {why}"));
        } else {
            state.joints_deg = q;
            state.mode = Mode::Fk;
            state.solve();
        }
    }
    if let Some([x, y, z, pitch, roll]) = config.target {
        state.mode = Mode::Ik;
        state.set_target(TargetInput {
            xyz_mm: [x, y, z],
            pitch_deg: pitch,
            roll_deg: roll,
        });
    }
    if !problems.is_empty() {
        for problem in &problems {
            console_warn(&format!("lv5150: ignored in the link: {problem}"));
        }
        state.status = format!("Ignored in the link: {}", problems.join("; "));
    }
}

#[wasm_bindgen]
impl WebViewer {
    /// Applies what the link asked for (its view, gripper, joints and target) to the arm now
    /// loaded: the page calls it once the robot of `?urdf=` is open (or could not be), so
    /// that `?urdf=…&target=…` solves the target on that robot.
    pub fn apply_link(&mut self) {
        let status = std::mem::take(&mut self.state.status);
        apply_config(&mut self.state, &self.config);
        if self.state.status.is_empty() {
            self.state.status = status;
        }
    }
}
