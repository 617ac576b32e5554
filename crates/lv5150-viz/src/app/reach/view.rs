//! The reachability overlay's egui parts: the panel's "Reachability" section (compute or
//! load a map, the slice, the legend) and the value under the cursor in the 3D view. The
//! state and logic are [`super::overlay`]'s.

use egui::{Color32, RichText};

use super::overlay::SliceView;
use super::slice::{self, Picked};
use crate::app::state::AppState;
use crate::app::wording::fixed;

/// What the cursor's voxel says: `x, y, z mm: fraction of N pitches` (the centre, mm).
#[must_use]
pub fn hover_text(picked: &Picked, pitches: usize) -> String {
    let [x, y, z] = [0, 1, 2].map(|a| fixed(picked.centre_m[a] * 1e3, 0));
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss,
        reason = "a count of at most MAX_PITCHES angles"
    )]
    let reached = (f64::from(picked.fraction) * pitches as f64).round() as usize;
    format!(
        "{x}, {y}, {z} mm: {:.2} of {pitches} pitches ({reached} reach it)",
        picked.fraction
    )
}

fn color32(c: crate::color::Rgba) -> Color32 {
    let [r, g, b, _] = c.to_srgba8();
    Color32::from_rgb(r, g, b)
}

/// The colour ramp as a bar with its ends named.
fn legend(ui: &mut egui::Ui, pitches: usize) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(220.0, 14.0), egui::Sense::hover());
    let steps = 40;
    for s in 0..steps {
        #[allow(clippy::cast_precision_loss, reason = "a few steps")]
        let (f, w) = ((s as f32 + 0.5) / steps as f32, rect.width() / steps as f32);
        #[allow(clippy::cast_precision_loss, reason = "a few steps")]
        let x = rect.min.x + w * s as f32;
        let cell = egui::Rect::from_min_size(egui::pos2(x, rect.min.y), egui::vec2(w + 0.5, 14.0));
        if let Some(c) = slice::fraction_color(f) {
            ui.painter().rect_filled(cell, 0.0, color32(c));
        }
    }
    ui.label(format!(
        "pale pink: a few of the {pitches} approach angles reach the voxel; dark crimson: \
         all of them; not drawn: none"
    ));
}

/// The "Reachability" section's body.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    ui.label(
        "Where the gripper can get to, and at how many angles: for each voxel (a small cube) \
         of the arm's reach, the fraction of the approach angles (pitch over a whole turn, \
         roll 0) at which IK reaches the voxel's centre within the joint limits.",
    );
    let reach = &mut state.reach;
    egui::Grid::new("reach settings")
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("voxel edge");
            ui.add(
                egui::DragValue::new(&mut reach.resolution_mm)
                    .range(5.0..=100.0)
                    .speed(0.5)
                    .suffix(" mm"),
            );
            ui.end_row();
            ui.label("approach angles");
            ui.add(egui::DragValue::new(&mut reach.pitches).range(1..=72))
                .on_hover_text("Pitches tried per voxel, evenly spaced over a turn");
            ui.end_row();
        });
    match reach.progress() {
        Some((done, total)) => {
            ui.horizontal(|ui| {
                #[allow(clippy::cast_precision_loss, reason = "a progress fraction")]
                let f = done as f32 / total.max(1) as f32;
                ui.add(
                    egui::ProgressBar::new(f)
                        .desired_width(180.0)
                        .text(format!("{done} of {total} voxels")),
                );
                if ui.button("cancel").clicked() {
                    reach.cancel();
                }
            });
        }
        None => {
            if ui
                .button("compute the map")
                .on_hover_text("Computed without stopping the viewer; the progress shows here")
                .clicked()
            {
                reach.start(&state.arm);
            }
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    load_row(ui, state);
    let reach = &mut state.reach;
    if let Some(e) = &reach.error {
        ui.colored_label(Color32::from_rgb(180, 30, 30), e);
    }
    if reach.map.is_some() {
        slice_controls(ui, state);
    }
}

/// The desktop's row to load a map written by `lv5150 reach --out map.npz`.
#[cfg(not(target_arch = "wasm32"))]
fn load_row(ui: &mut egui::Ui, state: &mut AppState) {
    ui.horizontal(|ui| {
        ui.add(
            egui::TextEdit::singleline(&mut state.reach.npz_path)
                .desired_width(170.0)
                .hint_text("map.npz"),
        )
        .on_hover_text("A map written by `lv5150 reach --out map.npz` (or Python's save_npz)");
        if ui.button("load").clicked() {
            let path = std::path::PathBuf::from(state.reach.npz_path.trim());
            let loaded = super::npz::load_npz(&path)
                .map_err(|e| e.to_string())
                .and_then(|m| m.for_arm(state.arm.name()));
            match loaded {
                Ok(map) => state.reach.set_map(map, path.display().to_string()),
                Err(e) => state.reach.error = Some(e),
            }
        }
    });
}

/// The map's description, the slice's axis and position, and the legend.
fn slice_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let reach = &mut state.reach;
    let Some(map) = reach.map.clone() else {
        return;
    };
    let [nx, ny, nz] = map.shape;
    ui.label(format!(
        "{}: {nx} × {ny} × {nz} voxels of {} mm, {} pitches",
        reach.source,
        fixed(map.resolution * 1e3, 1),
        map.pitches
    ));
    ui.checkbox(&mut reach.visible, "show the map");
    ui.horizontal(|ui| {
        ui.label("slice:");
        let before = reach.view;
        for (view, name, tip) in [
            (SliceView::Plane(0), "x", "The vertical plane x = const"),
            (
                SliceView::Plane(1),
                "y",
                "The vertical plane y = const (through the base axis first)",
            ),
            (
                SliceView::Plane(2),
                "z",
                "The horizontal plane z = const (at the shoulder first)",
            ),
            (
                SliceView::Cloud,
                "all",
                "Every reached voxel as a point (thinned), no plane",
            ),
        ] {
            ui.selectable_value(&mut reach.view, view, name)
                .on_hover_text(tip);
        }
        if reach.view != before {
            reach.reset_position();
        }
    });
    if let SliceView::Plane(axis) = reach.view {
        let lo = map.origin[axis];
        let hi = lo + map.shape[axis] as f64 * map.resolution;
        let mut mm = reach.position_m * 1e3;
        let name = ["x", "y", "z"][axis];
        ui.horizontal(|ui| {
            ui.label(format!("{name} ="));
            if ui
                .add(egui::Slider::new(&mut mm, lo * 1e3..=hi * 1e3).suffix(" mm"))
                .changed()
            {
                reach.position_m = mm * 1e-3;
            }
            if ui
                .button("shoulder")
                .on_hover_text("Back through the shoulder")
                .clicked()
            {
                reach.reset_position();
            }
        });
        ui.label("Hover the 3D view for the value of a voxel of the slice.");
    }
    legend(ui, map.pitches);
}

/// The value of the slice's voxel under the cursor, drawn beside it (and kept in
/// `state.reach.hovered`); `size_px` is the view's size, `ppp` egui's pixels per point.
pub fn hover(
    ui: &egui::Ui,
    response: &egui::Response,
    rect: egui::Rect,
    ppp: f32,
    size_px: [u32; 2],
    state: &mut AppState,
) {
    state.reach.hovered = None;
    let Some(pos) = response.hover_pos().filter(|_| !response.dragged()) else {
        return;
    };
    let pixel = nalgebra::Point2::new(
        f64::from((pos.x - rect.min.x) * ppp),
        f64::from((pos.y - rect.min.y) * ppp),
    );
    let Some(picked) = state.reach.pick(&state.camera, &pixel, size_px) else {
        return;
    };
    state.reach.hovered = Some(picked);
    let pitches = state.reach.map.as_ref().map_or(0, |m| m.pitches);
    let text = hover_text(&picked, pitches);
    let painter = ui.painter();
    let galley = painter.layout_no_wrap(text, egui::FontId::proportional(13.0), Color32::BLACK);
    let at = pos + egui::vec2(14.0, 10.0);
    let background = egui::Rect::from_min_size(at, galley.size()).expand(3.0);
    painter.rect_filled(background, 3.0, Color32::from_white_alpha(230));
    painter.galley(at, galley, Color32::BLACK);
}

/// The section as the panel shows it: a collapsed header, "Reachability".
pub fn section(ui: &mut egui::Ui, state: &mut AppState) {
    egui::CollapsingHeader::new(RichText::new("Reachability").strong())
        .default_open(false)
        .show(ui, |ui| show(ui, state));
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;

    #[test]
    fn the_hover_text_names_the_voxel_and_its_fraction() {
        let picked = Picked {
            index: [1, 2, 3],
            centre_m: Point3::new(0.25, -0.0401, 0.1),
            fraction: 5.0 / 12.0,
        };
        assert_eq!(
            hover_text(&picked, 12),
            "250, -40, 100 mm: 0.42 of 12 pitches (5 reach it)"
        );
    }
}
