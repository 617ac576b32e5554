//! The messages where the eye is: a banner over the 3D view's top, below the panel toggle.
//! The error the person must see ([`AppState::error`]: a robot that could not be opened, a
//! refused move) with a button that dismisses it, then the live warnings (an unreachable
//! target, a move that cannot be planned, an effort limit, a singularity); the panel's foot
//! lists the warnings too.

use egui::{Color32, RichText};

use crate::app::state::AppState;

/// The most warnings the banner lists; the rest are counted (the panel lists them all).
const MAX_BANNER_WARNINGS: usize = 4;

/// The banner's widest (points): a line a person reads at a glance.
const MAX_BANNER_WIDTH: f32 = 640.0;

/// Draws the banner at the top of the 3D view `view`, from `top` down; returns where the next
/// overlay (the IK hint, the Teleop status) may start.
pub(super) fn banner(ui: &mut egui::Ui, view: egui::Rect, top: f32, state: &mut AppState) -> f32 {
    let warnings = state.warnings();
    if state.error.is_none() && warnings.is_empty() {
        return top;
    }
    let width = (view.width() - 16.0).clamp(40.0, MAX_BANNER_WIDTH);
    let area = egui::Rect::from_min_size(
        egui::pos2(view.left() + 8.0, top),
        egui::vec2(width, (view.bottom() - top).max(20.0)),
    );
    let mut bottom = top;
    ui.scope_builder(egui::UiBuilder::new().max_rect(area), |ui| {
        ui.spacing_mut().item_spacing.y = 4.0;
        if let Some(error) = state.error.clone() {
            let frame = egui::Frame::new()
                .fill(Color32::from_rgb(176, 32, 24))
                .corner_radius(4.0)
                .inner_margin(6.0);
            frame.show(ui, |ui| {
                ui.set_width(width - 12.0);
                ui.horizontal_top(|ui| {
                    if ui
                        .small_button("✕")
                        .on_hover_text("Dismiss this message")
                        .clicked()
                    {
                        state.error = None;
                    }
                    ui.add(
                        egui::Label::new(RichText::new(sentence(&error)).color(Color32::WHITE))
                            .wrap(),
                    );
                });
            });
        }
        if !warnings.is_empty() {
            let frame = egui::Frame::new()
                .fill(Color32::from_rgba_unmultiplied(255, 243, 205, 240))
                .stroke(egui::Stroke::new(1.0, Color32::from_rgb(214, 150, 40)))
                .corner_radius(4.0)
                .inner_margin(6.0);
            frame.show(ui, |ui| {
                ui.set_width(width - 12.0);
                let warning_color = Color32::from_rgb(150, 40, 10);
                for warning in warnings.iter().take(MAX_BANNER_WARNINGS) {
                    ui.add(
                        egui::Label::new(
                            RichText::new(format!("⚠ {warning}")).color(warning_color),
                        )
                        .wrap(),
                    );
                }
                if warnings.len() > MAX_BANNER_WARNINGS {
                    ui.label(format!(
                        "… and {} more (the panel lists them all)",
                        warnings.len() - MAX_BANNER_WARNINGS
                    ));
                }
            });
        }
        bottom = ui.min_rect().bottom();
    });
    bottom + 6.0
}

/// `text` with a capital first letter (the core's and the loader's messages start in lower
/// case, to be put after a colon).
fn sentence(text: &str) -> String {
    let mut chars = text.chars();
    chars.next().map_or_else(String::new, |c| {
        c.to_uppercase().chain(chars).collect::<String>()
    })
}

/// A line of help over the 3D view at `at`, on a pale backing so that it reads over the arm
/// and a reachability slice; returns the y below it.
pub(super) fn hint(ui: &egui::Ui, view: egui::Rect, at: egui::Pos2, text: &str) -> f32 {
    let painter = ui.painter();
    let color = Color32::from_gray(50);
    let galley = painter.layout(
        text.to_owned(),
        egui::FontId::proportional(13.0),
        color,
        (view.right() - at.x - 8.0).max(40.0),
    );
    let backing = egui::Rect::from_min_size(at, galley.size()).expand(3.0);
    painter.rect_filled(backing, 3.0, Color32::from_white_alpha(200));
    let bottom = backing.bottom();
    painter.galley(at, galley, color);
    bottom + 6.0
}
