//! The side panel's number fields and width, headless: a field clicked into and away from
//! keeps its exact value (no rounding to the shown decimals unless the person typed), and
//! the panel keeps its width from FK to IK and while typing; at 1280 px the IK fields and
//! the candidates table's columns are not clipped.

use lv5150_kin::Arm;
use lv5150_viz::app::state::{AppState, Mode, TargetInput};

use crate::panel_harness::{Frame, Harness};

fn ik_state(x_mm: f64) -> AppState {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    state.set_target(TargetInput {
        xyz_mm: [x_mm, 12.345_678, 250.0],
        pitch_deg: -30.123_456,
        roll_deg: 0.0,
    });
    state
}

fn rect_of(frame: &Frame, text: &str) -> egui::Rect {
    match frame.texts.iter().find(|(t, _)| t == text) {
        Some((_, r)) => *r,
        None => panic!("no {text:?} in\n{}", frame.all_text()),
    }
}

/// Clicks at `at`, then on the panel's heading (away from every field).
fn click_in_and_away(h: &mut Harness, at: egui::Pos2) -> Frame {
    let frame = h.click(at);
    let heading = frame.find("lv5150 —").unwrap();
    h.click(heading.center())
}

#[test]
fn a_field_clicked_into_and_away_keeps_its_exact_value() {
    let mut h = Harness::new(ik_state(234.567_891), 1280.0, 800.0);
    let frame = h.settle();
    let before = h.state.target;
    for shown in ["234.57", "12.35", "-30.12"] {
        let at = rect_of(&frame, shown).center();
        click_in_and_away(&mut h, at);
        assert_eq!(h.state.target, before, "after clicking into {shown}");
    }
    // Typed text is taken: the field selects its text on focus, typing replaces it.
    let at = rect_of(&frame, "234.57").center();
    h.click(at);
    h.frame(0.0, vec![egui::Event::Text("150.5".into())]);
    let heading = h.settle().find("lv5150 —").unwrap();
    h.click(heading.center());
    assert_eq!(h.state.target.xyz_mm[0].to_bits(), 150.5_f64.to_bits());
    assert_eq!(
        h.state.target.xyz_mm[1].to_bits(),
        before.xyz_mm[1].to_bits()
    );
}

#[test]
fn the_panel_keeps_its_width_and_fits_the_ik_table_at_1280() {
    let mut state = ik_state(234.567_891);
    let target = state.target;
    state.set_mode(Mode::Fk);
    let mut h = Harness::new(state, 1280.0, 800.0);
    let fk = h.settle();
    let view_fk = fk.requests.view_size_px[0];
    h.state.set_mode(Mode::Ik);
    h.state.set_target(target);
    let ik = h.settle();
    assert_eq!(
        ik.requests.view_size_px[0], view_fk,
        "FK → IK moved the view"
    );
    // Typing a long number into a field.
    h.click(rect_of(&ik, "234.57").center());
    let typing = h.frame(0.0, vec![egui::Event::Text("-12345.678901".into())]);
    let typing = if typing.requests.view_size_px[0] == 0 {
        h.settle()
    } else {
        typing
    };
    assert_eq!(
        typing.requests.view_size_px[0], view_fk,
        "typing moved the view"
    );
    // Nothing of the IK controls is cut at the panel's edge (the 3D view's left).
    let panel_right = 1280.0 - view_fk as f32;
    for text in [
        "#", "status", "q1", "q2", "q3", "q4", "q5", "Δq", "branch", "12.35", "-30.12",
    ] {
        let r = rect_of(&ik, text);
        assert!(
            r.right() <= panel_right,
            "{text:?} ends at {} beyond the panel's {panel_right}",
            r.right()
        );
    }
    // The widest rows of the table: every branch cell.
    for (t, r) in &ik.texts {
        if t.ends_with(" up") || t.ends_with(" down") {
            assert!(r.right() <= panel_right, "{t:?} ends at {}", r.right());
        }
    }
}
