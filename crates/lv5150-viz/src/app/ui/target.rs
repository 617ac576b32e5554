//! IK mode's controls: the target, how and how fast the arm moves there, and the table of
//! the eight candidates (a click picks one).

use egui::{Color32, RichText};
use lv5150_kin::joints_to_deg;

use super::fields::number_field;
use crate::app::report::branch_labels;
use crate::app::state::{AppState, MoveKind, within_limits_representative};
use crate::app::wording::{count, fixed};

pub(super) fn ik_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let mut target = state.target;
    egui::Grid::new("target").num_columns(4).show(ui, |ui| {
        for (label, value) in ["x", "y", "z"].into_iter().zip(target.xyz_mm.iter_mut()) {
            ui.label(label);
            ui.add(number_field(value, 2, " mm", 1.0));
        }
        ui.end_row();
        ui.label("pitch");
        ui.add(number_field(&mut target.pitch_deg, 2, "°", 0.5));
        ui.label("roll");
        ui.add(number_field(&mut target.roll_deg, 2, "°", 0.5));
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
const CANDIDATE_HEADERS: [(&str, &str); 9] = [
    (
        "#",
        "Candidate index (★ = the paper's choice); click a row to move there instead",
    ),
    (
        "status",
        "Hover for the details and the FK residual of the candidate; a joint outside its limits is orange",
    ),
    ("q1", "Waist (°)"),
    ("q2", "Shoulder (°)"),
    ("q3", "Elbow (°)"),
    ("q4", "Wrist pitch (°)"),
    ("q5", "Wrist roll (°)"),
    (
        "Δq",
        "Weighted joint displacement from the current configuration (rad); the choice is \
         the solution with the least",
    ),
    (
        "branch",
        "Shoulder (front or back of the base axis), sign of sin(θ2 + θ3 + θ4) (the wrist \
         branch), elbow (up or down)",
    ),
];

/// The size of the table's numbers (points): small enough that the eight rows fit a side
/// panel of a 1280-px screen.
const TABLE_TEXT_SIZE: f32 = 11.5;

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
    let arm = &state.arm;
    egui::ScrollArea::horizontal()
        .id_salt("candidates scroll")
        .show(ui, |ui| {
            ui.spacing_mut().item_spacing.x = 3.0;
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
                        if candidate_row(ui, arm, c, chosen, selected) {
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
    arm: &lv5150_kin::Arm,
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
    let outside = match c.status {
        lv5150_kin::CandidateStatus::OutsideLimits { joints } => joints,
        _ => lv5150_kin::JointSet::EMPTY,
    };
    match &c.q {
        Some(q) => {
            let shown = within_limits_representative(arm, q);
            for (k, d) in joints_to_deg(&shown).into_iter().enumerate() {
                let mut text = RichText::new(format!("{:>7}", fixed(d, 2)))
                    .monospace()
                    .size(TABLE_TEXT_SIZE);
                if outside.contains(k) {
                    text = text.color(OUTSIDE_LIMITS_COLOR).strong();
                }
                clicked |= cell(ui, text);
            }
            clicked |= cell(
                ui,
                RichText::new(fixed(c.displacement, 2))
                    .monospace()
                    .size(TABLE_TEXT_SIZE),
            );
        }
        None => {
            for _ in 0..6 {
                ui.label("–");
            }
        }
    }
    clicked |= cell(
        ui,
        RichText::new(format!("{shoulder} {wrist} {elbow}")).size(TABLE_TEXT_SIZE),
    );
    clicked
}

/// The colour of a candidate outside the limits (its status, its joints past a limit).
const OUTSIDE_LIMITS_COLOR: Color32 = Color32::from_rgb(200, 110, 0);

/// The status cell (a short word), coloured, with the details and the FK residual on
/// hover; whether it was clicked.
fn status_cell(ui: &mut egui::Ui, c: &lv5150_kin::Candidate, sense: egui::Sense) -> bool {
    let (color, short) = match c.status {
        lv5150_kin::CandidateStatus::Solution => (Color32::from_rgb(20, 140, 50), "solution"),
        lv5150_kin::CandidateStatus::OutsideLimits { .. } => {
            (OUTSIDE_LIMITS_COLOR, "outside limits")
        }
        lv5150_kin::CandidateStatus::OutOfReach { .. } => {
            (Color32::from_rgb(190, 30, 30), "out of reach")
        }
        _ => (Color32::from_rgb(190, 30, 30), "not a solution"),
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
            egui::Label::new(RichText::new(short).color(color).size(TABLE_TEXT_SIZE))
                .sense(sense)
                .selectable(false),
        )
        .on_hover_text(format!(
            "{}\n{residual}",
            AppState::describe_status(&c.status)
        ));
    status.clicked()
}
