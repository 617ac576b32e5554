//! The torque bars and plot, headless: against the core's dynamics and the file's effort
//! limits, during a move, without masses, and the Lab-Volt's estimate.

use std::path::PathBuf;

use approx::assert_abs_diff_eq;
use lv5150_kin::{Arm, joints_from_deg};
use lv5150_viz::app::state::{AppState, Mode};
use lv5150_viz::app::torque::view::{Load, TorqueBars};

use crate::panel_harness::{Harness, WX250_POSE_DEG, efforts_in_file, wx250_path, wx250_state};

#[test]
fn the_torque_bars_of_the_wx250_are_the_cores_gravity_torques_against_the_files_limits() {
    let (Some(path), Some(mut state)) = (wx250_path(), wx250_state()) else {
        return;
    };
    state.joints_deg = WX250_POSE_DEG;
    let q = joints_from_deg(WX250_POSE_DEG);
    let d = state.arm.dynamics().unwrap();
    let g = d.gravity_torques(&q);
    let efforts = efforts_in_file(&path, &state.arm);
    let TorqueBars::Gravity(bars) = state.torque_bars() else {
        panic!("the WidowX carries masses");
    };
    assert_eq!(bars.len(), 5);
    for (k, bar) in bars.iter().enumerate() {
        assert_eq!(bar.label, format!("q{}", k + 1));
        assert_abs_diff_eq!(bar.torque_nm, g[k], epsilon = 1e-12);
        assert_abs_diff_eq!(bar.limit_nm.unwrap(), efforts[k], epsilon = 1e-12);
        assert_abs_diff_eq!(
            bar.fraction.unwrap(),
            g[k].abs() / efforts[k],
            epsilon = 1e-12
        );
    }
    // The shoulder holds the most of the arm's weight, a real share of its 20 N·m.
    assert!(bars[1].fraction.unwrap() > 0.05, "{:?}", bars[1]);

    // The panel shows them: labels, N·m and the fraction of the limit.
    let mut h = Harness::new(state, 1280.0, 800.0);
    let frame = h.settle();
    let text = frame.all_text();
    let shoulder = format!(
        "{:.0} % of {:.1} N·m",
        bars[1].fraction.unwrap() * 100.0,
        efforts[1]
    );
    assert!(
        text.contains(&shoulder),
        "no `{shoulder}` in the panel:\n{text}"
    );
    assert!(text.contains(&format!("{:.3} N·m", g[1])), "{text}");
    assert!(text.contains("Holding this pose against gravity"), "{text}");
}

#[test]
fn a_pose_over_an_effort_limit_turns_its_bar_red_and_warns() {
    let Some(mut state) = wx250_state() else {
        return;
    };
    // A half-kilogram at the tool, the arm stretched out horizontally: the shoulder's 20 N·m
    // are not enough... find the first payload over the limit instead of guessing it.
    state.joints_deg = [0.0, 90.0, -90.0, 0.0, 0.0];
    let mut over = None;
    for grams in (100..=5000).step_by(100) {
        let payload =
            lv5150_kin::Payload::point(f64::from(grams) * 1e-3, nalgebra::Vector3::zeros());
        let mut s = state.clone();
        s.arm = state.arm.with_payload(payload).unwrap();
        if let TorqueBars::Gravity(bars) = s.torque_bars()
            && bars.iter().any(|b| b.load == Load::Over)
        {
            over = Some(s);
            break;
        }
    }
    let over = over.expect("some payload up to 5 kg exceeds a limit");
    let TorqueBars::Gravity(bars) = over.torque_bars() else {
        panic!()
    };
    let bar = bars.iter().find(|b| b.load == Load::Over).unwrap();
    assert!(bar.fraction.unwrap() > 1.0);
    assert!(
        over.warnings()
            .iter()
            .any(|w| w.contains(&bar.label) && w.contains("effort limit")),
        "{:?}",
        over.warnings()
    );
}

#[test]
fn an_arm_without_masses_says_so_instead_of_showing_zeros() {
    // The project's own URDF of the Lab-Volt has no <inertial>.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/lv5150/lv5150.urdf");
    let arm = Arm::from_urdf_file(&path, &lv5150_kin::urdf::UrdfOptions::default()).unwrap();
    let state = AppState::new(arm).unwrap();
    assert!(
        matches!(state.torque_bars(), TorqueBars::NoMasses(ref why) if why.contains("no masses")),
        "{:?}",
        state.torque_bars()
    );
    let mut h = Harness::new(state, 1280.0, 800.0);
    let text = h.settle().all_text();
    assert!(text.contains("no masses"), "{text}");
    assert!(!text.contains("0.000 N·m"), "{text}");
}

#[test]
fn during_a_move_the_bars_follow_the_plans_torques_and_the_plot_shows_the_move() {
    let Some(mut state) = wx250_state() else {
        return;
    };
    state.set_mode(Mode::Ik);
    let mut target = state.target;
    target.xyz_mm[2] -= 80.0;
    target.xyz_mm[0] -= 60.0;
    state.set_target(target);
    let Some(Ok(plan)) = state.plan.clone() else {
        panic!("the move is planned: {:?}", state.plan)
    };
    assert_eq!(plan.tau.len(), plan.samples.len());
    state.start_move();
    let mut h = Harness::new(state, 1280.0, 1800.0);
    h.settle();
    let frame = h.frame(plan.duration_s() / 2.0, Vec::new());
    let text = frame.all_text();
    assert!(text.contains("Torque over the planned move"), "{text}");
    assert!(text.contains("q2 peak"), "{text}");
    let TorqueBars::Move { t_s, bars } = h.state.torque_bars() else {
        panic!("a move is playing")
    };
    assert_abs_diff_eq!(t_s, plan.duration_s() / 2.0, epsilon = 1e-9);
    // The bars are the plan's inverse dynamics at that time (between two samples).
    let animation = h.state.animation.clone().unwrap();
    let i = animation.samples.partition_point(|s| s.0 <= t_s);
    for (k, bar) in bars.iter().enumerate() {
        let (a, b) = (
            animation.tau[i - 1][k],
            animation.tau[i.min(animation.tau.len() - 1)][k],
        );
        assert!(
            bar.torque_nm >= a.min(b) - 1e-12 && bar.torque_nm <= a.max(b) + 1e-12,
            "q{}: {} not between {a} and {b}",
            k + 1,
            bar.torque_nm
        );
    }
    // And the plan's torques are the core's inverse dynamics of its samples.
    let d = h.state.arm.dynamics().unwrap();
    let lone = h
        .state
        .arm
        .plan_joint(
            &animation.samples[0].1,
            &animation.samples.last().unwrap().1,
            lv5150_kin::Profile::Trapezoidal,
            60.0,
        )
        .unwrap();
    let tau = d.trajectory_torques(&lone);
    assert_eq!(tau.len(), animation.tau.len());
    assert_abs_diff_eq!((tau[3] - animation.tau[3]).amax(), 0.0, epsilon = 1e-12);
}

#[test]
fn the_lab_volt_shows_estimated_torques_without_limits() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.load_table2(1);
    let TorqueBars::Gravity(bars) = state.torque_bars() else {
        panic!("the preset carries an estimate")
    };
    assert!(
        bars.iter()
            .all(|b| b.load == Load::Unlimited && b.limit_nm.is_none())
    );
    assert!(bars[1].torque_nm.abs() > 0.1, "{:?}", bars[1]);
    let mut h = Harness::new(state, 1280.0, 1000.0);
    let text = h.settle().all_text();
    assert!(text.contains("The masses are an estimate"), "{text}");
    assert!(text.contains("no effort limit"), "{text}");
}
