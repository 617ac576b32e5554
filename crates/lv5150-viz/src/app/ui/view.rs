//! The view's controls (presets, ghosts, what is drawn, screenshot, URDF) and the 3D view
//! itself: its texture, and the mouse and touch gestures that orbit, pan and zoom the
//! camera or drag the target (IK or Teleop).

use egui::Color32;
use nalgebra::Point2;

use super::gpu::ViewTexture;
use super::{UiRequests, UiState};
use crate::app::arm_scene::ShownCandidates;
use crate::app::reach::view as reach_view;
use crate::app::state::{AppState, Mode};
use crate::camera::ViewPreset;

/// Pixels around the target marker within which a drag grabs the target.
const GRAB_RADIUS_PX: f64 = 18.0;

/// The view presets, the ghosts shown, what else is drawn, the screenshot and the URDF field.
pub(super) fn view_controls(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    requests: &mut UiRequests,
) {
    ui.horizontal(|ui| {
        ui.label("view:");
        for (preset, name) in [
            (ViewPreset::Front, "front"),
            (ViewPreset::Side, "side"),
            (ViewPreset::Top, "top"),
            (ViewPreset::Iso, "iso"),
        ] {
            if ui.button(name).clicked() {
                state.camera.set_view(preset);
                requests.fit = true;
            }
        }
        if ui
            .button("fit")
            .on_hover_text("Frame the arm (or double-click the view)")
            .clicked()
        {
            requests.fit = true;
        }
    });
    ui.label("Drag: orbit · right/middle drag or two fingers: pan · wheel or pinch: zoom");
    ui.horizontal(|ui| {
        let o = &mut state.options;
        ui.label("ghosts:").on_hover_text(
            "Which IK candidates are drawn besides the chosen one: green solutions, orange \
             outside the joint limits, red not a solution",
        );
        for shown in [
            ShownCandidates::Chosen,
            ShownCandidates::Solutions,
            ShownCandidates::All,
        ] {
            ui.selectable_value(&mut o.candidates, shown, shown.name());
        }
    });
    ui.horizontal_wrapped(|ui| {
        let o = &mut state.options;
        ui.checkbox(&mut o.floor_grid, "floor");
        ui.checkbox(&mut o.base_axes, "base axes");
        ui.checkbox(&mut o.tool_axes, "tool axes");
        ui.checkbox(&mut o.trail, "trail");
        ui.checkbox(&mut o.target_marker, "target");
        ui.checkbox(&mut o.workspace, "workspace (this pitch)");
        if state.collision_visuals.is_some() {
            ui.checkbox(&mut state.show_collision, "collision geometry");
        }
    });
    ui.horizontal(|ui| {
        if ui.button("Screenshot").clicked() {
            requests.screenshot = true;
        }
    });
    ui.label(format!("model: {}", state.model_source));
    ui.horizontal(|ui| {
        ui.label("URDF:");
        let field = ui
            .text_edit_singleline(&mut ui_state.urdf_path)
            .on_hover_text(
                "A URDF or xacro file (.urdf.xacro: its arguments take their defaults), or drop a file on the window; Enter opens it",
            );
        let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (ui.button("Open").clicked() || entered) && !ui_state.urdf_path.trim().is_empty() {
            requests.open_urdf = Some(ui_state.urdf_path.trim().into());
        }
    });
}

/// The 3D view: its texture, the gestures over it, the panel toggle, the IK hint or the
/// Teleop status.
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "view sizes are small positive pixel counts"
)]
pub(super) fn view_3d(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    view: Option<ViewTexture>,
    requests: &mut UiRequests,
) {
    let size = ui.available_size();
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    requests.view_size_px = [
        (rect.width() * ppp).round().max(1.0) as u32,
        (rect.height() * ppp).round().max(1.0) as u32,
    ];
    if let Some(view) = view {
        ui.painter().image(
            view.id,
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            Color32::WHITE,
        );
    }
    let pixels = ViewPixels {
        rect,
        ppp,
        size_px: requests.view_size_px,
    };
    if response.drag_started_by(egui::PointerButton::Primary) {
        ui_state.dragging_target =
            state.mode != Mode::Fk && grabs_target(ui, state, &response, &pixels);
    }
    if response.double_clicked() {
        requests.fit = true;
    }
    follow_gestures(ui, state, ui_state, &response, &pixels);
    // The reachability value under the cursor.
    reach_view::hover(ui, &response, rect, ppp, pixels.size_px, state);
    panel_toggle(ui, rect, ui_state);
    // Below the toggle: the errors and warnings, then the mode's help or status.
    let top = super::messages::banner(ui, rect, rect.top() + 34.0, state);
    if state.mode == Mode::Teleop {
        super::teleop::status_overlay(ui, rect, top, state);
    }
    if state.mode == Mode::Ik {
        super::messages::hint(
            ui,
            rect,
            egui::pos2(rect.left() + 8.0, top),
            "Drag the cyan target marker (or shift-drag) to move the target",
        );
    }
}

/// Where the 3D view is on the screen and its size in the texture's pixels.
struct ViewPixels {
    /// The view's rectangle (points).
    rect: egui::Rect,
    /// Pixels per point.
    ppp: f32,
    /// The texture's size (pixels).
    size_px: [u32; 2],
}

impl ViewPixels {
    /// A screen position (points) as a pixel of the view's texture.
    fn to_pixel(&self, p: egui::Pos2) -> Point2<f64> {
        Point2::new(
            f64::from((p.x - self.rect.min.x) * self.ppp),
            f64::from((p.y - self.rect.min.y) * self.ppp),
        )
    }
}

/// Whether a primary drag just started grabs the target (IK or Teleop, not the camera):
/// with shift held, or near the target marker.
fn grabs_target(
    ui: &egui::Ui,
    state: &AppState,
    response: &egui::Response,
    pixels: &ViewPixels,
) -> bool {
    let [w, h] = pixels.size_px;
    let target = nalgebra::Point3::from(state.drag_handle());
    if let (Some(pointer), Some(marker)) = (
        response.interact_pointer_pos(),
        state.camera.project(&target, w, h),
    ) {
        let shift = ui.input(|i| i.modifiers.shift);
        shift || (pixels.to_pixel(pointer) - marker).norm() < GRAB_RADIUS_PX
    } else {
        false
    }
}

/// Moves the camera (or the grabbed target) by this frame's gestures: two fingers pan and
/// pinch; a primary drag orbits or drags the target; a secondary or middle drag pans; the
/// wheel or a pinch over the view zooms.
fn follow_gestures(
    ui: &egui::Ui,
    state: &mut AppState,
    ui_state: &UiState,
    response: &egui::Response,
    pixels: &ViewPixels,
) {
    let multi_touch = ui.input(egui::InputState::multi_touch);
    if let Some(touch) = multi_touch {
        // Two fingers: pan and pinch.
        let d = touch.translation_delta;
        let scale = state.camera.distance_m * 0.0015;
        state
            .camera
            .pan(-f64::from(d.x) * scale, f64::from(d.y) * scale);
        if touch.zoom_delta > 0.0 {
            state.zoom_view(1.0 / f64::from(touch.zoom_delta));
        }
    } else if response.dragged_by(egui::PointerButton::Primary) {
        if ui_state.dragging_target {
            if let Some(pointer) = response.interact_pointer_pos() {
                let [w, h] = pixels.size_px;
                state.drag_target_to_pixel(pixels.to_pixel(pointer), w, h);
            }
        } else {
            let d = response.drag_delta();
            state
                .camera
                .orbit(-f64::from(d.x) * 0.01, f64::from(d.y) * 0.01);
        }
    } else if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
    {
        let d = response.drag_delta();
        let scale = state.camera.distance_m * 0.0015;
        state
            .camera
            .pan(-f64::from(d.x) * scale, f64::from(d.y) * scale);
    }
    if response.hovered() && multi_touch.is_none() {
        let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        if scroll != 0.0 {
            state.zoom_view((-f64::from(scroll) * 0.002).exp());
        }
        if (zoom - 1.0).abs() > 1e-6 && zoom > 0.0 {
            state.zoom_view(1.0 / f64::from(zoom));
        }
    }
}

/// The button at the 3D view's top left that hides or shows the side panel.
fn panel_toggle(ui: &mut egui::Ui, rect: egui::Rect, ui_state: &mut UiState) {
    let toggle = if ui_state.panel_hidden {
        "» panel"
    } else {
        "« panel"
    };
    let toggle_rect = egui::Rect::from_min_size(
        rect.left_top() + egui::vec2(6.0, 6.0),
        egui::vec2(72.0, 22.0),
    );
    if ui
        .put(toggle_rect, egui::Button::new(toggle))
        .on_hover_text("Show or hide the side panel (or drag its edge)")
        .clicked()
    {
        ui_state.panel_hidden = !ui_state.panel_hidden;
    }
}
