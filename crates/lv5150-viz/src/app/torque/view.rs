//! The torque view: a bar per joint (its torque as a fraction of its effort limit) and the
//! planned move's torque over time, drawn with egui's painter. The same code runs in the
//! window and the page; the numbers come from the core's dynamics model
//! ([`lv5150_kin::Dynamics`]): gravity torques g(q) at rest, inverse dynamics along a move.

use egui::{Color32, RichText, Stroke};
use lv5150_kin::Joints;

pub use super::numbers::{
    Load, NEAR_LIMIT_FRACTION, TorqueBar, TorqueBars, first_over_limit, joint_color,
    no_masses_reason, torque_bars,
};
use crate::app::state::{Animation, AppState};
use crate::app::wording::{fixed, joint_label};

/// The plot's vertical half-range (N·m): the largest torque of the move, and every effort
/// limit that is not far beyond it (a limit more than twice the peak would flatten the
/// curves; it is named in the legend instead), with a 10 % margin.
#[must_use]
pub fn plot_half_range_nm(tau: &[Joints], limits: &[f64; 5]) -> f64 {
    let peak = tau.iter().map(Joints::amax).fold(0.0_f64, f64::max);
    let shown_limit = limits
        .iter()
        .filter(|l| l.is_finite() && **l > 0.0 && **l <= 2.0 * peak.max(1e-9))
        .fold(0.0_f64, |a, l| a.max(*l));
    let range = peak.max(shown_limit) * 1.1;
    if range.is_finite() && range > 1e-9 {
        range
    } else {
        1.0
    }
}

/// The torque section of the panel: the bars, and the plot of the planned move.
pub fn show(ui: &mut egui::Ui, state: &AppState) {
    match state.torque_bars() {
        TorqueBars::NoMasses(why) => {
            ui.label(why);
            return;
        }
        TorqueBars::Gravity(bars) => {
            ui.label("Holding this pose against gravity:")
                .on_hover_text("g(q), the torques at rest, from the model's masses");
            bar_grid(ui, &bars);
        }
        TorqueBars::Move { t_s, bars } => {
            ui.label(format!("During the move, t = {t_s:.2} s:"))
                .on_hover_text("Inverse dynamics τ(q, q̇, q̈) of the planned move");
            bar_grid(ui, &bars);
        }
    }
    if let Some(d) = state.arm.dynamics()
        && d.sources().iter().any(|s| s.starts_with("ESTIMATE"))
    {
        ui.label(RichText::new("The masses are an estimate (docs/dynamics.md).").small())
            .on_hover_text(d.sources().join("\n"));
    }
    if let (Some(animation), Some(d)) = (state.torque_plot_move(), state.arm.dynamics())
        && !animation.tau.is_empty()
    {
        let cursor = state.animation.as_ref().map(Animation::plan_time_s);
        ui.label(RichText::new("Torque over the planned move").strong());
        plot(ui, animation, &d.effort_limits(), cursor);
    }
}

fn bar_grid(ui: &mut egui::Ui, bars: &[TorqueBar]) {
    // Joints without a limit: grey bars relative to the largest of them.
    let unlimited_scale = bars
        .iter()
        .filter(|b| b.load == Load::Unlimited)
        .map(|b| b.torque_nm.abs())
        .fold(0.0_f64, f64::max);
    egui::Grid::new("torque bars")
        .num_columns(4)
        .show(ui, |ui| {
            for bar in bars {
                ui.label(&bar.label).on_hover_text(&bar.joint_name);
                ui.monospace(format!("{:>8} N·m", fixed(bar.torque_nm, 3)));
                load_bar(ui, bar, unlimited_scale);
                let text = match (bar.fraction, bar.limit_nm) {
                    (Some(f), Some(l)) => format!("{:.0} % of {} N·m", f * 100.0, fixed(l, 1)),
                    _ => "no effort limit".to_owned(),
                };
                ui.label(RichText::new(text).small().color(match bar.load {
                    Load::Over => Load::Over.color(),
                    _ => ui.visuals().text_color(),
                }));
                ui.end_row();
            }
        });
}

/// Width of a torque bar (points); the bar's full width is the effort limit.
const BAR_WIDTH: f32 = 110.0;

/// One bar: the fraction of the limit filled in the load's colour, a tick at
/// [`NEAR_LIMIT_FRACTION`]; over the limit the whole bar is red. Without a limit, grey: the
/// torque relative to `unlimited_scale` (the largest torque of the joints without one).
fn load_bar(ui: &mut egui::Ui, bar: &TorqueBar, unlimited_scale: f64) {
    let (rect, response) =
        ui.allocate_exact_size(egui::vec2(BAR_WIDTH, 12.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 1.0, Color32::from_gray(225));
    let fraction = match bar.fraction {
        Some(f) => f,
        None if unlimited_scale > 0.0 => bar.torque_nm.abs() / unlimited_scale,
        None => 0.0,
    };
    #[allow(clippy::cast_possible_truncation, reason = "a fraction for a bar")]
    let filled = fraction.clamp(0.0, 1.0) as f32;
    let mut fill = rect;
    fill.set_width(rect.width() * filled);
    painter.rect_filled(fill, 1.0, bar.load.color());
    if bar.load != Load::Unlimited {
        #[allow(clippy::cast_possible_truncation, reason = "a constant fraction")]
        let tick = rect.left() + rect.width() * NEAR_LIMIT_FRACTION as f32;
        painter.vline(
            tick,
            rect.y_range(),
            Stroke::new(1.0, Color32::from_gray(150)),
        );
    }
    response.on_hover_text(match bar.load {
        Load::Over => "over the effort limit (the bar's end)",
        Load::Near => "near the effort limit (past the tick at 80 %)",
        Load::Low => "within the effort limit (the bar's end; the tick is 80 %)",
        Load::Unlimited => "no effort limit: the bar is relative to the largest such torque",
    });
}

#[allow(
    clippy::cast_possible_truncation,
    reason = "plot coordinates in points are small"
)]
fn plot(ui: &mut egui::Ui, animation: &Animation, limits: &[f64; 5], cursor_s: Option<f64>) {
    let width = ui.available_width().clamp(160.0, 420.0);
    let (rect, response) = ui.allocate_exact_size(egui::vec2(width, 140.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, Color32::WHITE);
    painter.rect_stroke(
        rect,
        2.0,
        Stroke::new(1.0, Color32::from_gray(170)),
        egui::StrokeKind::Inside,
    );
    let duration = animation.duration_s().max(1e-9);
    let half = plot_half_range_nm(&animation.tau, limits);
    let x_of = |t: f64| rect.left() + (t / duration) as f32 * rect.width();
    let y_of = |tau: f64| rect.center().y - (tau / half) as f32 * (rect.height() / 2.0 - 4.0);
    painter.hline(
        rect.x_range(),
        rect.center().y,
        Stroke::new(1.0, Color32::from_gray(200)),
    );
    for (k, limit) in limits.iter().enumerate() {
        if limit.is_finite() && *limit < half {
            for y in [y_of(*limit), y_of(-limit)] {
                painter.extend(egui::Shape::dashed_line(
                    &[egui::pos2(rect.left(), y), egui::pos2(rect.right(), y)],
                    Stroke::new(1.0, joint_color(k)),
                    5.0,
                    4.0,
                ));
            }
        }
    }
    let step = (animation.samples.len() / 400).max(1);
    for k in 0..5 {
        let points: Vec<egui::Pos2> = animation
            .samples
            .iter()
            .zip(&animation.tau)
            .step_by(step)
            .map(|((t, _), tau)| egui::pos2(x_of(*t), y_of(tau[k])))
            .collect();
        painter.add(egui::Shape::line(points, Stroke::new(1.5, joint_color(k))));
    }
    if let Some(t) = cursor_s {
        painter.vline(
            x_of(t.clamp(0.0, duration)),
            rect.y_range(),
            Stroke::new(1.5, Color32::from_gray(40)),
        );
    }
    axis_labels(&painter, rect, half, duration);
    let hover = response.hover_pos().map(|p| {
        let t = f64::from((p.x - rect.left()) / rect.width()) * duration;
        painter.vline(
            p.x,
            rect.y_range(),
            Stroke::new(1.0, Color32::from_gray(170)),
        );
        readout(animation, t)
    });
    response.on_hover_text(format!(
        "{}Dashed: the effort limits (±), in each joint's colour",
        hover.unwrap_or_default()
    ));
    legend(ui, animation, limits, half);
}

/// The plot's scale: the half-range at the top (+) and bottom (−) left, the duration at the
/// bottom right.
fn axis_labels(painter: &egui::Painter, rect: egui::Rect, half_nm: f64, duration_s: f64) {
    let font = egui::FontId::proportional(11.0);
    let grey = Color32::from_gray(90);
    painter.text(
        rect.left_top() + egui::vec2(3.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("+{} N·m", fixed(half_nm, 2)),
        font.clone(),
        grey,
    );
    painter.text(
        rect.left_bottom() + egui::vec2(3.0, -2.0),
        egui::Align2::LEFT_BOTTOM,
        format!("−{} N·m", fixed(half_nm, 2)),
        font.clone(),
        grey,
    );
    painter.text(
        rect.right_bottom() + egui::vec2(-3.0, -2.0),
        egui::Align2::RIGHT_BOTTOM,
        format!("{duration_s:.2} s"),
        font,
        grey,
    );
}

/// The torques of the plan at time `t_s` (the sample at or before it), one line per joint.
#[must_use]
pub fn readout(animation: &Animation, t_s: f64) -> String {
    use std::fmt::Write as _;
    let i = animation
        .samples
        .partition_point(|s| s.0 <= t_s)
        .saturating_sub(1);
    let Some(tau) = animation.tau.get(i) else {
        return String::new();
    };
    let t = animation.samples.get(i).map_or(0.0, |s| s.0);
    let mut text = format!("t = {t:.2} s\n");
    for k in 0..5 {
        let _ = writeln!(text, "{}: {} N·m", joint_label(k), fixed(tau[k], 3));
    }
    text
}

fn legend(ui: &mut egui::Ui, animation: &Animation, limits: &[f64; 5], half: f64) {
    ui.horizontal_wrapped(|ui| {
        for (k, limit) in limits.iter().enumerate() {
            let peak = animation
                .tau
                .iter()
                .map(|t| t[k].abs())
                .fold(0.0_f64, f64::max);
            let limit_text = if !limit.is_finite() {
                "no limit".to_owned()
            } else if *limit >= half {
                format!("limit {} off the scale", fixed(*limit, 1))
            } else {
                format!("limit {}", fixed(*limit, 1))
            };
            ui.colored_label(
                joint_color(k),
                format!(
                    "{} peak {} N·m ({limit_text})",
                    joint_label(k),
                    fixed(peak, 2)
                ),
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readout_gives_the_sample_at_the_pointers_time() {
        let animation = Animation {
            samples: vec![
                (0.0, Joints::zeros()),
                (1.0, Joints::zeros()),
                (2.0, Joints::zeros()),
            ],
            tau: vec![
                Joints::repeat(1.0),
                Joints::new(-0.0001, 2.5, 0.0, 0.0, 0.0),
                Joints::repeat(3.0),
            ],
            elapsed_s: 0.0,
            speed_factor: 1.0,
        };
        let text = readout(&animation, 1.5);
        assert!(text.starts_with("t = 1.00 s"), "{text}");
        assert!(
            text.contains("q1: 0.000 N·m") && text.contains("q2: 2.500 N·m"),
            "{text}"
        );
        assert!(
            readout(
                &Animation {
                    tau: Vec::new(),
                    ..animation
                },
                1.0
            )
            .is_empty()
        );
    }

    #[test]
    fn loads_change_near_and_over_the_limit() {
        assert_eq!(Load::of(None), Load::Unlimited);
        assert_eq!(Load::of(Some(0.5)), Load::Low);
        assert_eq!(Load::of(Some(0.85)), Load::Near);
        assert_eq!(Load::of(Some(1.0)), Load::Near);
        assert_eq!(Load::of(Some(1.2)), Load::Over);
    }

    #[test]
    fn the_plot_range_keeps_near_limits_and_drops_far_ones() {
        let tau = vec![Joints::new(1.0, -2.0, 0.5, 0.0, 0.0)];
        // A limit of 3 N·m is within twice the peak (2): shown.
        let near = plot_half_range_nm(&tau, &[3.0, f64::INFINITY, 100.0, 100.0, 100.0]);
        assert!((near - 3.3).abs() < 1e-12, "{near}");
        // Only far limits: the peak sets the range.
        let far = plot_half_range_nm(&tau, &[100.0; 5]);
        assert!((far - 2.2).abs() < 1e-12, "{far}");
        assert!((plot_half_range_nm(&[], &[f64::INFINITY; 5]) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_lab_volt_estimate_gives_bars_and_a_massless_arm_says_so() {
        let arm = lv5150_kin::Arm::lab_volt_5150();
        let q = lv5150_kin::joints_from_deg([0.0, 30.0, -60.0, 0.0, 0.0]);
        let Some(d) = arm.dynamics() else {
            panic!("the preset carries an estimate");
        };
        let bars = torque_bars(&arm, &d.gravity_torques(&q));
        assert!(bars.is_some_and(|b| b.len() == 5 && b[1].label == "q2"));
        let massless = arm.with_dynamics(lv5150_kin::Dynamics::massless(arm.chain()));
        assert!(torque_bars(&massless, &Joints::zeros()).is_none());
        assert!(no_masses_reason(&massless).is_some_and(|r| r.contains("no masses")));
    }
}
