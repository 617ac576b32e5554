//! Issue 25, "real files that must load and solve": the defects of real arms' files, as
//! generated files of our own (`tests/urdf_corpus/`, by its `generate.py`) and on the real
//! files of `../shared/robots/` where they are beside the checkout.
#![allow(
    clippy::float_cmp,
    reason = "limits are compared with the values parsed from the files, exactly"
)]

use std::f64::consts::PI;

use lv5150_kin::limits::PLANE_TOLERANCE;
use lv5150_kin::urdf::{UrdfModel, UrdfOptions, UrdfWarning, load_urdf};
use lv5150_kin::{
    Arm, IkError, IkOptions, JointSet, Joints, LimitViolation, Target, Xyzpr, joints_from_deg,
};
use nalgebra::{Isometry3, Matrix4, Vector3};

use super::workspace;

fn corpus(name: &str) -> UrdfModel {
    let path = workspace().join(format!("tests/urdf_corpus/{name}.urdf"));
    load_urdf(&path, &UrdfOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn shared(rel: &str) -> Option<UrdfModel> {
    let path = workspace().join("../shared/robots").join(rel);
    if !path.is_file() {
        eprintln!("no {} beside the checkout: skipped", path.display());
        return None;
    }
    Some(load_urdf(&path, &UrdfOptions::default()).unwrap_or_else(|e| panic!("{rel}: {e}")))
}

/// Configurations spread over the limits (xorshift, fixed seed), `margin` of each range
/// kept clear of the bounds.
fn configs(arm: &Arm, n: usize, margin: f64) -> Vec<Joints> {
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let mut state = 0x2545_f491_4f6c_dd1du64;
    (0..n)
        .map(|_| {
            Joints::from_fn(|i, _| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                #[allow(clippy::cast_precision_loss)]
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                lo[i] + (margin + (1.0 - 2.0 * margin) * u) * (hi[i] - lo[i])
            })
        })
        .collect()
}

// 1. Inertias never block kinematics.

#[test]
fn an_inertia_breaking_the_triangle_inequality_loads_and_its_dynamics_say_so() {
    let m = corpus("inertia_triangle");
    let [
        UrdfWarning::Inertia {
            link,
            in_dynamics: true,
            condition,
            ..
        },
    ] = m.warnings.as_slice()
    else {
        panic!("{:?}", m.warnings)
    };
    assert_eq!(link, "l3");
    assert!(condition.contains("triangle inequality"), "{condition}");
    // The kinematics are the file's.
    let q = joints_from_deg([20.0, 40.0, -70.0, 20.0, 10.0]);
    let s = m.arm.ik(&m.arm.fk(&q), &m.arm.home()).unwrap();
    assert!((s.q - q).amax() < 1e-9);
    // The dynamics use the forearm as given and say so; strictly, they are refused.
    let d = m.arm.dynamics().unwrap();
    assert_eq!(d.doubtful_links(), ["l3"]);
    assert!(d.gravity_torques(&q).iter().all(|t| t.is_finite()));
    assert!(d.strict().is_err());
    let strict = UrdfOptions::default().with_strict_inertia(true);
    let path = workspace().join("tests/urdf_corpus/inertia_triangle.urdf");
    let e = load_urdf(&path, &strict).unwrap_err().to_string();
    assert!(e.contains("\"l3\"") && e.contains("triangle"), "{e}");
}

#[test]
fn a_non_positive_definite_inertia_fixed_to_the_base_loads_and_is_left_out() {
    let m = corpus("inertia_not_pd_fixed");
    let [
        UrdfWarning::Inertia {
            link,
            in_dynamics: false,
            ..
        },
    ] = m.warnings.as_slice()
    else {
        panic!("{:?}", m.warnings)
    };
    assert_eq!(link, "base_plate");
    let text = m.warnings[0].to_string();
    assert!(
        text.contains("not positive definite") && text.contains("fixed to the base"),
        "{text}"
    );
    // No joint carries it: the dynamics rest on rigid bodies only.
    let d = m.arm.dynamics().unwrap();
    assert!(d.doubtful_links().is_empty() && d.strict().is_ok());
    let q = joints_from_deg([0.0, 30.0, -60.0, 0.0, 0.0]);
    assert!(d.mass_matrix(&q).cholesky().is_some());
}

// 2. Limits as real files write them.

#[test]
fn limits_of_3_14158_accept_a_target_needing_pi_clamped_onto_the_limit() {
    let m = corpus("limits_pi");
    let arm = &m.arm;
    assert_eq!(arm.joints()[4].upper, 3.14158);
    for roll in [PI, -PI] {
        let q = Joints::new(0.3, 0.4, -0.8, 0.3, roll);
        let target = arm.fk(&q);
        let s = arm
            .ik(&target, &arm.home())
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(s.clamped.contains(4) && !s.clamped.contains(0), "{s:?}");
        assert_eq!(s.q[4].abs(), 3.14158);
        assert!((s.q.xyz() - q.xyz()).amax() < 1e-9, "{:?}", s.q);
        // The residual is the clamp's: 1.27e-5 rad about the roll axis.
        assert!((s.rotation_error - (PI - 3.14158)).abs() < 1e-9, "{s:?}");
        let reached = arm.fk(&s.q);
        let dr = reached.rotation.angle_to(&target.rotation);
        assert!((dr - s.rotation_error).abs() < 1e-9);
    }
    // The waist at π too (both ends of the chain).
    let q = Joints::new(PI, 0.2, -0.5, 0.4, 1.0);
    let s = arm.ik(&arm.fk(&q), &arm.home()).unwrap();
    assert!(s.q[0].abs() == 3.14158 || !s.clamped.is_empty(), "{s:?}");
}

#[test]
fn ik_batch_solves_the_limit_poses_as_ik_does_to_the_bit() {
    let m = corpus("limits_pi");
    let arm = &m.arm;
    let mut targets = Vec::new();
    let mut want = Vec::new();
    for (k, q) in configs(arm, 400, 0.02).into_iter().enumerate() {
        let mut q = q;
        // Half the poses need the roll at ±π, a quarter the waist.
        match k % 4 {
            0 => q[4] = PI,
            1 => q[4] = -PI,
            2 => q[0] = if k % 8 == 2 { PI } else { -PI },
            _ => {}
        }
        let t = arm.fk_matrix(&q);
        targets.extend(t.transpose().iter().copied());
        want.push(arm.ik(&t, &arm.home()));
    }
    let n = want.len();
    let mut q_out = vec![0.0f64; 5 * n];
    let mut ok = vec![false; n];
    arm.ik_batch(
        &targets,
        arm.home().as_slice(),
        IkOptions::default(),
        &mut q_out,
        &mut ok,
    )
    .unwrap();
    let mut solved = 0;
    for (i, w) in want.iter().enumerate() {
        match w {
            Ok(s) => {
                solved += 1;
                assert!(ok[i], "pose {i}: ik solves, ik_batch does not");
                for j in 0..5 {
                    assert_eq!(q_out[5 * i + j].to_bits(), s.q[j].to_bits(), "pose {i}");
                }
            }
            Err(e) => assert!(!ok[i], "pose {i}: {e}"),
        }
    }
    assert_eq!(solved, n, "every pose of the file's own FK solves");
}

#[test]
fn the_zero_pose_on_two_limits_solves_a_hair_off() {
    let m = corpus("zero_on_limits");
    let arm = &m.arm;
    let zero = Joints::zeros();
    assert_eq!((arm.joints()[1].lower, arm.joints()[2].lower), (0.0, 0.0));
    let home = arm.fk(&zero);
    // Up, down and sideways the joints move by about 1e-7 m / 0.4 m, some a hair outside
    // their limits: solved, clamped onto them (refused before the clamp, down by
    // 2.5e-7 rad).
    for d in [Vector3::z(), -Vector3::z(), Vector3::y(), -Vector3::y()] {
        let mut t = home;
        t.translation.vector += d * 1e-7;
        let s = arm.ik(&t, &zero).unwrap_or_else(|e| panic!("{d:?}: {e}"));
        // The residual of a clamped joint is at most the move itself.
        assert!(s.displacement < 1e-5, "{d:?}: {s:?}");
        assert!(
            s.position_error <= 2e-7 && s.rotation_error <= 1e-6,
            "{d:?}: {s:?}"
        );
        let (dp, dr) = (
            (arm.fk(&s.q).translation.vector - t.translation.vector).norm(),
            arm.fk(&s.q).rotation.angle_to(&t.rotation),
        );
        assert!((dp - s.position_error).abs() < 1e-12 && (dr - s.rotation_error).abs() < 1e-12);
    }
    // Inward the stretched elbow must bend by √(2·1e-7 m / 0.2 m) ≈ 1.4e-3 rad, the way
    // its limit forbids: beyond the clamp, refused, the message saying by how much.
    let mut t = home;
    t.translation.vector -= Vector3::x() * 1e-7;
    let e = arm.ik(&t, &zero).unwrap_err().to_string();
    assert!(e.contains("rad beyond the lower limit"), "{e}");
    // Not "-0.00° not in [0.00°, …]": the digits that show it.
    assert!(e.contains("q3 = -0.08° not in [0.00°, 171.89°]"), "{e}");
    // Outward it is out of reach.
    let mut t = home;
    t.translation.vector += Vector3::x() * 1e-7;
    assert!(matches!(arm.ik(&t, &zero), Err(IkError::OutOfReach { .. })));
    // The home itself, exactly on both limits.
    let s = arm.ik(&home, &zero).unwrap();
    assert!(s.q.amax() < 1e-9 && s.clamped.is_empty(), "{s:?}");
}

#[test]
fn a_limit_message_prints_the_digits_that_show_why() {
    // 1.2e-4 rad (0.0069°) beyond an upper limit of 3 rad, past the clamp: at two decimals
    // both read 171.89°.
    let mut joints = JointSet::EMPTY;
    joints.insert(2);
    let e = IkError::OutsideLimits {
        violations: vec![LimitViolation {
            candidate: 3,
            joints,
            q: [0.0, 0.0, 3.0 + 1.2e-4, 0.0, PI],
            lower: [-3.14158, -3.0, -3.0, -3.0, -3.14158],
            upper: [3.14158, 3.0, 3.0, 3.0, 3.14158],
        }],
    }
    .to_string();
    assert!(
        e.contains(
            "q3 = 171.894° not in [-171.887°, 171.887°] (1.20000e-4 rad beyond the upper limit)"
        ),
        "{e}"
    );
}

// 3. Roll and pitch as the maker means them.

#[test]
fn the_files_zero_pose_reads_roll_zero() {
    let m = corpus("zero_on_limits");
    // The tool points down at the zero pose (pitch −90°), its frame half a turn from the
    // family's about the approach: roll 0, not ±180°.
    let x = m.arm.fk_xyzpr(&Joints::zeros());
    assert!(
        x.roll.abs() < 1e-12 && (x.pitch + PI / 2.0).abs() < 1e-12,
        "{x:?}"
    );
    assert!((m.arm.roll_zero().abs() - PI).abs() < 1e-12);
    // Typing roll 0 keeps the wrist where the maker put it.
    let raised = m.arm.fk_xyzpr(&Joints::new(0.2, 0.3, 0.5, 0.1, 0.0));
    assert!(raised.roll.abs() < 1e-12, "{raised:?}");
    let target = Xyzpr::new(raised.position, raised.pitch, 0.0);
    let s = m.arm.ik_xyzpr(&target, &Joints::zeros()).unwrap();
    assert!(s.q[4].abs() < 1e-9 && s.clamped.is_empty(), "{s:?}");
    let back = m.arm.fk_xyzpr(&s.q);
    assert!(back.roll.abs() < 1e-9 && (back.position - target.position).norm() < 1e-9);
    // A turn of the roll joint reads as that turn.
    let turned = m.arm.fk_xyzpr(&Joints::new(0.0, 0.3, -0.6, 0.3, 0.5));
    assert!((turned.roll.abs() - 0.5).abs() < 1e-9, "{turned:?}");
}

#[test]
fn the_wx250_zero_pose_reads_roll_zero() {
    let Some(m) = shared("wx250/wx250.urdf") else {
        return;
    };
    let x = m.arm.fk_xyzpr(&Joints::zeros());
    assert!(x.roll.abs() < 1e-9 && x.pitch.abs() < 1e-9, "{x:?}");
    assert!((m.arm.roll_zero().to_degrees() + 90.0).abs() < 1e-6);
    for q in configs(&m.arm, 50, 0.05) {
        let x = m.arm.fk_xyzpr(&q);
        let s = m.arm.ik_xyzpr(&x, &q).unwrap();
        assert!((m.arm.fk(&s.q).translation.vector - x.position).norm() < 1e-9);
        let back = m.arm.fk_xyzpr(&s.q);
        assert!((back.roll - x.roll).abs() < 1e-9 && (back.pitch - x.pitch).abs() < 1e-9);
    }
}

#[test]
fn the_lab_volt_keeps_its_roll() {
    assert_eq!(Arm::lab_volt_5150().roll_zero(), 0.0);
    let path = workspace().join("assets/lv5150/lv5150.urdf");
    let m = load_urdf(&path, &UrdfOptions::default()).unwrap();
    assert!(m.arm.roll_zero().abs() < 1e-12, "{}", m.arm.roll_zero());
}

// 4. Poses a hair off on refined files.

/// Solved of `n` poses of `arm` changed by `change`.
fn solved(arm: &Arm, n: usize, change: impl Fn(Isometry3<f64>) -> Matrix4<f64>) -> usize {
    let (mut count, mut failed) = (0, 0);
    for q in configs(arm, n, 0.05) {
        let t = change(arm.fk(&q));
        match arm.ik(&t, &q) {
            Ok(s) => {
                let reached = arm.fk_matrix(&s.q);
                assert!((reached - t).amax() <= 2.0 * PLANE_TOLERANCE + 1e-9);
                count += 1;
            }
            Err(e) => {
                failed += 1;
                if failed < 6 {
                    eprintln!("{q:?}: {e}");
                }
            }
        }
    }
    count
}

#[test]
fn the_so101_accepts_float32_poses_and_tiny_rotations() {
    let Some(m) = shared("so101/so101.urdf") else {
        return;
    };
    let arm = &m.arm;
    assert!(
        !arm.urdf_fit().unwrap().is_exact(),
        "refined on its own chain"
    );
    let n = 300;
    #[allow(clippy::cast_possible_truncation)]
    let f32s = solved(arm, n, |t| t.to_homogeneous().map(|x| f64::from(x as f32)));
    assert!(f32s * 100 >= n * 99, "float32: {f32s} of {n}");
    let tilt = Isometry3::rotation(Vector3::new(1e-8, 0.0, 0.0));
    let tiny = solved(arm, n, |t| (t * tilt).to_homogeneous());
    assert!(tiny * 100 >= n * 99, "1e-8 rad: {tiny} of {n}");
    // A real tilt is still refused.
    let q = arm.home();
    let far = arm.fk(&q) * Isometry3::rotation(Vector3::x() * 1e-3);
    assert!(arm.ik(&far.to_frame().unwrap(), &q).is_err());
}
