//! The tracker as a teleoperation loop uses it: bounded steps, any finite target, exact on
//! reachable slow streams, on its branch, the roll held at its limit rather than wrapped, and
//! the same commands for the same stream. On the Lab-Volt, family members and the shared
//! robots.

#[path = "../../benches/common/streams.rs"]
mod streams;

use std::f64::consts::PI;

use lv5150_kin::{Arm, Joints, TrackState, TrackStep, Tracker, TrackerOptions};
use nalgebra::{Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::strategy::Just;

use super::common::{config_within, family_member};
use streams::{DT, glitched, phone, smooth};

const TICKS: usize = 1200;

fn arms() -> Vec<Arm> {
    streams::robots()
}

fn options(arm: &Arm) -> TrackerOptions {
    let mut o = TrackerOptions::for_arm(arm);
    o.max_velocity = [2.0; 5];
    o
}

fn run(arm: &Arm, start: &Joints, stream: &[Isometry3<f64>]) -> Vec<TrackStep> {
    let mut tracker = Tracker::new(arm, start, options(arm)).unwrap();
    stream.iter().map(|t| tracker.step(arm, t, DT)).collect()
}

/// The largest step of any joint over its speed limit's step, across the stream.
fn worst_step_ratio(arm: &Arm, start: &Joints, steps: &[TrackStep]) -> f64 {
    let cap = options(arm).max_velocity;
    let mut prev = *start;
    let mut worst: f64 = 0.0;
    for s in steps {
        for i in 0..5 {
            worst = worst.max((s.q[i] - prev[i]).abs() / (cap[i] * DT));
        }
        prev = s.q;
    }
    worst
}

#[test]
fn reproduces_a_smooth_reachable_path_exactly_on_its_branch() {
    for arm in arms() {
        let (qs, poses) = smooth(&arm, TICKS, 0.35, 7);
        let steps = run(&arm, &qs[0], &poses);
        for (k, (s, q)) in steps.iter().zip(&qs).enumerate() {
            assert!(
                !s.status.branch_changed,
                "{}: tick {k} changed branch",
                arm.name()
            );
            assert!(
                !s.status.rate_limited,
                "{}: tick {k} rate limited",
                arm.name()
            );
            let (dp, dr) = residual(&arm, &s.q, &poses[k]);
            assert!(
                dp <= 1e-10 && dr <= 1e-10,
                "{}: tick {k}: {dp:e} m {dr:e} rad",
                arm.name()
            );
            let d = (s.q - q).amax();
            assert!(
                d < 1e-6,
                "{}: tick {k}: the command {:?} is {d} rad off the path {:?}",
                arm.name(),
                s.q,
                q
            );
        }
    }
}

fn residual(arm: &Arm, q: &Joints, target: &Isometry3<f64>) -> (f64, f64) {
    let t = arm.fk(q);
    (
        (t.translation.vector - target.translation.vector).norm(),
        t.rotation.angle_to(&target.rotation),
    )
}

#[test]
fn every_step_is_within_the_speed_limit_on_phone_streams_with_glitches() {
    for arm in arms() {
        for seed in [1, 2] {
            let stream = glitched(&phone(&arm, TICKS, seed), seed);
            let steps = run(&arm, &arm.home(), &stream);
            let ratio = worst_step_ratio(&arm, &arm.home(), &steps);
            assert!(
                ratio <= 1.0 + 1e-9,
                "{}: a step of {ratio} times the limit",
                arm.name()
            );
            for (k, s) in steps.iter().enumerate() {
                assert_ne!(s.status.state, TrackState::Held, "{}: tick {k}", arm.name());
                assert!(
                    arm.limit_violations(&s.q).is_empty(),
                    "{}: tick {k} {:?}",
                    arm.name(),
                    s.q
                );
                assert!(s.q.iter().all(|v| v.is_finite()));
            }
        }
    }
}

#[test]
fn a_one_tick_glitch_moves_one_bounded_step_and_no_branch() {
    for arm in arms() {
        let (qs, poses) = smooth(&arm, 300, 0.2, 11);
        let mut stream = poses.clone();
        stream[150] = Isometry3::from_parts(
            Translation3::from(poses[150].translation.vector + Vector3::new(0.0, 0.15, 0.0)),
            poses[150].rotation,
        );
        let steps = run(&arm, &qs[0], &stream);
        assert!(
            steps.iter().all(|s| !s.status.branch_changed),
            "{}",
            arm.name()
        );
        let cap = options(&arm).max_velocity[0] * DT;
        let off = (steps[150].q - qs[150]).amax();
        let path_step = (qs[150] - qs[149]).amax();
        assert!(
            off <= cap + path_step + 1e-9,
            "{}: the glitch moved the arm {off} rad",
            arm.name()
        );
        // Back on the path within a few ticks.
        let back = (steps[160].q - qs[160]).amax();
        assert!(
            back < 1e-6,
            "{}: {back} rad off ten ticks after the glitch",
            arm.name()
        );
    }
}

#[test]
fn the_same_stream_gives_the_same_commands() {
    for arm in arms() {
        let stream = glitched(&phone(&arm, 600, 3), 3);
        let a = run(&arm, &arm.home(), &stream);
        let b = run(&arm, &arm.home(), &stream);
        assert_eq!(a, b, "{}", arm.name());
    }
}

#[test]
fn out_of_reach_targets_are_clamped_onto_the_workspace_and_held_still() {
    let arm = Arm::lab_volt_5150();
    let home = arm.fk(&arm.home());
    let far = Isometry3::from_parts(Translation3::new(2.0, 0.5, 0.3), home.rotation);
    let mut tracker = Tracker::new(&arm, &arm.home(), options(&arm)).unwrap();
    let steps: Vec<TrackStep> = (0..600).map(|_| tracker.step(&arm, &far, DT)).collect();
    let last = steps.last().unwrap();
    assert_eq!(last.status.state, TrackState::Clamped);
    assert!(!last.status.rate_limited, "still moving after 10 s");
    // Settled: no chatter between ticks.
    assert!((steps[598].q - steps[599].q).amax() < 1e-12);
    // The tool points at the target from the edge of the workspace: the stretched arm.
    let p = arm.fk(&last.q).translation.vector;
    let to_target = (far.translation.vector - p).norm();
    assert!((to_target - last.status.clamped).abs() < 1e-9);
    assert!(last.status.clamped > 1.5);
}

#[test]
fn a_roll_past_its_limit_is_held_there_not_wrapped() {
    // Limits a hair short of ±π on the roll, as Interbotix and SO-100 files write them.
    let arm = Arm::lab_volt_5150()
        .with_limits(4, -3.14158, 3.14158)
        .unwrap()
        .with_symmetric_tool(false)
        .unwrap();
    let base = lv5150_kin::joints_from_deg([10.0, 60.0, -90.0, 20.0, 170.0]);
    assert!(arm.limit_violations(&base).is_empty());
    let mut tracker = Tracker::new(&arm, &base, options(&arm)).unwrap();
    let mut prev = base;
    for k in 0..400 {
        // The wanted roll swings from 170° through 180° to 195° and back.
        let roll = (170.0 + 25.0 * (f64::from(k) * 0.02).sin().abs()).to_radians();
        let mut q = base;
        q[4] = roll;
        let s = tracker.step(&arm, &arm.fk(&q), DT);
        assert!(s.q[4] > 2.9, "tick {k}: the roll wrapped to {}", s.q[4]);
        assert!((s.q[4] - prev[4]).abs() <= 2.0 * DT + 1e-12);
        if roll > PI {
            assert_eq!(
                s.status.state,
                TrackState::AtLimit,
                "tick {k}: {s:?} roll {roll}"
            );
            assert!(s.status.at_limits.contains(4));
        }
        prev = s.q;
    }
}

#[test]
fn a_nan_or_a_non_rigid_target_holds_the_last_command() {
    let arm = Arm::lab_volt_5150();
    let mut tracker = Tracker::new(&arm, &arm.home(), options(&arm)).unwrap();
    let mut m = Matrix4::identity();
    m[(0, 3)] = f64::NAN;
    let s = tracker.step(&arm, &m, DT);
    assert_eq!(s.status.state, TrackState::Held);
    assert_eq!(s.q, arm.home());
    assert!(
        s.status.to_string().contains("invalid target"),
        "{}",
        s.status
    );
    let mut sheared = Matrix4::identity();
    sheared[(0, 1)] = 0.3;
    assert_eq!(
        tracker.step(&arm, &sheared, DT).status.state,
        TrackState::Held
    );
    let s = tracker.step(&arm, &arm.fk(&arm.home()), f64::NAN);
    assert_eq!(s.status.state, TrackState::Held);
    assert!(s.status.to_string().contains("dt"));
}

#[test]
fn position_only_keeps_the_pitch_where_it_can() {
    let arm = Arm::lab_volt_5150();
    let mut tracker = Tracker::new(&arm, &arm.home(), options(&arm)).unwrap();
    let start = arm.fk_xyzpr(&arm.home());
    let goal = start.position + Vector3::new(0.02, 0.03, -0.02);
    let mut last = None;
    for _ in 0..300 {
        last = Some(tracker.step_position(&arm, &goal, DT));
    }
    let last = last.unwrap();
    assert_eq!(last.status.state, TrackState::Exact);
    let reached = arm.fk_xyzpr(&last.q);
    assert!((reached.position - goal).norm() < 1e-9);
    assert!((reached.pitch - start.pitch).abs() < 1e-9);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any finite 4×4, rigid or not, reachable or not: a finite command within the speed
    /// limit and the joint limits, never a panic.
    #[test]
    fn any_finite_matrix_gives_a_bounded_command(
        arm in family_member(),
        values in proptest::collection::vec(-5.0f64..5.0, 12),
        rigid in any::<bool>(),
    ) {
        let home = arm.home();
        let mut tracker = Tracker::new(&arm, &home, options(&arm)).unwrap();
        let target = if rigid {
            let rot = UnitQuaternion::from_euler_angles(values[3], values[4], values[5]);
            Isometry3::from_parts(Translation3::new(values[0], values[1], values[2]), rot).to_homogeneous()
        } else {
            let mut m = Matrix4::identity();
            for (i, v) in values.iter().enumerate() {
                m[(i / 4, i % 4)] = *v;
            }
            m
        };
        let s = tracker.step(&arm, &target, DT);
        prop_assert!(s.q.iter().all(|v| v.is_finite()));
        for i in 0..5 {
            prop_assert!((s.q[i] - home[i]).abs() <= 2.0 * DT + 1e-12);
        }
    }

    /// From a configuration within the limits, its own pose is exact at once, on its branch.
    #[test]
    fn the_start_pose_is_exact_and_still(
        (arm, q) in family_member().prop_flat_map(|arm| {
            let within = config_within(&arm);
            (Just(arm), within)
        })
    ) {
        let mut tracker = Tracker::new(&arm, &q, options(&arm)).unwrap();
        let s = tracker.step(&arm, &arm.fk(&q), DT);
        prop_assert_eq!(s.status.state, TrackState::Exact);
        prop_assert!((s.q - q).amax() < 1e-9, "{:?} vs {:?}", s.q, q);
    }
}
