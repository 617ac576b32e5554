//! FK mode's controls: the joint sliders, the tool pose and transform they give, and the
//! gripper opening.

use std::fmt::Write as _;

use egui::RichText;

use super::fields::number_field;
use crate::app::report::FkReport;
use crate::app::state::AppState;
use crate::app::wording::fixed;

pub(super) fn fk_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let mut changed = false;
    let joints = state.arm.joints().clone();
    egui::Grid::new("joints").num_columns(4).show(ui, |ui| {
        for (i, joint) in joints.iter().enumerate() {
            let range = joint.lower.to_degrees()..=joint.upper.to_degrees();
            ui.label(format!("q{} {}", i + 1, joint.name));
            changed |= ui
                .add(egui::Slider::new(&mut state.joints_deg[i], range.clone()).show_value(false))
                .changed();
            changed |= ui
                .add(number_field(&mut state.joints_deg[i], 3, "°", 0.5).range(range))
                .changed();
            changed |= fine_steps(ui, &mut state.joints_deg[i], joint);
            ui.end_row();
        }
        gripper_control(ui, state);
    });
    if changed {
        state.animation = None;
    }
    let report = FkReport::new(&state.arm, &state.shown_q());
    ui.label(RichText::new("Tool pose").strong());
    let [x, y, z] = report.xyz_mm.map(|v| fixed(v, 3));
    let (pitch, roll) = (fixed(report.pitch_deg, 3), fixed(report.roll_deg, 3));
    ui.monospace(format!(
        "x = {x:>9} mm   pitch = {pitch:>8}°\ny = {y:>9} mm   roll  = {roll:>8}°\nz = {z:>9} mm"
    ));
    ui.label("base_from_tool (translation in m):");
    let mut matrix = String::new();
    for row in &report.base_from_tool {
        let [a, b, c, d] = row.map(|v| fixed(v, 5));
        _ = writeln!(matrix, "[{a:>9} {b:>9} {c:>9} {d:>9}]");
    }
    ui.monospace(matrix.trim_end());
}

/// A joint's step buttons (a slider is a couple of degrees a pixel on a phone).
pub(super) const FINE_STEP_DEG: f64 = 0.1;

/// The − and + buttons that turn a joint by [`FINE_STEP_DEG`] within its limits; whether
/// one was clicked.
fn fine_steps(ui: &mut egui::Ui, value_deg: &mut f64, joint: &lv5150_kin::Joint) -> bool {
    let (lower, upper) = (joint.lower.to_degrees(), joint.upper.to_degrees());
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.spacing_mut().item_spacing.x = 2.0;
        for (text, sign) in [("−", -1.0), ("+", 1.0)] {
            if ui
                .small_button(text)
                .on_hover_text(format!("{sign:+.1}°", sign = sign * FINE_STEP_DEG))
                .clicked()
            {
                *value_deg = (*value_deg + sign * FINE_STEP_DEG).clamp(lower, upper);
                changed = true;
            }
        }
    });
    changed
}

/// The gripper row: the primitive fingers' opening in mm, or the file's gripper joints by
/// a fraction of their range (the first joint's value shown); nothing when there is none.
fn gripper_control(ui: &mut egui::Ui, state: &mut AppState) {
    let visuals = state.shown_visuals();
    if visuals.has_primitive_fingers() {
        ui.label("gripper");
        ui.add(egui::Slider::new(&mut state.gripper_mm, 0.0..=50.0).show_value(false));
        ui.add(
            egui::DragValue::new(&mut state.gripper_mm)
                .range(0.0..=50.0)
                .suffix(" mm"),
        );
        ui.end_row();
    } else if let Some(first) = visuals.gripper_joints.first().cloned() {
        let names: Vec<&str> = visuals
            .gripper_joints
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        let value = first.value_at(state.gripper_fraction);
        let shown = if first.prismatic {
            format!("{:.1} mm", value * 1e3)
        } else {
            format!("{:.1}°", value.to_degrees())
        };
        ui.label("gripper")
            .on_hover_text(format!("drives {}", names.join(", ")));
        ui.add(egui::Slider::new(&mut state.gripper_fraction, 0.0..=1.0).show_value(false));
        ui.label(format!("{:.0} % ({shown})", state.gripper_fraction * 100.0));
        ui.end_row();
    }
}
