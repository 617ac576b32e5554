//! Errors and warnings where the eye is: in a banner over the 3D view's top, not only at the
//! foot of a long panel (below the fold at 1280 × 800); a robot that cannot be opened leaves
//! the previous one, saying so.

use lv5150_kin::Arm;
use lv5150_viz::app::state::{AppState, Mode, TargetInput};

use crate::common::scratch;
use crate::panel_harness::{Frame, Harness};

/// Where `needle` is drawn over the 3D view (right of the panel), if it is.
fn over_the_view(frame: &Frame, needle: &str, view_left: f32) -> Option<egui::Rect> {
    frame
        .texts
        .iter()
        .filter(|(t, r)| t.contains(needle) && r.left() >= view_left)
        .map(|(_, r)| *r)
        .next()
}

/// The left edge of the 3D view: the panel toggle's.
fn view_left(frame: &Frame) -> f32 {
    frame.find("« panel").map_or(0.0, |r| r.left() - 20.0)
}

#[test]
fn a_robot_that_cannot_be_opened_is_said_over_the_view_and_the_previous_one_stays() {
    let dir = scratch("messages");
    let bad = dir.join("broken.urdf");
    std::fs::write(&bad, "<robot name='x'><link name='a'>").unwrap();
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    let Err(e) = lv5150_viz::app::load_urdf(&mut state, &bad) else {
        panic!("a broken file loads")
    };
    state.post_load_error(&e.to_string());
    assert_eq!(state.robot_name, "Lab-Volt 5150");
    let mut h = Harness::new(state, 1280.0, 800.0);
    let frame = h.settle();
    let left = view_left(&frame);
    let rect = over_the_view(
        &frame,
        "Still showing the previous robot, Lab-Volt 5150",
        left,
    )
    .unwrap_or_else(|| panic!("no banner over the view:\n{}", frame.all_text()));
    assert!(rect.top() < 120.0, "the banner is at y = {}", rect.top());
    let text = frame.all_text();
    assert!(text.contains("broken.urdf"), "{text}");
    // Its ✕ dismisses it.
    let close = frame
        .texts
        .iter()
        .find(|(t, r)| t == "✕" && r.left() >= left)
        .map(|(_, r)| *r)
        .unwrap();
    let after = h.click(close.center());
    assert!(h.state.error.is_none());
    assert!(over_the_view(&after, "Still showing", left).is_none());
}

#[test]
fn an_unreachable_target_is_said_at_the_top_of_the_view() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    state.set_target(TargetInput {
        xyz_mm: [900.0, 0.0, 100.0],
        pitch_deg: 0.0,
        roll_deg: 0.0,
    });
    let mut h = Harness::new(state, 1280.0, 800.0);
    let frame = h.settle();
    let left = view_left(&frame);
    let rect = over_the_view(&frame, "Target not reachable", left)
        .unwrap_or_else(|| panic!("no warning over the view:\n{}", frame.all_text()));
    assert!(rect.top() < 150.0, "the warning is at y = {}", rect.top());
    // The hint follows below the banner, not under it.
    let hint = over_the_view(&frame, "Drag the cyan target marker", left).unwrap();
    assert!(hint.top() > rect.bottom(), "{hint:?} overlaps {rect:?}");
}

#[test]
fn a_refused_move_is_an_error_in_the_banner() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    state.set_target(TargetInput {
        xyz_mm: [900.0, 0.0, 100.0],
        pitch_deg: 0.0,
        roll_deg: 0.0,
    });
    state.start_move();
    assert!(
        state
            .error
            .as_deref()
            .is_some_and(|e| e.starts_with("Nothing to move to")),
        "{:?}",
        state.error
    );
}
