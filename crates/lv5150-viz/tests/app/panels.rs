//! The viewer's panels run headless: clicks in the candidates table, the side panel's
//! width, the FK → IK switch, tooltips after their delay, and the state-level rules behind
//! them (clock-time moves, refused moves into outside-limits candidates, ghosts drawn once).

use approx::assert_abs_diff_eq;
use lv5150_kin::{Arm, CandidateStatus};
use lv5150_viz::app::arm_scene::{ShownCandidates, TARGET_COLOR, ghost_candidates, status_color};
use lv5150_viz::app::state::{AppState, Mode, TargetInput};

use crate::panel_harness::Harness;

#[test]
fn moves_advance_by_clock_time_at_any_frame_rate() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    state.load_table2(3);
    let Some(Ok(plan)) = state.plan.clone() else {
        panic!("case 3 is reachable")
    };
    let duration = plan.duration_s();
    assert!(duration > 1.0);
    state.start_move();
    // Two frames a second: after a quarter of the plan's time, a quarter of the plan.
    let steps = 4;
    for _ in 0..steps {
        state.advance(duration / 16.0);
    }
    let a = state.animation.as_ref().unwrap();
    assert_abs_diff_eq!(a.plan_time_s(), duration / 4.0, epsilon = 1e-9);
    // One slow frame longer than the rest of the move ends it.
    state.advance(duration);
    assert!(state.animation.is_none());
}

#[test]
fn switching_fk_to_ik_keeps_the_arm_where_it_is() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.load_table2(2);
    state.joints_deg[0] += 10.0;
    let before = state.shown_q();
    state.set_mode(Mode::Ik);
    let after = state.shown_q();
    assert!((after - before).amax() < 1e-9, "{before} → {after}");
    let fk = TargetInput::from_xyzpr(&state.arm.fk_xyzpr(&before));
    assert_abs_diff_eq!(state.target.xyz_mm[0], fk.xyz_mm[0], epsilon = 1e-9);
}

/// A target of the Lab-Volt with a candidate outside the joint limits.
fn state_with_an_outside_limits_candidate() -> (AppState, usize) {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    for x in [150.0, 250.0, 350.0] {
        for z in [0.0, 100.0, 300.0, 450.0] {
            for pitch in [-90.0, -45.0, 0.0, 45.0] {
                state.set_target(TargetInput {
                    xyz_mm: [x, 30.0, z],
                    pitch_deg: pitch,
                    roll_deg: 0.0,
                });
                let ik = state.ik.as_ref().unwrap();
                if ik.chosen.is_some()
                    && let Some(c) = ik
                        .candidates
                        .candidates
                        .iter()
                        .find(|c| matches!(c.status, CandidateStatus::OutsideLimits { .. }))
                {
                    let i = c.index;
                    return (state, i);
                }
            }
        }
    }
    panic!("no target with a candidate outside the limits");
}

#[test]
fn a_move_into_an_outside_limits_candidate_is_refused_with_the_reason() {
    let (mut state, i) = state_with_an_outside_limits_candidate();
    state.pick(Some(i));
    assert_eq!(state.selected(), Some(i));
    let Some(Err(why)) = &state.plan else {
        panic!(
            "a plan into candidate {i} must be refused: {:?}",
            state.plan
        )
    };
    assert!(why.contains("outside limits (q"), "{why}");
    assert!(state.warnings().iter().any(|w| w.contains(why.as_str())));
    state.start_move();
    assert!(state.animation.is_none());
    assert!(state.status.contains("Cannot move"), "{}", state.status);
}

#[test]
fn a_click_anywhere_in_a_candidate_row_selects_it() {
    let (state, _) = state_with_an_outside_limits_candidate();
    let chosen = state.ik.as_ref().unwrap().chosen.unwrap();
    // Another candidate with joint values: click its q3 cell (not the "#" button).
    let other = state
        .ik
        .as_ref()
        .unwrap()
        .candidates
        .candidates
        .iter()
        .find(|c| c.index != chosen && c.q.is_some() && c.status == CandidateStatus::Solution)
        .or_else(|| {
            state
                .ik
                .as_ref()
                .unwrap()
                .candidates
                .candidates
                .iter()
                .find(|c| c.index != chosen && c.q.is_some())
        })
        .copied()
        .unwrap();
    let mut h = Harness::new(state, 1600.0, 900.0);
    let frame = h.settle();
    // The row's "#" button, then a cell to its right in the same row (a joint value).
    let button = frame
        .texts
        .iter()
        .find(|(t, _)| t.trim_end_matches('★') == other.index.to_string())
        .map(|(_, r)| *r)
        .unwrap();
    let cell = frame
        .texts
        .iter()
        .filter(|(t, r)| {
            (r.center().y - button.center().y).abs() < 3.0
                && r.left() > button.right() + 60.0
                && t.trim().parse::<f64>().is_ok()
        })
        .map(|(_, r)| *r)
        .next()
        .unwrap_or_else(|| {
            panic!(
                "no joint cell in row {}:\n{}",
                other.index,
                frame.all_text()
            )
        });
    h.click(cell.center());
    assert_eq!(h.state.selected(), Some(other.index));
}

#[test]
fn the_side_panel_leaves_the_view_its_share_and_collapses() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    state.load_table2(1);
    let mut h = Harness::new(state, 1024.0, 640.0);
    let ik = h.settle();
    let view_ik = ik.requests.view_size_px[0];
    // The eight-candidate table scrolls inside the panel instead of widening it.
    assert!(
        view_ik >= 540,
        "the 3D view keeps only {view_ik} px of 1024"
    );
    h.state.set_mode(Mode::Fk);
    let fk = h.settle();
    assert!(fk.requests.view_size_px[0] >= view_ik);
    h.ui_state.panel_hidden = true;
    for _ in 0..30 {
        h.frame(0.05, Vec::new());
    }
    let hidden = h.settle();
    assert!(
        hidden.requests.view_size_px[0] >= 1000,
        "collapsed, the view is {} px",
        hidden.requests.view_size_px[0]
    );
}

#[test]
fn a_tooltip_asks_for_a_delayed_repaint_and_then_shows() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    let mut h = Harness::new(state, 1280.0, 800.0);
    let frame = h.settle();
    let header = frame.find("status").expect("the header");
    h.frame(0.0, vec![egui::Event::PointerMoved(header.center())]);
    // Once the hover and egui's animations have settled (frames of immediate repaints),
    // egui waits for the tooltip's delay.
    let mut waiting = h.frame(0.01, Vec::new());
    for _ in 0..40 {
        if !waiting.repaint_delay.is_zero() {
            break;
        }
        waiting = h.frame(0.01, Vec::new());
    }
    assert!(!waiting.all_text().contains("FK residual of the candidate"));
    // egui asks to be woken up later (what the window must honour), not now, not never.
    assert!(
        !waiting.repaint_delay.is_zero()
            && waiting.repaint_delay < std::time::Duration::from_secs(5),
        "{:?}",
        waiting.repaint_delay
    );
    let shown = h.frame(waiting.repaint_delay.as_secs_f64() + 0.05, Vec::new());
    let shown = if shown.all_text().contains("FK residual of the candidate") {
        shown
    } else {
        h.frame(0.0, Vec::new())
    };
    assert!(
        shown.all_text().contains("FK residual of the candidate"),
        "{}",
        shown.all_text()
    );
}

#[test]
fn identical_candidates_are_drawn_once_and_the_target_has_its_own_colour() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    // A vertical approach: candidates come in identical pairs.
    state.set_target(TargetInput {
        xyz_mm: [250.0, 0.0, 150.0],
        pitch_deg: -90.0,
        roll_deg: 0.0,
    });
    let ik = state.ik.clone().unwrap();
    let solid = state.shown_q();
    let ghosts = ghost_candidates(&ik.candidates, ShownCandidates::All, ik.chosen, &solid);
    for (a, (qa, _)) in ghosts.iter().enumerate() {
        assert!((*qa - solid).amax() > 1e-6, "a ghost on the solid arm");
        for (qb, _) in &ghosts[a + 1..] {
            assert!((*qa - *qb).amax() > 1e-6, "a configuration drawn twice");
        }
    }
    let with_q = ik
        .candidates
        .candidates
        .iter()
        .filter(|c| c.q.is_some())
        .count();
    assert!(
        ghosts.len() < with_q - 1,
        "{} ghosts of {with_q}",
        ghosts.len()
    );
    // Only the chosen: no ghosts; solutions: only green ones.
    assert!(
        ghost_candidates(&ik.candidates, ShownCandidates::Chosen, ik.chosen, &solid).is_empty()
    );
    assert!(
        ghost_candidates(
            &ik.candidates,
            ShownCandidates::Solutions,
            ik.chosen,
            &solid
        )
        .iter()
        .all(|(_, s)| **s == CandidateStatus::Solution)
    );
    let only_chosen = {
        let mut s = state.clone();
        s.options.candidates = ShownCandidates::Chosen;
        s.scene().instances.len()
    };
    state.options.candidates = ShownCandidates::All;
    assert!(state.scene().instances.len() >= only_chosen);
    // The target's colour is none of the ghosts'.
    for status in [CandidateStatus::Solution, CandidateStatus::NotASolution] {
        let g = status_color(&status);
        let d = (g.r - TARGET_COLOR.r).abs()
            + (g.g - TARGET_COLOR.g).abs()
            + (g.b - TARGET_COLOR.b).abs();
        assert!(d > 0.5, "target {TARGET_COLOR:?} like a ghost {g:?}");
    }
}

#[test]
fn an_outside_limits_failure_names_the_joints_as_the_table_does() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    let mut found = None;
    'search: for x in [-300.0, -200.0, -100.0, 100.0, 200.0, 300.0, 400.0] {
        for z in [-100.0, 0.0, 100.0, 300.0, 500.0] {
            for pitch in [-90.0, -45.0, 0.0, 45.0, 90.0] {
                state.set_target(TargetInput {
                    xyz_mm: [x, 10.0, z],
                    pitch_deg: pitch,
                    roll_deg: 0.0,
                });
                if let Some(why) = state.ik.as_ref().and_then(|ik| ik.failure.clone())
                    && why.contains("outside the joint limits")
                {
                    found = Some(why);
                    break 'search;
                }
            }
        }
    }
    let why = found.expect("a target whose exact solutions are all outside the limits");
    assert!(why.contains(" = ") && why.contains('°'), "{why}");
    assert!((1..=5).any(|k| why.contains(&format!("q{k} ="))), "{why}");
    for k in 0..5 {
        assert!(!why.contains(&format!("joint {k}")), "{why}");
    }
    assert!(
        state.warnings().iter().any(|w| w.contains(&why)),
        "{:?}",
        state.warnings()
    );
}
