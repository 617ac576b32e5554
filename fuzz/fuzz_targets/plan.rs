//! The trajectory planner's inputs: `plan_joint`, `plan_line` (and `plan_arc`,
//! `plan_waypoints`) with arbitrary configurations, goals and options. A plan returned is
//! finite, starts at the start, stays within the limits and runs forward in time.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use lv5150_fuzz::{Current, JointPick, Num, arm, config_within};
use lv5150_kin::{Arm, CartesianOptions, Joints, Profile, Trajectory, Xyzpr};
use nalgebra::{Point3, Rotation3, Translation3, Vector3};

#[derive(Arbitrary, Debug)]
enum Goal {
    /// FK of a configuration within the limits, moved by a small rigid motion.
    Near([JointPick; 5], [i8; 3], [i8; 3], u8),
    /// Any bits.
    Raw([u64; 3], [u64; 3]),
}

#[derive(Arbitrary, Debug)]
enum Opt {
    Default,
    /// Each option from the default scaled by `2^k` (k from −20 to 20), or replaced.
    Scaled([i8; 6]),
    Any([Num; 6]),
}

#[derive(Arbitrary, Debug)]
struct Input {
    arm: u8,
    start: Current,
    goal_q: Current,
    quintic: bool,
    rate: Num,
    goal: Goal,
    options: Opt,
    via: [i8; 3],
    waypoints: Vec<([i8; 3], i8, i8)>,
}

fn options(o: &Opt) -> CartesianOptions {
    let d = CartesianOptions::default();
    match o {
        Opt::Default => d,
        Opt::Scaled(k) => {
            let s = |i: usize| 2f64.powi(i32::from(k[i].clamp(-20, 20)));
            CartesianOptions {
                speed: d.speed * s(0),
                acceleration: d.acceleration * s(1),
                step: d.step * s(2).max(1.0 / 64.0),
                tolerance: d.tolerance * s(3),
                max_joint_step: d.max_joint_step * s(4),
                min_manipulability: d.min_manipulability * s(5),
            }
        }
        Opt::Any(v) => CartesianOptions {
            speed: v[0].get(),
            acceleration: v[1].get(),
            step: v[2].get(),
            tolerance: v[3].get(),
            max_joint_step: v[4].get(),
            min_manipulability: v[5].get(),
        },
    }
}

fn check(arm: &Arm, start: &Joints, t: &Trajectory) {
    let s = t.samples();
    assert!(!s.is_empty());
    assert!((s[0].q - start).amax() <= 1e-9, "{:?} vs {start:?}", s[0].q);
    let mut last = 0.0;
    for x in s {
        assert!(x.t.is_finite() && x.t >= last, "time {} after {last}", x.t);
        last = x.t;
        assert!(
            x.q.iter()
                .chain(x.qd.iter())
                .chain(x.qdd.iter())
                .all(|v| v.is_finite())
        );
        assert!(arm.limit_violations(&x.q).is_empty(), "{:?}", x.q);
    }
    assert!((t.duration() - last).abs() <= 1e-9 * (1.0 + last));
}

fuzz_target!(|input: Input| {
    let arm = arm(input.arm);
    let start = input.start.get(arm);
    let goal_q = input.goal_q.get(arm);
    let profile = if input.quintic {
        Profile::Quintic
    } else {
        Profile::Trapezoidal
    };
    // The rate is capped at 1 kHz only to keep one run short; the planner's own bound
    // (100 kHz, `MAX_SAMPLES`) is checked by the tests.
    let rate = input.rate.get();
    let rate = if rate.is_finite() && rate > 1e3 {
        1e3
    } else {
        rate
    };
    if let Ok(t) = arm.plan_joint(&start, &goal_q, profile, rate) {
        check(arm, &start, &t);
        let end = t.samples()[t.samples().len() - 1].q;
        assert!((end - goal_q).amax() <= 1e-12, "{end:?} vs {goal_q:?}");
    }
    let opts = options(&input.options);
    let goal = match input.goal {
        Goal::Near(q, dp, dr, e) => {
            let q = config_within(arm, &q);
            let s = 10f64.powi(-i32::from(e % 8));
            let v =
                |d: [i8; 3]| Vector3::new(f64::from(d[0]), f64::from(d[1]), f64::from(d[2])) * s;
            let mut g = arm.fk_frame(&q);
            g.translation = Translation3::from(g.translation.vector + v(dp));
            g.rotation = Rotation3::new(v(dr)) * g.rotation;
            g
        }
        Goal::Raw(t, r) => {
            let t = Vector3::from_fn(|i, _| f64::from_bits(t[i]));
            let r = Vector3::from_fn(|i, _| f64::from_bits(r[i]));
            let mut g = nalgebra::IsometryMatrix3::identity();
            g.translation = Translation3::from(t);
            if r.iter().all(|v| v.is_finite()) {
                g.rotation = Rotation3::new(r);
            }
            g
        }
    };
    if let Ok(t) = arm.plan_line(&start, &goal, &opts) {
        check(arm, &start, &t);
    }
    let p0 = arm.fk_frame(&start).translation.vector;
    let via = Point3::from(
        p0 + Vector3::new(
            f64::from(input.via[0]),
            f64::from(input.via[1]),
            f64::from(input.via[2]),
        ) * 1e-3,
    );
    if let Ok(t) = arm.plan_arc(&start, &via, &goal, &opts) {
        check(arm, &start, &t);
    }
    if !input.waypoints.is_empty() {
        let x0 = if start.iter().all(|v| v.is_finite() && v.abs() < 1e4) {
            arm.fk_xyzpr(&start)
        } else {
            Xyzpr::new(Vector3::zeros(), 0.0, 0.0)
        };
        let w: Vec<Xyzpr> = input
            .waypoints
            .iter()
            .take(4)
            .map(|(d, p, r)| {
                Xyzpr::new(
                    x0.position
                        + Vector3::new(f64::from(d[0]), f64::from(d[1]), f64::from(d[2])) * 1e-3,
                    x0.pitch + f64::from(*p) * 1e-2,
                    x0.roll + f64::from(*r) * 1e-2,
                )
            })
            .collect();
        if let Ok(t) = arm.plan_waypoints(&start, &w, &opts) {
            check(arm, &start, &t);
        }
    }
});
