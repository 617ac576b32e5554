//! The numbers of the torque view, apart from drawing them: each joint's torque as a
//! fraction of its effort limit and its load class, from the core's dynamics model.

use egui::Color32;
use lv5150_kin::{Arm, EffortViolation, Joints};

use crate::app::wording::joint_label;

/// Above this fraction of its effort limit a joint is shown as near the limit.
pub const NEAR_LIMIT_FRACTION: f64 = 0.8;

/// How loaded a joint is, which decides its bar's colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Load {
    /// Below [`NEAR_LIMIT_FRACTION`] of the limit.
    Low,
    /// From [`NEAR_LIMIT_FRACTION`] to the limit.
    Near,
    /// Over the limit.
    Over,
    /// The joint has no effort limit.
    Unlimited,
}

impl Load {
    /// The load of a torque at `fraction` of its limit (`None`: no limit).
    #[must_use]
    pub fn of(fraction: Option<f64>) -> Load {
        match fraction {
            None => Load::Unlimited,
            Some(f) if f > 1.0 => Load::Over,
            Some(f) if f >= NEAR_LIMIT_FRACTION => Load::Near,
            Some(_) => Load::Low,
        }
    }

    /// The bar's colour.
    #[must_use]
    pub fn color(self) -> Color32 {
        match self {
            Load::Low => Color32::from_rgb(40, 150, 70),
            Load::Near => Color32::from_rgb(225, 150, 0),
            Load::Over => Color32::from_rgb(205, 30, 30),
            Load::Unlimited => Color32::from_gray(140),
        }
    }
}

/// One joint's bar.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueBar {
    /// `q1`…`q5`, as the tables number the joints.
    pub label: String,
    /// The joint's name in the model.
    pub joint_name: String,
    /// The torque (N·m, signed).
    pub torque_nm: f64,
    /// The effort limit (N·m); `None` when the model gives none.
    pub limit_nm: Option<f64>,
    /// `|torque| / limit`; `None` without a limit.
    pub fraction: Option<f64>,
    /// Its load class.
    pub load: Load,
}

/// What the bars show now.
#[derive(Clone, Debug, PartialEq)]
pub enum TorqueBars {
    /// The torques that hold the shown pose against gravity.
    Gravity(Vec<TorqueBar>),
    /// The torques of the move at its current time `t_s` (inverse dynamics).
    Move {
        /// Time in the plan (s, at speed 1).
        t_s: f64,
        /// The bars.
        bars: Vec<TorqueBar>,
    },
    /// The arm has no masses: why, for a person (instead of bars of zeros).
    NoMasses(String),
}

/// Why `arm` has no torques to show, or `None` when it has masses.
#[must_use]
pub fn no_masses_reason(arm: &Arm) -> Option<String> {
    match arm.dynamics() {
        None => Some("No torques: this arm has no dynamics model (no masses).".into()),
        Some(d) if d.moving_mass() <= 0.0 => Some(
            "No torques: the arm's moving links carry no masses (its URDF has no <inertial>)."
                .into(),
        ),
        Some(_) => None,
    }
}

/// The bars of torques `tau` on `arm`'s joints, against its effort limits; `None` when the
/// arm has no masses.
#[must_use]
pub fn torque_bars(arm: &Arm, tau: &Joints) -> Option<Vec<TorqueBar>> {
    if no_masses_reason(arm).is_some() {
        return None;
    }
    let limits = arm.dynamics()?.effort_limits();
    Some(
        (0..5)
            .map(|k| {
                let limit_nm = (limits[k].is_finite() && limits[k] > 0.0).then_some(limits[k]);
                let fraction = limit_nm.map(|l| tau[k].abs() / l);
                TorqueBar {
                    label: joint_label(k),
                    joint_name: arm.joints()[k].name.clone(),
                    torque_nm: tau[k],
                    limit_nm,
                    fraction,
                    load: Load::of(fraction),
                }
            })
            .collect(),
    )
}

/// The first of a planned move's `(t_s, q)` samples where a joint's torque (`torques`, one
/// row a sample) exceeds its effort limit, at the joint of the largest relative excess there.
#[must_use]
pub fn first_over_limit(
    samples: &[(f64, Joints)],
    torques: &[Joints],
    limits: &[f64; 5],
) -> Option<EffortViolation> {
    for (index, ((t, _), tau)) in samples.iter().zip(torques).enumerate() {
        let worst = (0..5)
            .filter(|&k| limits[k].is_finite() && tau[k].abs() > limits[k])
            .max_by(|&a, &b| (tau[a].abs() / limits[a]).total_cmp(&(tau[b].abs() / limits[b])));
        if let Some(k) = worst {
            return Some(EffortViolation {
                index,
                joint: k,
                t: *t,
                torque: tau[k],
                limit: limits[k],
            });
        }
    }
    None
}

/// The colour of joint `k`'s curve in the plot.
#[must_use]
pub fn joint_color(k: usize) -> Color32 {
    const COLORS: [Color32; 5] = [
        Color32::from_rgb(31, 119, 180),
        Color32::from_rgb(255, 127, 14),
        Color32::from_rgb(44, 160, 44),
        Color32::from_rgb(214, 39, 40),
        Color32::from_rgb(148, 103, 189),
    ];
    COLORS[k % 5]
}
