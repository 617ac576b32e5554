//! The egui panels over [`AppState`]: FK and IK controls, the candidates table, warnings,
//! view switches, and the 3D view's mouse and touch handling. No window code: the
//! integration (desktop or browser) hands in the 3D view's texture and acts on the returned
//! [`UiRequests`].
//!
//! This file holds the entry point [`show`], what it returns and keeps ([`UiRequests`],
//! [`UiState`]) and the side panel's order; the parts:
//!
//! - `fields`: the number fields (fixed decimals and width, left alone unless typed in);
//! - `joints`: FK mode's joint sliders, pose readout and gripper;
//! - `target`: IK mode's target, move controls and the candidates table;
//! - `teleop`: Teleop mode's speeds, keys, recording, and its status over the 3D view;
//! - `view`: the view switches and the 3D view itself (orbit, pan, zoom, target drag);
//! - `messages`: the banner of errors and warnings over the 3D view, and its hints;
//! - `gpu`: egui on wgpu, shared by the integrations ([`ViewTexture`], [`encode_egui`], …).

mod fields;
mod gpu;
mod joints;
mod messages;
mod target;
mod teleop;
mod view;

pub use gpu::{VIEW_FORMAT, ViewTexture, apply_texture_deltas, encode_egui, ensure_view_texture};

use egui::{Color32, RichText};
use lv5150_kin::{joints_to_deg, paper};

use super::layout;
use super::reach::view as reach_view;
use super::state::{AppState, Mode};
use super::torque::view as torque_view;

/// What the UI asks the integration to do after a frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UiRequests {
    /// The size in pixels the 3D view should be rendered at.
    pub view_size_px: [u32; 2],
    /// Save a screenshot of the 3D view.
    pub screenshot: bool,
    /// Open this robot description.
    pub open_urdf: Option<std::path::PathBuf>,
    /// Frame the arm in the view (the fit button, a view preset, a double-click); done by
    /// [`show`] itself, reported for the integration's information.
    pub fit: bool,
    /// Save Teleop mode's recording as CSV (desktop: a file beside the screenshots; page: a
    /// download).
    pub save_recording: bool,
}

/// UI-only state that is not part of the arm's state.
#[derive(Clone, Debug, Default)]
pub struct UiState {
    /// The path typed into the "Open URDF" field.
    pub urdf_path: String,
    /// A drag in the 3D view is moving the target (not the camera).
    pub dragging_target: bool,
    /// The side panel is collapsed (the 3D view takes the whole width).
    pub panel_hidden: bool,
}

/// The side panel's narrowest width when it opens (points).
pub const PANEL_DEFAULT_WIDTH: f32 = 380.0;
/// The side panel's width when it opens, as a fraction of the window (at least
/// [`PANEL_DEFAULT_WIDTH`], at most [`PANEL_DEFAULT_MAX_WIDTH`]): at 1280 px the candidates
/// table fits.
pub const PANEL_DEFAULT_FRACTION: f32 = 0.39;
/// The side panel's widest when it opens (points).
pub const PANEL_DEFAULT_MAX_WIDTH: f32 = 520.0;
/// The narrowest the side panel may be dragged (points).
pub const PANEL_MIN_WIDTH: f32 = 240.0;
/// The widest the side panel may be, as a fraction of the window: the 3D view keeps the rest.
pub const PANEL_MAX_FRACTION: f32 = 0.45;

/// Draws the whole UI into `ui` (the root of the frame).
pub fn show(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    view: Option<ViewTexture>,
) -> UiRequests {
    let mut requests = UiRequests::default();
    let dropped: Vec<std::path::PathBuf> = ui.input(|i| {
        i.raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_path_buf())
            .collect()
    });
    if let Some(path) = dropped.into_iter().next() {
        ui_state.urdf_path = path.display().to_string();
        requests.open_urdf = Some(path);
    }
    if state.mode == Mode::Teleop {
        teleop::read_keys(ui, state); // held keys, whether or not the panel is shown
    }
    let mut open = !ui_state.panel_hidden;
    // A narrow screen (a phone upright) has the panel below the view, which keeps the width.
    let panel = if layout::is_narrow(ui.available_width()) {
        layout::panel_below_view(ui.max_rect())
    } else {
        let max_width = (ui.available_width() * PANEL_MAX_FRACTION).max(PANEL_MIN_WIDTH);
        let default = (ui.available_width() * PANEL_DEFAULT_FRACTION)
            .clamp(PANEL_DEFAULT_WIDTH, PANEL_DEFAULT_MAX_WIDTH);
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(default.min(max_width))
            .size_range(PANEL_MIN_WIDTH.min(max_width)..=max_width)
    };
    panel.show_collapsible(ui, &mut open, |ui| {
        // The scroll area takes the panel's whole width, whatever its content: the panel
        // keeps the width it was given (FK or IK, typing numbers), content wider than it
        // scrolls instead of widening it and moving the 3D view.
        egui::ScrollArea::both()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                controls(ui, state, ui_state, &mut requests);
            });
    });
    ui_state.panel_hidden = !open;
    egui::CentralPanel::no_frame().show(ui, |ui| {
        view::view_3d(ui, state, ui_state, view, &mut requests);
    });
    if requests.fit || state.fit_pending {
        state.fit_pending = false;
        let [w, h] = requests.view_size_px;
        state.fit_camera(f64::from(w.max(1)) / f64::from(h.max(1)));
    }
    requests
}

fn controls(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    requests: &mut UiRequests,
) {
    ui.heading(format!("lv5150 — {}", state.robot_name));
    ui.horizontal(|ui| {
        let mut mode = state.mode;
        ui.selectable_value(&mut mode, Mode::Fk, "FK: set joints");
        ui.selectable_value(&mut mode, Mode::Ik, "IK: set a target")
            .on_hover_text("The target starts at the arm's current pose");
        ui.selectable_value(&mut mode, Mode::Teleop, "Teleop")
            .on_hover_text(
                "Drive a target by dragging it, keys or a gamepad: the arm follows at its \
                 joint speeds, never jumping",
            );
        state.set_mode(mode);
    });
    ui.horizontal_wrapped(|ui| {
        if state.is_lab_volt {
            ui.label("Table 2:");
            for case in paper::TABLE_2 {
                if ui.button(format!("case {}", case.case)).clicked() {
                    state.load_table2(usize::from(case.case));
                }
            }
        }
        if ui.button("home").clicked() {
            state.animation = None;
            state.joints_deg = joints_to_deg(&state.arm.home());
            if state.mode == Mode::Teleop {
                state.restart_teleop();
            }
            state.solve();
        }
    });
    ui.separator();
    match state.mode {
        Mode::Fk => joints::fk_controls(ui, state),
        Mode::Ik => target::ik_controls(ui, state),
        Mode::Teleop => teleop::teleop_controls(ui, state, requests),
    }
    ui.separator();
    egui::CollapsingHeader::new(RichText::new("Joint torques").strong())
        .default_open(true)
        .show(ui, |ui| torque_view::show(ui, state));
    ui.separator();
    reach_view::section(ui, state); // the reachability overlay's panel
    ui.separator();
    warnings(ui, state);
    ui.separator();
    view::view_controls(ui, state, ui_state, requests);
    if !state.status.is_empty() {
        ui.separator();
        ui.label(&state.status);
    }
}

fn warnings(ui: &mut egui::Ui, state: &AppState) {
    let (w, ratio) = state.manipulability();
    ui.label(format!(
        "manipulability {w:.3e} ({:.0} % of home)",
        ratio * 100.0
    ));
    for warning in state.warnings() {
        ui.colored_label(Color32::from_rgb(200, 40, 20), format!("⚠ {warning}"));
    }
}
