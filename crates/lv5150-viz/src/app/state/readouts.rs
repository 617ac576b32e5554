//! What the panels read off the state: the warnings (unreachable target, projected
//! orientation, effort limits, singularity), the manipulability and the joint torques.

use lv5150_kin::Joints;

use super::{Animation, AppState, Mode, SINGULARITY_FRACTION};
use crate::app::torque::numbers::{self as torques, Load, TorqueBars};
use crate::app::wording;

impl AppState {
    /// Manipulability of the shown configuration, and its ratio to the home value.
    #[must_use]
    pub fn manipulability(&self) -> (f64, f64) {
        let w = self.arm.manipulability(&self.shown_q());
        let ratio = if self.manipulability_home > 0.0 {
            w / self.manipulability_home
        } else {
            1.0
        };
        (w, ratio)
    }

    /// Warnings to show: the file's (doubtful inertias), unreachable target, projected
    /// orientation, torques on doubtful inertias, near a singularity.
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .model_warnings
            .iter()
            .map(|w| format!("File: {w}"))
            .collect();
        if self.mode == Mode::Ik
            && let Some(ik) = &self.ik
        {
            {
                if let Some(why) = &ik.failure {
                    out.push(format!("Target not reachable: {why}"));
                }
                if let Some(Err(why)) = &self.plan {
                    out.push(format!("Move cannot be planned: {why}"));
                }
                if let (Some(Ok(plan)), Some(d)) = (&self.plan, self.arm.dynamics())
                    && let Some(violation) =
                        torques::first_over_limit(&plan.samples, &plan.tau, &d.effort_limits())
                {
                    out.push(format!("The move exceeds an effort limit: {violation}"));
                }
                if ik.projected_rad > 1e-9 {
                    out.push(format!(
                        "Orientation projected into the arm's plane by {:.2}°",
                        ik.projected_rad.to_degrees()
                    ));
                }
            }
        }
        if let Some(d) = self.arm.dynamics()
            && !d.doubtful_links().is_empty()
        {
            out.push(format!(
                "Torques rest on inertias that are not rigid bodies' (links {}), used as the file gives them",
                d.doubtful_links().join(", ")
            ));
        }
        if let TorqueBars::Gravity(bars) = self.torque_bars() {
            for bar in bars.iter().filter(|b| b.load == Load::Over) {
                out.push(format!(
                    "{} needs {} N·m to hold this pose, over its effort limit of {} N·m",
                    bar.label,
                    wording::fixed(bar.torque_nm, 2),
                    wording::fixed(bar.limit_nm.unwrap_or(f64::NAN), 2)
                ));
            }
        }
        let (w, ratio) = self.manipulability();
        if ratio < SINGULARITY_FRACTION {
            out.push(format!(
                "Near a singularity: manipulability {w:.2e} ({:.1} % of home)",
                ratio * 100.0
            ));
        }
        out
    }

    /// The torque bars of what is shown: the move's torques at its current time while a
    /// move plays, else the gravity torques of the shown pose.
    #[must_use]
    pub fn torque_bars(&self) -> TorqueBars {
        if let Some(why) = torques::no_masses_reason(&self.arm) {
            return TorqueBars::NoMasses(why);
        }
        if let Some(animation) = &self.animation
            && let Some(tau) = animation.current_tau()
            && let Some(bars) = torques::torque_bars(&self.arm, &tau)
        {
            return TorqueBars::Move {
                t_s: animation.plan_time_s(),
                bars,
            };
        }
        let g = self
            .arm
            .dynamics()
            .map_or_else(Joints::zeros, |d| d.gravity_torques(&self.shown_q()));
        match torques::torque_bars(&self.arm, &g) {
            Some(bars) => TorqueBars::Gravity(bars),
            None => TorqueBars::NoMasses("No torques.".into()),
        }
    }

    /// The planned move whose torques the plot shows: the one playing, else the plan to the
    /// selected candidate (IK mode).
    #[must_use]
    pub fn torque_plot_move(&self) -> Option<&Animation> {
        if let Some(a) = &self.animation {
            return Some(a);
        }
        match &self.plan {
            Some(Ok(plan)) if self.mode == Mode::Ik => Some(plan),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use lv5150_kin::Arm;

    use crate::app::state::{AppState, Mode, TargetInput};

    #[test]
    fn unreachable_target_warns() {
        let Ok(mut state) = AppState::new(Arm::lab_volt_5150()) else {
            return;
        };
        state.mode = Mode::Ik;
        state.set_target(TargetInput {
            xyz_mm: [900.0, 0.0, 100.0],
            pitch_deg: 0.0,
            roll_deg: 0.0,
        });
        assert!(state.warnings().iter().any(|w| w.contains("not reachable")));
    }
}
