//! The viewer's panels run headless (an egui context, no window, no GPU): the torque bars and
//! plot against the core's dynamics and the file's effort limits, clicks in the candidates
//! table, the side panel's width, the FK → IK switch, tooltips after their delay, and the
//! state-level rules behind them (clock-time moves, refused moves into outside-limits
//! candidates, ghosts drawn once).

use std::path::PathBuf;

use approx::assert_abs_diff_eq;
use lv5150_kin::{Arm, CandidateStatus, joints_from_deg};
use lv5150_viz::app::arm_scene::{ShownCandidates, TARGET_COLOR, ghost_candidates, status_color};
use lv5150_viz::app::state::{AppState, Mode, TargetInput};
use lv5150_viz::app::torque_view::{Load, TorqueBars};
use lv5150_viz::app::ui::{self, UiRequests, UiState};

/// The WidowX-250 of `../shared/robots/`, or `None` when absent and `LV5150_SKIP_ROBOTS=1`.
fn wx250_path() -> Option<PathBuf> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/robots/wx250/wx250.urdf");
    if path.is_file() {
        return Some(path);
    }
    assert!(
        std::env::var("LV5150_SKIP_ROBOTS").is_ok_and(|v| v == "1"),
        "{} is absent (set LV5150_SKIP_ROBOTS=1 to skip)",
        path.display()
    );
    None
}

fn wx250_state() -> Option<AppState> {
    let path = wx250_path()?;
    let arm = Arm::from_urdf_file(&path, &lv5150_kin::urdf::UrdfOptions::default()).unwrap();
    Some(AppState::new(arm).unwrap())
}

/// The `<limit effort>` of each of the arm's joints, read from the file with urdf-rs (not
/// through the core's loader).
fn efforts_in_file(path: &std::path::Path, arm: &Arm) -> [f64; 5] {
    let robot = urdf_rs::read_file(path).unwrap();
    std::array::from_fn(|k| {
        let name = &arm.joints()[k].name;
        robot
            .joints
            .iter()
            .find(|j| &j.name == name)
            .map(|j| j.limit.effort)
            .unwrap()
    })
}

/// Runs the viewer's UI headless, frame by frame.
struct Harness {
    ctx: egui::Context,
    state: AppState,
    ui_state: UiState,
    time_s: f64,
    size: egui::Vec2,
}

/// What one frame drew and asked for.
struct Frame {
    texts: Vec<(String, egui::Rect)>,
    requests: UiRequests,
    repaint_delay: std::time::Duration,
}

impl Frame {
    fn all_text(&self) -> String {
        self.texts
            .iter()
            .map(|(t, _)| t.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn find(&self, needle: &str) -> Option<egui::Rect> {
        self.texts
            .iter()
            .find(|(t, _)| t.contains(needle))
            .map(|(_, r)| *r)
    }
}

fn collect_texts(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
    match shape {
        egui::Shape::Text(t) => {
            let rect = t.galley.rect.translate(t.pos.to_vec2());
            out.push((t.galley.text().to_owned(), rect));
        }
        egui::Shape::Vec(shapes) => {
            for s in shapes {
                collect_texts(s, out);
            }
        }
        _ => {}
    }
}

impl Harness {
    fn new(state: AppState, width: f32, height: f32) -> Self {
        let ctx = egui::Context::default();
        lv5150_viz::app::fonts::install(&ctx);
        Self {
            ctx,
            state,
            ui_state: UiState::default(),
            time_s: 0.0,
            size: egui::vec2(width, height),
        }
    }

    fn frame(&mut self, dt_s: f64, events: Vec<egui::Event>) -> Frame {
        self.time_s += dt_s;
        self.state.advance(dt_s);
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, self.size)),
            time: Some(self.time_s),
            events,
            ..egui::RawInput::default()
        };
        let mut requests = UiRequests::default();
        let (state, ui_state) = (&mut self.state, &mut self.ui_state);
        let mut output = self.ctx.run_ui(input, |ui| {
            requests = ui::show(ui, state, ui_state, None);
        });
        output.textures_delta.clear();
        let mut texts = Vec::new();
        for clipped in &output.shapes {
            collect_texts(&clipped.shape, &mut texts);
        }
        let repaint_delay = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(std::time::Duration::MAX, |v| v.repaint_delay);
        Frame {
            texts,
            requests,
            repaint_delay,
        }
    }

    /// A few frames so that egui's layout settles (first frames measure, later ones draw).
    fn settle(&mut self) -> Frame {
        for _ in 0..3 {
            self.frame(0.0, Vec::new());
        }
        self.frame(0.0, Vec::new())
    }

    fn click(&mut self, at: egui::Pos2) -> Frame {
        self.frame(0.0, vec![egui::Event::PointerMoved(at)]);
        let button = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        self.frame(0.0, vec![button(true)]);
        self.frame(0.05, vec![button(false)]);
        self.settle()
    }
}

const WX250_POSE_DEG: [f64; 5] = [0.0, 30.0, -30.0, 20.0, 0.0];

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
    assert!(state.status.contains("cannot move"), "{}", state.status);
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
