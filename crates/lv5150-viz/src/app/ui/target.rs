//! IK mode's controls: the target, how and how fast the arm moves there, and the table of
//! the eight candidates (a click picks one).

use egui::{Color32, RichText};
use lv5150_kin::joints_to_deg;

use crate::app::report::branch_labels;
use crate::app::state::{AppState, MoveKind};
use crate::app::wording::{count, fixed};

pub(super) fn ik_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let mut target = state.target;
    egui::Grid::new("target").num_columns(4).show(ui, |ui| {
        for (label, value) in ["x", "y", "z"].into_iter().zip(target.xyz_mm.iter_mut()) {
            ui.label(label);
            ui.add(
                egui::DragValue::new(value)
                    .speed(1.0)
                    .suffix(" mm")
                    .max_decimals(2)
                    .custom_formatter(|v, _| fixed(v, 2)),
            );
        }
        ui.end_row();
        ui.label("pitch");
        ui.add(
            egui::DragValue::new(&mut target.pitch_deg)
                .speed(0.5)
                .suffix("°")
                .max_decimals(2)
                .custom_formatter(|v, _| fixed(v, 2)),
        );
        ui.label("roll");
        ui.add(
            egui::DragValue::new(&mut target.roll_deg)
                .speed(0.5)
                .suffix("°")
                .max_decimals(2)
                .custom_formatter(|v, _| fixed(v, 2)),
        );
        ui.end_row();
    });
    let mut keep = state.keep_world_orientation;
    ui.checkbox(
        &mut keep,
        "Keep the orientation fixed in the world (may need projecting)",
    )
    .on_hover_text("Drag the cyan target marker in the 3D view to move the target.");
    if keep != state.keep_world_orientation {
        state.keep_world_orientation = keep;
        state.fixed_target_pose = state.ik.as_ref().map(|ik| ik.pose);
        state.solve();
    }
    if target != state.target {
        state.set_target(target);
    }
    candidates_table(ui, state);
    ui.horizontal(|ui| {
        let can_move = matches!(state.plan, Some(Ok(_))) && state.animation.is_none();
        if ui
            .add_enabled(can_move, egui::Button::new("Move"))
            .clicked()
        {
            state.start_move();
        }
        if state.animation.is_some()
            && ui.button("Stop").clicked()
            && let Some(a) = state.animation.take()
        {
            state.joints_deg = joints_to_deg(&a.current());
            state.solve();
        }
        let before = state.move_kind;
        ui.radio_value(&mut state.move_kind, MoveKind::Joint, "joint");
        ui.radio_value(&mut state.move_kind, MoveKind::Line, "straight line");
        if before != state.move_kind {
            state.replan();
        }
    });
    ui.add(
        egui::Slider::new(&mut state.speed_factor, 0.1..=4.0)
            .logarithmic(true)
            .text("speed (× motion limits)"),
    );
    if let Some(Ok(plan)) = &state.plan {
        ui.label(format!(
            "planned move: {:.2} s at 1×, {}",
            plan.duration_s(),
            count(plan.samples.len(), "sample", "samples")
        ));
    }
}

/// The candidates table's columns and their tooltips.
const CANDIDATE_HEADERS: [(&str, &str); 11] = [
    (
        "#",
        "Candidate index (★ = the paper's choice); click a row to move there instead",
    ),
    ("status", "Hover for the FK residual of the candidate"),
    ("q1", "Waist (°)"),
    ("q2", "Shoulder (°)"),
    ("q3", "Elbow (°)"),
    ("q4", "Wrist pitch (°)"),
    ("q5", "Wrist roll (°)"),
    (
        "Δq (rad)",
        "Weighted joint displacement from the current configuration (rad); the choice is \
         the solution with the least",
    ),
    (
        "shoulder",
        "Shoulder branch: the arm in front of or behind the base axis",
    ),
    ("S234", "Sign of sin(θ2 + θ3 + θ4), the wrist branch"),
    ("elbow", "Elbow up or down"),
];

fn candidates_table(ui: &mut egui::Ui, state: &mut AppState) {
    let Some(ik) = &state.ik else {
        ui.label("no target");
        return;
    };
    let selected = state.selected();
    let chosen = ik.chosen;
    let mut pick = None;
    ui.label(RichText::new("The eight candidates").strong())
        .on_hover_text("Click anywhere in a row to move to that candidate");
    egui::ScrollArea::horizontal()
        .id_salt("candidates scroll")
        .show(ui, |ui| {
            egui::Grid::new("candidates")
                .striped(true)
                .num_columns(CANDIDATE_HEADERS.len())
                .show(ui, |ui| {
                    for (h, tip) in CANDIDATE_HEADERS {
                        ui.label(RichText::new(h).small().strong())
                            .on_hover_text(tip);
                    }
                    ui.end_row();
                    for c in &ik.candidates.candidates {
                        if candidate_row(ui, c, chosen, selected) {
                            pick = Some(c.index);
                        }
                        ui.end_row();
                    }
                });
        });
    if let Some(i) = pick {
        state.pick(if Some(i) == chosen { None } else { Some(i) });
    }
}

/// One row of the candidates table; returns whether it was clicked (anywhere in the row,
/// for a candidate with joint values).
fn candidate_row(
    ui: &mut egui::Ui,
    c: &lv5150_kin::Candidate,
    chosen: Option<usize>,
    selected: Option<usize>,
) -> bool {
    let enabled = c.q.is_some();
    let sense = if enabled {
        egui::Sense::click()
    } else {
        egui::Sense::hover()
    };
    let cell = |ui: &mut egui::Ui, text: RichText| {
        ui.add(egui::Label::new(text).sense(sense).selectable(false))
            .clicked()
    };
    let (shoulder, wrist, elbow) = branch_labels(&c.branch);
    let mark = if Some(c.index) == chosen { "★" } else { "" };
    let mut clicked = ui
        .add_enabled(
            enabled,
            egui::Button::selectable(Some(c.index) == selected, format!("{}{mark}", c.index)),
        )
        .on_hover_text("Click to move to this candidate instead (★ = the choice)")
        .clicked();
    clicked |= status_cell(ui, c, sense);
    match &c.q {
        Some(q) => {
            for d in joints_to_deg(q) {
                clicked |= cell(ui, RichText::new(format!("{:>7}", fixed(d, 2))).monospace());
            }
            clicked |= cell(ui, RichText::new(fixed(c.displacement, 3)).monospace());
        }
        None => {
            for _ in 0..6 {
                ui.label("–");
            }
        }
    }
    for text in [shoulder, wrist, elbow] {
        clicked |= cell(ui, RichText::new(text));
    }
    clicked
}

/// The status cell, coloured, with the FK residual on hover; whether it was clicked.
fn status_cell(ui: &mut egui::Ui, c: &lv5150_kin::Candidate, sense: egui::Sense) -> bool {
    let color = match c.status {
        lv5150_kin::CandidateStatus::Solution => Color32::from_rgb(20, 140, 50),
        lv5150_kin::CandidateStatus::OutsideLimits { .. } => Color32::from_rgb(200, 110, 0),
        _ => Color32::from_rgb(190, 30, 30),
    };
    let residual = if c.position_error.is_finite() {
        format!(
            "FK residual {:.2e} mm, {:.2e}°",
            c.position_error * 1e3,
            c.rotation_error.to_degrees()
        )
    } else {
        "no joint values".into()
    };
    let status = ui
        .add(
            egui::Label::new(RichText::new(AppState::describe_status(&c.status)).color(color))
                .sense(sense)
                .selectable(false),
        )
        .on_hover_text(residual);
    status.clicked()
}
