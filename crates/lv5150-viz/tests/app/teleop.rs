//! Teleop mode: run headless through the panels (switched to by a click, the target moved
//! by held keys frame by frame, the arm following within its joint speeds, the status over
//! the view), and the recording of the commands as CSV.

use lv5150_kin::{Arm, TrackState};
use lv5150_viz::app::state::{AppState, Mode, RECORDING_CSV_HEADER};
use nalgebra::Vector3;

use crate::panel_harness::Harness;

const DT: f64 = 1.0 / 60.0;

fn key(key: egui::Key, pressed: bool) -> egui::Event {
    egui::Event::Key {
        key,
        physical_key: None,
        pressed,
        repeat: false,
        modifiers: egui::Modifiers::NONE,
    }
}

/// The largest step of any joint between `a` and `b` as a fraction of its limit for one
/// frame.
fn step_over_limit(arm: &Arm, a: &lv5150_kin::Joints, b: &lv5150_kin::Joints) -> f64 {
    let v = arm.spec().motion.velocity;
    (0..5)
        .map(|i| (b[i] - a[i]).abs() / (v[i] * DT))
        .fold(0.0, f64::max)
}

/// The harness switched to Teleop by a click on the mode's button.
fn teleop_harness(height: f32) -> Harness {
    let mut h = Harness::new(AppState::new(Arm::lab_volt_5150()).unwrap(), 1280.0, height);
    let f = h.settle();
    let button = f.find("Teleop").expect("the Teleop mode button");
    let f = h.click(button.center());
    assert_eq!(h.state.mode, Mode::Teleop, "{}", f.all_text());
    h
}

#[test]
fn keys_move_the_target_and_the_arm_follows_within_its_joint_speeds() {
    let mut h = teleop_harness(800.0);
    let f = h.frame(DT, Vec::new());
    assert!(f.find("Teleop: ").is_some(), "no status: {}", f.all_text());
    // Faster than the arm can follow (0.5 rad/s a joint), forward and up.
    h.state.teleop.speed_mm_s = 400.0;
    let start = h.state.teleop.target.translation.vector;
    let mut prev = h.state.q();
    h.frame(DT, vec![key(egui::Key::W, true), key(egui::Key::E, true)]);
    let frames = 10;
    let mut rate_limited_shown = false;
    for _ in 0..frames {
        let f = h.frame(DT, Vec::new());
        let q = h.state.q();
        let over = step_over_limit(&h.state.arm, &prev, &q);
        assert!(
            over <= 1.0 + 1e-9,
            "a joint moved {over} × its speed limit in a frame"
        );
        rate_limited_shown |= f.find("rate limited").is_some();
        prev = q;
    }
    h.frame(DT, vec![key(egui::Key::W, false), key(egui::Key::E, false)]);
    assert!(rate_limited_shown, "the status never said rate limited");
    // The target went forward (the view's horizontal) and up at the speed set, one frame a
    // tick (the first frame's keys move it from the next frame on).
    let moved = h.state.teleop.target.translation.vector - start;
    let travelled = 0.4 * DT * f64::from(frames);
    assert!(
        (moved.norm() - travelled * 2.0_f64.sqrt()).abs() < 0.4 * DT * 2.0 * 1.5,
        "{moved:?}"
    );
    assert!((moved.z - travelled).abs() < 0.4 * DT * 1.5, "{moved:?}");
    let lag = tool_to_target(&h.state);
    assert!(lag > 0.01, "the arm should lag the fast target: {lag} m");
    // Released, the arm catches up, never faster than its limits, and the status says so.
    let mut last = h.frame(DT, Vec::new());
    for _ in 0..600 {
        let q = h.state.q();
        last = h.frame(DT, Vec::new());
        assert!(step_over_limit(&h.state.arm, &q, &h.state.q()) <= 1.0 + 1e-9);
        if !h.state.teleop.wants_frames() {
            break;
        }
    }
    let status = h.state.teleop.last.clone().unwrap().status;
    assert!(!status.rate_limited, "{status}");
    assert!(
        matches!(status.state, TrackState::Exact | TrackState::Projected),
        "{status}"
    );
    assert!(
        tool_to_target(&h.state) < 1e-6,
        "{}",
        tool_to_target(&h.state)
    );
    let shown = format!("Teleop: {status}");
    assert!(
        last.find(&shown).is_some(),
        "{shown} not in {}",
        last.all_text()
    );
    assert!(h.state.teleop.trail.len() > 10);
}

fn tool_to_target(state: &AppState) -> f64 {
    let tool = state.arm.fk(&state.q()).translation.vector;
    (tool - state.teleop.target.translation.vector).norm()
}

#[test]
fn typing_in_a_field_does_not_move_the_target() {
    // Tall enough for the whole panel, the URDF field at its end included.
    let mut h = teleop_harness(2400.0);
    h.frame(DT, Vec::new());
    let start = h.state.teleop.target.translation.vector;
    // With the keyboard in a text field, W is a letter typed, not a jog.
    let field = h.settle().find("URDF:").expect("the URDF field's label");
    h.click(field.right_center() + egui::vec2(60.0, 0.0));
    h.frame(DT, vec![key(egui::Key::W, true)]);
    for _ in 0..10 {
        h.frame(DT, Vec::new());
    }
    h.frame(DT, vec![key(egui::Key::W, false)]);
    let moved = (h.state.teleop.target.translation.vector - start).norm();
    assert!(moved < 1e-12, "moved by {moved} m");
}

/// Parses a recording's row into its fields.
fn fields(line: &str) -> Vec<&str> {
    line.split(',').collect()
}

#[test]
fn the_recording_has_a_row_a_tick_with_time_joints_and_state() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Teleop);
    state.advance(DT); // before the recording: not in it
    state.set_recording(true);
    let start = state.teleop.target.translation.vector;
    state.set_teleop_position(&(start + Vector3::new(0.03, 0.02, -0.02)));
    let mut commands = Vec::new();
    for _ in 0..30 {
        state.advance(DT);
        commands.push(state.joints_deg);
    }
    state.advance(0.0); // no tick, no row
    // Far out of reach: clamped rows.
    state.set_teleop_position(&Vector3::new(3.0, 0.0, 0.2));
    for _ in 0..10 {
        state.advance(DT);
        commands.push(state.joints_deg);
    }
    state.set_recording(false);
    state.advance(DT); // after it: not in it
    let csv = state.teleop.recording.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], RECORDING_CSV_HEADER);
    let header = fields(lines[0]);
    assert_eq!(
        &header[..7],
        &[
            "t_s", "q1_deg", "q2_deg", "q3_deg", "q4_deg", "q5_deg", "state"
        ]
    );
    assert_eq!(lines.len(), 1 + commands.len(), "{csv}");
    for (k, (line, q_deg)) in lines[1..].iter().zip(&commands).enumerate() {
        let f = fields(line);
        assert_eq!(f.len(), header.len(), "{line}");
        let t: f64 = f[0].parse().unwrap();
        #[allow(clippy::cast_precision_loss, reason = "a row index")]
        let expected_t = (k + 1) as f64 * DT;
        assert!((t - expected_t).abs() < 1e-4, "row {k}: t {t}");
        for j in 0..5 {
            let q: f64 = f[1 + j].parse().unwrap();
            assert!((q - q_deg[j]).abs() < 1e-5, "row {k}: q{} {q}", j + 1);
        }
        assert!(
            ["exact", "projected", "clamped", "at_limit", "held"].contains(&f[6]),
            "{line}"
        );
        assert!(
            ["0", "1"].contains(&f[10]) && ["0", "1"].contains(&f[11]),
            "{line}"
        );
    }
    let first = fields(lines[1]);
    assert_eq!(
        first[10], "1",
        "the first ticks are rate limited: {}",
        lines[1]
    );
    let last = fields(lines[lines.len() - 1]);
    assert_eq!(last[6], "clamped", "{}", lines[lines.len() - 1]);
    let clamped_mm: f64 = last[7].parse().unwrap();
    assert!(clamped_mm > 100.0, "{clamped_mm}");
    // A new recording starts empty.
    state.set_recording(true);
    assert!(state.teleop.recording.rows().is_empty());
}

#[test]
fn leaving_teleop_keeps_the_arm_where_it_went() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Teleop);
    let start = state.teleop.target.translation.vector;
    state.set_teleop_position(&(start + Vector3::new(0.02, 0.0, 0.02)));
    for _ in 0..120 {
        state.advance(DT);
    }
    let q = state.q();
    assert!((q - state.arm.home()).amax() > 1e-3, "the arm moved");
    state.set_mode(Mode::Fk);
    assert!((state.shown_q() - q).amax() < 1e-12);
    // Back in Teleop, the target starts at the tool: the arm stays.
    state.set_mode(Mode::Teleop);
    state.advance(DT);
    assert!((state.q() - q).amax() < 1e-9);
    // Non-finite positions are ignored; the scene shows both trails' target marker.
    state.set_teleop_position(&Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(
        state
            .teleop
            .target
            .translation
            .vector
            .iter()
            .all(|v| v.is_finite())
    );
}
