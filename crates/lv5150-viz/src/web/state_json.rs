//! What the page reads back from [`WebViewer`]: the state as JSON (`lv5150.state()`, for
//! scripts and the tests) and the live text a screen reader hears (status, warnings, tool
//! pose), which the page keeps in an `aria-live` element.

use lv5150_kin::joints_to_deg;
use nalgebra::Point3;
use serde_json::json;
use wasm_bindgen::prelude::*;

use super::entry::WebViewer;
use crate::app::report::CandidateReport;
use crate::app::state::{AppState, Mode};

#[wasm_bindgen]
impl WebViewer {
    /// The state as JSON: backend, mode, joints, tool pose, target, candidates (as
    /// `lv5150 ik --json` reports them), choice, warnings, and where the 3D view and the
    /// tool point are on the canvas.
    #[must_use]
    pub fn state_json(&self) -> String {
        let state = &self.state;
        let shown = state.shown_q();
        let tool = state.arm.fk(&shown);
        let xyzpr = state.arm.fk_xyzpr(&shown);
        let [w, h] = self.view_size_px;
        let ppp = f64::from(self.pixels_per_point);
        let to_css = |p: nalgebra::Point2<f64>| {
            [
                f64::from(self.view_origin_css[0]) + p.x / ppp,
                f64::from(self.view_origin_css[1]) + p.y / ppp,
            ]
        };
        let project = |p: &Point3<f64>| state.camera.project(p, w, h).map(to_css);
        // A millimetre or two inside the closed fingers' tips, as the native pixel tests.
        let tip = tool * Point3::new(0.0, 0.0, -0.002);
        let base = Point3::origin();
        let candidates: Vec<CandidateReport> = state
            .ik
            .as_ref()
            .map(|ik| {
                ik.candidates
                    .candidates
                    .iter()
                    .map(CandidateReport::new)
                    .collect()
            })
            .unwrap_or_default();
        let background = crate::scene::Scene::new().background;
        let srgb8 = |v: f32| (f64::from(v).clamp(0.0, 1.0) * 255.0).round();
        // The widget with the keyboard focus, in CSS pixels of the canvas (where a test taps).
        let ctx = &self.gpu.egui_ctx;
        let focused = ctx
            .memory(egui::Memory::focused)
            .and_then(|id| ctx.read_response(id))
            .map(|r| [r.rect.min.x, r.rect.min.y, r.rect.width(), r.rect.height()]);
        json!({
            "backend": self.backend,
            "adapter": self.adapter,
            "mode": match state.mode { Mode::Fk => "fk", Mode::Ik => "ik", Mode::Teleop => "teleop" },
            "model": state.model_source,
            "robot": state.robot_name,
            "is_lab_volt": state.is_lab_volt,
            "show_collision": state.show_collision,
            "mesh_instances": state.scene().instances.len(),
            "joints_deg": state.joints_deg,
            "shown_joints_deg": joints_to_deg(&shown),
            "gripper_mm": state.gripper_mm,
            "tool_mm": [xyzpr.position.x * 1e3, xyzpr.position.y * 1e3, xyzpr.position.z * 1e3],
            "tool_pitch_deg": xyzpr.pitch.to_degrees(),
            "tool_roll_deg": xyzpr.roll.to_degrees(),
            "target": {
                "xyz_mm": state.target.xyz_mm,
                "pitch_deg": state.target.pitch_deg,
                "roll_deg": state.target.roll_deg,
            },
            "candidates": candidates,
            "chosen": state.ik.as_ref().and_then(|ik| ik.chosen),
            "selected": state.selected(),
            "failure": state.ik.as_ref().and_then(|ik| ik.failure.clone()),
            "warnings": state.warnings(),
            "status": state.status,
            "animating": state.animation.is_some(),
            "teleop": teleop_json(state),
            "view_css": {
                "x": self.view_origin_css[0],
                "y": self.view_origin_css[1],
                "width": f64::from(w) / ppp,
                "height": f64::from(h) / ppp,
            },
            "pixels_per_point": self.pixels_per_point,
            "egui_zoom": self.gpu.egui_ctx.zoom_factor(),
            "tool_tip_css": project(&tip),
            "base_css": project(&base),
            "background_srgb8": [srgb8(background.r), srgb8(background.g), srgb8(background.b)],
            "frames": self.frames,
            "first_frame_s": self.first_view_frame_s,
            "focused_css": focused,
        })
        .to_string()
    }

    /// What a screen reader should hear of the viewer now: the mode, the tool pose, the
    /// warnings and the status line, one sentence each.
    #[must_use]
    pub fn live_text(&self) -> String {
        let state = &self.state;
        let x = state.arm.fk_xyzpr(&state.shown_q());
        let mut lines = vec![format!(
            "{} mode. Tool at x {:.1}, y {:.1}, z {:.1} mm, pitch {:.1}°, roll {:.1}°.",
            match state.mode {
                Mode::Fk => "FK",
                Mode::Ik => "IK",
                Mode::Teleop => "Teleop",
            },
            x.position.x * 1e3,
            x.position.y * 1e3,
            x.position.z * 1e3,
            x.pitch.to_degrees(),
            x.roll.to_degrees()
        )];
        if state.mode == Mode::Teleop {
            lines.push(format!("{}.", state.teleop.status_text()));
        }
        for warning in state.warnings() {
            lines.push(format!("Warning: {warning}."));
        }
        if !state.status.is_empty() {
            lines.push(state.status.clone());
        }
        lines.join("\n")
    }
}

/// Teleop mode's part of the state: the target (mm), the last tick's status (its words and
/// its parts), the trail's length and the rows recorded.
fn teleop_json(state: &AppState) -> serde_json::Value {
    let t = &state.teleop;
    let p = t.target.translation.vector * 1e3;
    let status = t.last.as_ref().map(|s| &s.status);
    json!({
        "target_mm": [p.x, p.y, p.z],
        "status": t.status_text(),
        "state": status.map(|s| s.state.name()),
        "clamped_mm": status.map(|s| s.clamped * 1e3),
        "projected_deg": status.map(|s| s.projected.to_degrees()),
        "at_limits": status.map(|s| s.at_limits.iter().map(|i| i + 1).collect::<Vec<_>>()),
        "rate_limited": status.map(|s| s.rate_limited),
        "trail_points": t.trail.len(),
        "recording": t.recording.is_on(),
        "recorded_rows": t.recording.rows().len(),
        "time_s": t.time_s,
    })
}
