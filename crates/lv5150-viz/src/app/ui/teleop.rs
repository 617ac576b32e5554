//! Teleop mode's panel (the target's speeds, its position, the recording) and what is
//! Teleop's over the 3D view: the held keys read into the jog, and the tracker's status
//! where the eye is.

use egui::{Color32, Key};
use lv5150_kin::TrackState;

use super::UiRequests;
use crate::app::state::{AppState, Jog};

/// The keys of the jog: W/S or ↑/↓ forward and back, A/D or ←/→ left and right, E/Q or
/// Page Up/Down up and down (the view's horizontal directions and the world's up).
const MOVE_KEYS: [(Key, Key, usize); 6] = [
    (Key::D, Key::A, 0),
    (Key::ArrowRight, Key::ArrowLeft, 0),
    (Key::W, Key::S, 1),
    (Key::ArrowUp, Key::ArrowDown, 1),
    (Key::E, Key::Q, 2),
    (Key::PageUp, Key::PageDown, 2),
];
/// R/F pitch the approach up and down, Z/X roll it.
const TURN_KEYS: [(Key, Key, usize); 2] = [(Key::R, Key::F, 0), (Key::Z, Key::X, 1)];

/// The keys' help, as the panel and the view show it.
pub(super) const KEYS_HELP: &str =
    "W/S or ↑/↓ forward/back, A/D or ←/→ left/right, E/Q up/down, R/F pitch, Z/X roll";

/// Reads the held keys into the Teleop jog (none while a text field has the keyboard, or
/// with Ctrl or ⌘ held: those keys are someone else's).
pub(super) fn read_keys(ui: &egui::Ui, state: &mut AppState) {
    let typing = ui.ctx().egui_wants_keyboard_input();
    state.teleop.jog_keys = ui.input(|i| {
        if typing || i.modifiers.command {
            return Jog::default();
        }
        let axis = |plus: Key, minus: Key| {
            f64::from(u8::from(i.key_down(plus))) - f64::from(u8::from(i.key_down(minus)))
        };
        let mut jog = Jog::default();
        for (plus, minus, k) in MOVE_KEYS {
            jog.right_forward_up[k] += axis(plus, minus);
        }
        for (plus, minus, k) in TURN_KEYS {
            jog.pitch_roll[k] += axis(plus, minus);
        }
        jog.plus(&Jog::default()) // each value within −1 to 1
    });
}

/// Teleop mode's panel.
pub(super) fn teleop_controls(ui: &mut egui::Ui, state: &mut AppState, requests: &mut UiRequests) {
    ui.label(
        "The arm follows the cyan target at its joint speeds. Drag the target (or shift-drag), \
         or hold keys over the view:",
    );
    ui.label(KEYS_HELP);
    ui.label(
        "A gamepad (on the page): left stick moves, right stick up/down and roll, d-pad pitch.",
    );
    if let Some(e) = state.teleop.error() {
        ui.colored_label(Color32::from_rgb(200, 40, 20), e);
    }
    egui::Grid::new("teleop speeds").show(ui, |ui| {
        ui.label("target speed");
        ui.add(egui::Slider::new(&mut state.teleop.speed_mm_s, 10.0..=500.0).suffix(" mm/s"));
        ui.end_row();
        ui.label("turn rate");
        ui.add(egui::Slider::new(&mut state.teleop.turn_deg_s, 5.0..=180.0).suffix(" °/s"));
        ui.end_row();
    });
    let p = state.teleop.target.translation.vector * 1e3;
    ui.label(format!(
        "target x {:.1}, y {:.1}, z {:.1} mm",
        p.x, p.y, p.z
    ));
    ui.colored_label(status_color(state), state.teleop.status_text());
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("target to the tool")
            .on_hover_text("Put the target where the tool is (the arm stops)")
            .clicked()
        {
            state.restart_teleop();
        }
        let recording = state.teleop.recording.is_on();
        let label = if recording { "■ stop" } else { "● record" };
        if ui
            .button(label)
            .on_hover_text("Record the commands, one row a frame (a new recording drops the last)")
            .clicked()
        {
            state.set_recording(!recording);
        }
        let rows = state.teleop.recording.rows().len();
        if ui
            .add_enabled(
                rows > 0,
                egui::Button::new(format!("save CSV ({rows} rows)")),
            )
            .on_hover_text("Time, q1…q5 (deg) and the tracker's status per row")
            .clicked()
        {
            requests.save_recording = true;
        }
    });
}

/// The colour of the status: green exact, amber projected or still on its way, red clamped,
/// at a limit or held.
fn status_color(state: &AppState) -> Color32 {
    let Some(step) = &state.teleop.last else {
        return Color32::from_gray(60);
    };
    match step.status.state {
        TrackState::Exact if step.status.rate_limited => Color32::from_rgb(170, 110, 0),
        TrackState::Exact => Color32::from_rgb(20, 120, 40),
        TrackState::Projected => Color32::from_rgb(170, 110, 0),
        TrackState::Clamped | TrackState::AtLimit | TrackState::Held => {
            Color32::from_rgb(200, 40, 20)
        }
        _ => Color32::from_gray(60),
    }
}

/// The tracker's status and the keys' help over the 3D view (`rect`), at its left from
/// `top` down (below the panel toggle and the messages), on a pale backing so that it reads
/// over the arm.
pub(super) fn status_overlay(ui: &egui::Ui, rect: egui::Rect, top: f32, state: &AppState) {
    let painter = ui.painter();
    let mut at = egui::pos2(rect.left() + 8.0, top);
    for (text, color, size) in [
        (state.teleop.status_text(), status_color(state), 15.0),
        (
            format!("Drag the cyan target or hold {KEYS_HELP}"),
            Color32::from_gray(60),
            12.0,
        ),
    ] {
        let galley = painter.layout(
            text,
            egui::FontId::proportional(size),
            color,
            (rect.width() - 16.0).max(40.0),
        );
        let backing = egui::Rect::from_min_size(at, galley.size()).expand(3.0);
        painter.rect_filled(backing, 3.0, Color32::from_white_alpha(190));
        let height = galley.size().y;
        painter.galley(at, galley, color);
        at.y += height + 8.0;
    }
}
