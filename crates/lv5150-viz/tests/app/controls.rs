//! Small controls of the panel, headless: Enter in the URDF field opens it, the joints' −/+
//! buttons turn a joint by a tenth of a degree (fine adjustment where a slider is a couple
//! of degrees a pixel, on a phone), and joint values shown turned into their limits.

use lv5150_kin::{Arm, joints_from_deg};
use lv5150_viz::app::state::{AppState, within_limits_representative};

use crate::panel_harness::Harness;

#[test]
fn enter_in_the_urdf_field_opens_it() {
    // Tall enough that the field is not scrolled out of the panel.
    let mut h = Harness::new(AppState::new(Arm::lab_volt_5150()).unwrap(), 1280.0, 2400.0);
    let frame = h.settle();
    let label = frame.find("URDF:").unwrap();
    // The field is right of its label.
    h.click(egui::pos2(label.right() + 40.0, label.center().y));
    h.frame(0.0, vec![egui::Event::Text("robots/arm.urdf".into())]);
    let key = |pressed| egui::Event::Key {
        key: egui::Key::Enter,
        physical_key: None,
        pressed,
        repeat: false,
        modifiers: egui::Modifiers::NONE,
    };
    let pressed = h.frame(0.0, vec![key(true), key(false)]);
    assert_eq!(
        pressed.requests.open_urdf.as_deref(),
        Some(std::path::Path::new("robots/arm.urdf")),
        "the field holds {:?}",
        h.ui_state.urdf_path
    );
}

#[test]
fn the_plus_and_minus_buttons_turn_a_joint_by_a_tenth_of_a_degree() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.joints_deg = [10.0, 20.0, -30.0, 40.0, 0.0];
    let mut h = Harness::new(state, 390.0, 844.0); // a phone upright
    let frame = h.settle();
    let plus: Vec<egui::Rect> = frame
        .texts
        .iter()
        .filter(|(t, _)| t == "+")
        .map(|(_, r)| *r)
        .collect();
    let minus: Vec<egui::Rect> = frame
        .texts
        .iter()
        .filter(|(t, _)| t == "−")
        .map(|(_, r)| *r)
        .collect();
    assert!(plus.len() >= 5 && minus.len() >= 5, "{}", frame.all_text());
    h.click(plus[2].center());
    assert!(
        (h.state.joints_deg[2] - -29.9).abs() < 1e-9,
        "{:?}",
        h.state.joints_deg
    );
    h.click(minus[0].center());
    h.click(minus[0].center());
    assert!(
        (h.state.joints_deg[0] - 9.8).abs() < 1e-9,
        "{:?}",
        h.state.joints_deg
    );
    assert!((h.state.joints_deg[1] - 20.0).abs() < 1e-12);
}

#[test]
fn joint_values_are_shown_turned_into_their_limits() {
    let arm = Arm::lab_volt_5150();
    let limits: Vec<(f64, f64)> = arm.joints().iter().map(|j| (j.lower, j.upper)).collect();
    // q1 = 370° is 10° a turn back; q3 = 211.28° is −148.72° (within, or nearest the limits).
    let q = joints_from_deg([370.0, 20.0, 211.28, 40.0, 0.0]);
    let shown = within_limits_representative(&arm, &q);
    assert!((shown[0].to_degrees() - 10.0).abs() < 1e-9, "{shown}");
    for (k, (lower, upper)) in limits.iter().enumerate() {
        let v = shown[k];
        let turns = (v - q[k]) / std::f64::consts::TAU;
        assert!(
            (turns - turns.round()).abs() < 1e-12,
            "q{} moved by {turns} turns",
            k + 1
        );
        let within_after = v >= *lower - 1e-9 && v <= *upper + 1e-9;
        let could = (-2..=2).any(|t| {
            let x = q[k] + f64::from(t) * std::f64::consts::TAU;
            x >= *lower && x <= *upper
        });
        assert_eq!(within_after, could, "q{}: {v} in [{lower}, {upper}]", k + 1);
    }
}
