//! Inputs the fuzzers (fuzz/, `scripts/fuzz`) found to break an invariant, kept as tests.

use lv5150_kin::{Arm, Joints, Profile};

use crate::common::{residual, same_mod_2pi};

/// `ik_bits`: the waist at its upper limit, the upper arm upright, the elbow almost stretched
/// (θ3 = 1e-8) and the wrist pitch exactly at its upper limit (220°). Near the stretched
/// elbow the pitch joints come out of the closed form only to about √ε, and θ4 landed
/// 1e-8 beyond 220°: every exact solution was reported outside the limits, so FK of a
/// configuration within the limits was "unreachable".
#[test]
fn stretched_elbow_with_the_wrist_pitch_at_its_limit() {
    let arm = Arm::lab_volt_5150();
    let q = Joints::new(
        2.705_260_340_591_211,
        1.570_796_389_212_734_6,
        1e-8,
        3.839_724_354_387_525,
        1.047_197_551_684_236_7,
    );
    let current = Joints::new(1e-8, 2.617_993_877_991_494_4, 1e-8, 1e-8, -1e-9);
    let target = arm.fk(&q);
    let s = arm
        .ik(&target, &current)
        .unwrap_or_else(|e| panic!("FK of {q:?} unreachable: {e}"));
    let (dp, dr) = residual(&arm, &s.q, &target);
    assert!(dp <= 1e-9 && dr <= 1e-9, "{dp:e} {dr:e}");
    assert!(arm.limit_violations(&s.q).is_empty());
    // The configuration itself is among the solutions (to the √ε the singularity allows).
    let all = arm.ik_candidates(&target, &current).unwrap();
    assert!(
        all.solutions()
            .any(|c| same_mod_2pi(&c.q.unwrap(), &q, 1e-6)),
        "{all:#?}"
    );
}

/// The same at every pitch joint and both limits: the joint exactly at the limit, the elbow
/// 1e-8 from stretched or folded (where the limits allow).
#[test]
fn pitch_joints_at_a_limit_next_to_the_elbow_singularity() {
    let arm = Arm::lab_volt_5150();
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    for joint in 1..=3 {
        for limit in [lo[joint], hi[joint]] {
            for t3 in [1e-8, -1e-8, 1e-10, 0.0] {
                let mut q = Joints::new(0.3, 0.8, t3, 0.4, -0.2);
                q[joint] = limit;
                let target = arm.fk(&q);
                for current in [q, arm.home(), Joints::zeros()] {
                    let s = arm
                        .ik(&target, &current)
                        .unwrap_or_else(|e| panic!("joint {joint} at {limit}, θ3 = {t3}: {e}"));
                    let (dp, dr) = residual(&arm, &s.q, &target);
                    assert!(dp <= 1e-9 && dr <= 1e-9, "{dp:e} {dr:e}");
                }
            }
        }
    }
}

/// `plan`: a sample rate so low that its period is infinite (5e-324 Hz) made a plan of one
/// sample at t = 0 that was the goal, not the start: a jump. Now such a rate is refused, and
/// a move shorter than one period still has two samples, start and goal.
#[test]
fn joint_plan_with_a_vanishing_rate() {
    let arm = Arm::lab_volt_5150();
    let start = Joints::from_element(1.249_785_523_836_551_2e-221);
    let goal = Joints::new(
        2.705_260_340_591_211,
        -0.523_598_775_598_298_8,
        2.530_727_415_391_778,
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::PI,
    );
    assert!(
        arm.plan_joint(&start, &goal, Profile::Trapezoidal, 5e-324)
            .is_err()
    );
    for rate in [1e-300, 1e-3] {
        for profile in [Profile::Trapezoidal, Profile::Quintic] {
            let t = arm.plan_joint(&start, &goal, profile, rate).unwrap();
            let s = t.samples();
            assert_eq!(s.len(), 2, "{rate}");
            assert_eq!(s[0].q, start);
            assert!(s[0].t == 0.0);
            assert_eq!(s[1].q, goal);
            assert!(s[1].t > 0.0 && (s[1].t - t.duration()).abs() < 1e-12);
        }
    }
    // A move shorter than a sample period by hundreds of orders of magnitude.
    let near = start + Joints::from_element(1e-300);
    let t = arm
        .plan_joint(&start, &near, Profile::Trapezoidal, 1.0)
        .unwrap();
    assert_eq!(t.samples()[0].q, start);
    assert_eq!(t.samples()[t.samples().len() - 1].q, near);
}

/// `plan`: a joint move between configurations that differ by subnormal amounts (1e-309 rad)
/// divided the speed limits by the displacement into infinities, and every sample was NaN.
#[test]
fn joint_plan_between_subnormal_neighbours() {
    let arm = Arm::lab_volt_5150();
    let bits = |b: [u64; 5]| Joints::from_fn(|i, _| f64::from_bits(b[i]));
    let start = bits([281_474_976_710_898, 3_298_534_925_824, 4, 0, 0]);
    let goal = bits([3_801_088, 281_474_976_710_656, 845_447_132_348_416, 0, 0]);
    let rate = f64::from_bits(72_057_594_037_927_935);
    for profile in [Profile::Trapezoidal, Profile::Quintic] {
        for rate in [rate, 1.0, 1e3] {
            let t = arm.plan_joint(&start, &goal, profile, rate).unwrap();
            let s = t.samples();
            for x in s {
                assert!(
                    x.q.iter().chain(&x.qd).chain(&x.qdd).all(|v| v.is_finite()) && x.t.is_finite(),
                    "{profile:?} at {rate}: {x:?}"
                );
            }
            assert_eq!(s[0].q, start);
            assert_eq!(s[s.len() - 1].q, goal);
        }
    }
}

/// `ik_bits`: as above with two pitch joints on their limits at once (shoulder at −30°,
/// wrist pitch at −40°) and the elbow 1e-7 from stretched.
#[test]
fn two_pitch_joints_at_their_limits_next_to_the_stretched_elbow() {
    let arm = Arm::lab_volt_5150();
    let q = Joints::new(
        -2.705_260_340_591_211,
        -0.523_598_775_598_298_8,
        -1e-7,
        -0.698_131_700_764_65,
        -std::f64::consts::PI,
    );
    let current = Joints::new(
        -std::f64::consts::FRAC_PI_2,
        2.617_993_877_991_494_4,
        2.530_727_415_391_778,
        1e-6,
        std::f64::consts::PI,
    );
    let target = arm.fk(&q);
    let s = arm
        .ik(&target, &current)
        .unwrap_or_else(|e| panic!("FK of {q:?} unreachable: {e}"));
    let (dp, dr) = residual(&arm, &s.q, &target);
    assert!(dp <= 1e-9 && dr <= 1e-9, "{dp:e} {dr:e}");
    let lo = arm.lower_limits();
    for t3 in [1e-7, -1e-7, 1e-9, 0.0] {
        for (a, b) in [(1, 2), (1, 3), (2, 3)] {
            let mut q = Joints::new(0.3, 0.8, t3, 0.4, -0.2);
            q[a] = lo[a];
            q[b] = if b == 2 { t3.max(lo[2]) } else { lo[b] };
            let target = arm.fk(&q);
            let s = arm
                .ik(&target, &arm.home())
                .unwrap_or_else(|e| panic!("{q:?}: {e}"));
            let (dp, dr) = residual(&arm, &s.q, &target);
            assert!(dp <= 1e-9 && dr <= 1e-9, "{dp:e} {dr:e}");
        }
    }
}

/// `ik_bits`: a current configuration far from the limits (shoulder at −8584 rad, within
/// the accepted ±1e4) and the solution's shoulder exactly at its lower limit. Reducing by
/// 1366 turns rounded the value 8e-13 rad below `lower − LIMIT_TOLERANCE`, and the
/// candidate was reported a `Solution` outside the limits.
#[test]
fn reduction_by_many_turns_stays_within_the_limits() {
    let arm = Arm::lab_volt_5150();
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let bits = |b: [u64; 5]| Joints::from_fn(|i, _| f64::from_bits(b[i]));
    let current = bits([
        738_155_406_499_473_963,
        13_889_313_193_500_655_808,
        49_344,
        0,
        0,
    ]);
    let mut rng = 1u64;
    let mut next = || {
        rng = rng
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut cases = vec![Joints::new(
        lo[0],
        lo[1] + 0.5 * (hi[1] - lo[1]),
        -std::f64::consts::FRAC_PI_2 - 1e-9,
        lo[3] + 0.5 * (hi[3] - lo[3]),
        -std::f64::consts::PI,
    )];
    for k in 0..200 {
        let mut q = Joints::from_fn(|i, _| lo[i] + (hi[i] - lo[i]) * next());
        let j = k % 5;
        q[j] = if next() < 0.5 { lo[j] } else { hi[j] };
        cases.push(q);
    }
    for q in cases {
        let target = arm.fk(&q);
        for current in [
            current,
            Joints::from_element(-9999.0),
            Joints::from_element(9999.5),
        ] {
            let all = arm.ik_candidates(&target, &current).unwrap();
            for c in all.solutions() {
                let qc = c.q.unwrap();
                assert!(
                    arm.limit_violations(&qc).is_empty(),
                    "{q:?} from {current:?}: {c:?}"
                );
            }
            let s = arm
                .ik(&target, &current)
                .unwrap_or_else(|e| panic!("{q:?} from {current:?}: {e}"));
            let (dp, dr) = residual(&arm, &s.q, &target);
            assert!(dp <= 1e-9 && dr <= 1e-9);
        }
    }
}

/// `from_dh`: a family member with a2 = a3 whose elbow offset makes q = 0 a folded elbow:
/// the wrist is on the shoulder axis and θ2 is free. The solver took θ2 from the current
/// configuration, which put the wrist pitch 90° outside its narrow limits [0°, 21°], and
/// reported FK of a configuration within the limits as unreachable. Now, when the current
/// θ2 fails the limits of joint 2 or 4, the nearest θ2 on a bound of either is used.
#[test]
fn free_shoulder_at_a_folded_elbow_respects_the_limits() {
    use lv5150_kin::{ArmSpec, DhParams, Direction, Joint, MotionLimits};
    use nalgebra::Isometry3;
    let joint = |name: &str, offset: f64, negative: bool, lower: f64, upper: f64| Joint {
        name: name.into(),
        offset,
        direction: if negative {
            Direction::Negative
        } else {
            Direction::Positive
        },
        lower,
        upper,
        weight: 1.0,
    };
    let pi = std::f64::consts::PI;
    let spec = ArmSpec {
        name: "folded".into(),
        dh: DhParams {
            d1: -5.783,
            a1: 0.33,
            a2: 0.105,
            a3: 0.105,
            a4: -1.687,
            d5: 0.0,
        },
        joints: [
            joint("j1", 1.0, true, -3.0 * pi, 26.985),
            joint("j2", 0.0, false, -3.0 * pi, 3.0 * pi),
            joint("j3", pi, false, -3.0 * pi, 26.985),
            joint("j4", 0.0, false, 0.0, 0.368),
            joint("j5", 0.0, false, -3.0 * pi, 32.368),
        ],
        mount: Isometry3::identity(),
        tool: Isometry3::identity(),
        symmetric_tool: false,
        home: [0.0, 0.0, 0.0, 0.1, 0.0],
        motion: MotionLimits::default(),
        chain: None,
    };
    let arm = Arm::new(spec).unwrap();
    let q = Joints::new(1e-12, -1.5 * pi, -1e-12, 1e-12, 1e-12);
    for current in [
        Joints::new(0.0, -3.0 * pi, -3.0 * pi, 0.0, -3.0 * pi),
        arm.home(),
        q,
    ] {
        let target = arm.fk(&q);
        let s = arm
            .ik(&target, &current)
            .unwrap_or_else(|e| panic!("from {current:?}: {e}"));
        let (dp, dr) = residual(&arm, &s.q, &target);
        assert!(dp <= 1e-9 && dr <= 1e-9, "{dp:e} {dr:e}");
        assert!(arm.limit_violations(&s.q).is_empty());
    }
}

/// `from_dh`: with a1 = a4 = d5 = 0 and a folded elbow (a2 = a3) the tool point is on the
/// base axis and θ1 is free; the solver kept the current θ1, and θ5, which then compensates,
/// landed 90° outside the narrow roll limits [1e-9, 1e-3] rad, though another θ1 satisfies
/// them. Now θ5 goes on the nearest bound of its limits and θ1 turns to keep the pose.
#[test]
fn free_waist_on_the_base_axis_respects_the_roll_limits() {
    use lv5150_kin::{ArmSpec, DhParams, Direction, Joint, MotionLimits};
    use nalgebra::Isometry3;
    let joint = |name: &str, offset: f64, negative: bool, lower: f64, upper: f64| Joint {
        name: name.into(),
        offset,
        direction: if negative {
            Direction::Negative
        } else {
            Direction::Positive
        },
        lower,
        upper,
        weight: 1.0,
    };
    let (pi, inf) = (std::f64::consts::PI, f64::INFINITY);
    let spec = ArmSpec {
        name: "on the axis".into(),
        dh: DhParams {
            d1: -5.783,
            a1: -0.0,
            a2: 0.105,
            a3: 0.105,
            a4: 0.0,
            d5: 0.0,
        },
        joints: [
            joint("j1", -1.0, true, -inf, 26.985),
            joint("j2", 0.0, false, -inf, 26.985),
            joint("j3", 0.0, false, -inf, 0.0),
            joint("j4", pi, false, -inf, 26.985),
            joint("j5", 0.0, false, 1e-9, 1e-3),
        ],
        mount: Isometry3::identity(),
        tool: Isometry3::identity(),
        symmetric_tool: false,
        home: [0.0, 0.0, 0.0, 0.0, 5e-4],
        motion: MotionLimits::default(),
        chain: None,
    };
    let arm = Arm::new(spec).unwrap();
    let q = Joints::new(-3.0 * pi, -3.0 * pi, -3.0 * pi, -3.0 * pi, 0.000_500_000_5);
    let current = Joints::new(std::f64::consts::FRAC_PI_2 + 1e-12, 1e-12, 0.0, 0.0, 1e-9);
    let target = arm.fk(&q);
    let s = arm
        .ik(&target, &current)
        .unwrap_or_else(|e| panic!("FK of {q:?} unreachable: {e}"));
    let (dp, dr) = residual(&arm, &s.q, &target);
    assert!(dp <= 1e-9 && dr <= 1e-9);
    assert!(arm.limit_violations(&s.q).is_empty(), "{:?}", s.q);
}

/// Accepted nonsense now refused with a reason: weights that overflow the displacement
/// (1e308 each: the nearest solution was not chosen) and links too short to solve with.
#[test]
fn absurd_weights_and_links_are_refused() {
    use lv5150_kin::{ArmSpec, ModelError};
    let base: ArmSpec = Arm::lab_volt_5150().spec().clone();
    let mut heavy = base.clone();
    for j in &mut heavy.joints {
        j.weight = 1e308;
    }
    assert!(matches!(
        Arm::new(heavy),
        Err(ModelError::InvalidWeight { joint: 0, .. })
    ));
    let mut tiny = base;
    tiny.dh.a2 = 1e-300;
    let e = Arm::new(tiny).unwrap_err();
    assert!(
        matches!(&e, ModelError::NonPositiveLength { field, .. } if field == "dh.a2"),
        "{e}"
    );
    assert!(e.to_string().contains("1e-300"), "{e}");
}
