//! Singular and boundary sets: tool point on the base axis, θ5 = ±90°, stretched and folded
//! elbow, targets on the reach boundary, joints at their limits and at ±π.

use std::f64::consts::{FRAC_PI_2, PI};

use lv5150_kin::{Arm, Joints, joints_from_deg};

use crate::common::{residual, same_mod_2pi};

fn unlimited() -> Arm {
    (0..5).fold(Arm::lab_volt_5150(), |a, j| {
        a.with_limits(j, -10.0, 10.0).unwrap()
    })
}

/// The configuration is recovered: among the solutions, and each solution exact.
fn recovers(arm: &Arm, q: &Joints, current: &Joints) {
    let target = arm.fk(q);
    let all = arm.ik_candidates(&target, current).unwrap();
    let mut found = false;
    for c in all.solutions() {
        let qc = c.q.unwrap();
        let (dp, dr) = residual(arm, &qc, &target);
        assert!(
            dp < 1e-9 && dr < 1e-9,
            "{q:?}: candidate {} residual {dp:e} {dr:e}",
            c.index
        );
        let mut alt = *q;
        alt[4] += PI;
        found |= same_mod_2pi(&qc, q, 1e-7) || (c.roll_flipped && same_mod_2pi(&qc, &alt, 1e-7));
    }
    assert!(found, "{q:?} not recovered: {:#?}", all.candidates);
    assert!(arm.ik(&target, current).is_ok());
}

#[test]
fn theta5_at_plus_minus_90_degrees() {
    let arm = Arm::lab_volt_5150();
    for t5 in [-90.0, 90.0] {
        for t234 in [0.0, 30.0, 90.0] {
            let q = joints_from_deg([20.0, 60.0, -80.0, t234 - 60.0 + 80.0, t5]);
            recovers(&arm, &q, &arm.home());
        }
    }
}

#[test]
fn tool_point_on_the_base_axis() {
    let arm = unlimited();
    // Gripper pointing down with the tool point over the base axis: the wrist is on the axis
    // too, so θ1 is free and the current θ1 is kept.
    // Tool on the axis: radial = a2 c2 + a3 c23 + d5 s234 = 0.
    let (t2, t3) = (100f64.to_radians(), -150f64.to_radians());
    let radial = 0.19025 * t2.cos() + 0.19025 * (t2 + t3).cos();
    // Choose θ234 so that d5·s234 = −radial.
    let t234 = (-radial / 0.115).asin();
    let q = Joints::new(0.7, t2, t3, t234 - t2 - t3, 0.3);
    let p = arm.fk(&q).translation.vector;
    assert!(p.xy().norm() < 1e-15, "{p:?}");
    recovers(&arm, &q, &Joints::new(0.7, 1.0, -1.0, 0.0, 0.0));

    // Forearm folded straight down from an upright upper arm: the wrist is on the shoulder
    // axis and the tool point on the base axis, so θ1 and θ2 are both free; the current ones
    // are kept and every solution is exact.
    let q = Joints::new(0.4, FRAC_PI_2, PI, -FRAC_PI_2 - PI, 0.2);
    let target = arm.fk(&q);
    assert!(target.translation.vector.xy().norm() < 1e-12);
    let current = Joints::new(0.5, 1.0, 3.0, -4.0, 0.0);
    let all = arm.ik_candidates(&target, &current).unwrap();
    assert!(all.solutions().count() >= 2);
    for c in all.solutions() {
        let (dp, dr) = residual(&arm, &c.q.unwrap(), &target);
        assert!(dp < 1e-9 && dr < 1e-9, "{c:?}");
    }
    let chosen = arm.ik(&target, &current).unwrap();
    assert!(
        (chosen.q[0] - current[0]).abs() < 1e-12 && (chosen.q[1] - current[1]).abs() < 1e-12,
        "{chosen:?}"
    );
}

#[test]
fn stretched_and_folded_elbow() {
    let arm = unlimited();
    for t3 in [0.0, 1e-9, -1e-9, PI, PI - 1e-9, -PI + 1e-9] {
        let q = Joints::new(0.3, 0.5, t3, 0.2, -0.4);
        let target = arm.fk(&q);
        let all = arm.ik_candidates(&target, &q).unwrap();
        let best = all
            .solutions()
            .map(|c| residual(&arm, &c.q.unwrap(), &target))
            .fold(0.0f64, |m, (a, b)| m.max(a).max(b));
        assert!(best < 1e-9, "θ3 = {t3}: worst residual {best:e}");
        let chosen = arm.ik(&target, &q).unwrap();
        let (dp, dr) = residual(&arm, &chosen.q, &target);
        assert!(dp < 1e-9 && dr < 1e-9);
        // Continuity: the solution near q is q itself, to the precision the singularity allows.
        assert!((chosen.q - q).amax() < 1e-4, "θ3 = {t3}: {:?}", chosen.q);
    }
}

#[test]
fn targets_exactly_on_the_reach_boundary_are_kept() {
    let arm = Arm::lab_volt_5150();
    for t2 in [0.1, 0.5, 1.0, 1.5] {
        let q = Joints::new(-0.3, t2, 0.0, -0.2, 0.1);
        let target = arm.fk(&q);
        let chosen = arm.ik(&target, &q).unwrap();
        let (dp, dr) = residual(&arm, &chosen.q, &target);
        assert!(dp < 1e-9 && dr < 1e-9, "θ2 = {t2}: {dp:e} {dr:e}");
    }
}

#[test]
fn joints_exactly_at_their_limits() {
    let arm = Arm::lab_volt_5150();
    let lo = arm.lower_limits();
    let hi = arm.upper_limits();
    for j in 0..5 {
        for limit in [lo[j], hi[j]] {
            let mut q = joints_from_deg([10.0, 60.0, -70.0, 40.0, 20.0]);
            q[j] = limit;
            let target = arm.fk(&q);
            let chosen = arm
                .ik(&target, &q)
                .unwrap_or_else(|e| panic!("joint {j} at {limit}: {e}"));
            let (dp, dr) = residual(&arm, &chosen.q, &target);
            assert!(dp < 1e-9 && dr < 1e-9);
            assert!(
                chosen.displacement < 1e-8,
                "joint {j} at {limit}: {:?}",
                chosen.q
            );
        }
    }
}

#[test]
fn wrap_around_at_plus_minus_pi() {
    // Unlimited roll: the representative nearest the current value is chosen, across ±π.
    let arm = Arm::lab_volt_5150().with_limits(4, -10.0, 10.0).unwrap();
    let q = joints_from_deg([10.0, 60.0, -70.0, 40.0, 179.0]);
    let mut current = q;
    current[4] = -179f64.to_radians();
    let chosen = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!(
        (chosen.q[4] + 181f64.to_radians()).abs() < 1e-9,
        "{}",
        chosen.q[4].to_degrees()
    );
    current[4] = 179f64.to_radians() + 2.0 * PI;
    let chosen = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!((chosen.q[4] - current[4]).abs() < 1e-9);
}

#[test]
fn symmetric_gripper_accepts_a_half_turn_of_roll() {
    let arm = Arm::lab_volt_5150().with_symmetric_tool(true).unwrap();
    let q = joints_from_deg([10.0, 60.0, -70.0, 40.0, 170.0]);
    // From a current roll of −10°, the half-turned grasp (−10°) is nearer than 170°.
    let mut current = q;
    current[4] = -10f64.to_radians();
    let chosen = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!(chosen.roll_flipped);
    assert!(
        (chosen.q[4] - current[4]).abs() < 1e-9,
        "{}",
        chosen.q[4].to_degrees()
    );
    // The pose reached is the target turned by π about the approach: same point, same axis.
    let (reached, wanted) = (arm.fk(&chosen.q), arm.fk(&q));
    assert!((reached.translation.vector - wanted.translation.vector).norm() < 1e-12);
    let (za, zb) = (
        reached.rotation * nalgebra::Vector3::z(),
        wanted.rotation * nalgebra::Vector3::z(),
    );
    assert!((za - zb).norm() < 1e-12);
    assert!((reached.rotation.angle_to(&wanted.rotation) - PI).abs() < 1e-9);
    // Without the declaration the roll stays where the target puts it.
    let plain = Arm::lab_volt_5150();
    let chosen = plain.ik(&plain.fk(&q), &current).unwrap();
    assert!(!chosen.roll_flipped && (chosen.q[4] - q[4]).abs() < 1e-9);
}

/// A small seeded generator (splitmix64): the sweeps are reproducible without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A random direction in joint space (each component in [-1, 1]).
    fn dir(&mut self) -> Joints {
        Joints::from_fn(|_, _| self.range(-1.0, 1.0))
    }
}

const PERTURBATIONS: [f64; 6] = [0.0, 1e-12, 1e-10, 1e-9, 1e-8, 1e-6];

/// The worst of: residual of any solution (m, rad), and the distance (mod 2π) from `q` to
/// the nearest solution.
fn sweep_point(arm: &Arm, q: &Joints, current: &Joints) -> (f64, f64) {
    let target = arm.fk(q);
    let all = arm.ik_candidates(&target, current).unwrap();
    let mut worst = 0.0f64;
    let mut nearest = f64::INFINITY;
    for c in all.solutions() {
        let qc = c.q.unwrap();
        let (dp, dr) = residual(arm, &qc, &target);
        worst = worst.max(dp).max(dr);
        let d = (0..5)
            .map(|i| {
                let d = (qc[i] - q[i]).rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d)
            })
            .fold(0.0f64, f64::max);
        nearest = nearest.min(d);
    }
    let chosen = arm
        .ik(&target, current)
        .unwrap_or_else(|e| panic!("{q:?}: {e}"));
    let (dp, dr) = residual(arm, &chosen.q, &target);
    (worst.max(dp).max(dr), nearest)
}

/// A configuration of each singular or boundary set, by name.
fn on_set(set: usize, rng: &mut Rng) -> (&'static str, Arm, Joints) {
    let lv = Arm::lab_volt_5150();
    let un = unlimited();
    let mut q = Joints::new(
        rng.range(-2.5, 2.5),
        rng.range(0.2, 2.4),
        rng.range(-2.3, -0.3),
        rng.range(-0.5, 3.5),
        rng.range(-3.0, 3.0),
    );
    match set {
        0 => {
            q[4] = if rng.next().is_multiple_of(2) {
                FRAC_PI_2
            } else {
                -FRAC_PI_2
            };
            ("theta5 = ±90°", lv, q)
        }
        1 => {
            q[2] = 0.0;
            ("stretched elbow", un, q)
        }
        2 => {
            q[2] = if rng.next().is_multiple_of(2) {
                PI
            } else {
                -PI
            };
            ("folded elbow", un, q)
        }
        3 => {
            // Tool point on the base axis: d5·s234 = −(a2 c2 + a3 c23).
            let (t2, t3) = (rng.range(1.3, 1.8), rng.range(-2.9, -2.4));
            let radial = 0.19025 * t2.cos() + 0.19025 * (t2 + t3).cos();
            let t234 = (-radial / 0.115).clamp(-1.0, 1.0).asin();
            q[1] = t2;
            q[2] = t3;
            q[3] = t234 - t2 - t3;
            ("tool point on the base axis", un, q)
        }
        4 => {
            let j = (rng.next() % 5) as usize;
            q[j] = if rng.next().is_multiple_of(2) {
                lv.lower_limits()[j]
            } else {
                lv.upper_limits()[j]
            };
            ("a joint exactly at a limit", lv, q)
        }
        _ => {
            let j = if rng.next().is_multiple_of(2) { 0 } else { 4 };
            q[j] = if rng.next().is_multiple_of(2) {
                PI
            } else {
                -PI
            };
            ("a joint at ±π", un, q)
        }
    }
}

/// Seeded sweeps along every singular and boundary set, each configuration perturbed by
/// 1e-12 to 1e-6 in a random joint direction: every solution is exact (≤ 1e-9), the
/// configuration itself is among the solutions (within 1e-6 rad: on the stretched elbow
/// the joints are determined only to about √ε; where a joint is free, on the base axis and
/// at the folded elbow, exactly on the set), and away from the free sets the chosen solution
/// from the unperturbed configuration moves by at most 10·δ (plus 2e-7 rad on the stretched
/// elbow, 1e-12 elsewhere).
#[test]
fn seeded_sweep_along_singular_and_boundary_sets() {
    let mut rng = Rng(5150);
    let mut report = String::new();
    for set in 0..6 {
        let (mut worst_res, mut worst_dist, mut worst_gain) = (0.0f64, 0.0f64, 0.0f64);
        let mut name = "";
        for _ in 0..40 {
            let (n, arm, q0) = on_set(set, &mut rng);
            name = n;
            let free = set == 2 || set == 3;
            let u = rng.dir();
            for delta in PERTURBATIONS {
                let mut q = q0 + u * delta;
                // Keep a perturbed joint at a limit inside the limits.
                for i in 0..5 {
                    q[i] = q[i].clamp(arm.lower_limits()[i], arm.upper_limits()[i]);
                }
                // From q itself: the tool on the base axis leaves θ1 free (then kept).
                let (res, dist) = sweep_point(&arm, &q, &q);
                worst_res = worst_res.max(res);
                // The folded elbow of the Lab-Volt (a2 = a3) puts the wrist on the shoulder
                // axis and leaves θ2 free, as the base axis leaves θ1: a perturbation δ puts
                // the wrist δ·a off the axis, and θ2 follows from a vector that short, so
                // only residuals are promised there (and recovery exactly on the set).
                if !(free && delta > 0.0) {
                    worst_dist = worst_dist.max(dist);
                }
                // Continuity: from the unperturbed configuration, the choice for the
                // perturbed target is within O(delta) of it. Not on the base axis, where θ1
                // jumps as the tool point leaves the axis (a true discontinuity), nor at the
                // folded elbow, where θ2 does the same.
                if !free && delta > 0.0 {
                    let s = arm.ik(&arm.fk(&q), &q0).unwrap();
                    let moved = (0..5)
                        .map(|i| (s.q[i] - q0[i]).abs())
                        .fold(0.0f64, f64::max);
                    // On a kinematic singularity (stretched or folded elbow) the joints are
                    // determined only to about √ε, whatever δ: allow that much on top.
                    let floor = if set == 1 { 2e-7 } else { 1e-12 };
                    worst_gain = worst_gain.max((moved - floor).max(0.0) / delta);
                }
            }
        }
        report.push_str(&format!(
            "{name}: worst residual {worst_res:.2e}, farthest from the configuration {worst_dist:.2e} rad, worst moved/δ {worst_gain:.1}\n"
        ));
        assert!(worst_res <= 1e-9, "{report}");
        // On a singular set the configuration is determined only to about √ε·(1/δ-ish);
        // 1e-6 rad is far below any physical meaning and far above the rounding.
        assert!(worst_dist <= 1e-6, "{report}");
        assert!(worst_gain <= 10.0, "{report}");
    }
    println!("{report}");
}

/// Targets 1e-15 (and 1e-6) inside and outside the reach boundary: the outer boundary (a
/// stretched elbow) of the Lab-Volt, and the inner one (a folded elbow) of an arm with a
/// shorter forearm. Within the position tolerance both sides are solved exactly; 1e-6
/// outside is out of reach by that much.
#[test]
fn targets_just_inside_and_outside_the_reach_boundary() {
    let lv = unlimited();
    let mut spec = lv.spec().clone();
    spec.dh.a3 = 0.15;
    let short = Arm::new(spec).unwrap();
    let mut rng = Rng(42);
    for (arm, t3) in [(&lv, 0.0), (&short, PI)] {
        for _ in 0..30 {
            let q = Joints::new(
                rng.range(-3.0, 3.0),
                rng.range(-0.5, 2.5),
                t3,
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
            );
            let target = arm.fk(&q);
            // Wrist point (on the pitch axis) and the shoulder axis point of the arm's plane.
            let approach = target.rotation * nalgebra::Vector3::z();
            let wrist = target.translation.vector - approach * arm.dh().d5;
            let shoulder = nalgebra::Vector3::new(0.0, 0.0, arm.dh().d1);
            let out = (wrist - shoulder).normalize() * if t3 == 0.0 { 1.0 } else { -1.0 };
            for eps in [-1e-15, 1e-15, -1e-12, 1e-12, -1e-6, 1e-6] {
                let mut t = target;
                t.translation.vector += out * eps;
                match arm.ik(&t, &q) {
                    Ok(s) => {
                        let (dp, dr) = residual(arm, &s.q, &t);
                        assert!(eps < 1e-9, "{eps}: solved beyond the reach: {s:?}");
                        assert!(dp <= 1e-9 && dr <= 1e-9, "{eps}: {dp:e} {dr:e}");
                    }
                    Err(lv5150_kin::IkError::OutOfReach { distance }) => {
                        assert!(eps > 1e-9, "{eps}: {q:?} out of reach by {distance:e}");
                        assert!((distance - eps).abs() < 1e-9, "{eps}: {distance:e}");
                    }
                    Err(e) => panic!("{eps}: {e}"),
                }
            }
        }
    }
}
