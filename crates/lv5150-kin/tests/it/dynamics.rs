//! Rigid-body dynamics: inertial checks, the algorithms against independent references
//! (gravity as the gradient of the potential energy, the mass matrix from the kinetic energy
//! of the file's links), and the identities between them.

use lv5150_kin::limits::STANDARD_GRAVITY;
use lv5150_kin::urdf::{UrdfModel, UrdfOptions, UrdfWarning, load_urdf, load_urdf_str};
use lv5150_kin::{Arm, Joints, ModelError, Profile, joints_from_deg};
use lv5150_kin::{Dynamics, Payload, RigidBody};
use nalgebra::{Matrix3, Matrix5, Point3, Vector3, Vector6};
use proptest::prelude::*;

use super::urdf::workspace;

const ROBOTS: [&str; 3] = [
    "wx250/wx250.urdf",
    "so101/so101.urdf",
    "youbot_arm/youbot_arm.urdf",
];

fn shared(rel: &str) -> Option<UrdfModel> {
    let path = workspace().join("../shared/robots").join(rel);
    if !path.is_file() {
        eprintln!("no ../shared/robots/{rel}: skipped");
        return None;
    }
    Some(load_urdf(path, &UrdfOptions::default()).unwrap())
}

fn models() -> Vec<UrdfModel> {
    ROBOTS.iter().filter_map(|r| shared(r)).collect()
}

fn states(n: u32) -> impl Iterator<Item = (Joints, Joints, Joints)> {
    (0..n).map(|c| {
        let f = |s: f64| Joints::from_fn(|i, _| (s * f64::from(c + 1) + 1.3 * i as f64).sin());
        (1.5 * f(0.7), 2.0 * f(1.9), 3.0 * f(2.3))
    })
}

fn rel(a: &Joints, b: &Joints) -> f64 {
    (a - b).amax() / (1.0 + b.amax())
}

/// The values of every joint of the model with the arm at `q` (gripper at zero).
fn values(m: &UrdfModel, q: &Joints) -> Vec<f64> {
    m.joint_values(q, &[])
}

/// The potential energy of the file's moving links (J), from their own poses.
fn potential(m: &UrdfModel, q: &Joints, g: &Vector3<f64>) -> f64 {
    let poses = m.chain_fk(&values(m, q));
    m.links
        .iter()
        .zip(&poses)
        .filter(|(l, _)| l.dh_frame > 0)
        .map(|(l, p)| -l.inertial.mass * g.dot(&(p * Point3::from(l.inertial.com())).coords))
        .sum()
}

/// The kinetic energy of the file's moving links (J), velocities by central differences.
fn kinetic(m: &UrdfModel, q: &Joints, qd: &Joints) -> f64 {
    let h = 1e-6;
    let a = m.chain_fk(&values(m, &(q - qd * h)));
    let b = m.chain_fk(&values(m, &(q + qd * h)));
    let mut e = 0.0;
    for (i, l) in m.links.iter().enumerate() {
        if l.dh_frame == 0 || l.inertial.is_massless() {
            continue;
        }
        let c = |p: &nalgebra::Isometry3<f64>| (p * Point3::from(l.inertial.com())).coords;
        let v = (c(&b[i]) - c(&a[i])) / (2.0 * h);
        let w = (b[i].rotation * a[i].rotation.inverse()).scaled_axis() / (2.0 * h);
        let mid = m.chain_fk(&values(m, q))[i].rotation.to_rotation_matrix();
        let inertia = mid.matrix() * l.inertial.inertia_in_link() * mid.matrix().transpose();
        e += 0.5 * l.inertial.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
    }
    e
}

#[test]
fn the_shared_robots_carry_their_masses_and_effort_limits() {
    for m in models() {
        let d = m.arm.dynamics().unwrap();
        let file_mass: f64 = m
            .links
            .iter()
            .filter(|l| l.dh_frame > 0)
            .map(|l| l.inertial.mass)
            .sum();
        assert!(file_mass > 0.1, "{}", m.name);
        assert!((d.moving_mass() - file_mass).abs() < 1e-12 * file_mass);
        for (k, &j) in m.arm_joints.iter().enumerate() {
            assert_eq!(d.effort_limits()[k].to_bits(), m.joints[j].effort.to_bits());
            assert!(m.joints[j].effort > 0.0);
        }
    }
}

#[test]
fn gravity_torques_are_the_gradient_of_the_potential_energy() {
    for m in models() {
        let d = m.arm.dynamics().unwrap();
        for (q, _, _) in states(20) {
            let g = d.gravity_torques(&q);
            let h = 1e-6;
            let grad = Joints::from_fn(|k, _| {
                let e = Joints::from_fn(|i, _| if i == k { h } else { 0.0 });
                (potential(&m, &(q + e), &d.gravity()) - potential(&m, &(q - e), &d.gravity()))
                    / (2.0 * h)
            });
            assert!(rel(&g, &grad) < 1e-7, "{}: {g} {grad}", m.name);
        }
    }
}

#[test]
fn the_mass_matrix_gives_the_kinetic_energy_of_the_files_links() {
    for m in models() {
        let d = m.arm.dynamics().unwrap();
        for (q, qd, _) in states(20) {
            let a = d.kinetic_energy(&q, &qd);
            let b = kinetic(&m, &q, &qd);
            assert!((a - b).abs() < 1e-7 * (1.0 + b), "{}: {a} {b}", m.name);
        }
    }
}

/// Every model under test: the shared robots and the Lab-Volt estimate.
fn all_dynamics() -> Vec<Dynamics> {
    let mut out: Vec<Dynamics> = models()
        .iter()
        .map(|m| m.arm.dynamics().unwrap().clone())
        .collect();
    out.push(Arm::lab_volt_5150().dynamics().unwrap().clone());
    out
}

fn joints() -> impl Strategy<Value = Joints> {
    prop::array::uniform5(-3.0..3.0f64).prop_map(Joints::from)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_identities_hold(q in joints(), qd in joints(), qdd in joints()) {
        for d in all_dynamics() {
            let m = d.mass_matrix(&q);
            prop_assert!((m - m.transpose()).amax() < 1e-15 * (1.0 + m.amax()));
            prop_assert!(m.symmetric_eigenvalues().min() > 0.0);
            let z = Joints::zeros();
            let g = d.gravity_torques(&q);
            prop_assert!(rel(&d.inverse_dynamics(&q, &z, &z), &g) < 1e-14);
            let tau = d.inverse_dynamics(&q, &qd, &qdd);
            let sum = m * qdd + d.coriolis_torques(&q, &qd) + g;
            prop_assert!(rel(&sum, &tau) < 1e-12, "{} {}", sum, tau);
            let back = d.forward_dynamics(&q, &qd, &tau).unwrap();
            prop_assert!(rel(&back, &qdd) < 1e-8, "{} {}", back, qdd);
        }
    }

    #[test]
    fn power_balance_holds_at_every_state(q in joints(), qd in joints(), qdd in joints()) {
        // q̇ᵀ(τ − g) = d/dt(½ q̇ᵀ M q̇) = q̇ᵀ M q̈ + ½ q̇ᵀ Ṁ q̇, Ṁ by central differences.
        for d in all_dynamics() {
            let tau = d.inverse_dynamics(&q, &qd, &qdd);
            let h = 1e-6;
            let m_dot: Matrix5<f64> =
                (d.mass_matrix(&(q + qd * h)) - d.mass_matrix(&(q - qd * h))) / (2.0 * h);
            let power = qd.dot(&(tau - d.gravity_torques(&q)));
            let de = qd.dot(&(d.mass_matrix(&q) * qdd)) + 0.5 * qd.dot(&(m_dot * qd));
            prop_assert!((power - de).abs() < 1e-6 * (1.0 + power.abs()), "{power} {de}");
        }
    }
}

#[test]
fn a_gravity_compensated_free_motion_keeps_its_kinetic_energy() {
    // τ = g(q): the arm moves as in zero gravity, so ½ q̇ᵀ M q̇ is conserved (RK4).
    for d in all_dynamics() {
        let accel =
            |q: &Joints, qd: &Joints| d.forward_dynamics(q, qd, &d.gravity_torques(q)).unwrap();
        let (mut q, mut qd) = (
            joints_from_deg([10.0, 40.0, -70.0, 20.0, 5.0]),
            Joints::repeat(0.8),
        );
        let e0 = d.kinetic_energy(&q, &qd);
        let dt = 1e-3;
        for _ in 0..500 {
            let k1 = (qd, accel(&q, &qd));
            let k2 = (
                qd + k1.1 * dt / 2.0,
                accel(&(q + k1.0 * dt / 2.0), &(qd + k1.1 * dt / 2.0)),
            );
            let k3 = (
                qd + k2.1 * dt / 2.0,
                accel(&(q + k2.0 * dt / 2.0), &(qd + k2.1 * dt / 2.0)),
            );
            let k4 = (qd + k3.1 * dt, accel(&(q + k3.0 * dt), &(qd + k3.1 * dt)));
            q += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * dt / 6.0;
            qd += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * dt / 6.0;
        }
        let e1 = d.kinetic_energy(&q, &qd);
        assert!((e1 - e0).abs() < 1e-6 * e0, "{e0} {e1}");
    }
}

#[test]
fn a_payload_adds_its_weight_through_the_jacobian() {
    for d in all_dynamics() {
        let mass = 0.25;
        let with = d
            .with_payload(Payload::point(mass, Vector3::zeros()))
            .unwrap();
        for (q, _, _) in states(10) {
            let extra = with.gravity_torques(&q) - d.gravity_torques(&q);
            // Holding a weight m·g at the tool is exerting −m·g on nothing: τ = Jᵀ(−m g).
            let f = -mass * d.gravity();
            let w = Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0);
            let expected = -with.wrench_torques(&q, &w);
            assert!(rel(&extra, &-expected) < 1e-12, "{extra} {expected}");
        }
        assert!((with.moving_mass() - d.moving_mass() - mass).abs() < 1e-12);
        assert_eq!(with.without_payload(), d);
    }
}

#[test]
fn turning_gravity_over_turns_the_torques_over() {
    let d = Arm::lab_volt_5150().dynamics().unwrap().clone();
    let ceiling = d
        .with_gravity(Vector3::new(0.0, 0.0, STANDARD_GRAVITY))
        .unwrap();
    let q = joints_from_deg([20.0, 50.0, -40.0, 30.0, 0.0]);
    assert!(rel(&ceiling.gravity_torques(&q), &-d.gravity_torques(&q)) < 1e-14);
    // On a wall (gravity along x), the base yaw now holds the arm.
    let wall = d
        .with_gravity(Vector3::new(-STANDARD_GRAVITY, 0.0, 0.0))
        .unwrap();
    assert!(wall.gravity_torques(&q)[0].abs() > 0.1);
    assert!(d.gravity_torques(&q)[0].abs() < 1e-12);
    assert!(d.with_gravity(Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
}

#[test]
fn the_lab_volt_estimate_says_it_is_one() {
    let arm = Arm::lab_volt_5150();
    let d = arm.dynamics().unwrap();
    assert!(d.sources()[0].starts_with("ESTIMATE"));
    assert!((3.0..6.0).contains(&d.moving_mass()), "{}", d.moving_mass());
    // Survives a change of limits.
    assert!(arm.with_limits(0, -1.0, 1.0).unwrap().dynamics().is_some());
}

#[test]
fn a_move_carries_its_torques_and_its_first_effort_violation() {
    let arm = Arm::lab_volt_5150();
    let goal = joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
    let traj = arm
        .plan_joint(&arm.home(), &goal, Profile::Quintic, 100.0)
        .unwrap();
    let d = arm.dynamics().unwrap();
    let tau = d.trajectory_torques(&traj);
    assert_eq!(tau.len(), traj.samples().len());
    let s = &traj.samples()[7];
    assert_eq!(tau[7], d.inverse_dynamics(&s.q, &s.qd, &s.qdd));
    assert!(d.effort_violation(&traj, &tau).is_none());
    // A shoulder limit below the largest shoulder torque: the first sample above it.
    let peak = tau.iter().map(|t| t[1].abs()).fold(0.0, f64::max);
    let mut effort = [f64::INFINITY; 5];
    effort[1] = 0.9 * peak;
    let tight = Dynamics::new(d.chain().clone(), d.bodies().clone(), effort).unwrap();
    let v = tight.effort_violation(&traj, &tau).unwrap();
    let first = tau.iter().position(|t| t[1].abs() > effort[1]).unwrap();
    assert_eq!(
        (v.index, v.joint, v.t, v.limit),
        (first, 1, traj.samples()[first].t, effort[1])
    );
    assert_eq!(v.torque.to_bits(), tau[first][1].to_bits());
    // The planners refuse that move on an arm with those limits, naming the joint, the time
    // and both values; with the check off they plan it.
    let strict = arm.with_dynamics(tight);
    let e = strict
        .plan_joint(&arm.home(), &goal, Profile::Quintic, 100.0)
        .unwrap_err();
    match &e {
        lv5150_kin::PlanError::EffortExceeded {
            joint,
            time,
            torque,
            limit,
            name,
            ..
        } => {
            assert_eq!((*joint, time.to_bits()), (1, v.t.to_bits()));
            assert_eq!(
                (torque.to_bits(), limit.to_bits()),
                (v.torque.to_bits(), v.limit.to_bits())
            );
            assert_eq!(name, "shoulder");
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("shoulder"), "{e}");
    let lenient = strict.with_effort_check(false);
    assert!(!lenient.effort_check());
    assert!(
        lenient
            .plan_joint(&arm.home(), &goal, Profile::Quintic, 100.0)
            .is_ok()
    );
}

#[test]
fn a_wrench_at_the_tool_is_taken_by_the_jacobian_transpose() {
    let d = Arm::lab_volt_5150().dynamics().unwrap().clone();
    let q = joints_from_deg([0.0, 90.0, -90.0, 0.0, 0.0]);
    // Home: forearm horizontal along x at the elbow height; a 10 N push down at the tool.
    let w = Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0);
    let tau = d.wrench_torques(&q, &w);
    let tool = d.chain().fk(&q).translation.vector;
    let elbow = d.chain().joint_frames(&q)[2].translation.vector;
    let lever = (tool - elbow).xy().norm();
    assert!((tau[2].abs() - 10.0 * lever).abs() < 1e-9, "{tau} {lever}");
    assert!(tau[0].abs() < 1e-12);
}

const ONE_LINK: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="l1">INERTIAL</link>
  <link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="2" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="2" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="2" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="2" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.05 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="2" velocity="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l5"/><child link="tool"/><origin xyz="0.05 0 0"/></joint>
</robot>"#;

fn with_inertial(inertial: &str) -> Result<UrdfModel, ModelError> {
    load_urdf_str(
        &ONE_LINK.replace("INERTIAL", inertial),
        &UrdfOptions::default(),
    )
}

fn inertial(mass: &str, ixx: &str, iyy: &str, izz: &str) -> String {
    format!(
        r#"<inertial><mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>"#
    )
}

#[test]
fn inertials_that_are_not_rigid_bodies_load_with_a_warning_or_are_refused_strictly() {
    let ok = with_inertial(&inertial("1", "0.01", "0.01", "0.01")).unwrap();
    let d = ok.arm.dynamics().unwrap();
    assert!((d.moving_mass() - 1.0).abs() < 1e-15);
    assert_eq!(d.massless_links(), ["l2", "l3", "l4", "l5", "tool"]);
    assert!(ok.warnings.is_empty() && d.doubtful_links().is_empty());
    assert!(d.strict().is_ok());
    for (text, needle) in [
        (inertial("-1", "0.01", "0.01", "0.01"), "mass"),
        (inertial("1", "-0.01", "0.01", "0.01"), "positive definite"),
        (inertial("1", "0.01", "0.01", "0.03"), "triangle"),
        // A tensor with a zero moment is not a body.
        (inertial("1", "0.01", "0.01", "0.0"), "positive definite"),
    ] {
        // Loads: the kinematics are the file's, the link named with its defect.
        let m = with_inertial(&text).unwrap();
        assert_eq!(m.warnings.len(), 1, "{text}");
        let UrdfWarning::Inertia {
            link, in_dynamics, ..
        } = &m.warnings[0]
        else {
            panic!("{:?}", m.warnings)
        };
        assert!(link == "l1" && *in_dynamics);
        let msg = m.warnings[0].to_string();
        assert!(
            msg.contains(needle) && msg.contains("l1") && msg.contains("doubtful"),
            "{msg}"
        );
        // The dynamics use the numbers as given and say so.
        let d = m.arm.dynamics().unwrap();
        assert_eq!(d.doubtful_links(), ["l1"]);
        assert!(d.sources().iter().any(|s| s.contains("doubtful")));
        let e = d.strict().unwrap_err().to_string();
        assert!(e.contains("l1"), "{e}");
        // Strictly, refused by name as before.
        let e = load_urdf_str(
            &ONE_LINK.replace("INERTIAL", &text),
            &UrdfOptions::default().with_strict_inertia(true),
        )
        .unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(needle) && msg.contains("l1"), "{msg}");
    }
    // A number that is not finite is refused as everywhere in a file.
    let e = with_inertial(&inertial("nan", "0.01", "0.01", "0.01")).unwrap_err();
    assert!(e.to_string().contains("mass"), "{e}");
    let e = with_inertial(&inertial("1", "inf", "0.01", "0.01")).unwrap_err();
    assert!(e.to_string().contains("ixx"), "{e}");
    // A point mass is accepted; a thin rod sits on the triangle equality: accepted.
    assert!(
        with_inertial(&inertial("1", "0", "0", "0"))
            .unwrap()
            .warnings
            .is_empty()
    );
    let rod = with_inertial(&inertial("1", "0.01", "0.01", "1e-12")).unwrap();
    assert!(rod.warnings.is_empty());
}

#[test]
fn a_model_on_doubtful_inertias_survives_serialisation_and_says_so() {
    let m = with_inertial(&inertial("1", "0.01", "0.01", "0.03")).unwrap();
    let d = m.arm.dynamics().unwrap();
    let json = serde_json::to_string(d).unwrap();
    let back: Dynamics = serde_json::from_str(&json).unwrap();
    assert_eq!(&back, d);
    assert_eq!(back.doubtful_links(), ["l1"]);
    // Without the mark, the same bodies are refused as not physical.
    let unmarked = json.replace(r#","doubtful":["l1"]"#, "");
    assert_ne!(unmarked, json);
    assert!(serde_json::from_str::<Dynamics>(&unmarked).is_err());
}

#[test]
fn bodies_and_payloads_given_in_code_are_checked() {
    let chain = Arm::lab_volt_5150().chain();
    let bad = RigidBody {
        mass: 1.0,
        com: Vector3::zeros(),
        inertia: Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0)),
    };
    let mut bodies: [RigidBody; 5] = std::array::from_fn(|_| RigidBody::massless());
    bodies[2] = bad;
    let e = Dynamics::new(chain.clone(), bodies, [1.0; 5]).unwrap_err();
    assert!(e.to_string().contains("body 2"), "{e}");
    let d = Dynamics::massless(chain);
    assert!(
        d.with_payload(Payload::point(-1.0, Vector3::zeros()))
            .is_err()
    );
    assert!(
        d.with_payload(Payload::point(1.0, Vector3::new(f64::NAN, 0.0, 0.0)))
            .is_err()
    );
    // A massless model has a singular mass matrix: no forward dynamics.
    let z = Joints::zeros();
    assert!(d.forward_dynamics(&z, &z, &z).is_none());
}

#[test]
fn a_model_survives_serialisation_and_refuses_bad_bodies() {
    let d = Arm::lab_volt_5150()
        .dynamics()
        .unwrap()
        .with_payload(Payload::point(0.3, Vector3::new(0.0, 0.0, 0.01)))
        .unwrap()
        .with_gravity(Vector3::new(0.0, -STANDARD_GRAVITY, 0.0))
        .unwrap();
    let json = serde_json::to_string(&d).unwrap();
    let back: Dynamics = serde_json::from_str(&json).unwrap();
    assert_eq!(back, d);
    let bad = json.replacen("\"mass\":", "\"mass\":-", 1);
    assert!(serde_json::from_str::<Dynamics>(&bad).is_err());
}

#[test]
fn torques_that_overflow_are_an_error_naming_the_joint_and_the_input() {
    let z = Joints::zeros();
    for d in all_dynamics() {
        for (qd, qdd, says) in [
            (
                Joints::new(0.0, 1e200, 0.0, 0.0, 0.0),
                z,
                "q̇2 = 1e200 rad/s",
            ),
            (
                Joints::new(0.0, 0.0, 0.0, -3e160, 1.0),
                z,
                "q̇4 = -3e160 rad/s",
            ),
            (
                Joints::new(1e200, 0.0, 0.0, 0.0, -1e250),
                z,
                "q̇5 = -1e250 rad/s",
            ),
            (
                Joints::new(0.0, 0.0, f64::NAN, 0.0, 0.0),
                z,
                "q̇3 = NaN rad/s",
            ),
        ] {
            let tau = d.inverse_dynamics(&z, &qd, &qdd);
            assert!(tau.iter().any(|t| !t.is_finite()), "{tau}");
            let err = d.try_inverse_dynamics(&z, &qd, &qdd).unwrap_err();
            let ModelError::TorqueNotFinite { joint, value, .. } = &err else {
                panic!("{err:?}");
            };
            assert!(!value.is_finite() && *joint < 5 && value.to_bits() == tau[*joint].to_bits());
            assert!(tau.iter().take(*joint).all(|t| t.is_finite()));
            assert!(err.to_string().contains(says), "{err}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn checked_inverse_dynamics_is_the_unchecked_one_where_finite(
        q in joints(), qd in joints(), qdd in joints(), scale in -6..150i32
    ) {
        let s = 10f64.powi(scale);
        for d in all_dynamics() {
            let tau = d.inverse_dynamics(&q, &(qd * s), &(qdd * s));
            match d.try_inverse_dynamics(&q, &(qd * s), &(qdd * s)) {
                Ok(checked) => prop_assert_eq!(checked, tau),
                Err(_) => prop_assert!(tau.iter().any(|t| !t.is_finite())),
            }
        }
    }
}

#[test]
fn a_tampered_chain_in_a_serialised_model_is_refused() {
    let d = Arm::lab_volt_5150().dynamics().unwrap().clone();
    let good = serde_json::to_value(&d).unwrap();
    assert_eq!(serde_json::from_value::<Dynamics>(good.clone()).unwrap(), d);
    let tampered = |pointer: &str, value: serde_json::Value| {
        let mut v = good.clone();
        let slot = v
            .pointer_mut(pointer)
            .unwrap_or_else(|| panic!("{pointer} in {good}"));
        assert_eq!(
            slot.as_array().map(Vec::len),
            value.as_array().map(Vec::len),
            "{pointer}: {slot}"
        );
        *slot = value;
        serde_json::from_value::<Dynamics>(v)
    };
    let z = Joints::zeros();
    for (pointer, value, says) in [
        (
            "/chain/frames/1/rotation",
            serde_json::json!([0.0, 0.0, 0.0, 0.0]),
            "norm 0",
        ),
        (
            "/chain/frames/2/rotation",
            serde_json::json!([0.0, 0.0, 0.0, 1e200]),
            "norm",
        ),
        (
            "/chain/frames/3/translation",
            serde_json::json!([1e300, 0.0, 0.0]),
            "translation",
        ),
        (
            "/chain/axes/2",
            serde_json::json!([0.0, 0.0, 0.0]),
            "not a unit vector",
        ),
        (
            "/chain/axes/4",
            serde_json::json!([0.0, 3.0, 0.0]),
            "not a unit vector",
        ),
    ] {
        let err = tampered(pointer, value)
            .map(|d| d.gravity_torques(&z))
            .unwrap_err();
        assert!(err.to_string().contains(says), "{pointer}: {err}");
    }
}
