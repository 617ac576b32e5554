//! The batch kernels against the scalar calls, row by row.

use std::f64::consts::{FRAC_PI_2, PI};

use lv5150_kin::batch::POSE_LEN;
use lv5150_kin::{Arm, IkOptions, Joints};
use proptest::prelude::*;

use crate::common::family_member;

/// How many values of `fk_batch`'s rows differ from `fk_matrix`'s in any bit; a row with a
/// value that is not finite must be NaN everywhere.
fn fk_batch_against_scalar(arm: &Arm, q: &[f64]) -> usize {
    let n = q.len() / 5;
    let mut out = vec![0.0; n * POSE_LEN];
    arm.fk_batch(q, &mut out).unwrap();
    let mut differ = 0;
    for i in 0..n {
        let row = &q[5 * i..5 * i + 5];
        let got = &out[POSE_LEN * i..POSE_LEN * (i + 1)];
        if row.iter().all(|v| v.is_finite()) {
            let m = arm.fk_matrix(&Joints::from_column_slice(row));
            for r in 0..4 {
                for c in 0..4 {
                    differ += usize::from(got[4 * r + c].to_bits() != m[(r, c)].to_bits());
                }
            }
        } else {
            assert!(got.iter().all(|v| v.is_nan()), "row {i}: {got:?}");
        }
    }
    differ
}

/// Joint rows from a splitmix64 stream: within ±`span`, with every 97th row carrying a NaN,
/// an infinity or a huge value (those groups of four go scalar).
fn rows(n: usize, span: f64, seed: u64) -> Vec<f64> {
    let mut state = seed;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    let mut q: Vec<f64> = (0..n * 5).map(|_| span * (2.0 * next() - 1.0)).collect();
    for (k, i) in (0..n).step_by(97).enumerate() {
        q[5 * i + k % 5] = [f64::NAN, f64::INFINITY, -1e9, 2e5][k % 4];
    }
    q
}

#[test]
fn simd_fk_batch_equals_fk_matrix_to_the_bit_on_the_lab_volt() {
    let arm = Arm::lab_volt_5150();
    // Not a multiple of four: the last rows go scalar.
    let q = rows(20_003, 4.0 * PI, 1);
    assert_eq!(fk_batch_against_scalar(&arm, &q), 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn simd_fk_batch_equals_fk_matrix_to_the_bit_on_the_family(arm in family_member(), seed in any::<u64>()) {
        let q = rows(1_001, 10.0, seed);
        prop_assert_eq!(fk_batch_against_scalar(&arm, &q), 0);
    }
}

/// A splitmix64 stream of floats in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Poses of `arm` of every kind the closed form meets, and a current configuration for each:
/// random configurations within (and just past) the limits, each singular set (stretched and
/// folded elbow, θ5 = ±90°, the tool point on the base axis, the wrist on the shoulder axis,
/// the approach straight down),
/// joints exactly at and a hair past their limits, poses out of reach, approaches off the
/// arm's plane by rounding and by far, and poses that are not rigid transforms.
fn mixed_poses(arm: &Arm, n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng(seed);
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let bound = |v: f64, fallback: f64| if v.is_finite() { v } else { fallback };
    let mut targets = Vec::with_capacity(n * POSE_LEN);
    let mut currents = Vec::with_capacity(n * 5);
    for i in 0..n {
        let mut q =
            Joints::from_fn(|j, _| rng.range(bound(lo[j], -PI) - 0.1, bound(hi[j], PI) + 0.1));
        let kind = i % 16;
        match kind {
            0 => q[2] = 0.0, // stretched elbow
            1 => q[2] = PI,  // folded
            2 => {
                q[4] = if rng.next() < 0.5 {
                    FRAC_PI_2
                } else {
                    -FRAC_PI_2
                }
            }
            3 => {
                // θ5 = ±90° of the DH angle
                let j = &arm.joints()[4];
                q[4] = j.q_of_theta(FRAC_PI_2);
            }
            4 => q[1] = bound(lo[1], -1.0), // at a limit
            5 => q[3] = bound(hi[3], 1.0) + 1e-9 * rng.next(), // a hair past one
            6 => q[2] = bound(lo[2], -1.0) - 2e-7, // past by rounding of a stretched pitch
            14 => {
                // The approach straight down (θ234 = π): both wrist signs agree with it.
                let j = arm.joints();
                let th23 = j[1].theta(q[1]) + j[2].theta(q[2]);
                q[3] = j[3].q_of_theta(PI - th23);
            }
            _ => {}
        }
        let mut m = arm.fk_matrix(&q);
        match kind {
            7 => {
                // The tool point onto the base axis (the facing direction is free or ill-posed).
                m[(0, 3)] = 1e-9 * rng.range(-1.0, 1.0);
                m[(1, 3)] = 0.0;
            }
            8 => {
                // Out of reach.
                let s = rng.range(1.5, 3.0);
                for r in 0..3 {
                    m[(r, 3)] *= s;
                }
            }
            9 => {
                // The approach turned off the plane: by rounding, and by far.
                let angle = if rng.next() < 0.5 { 3e-9 } else { 0.2 };
                let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), angle);
                let r = m.fixed_view::<3, 3>(0, 0) * rot.matrix();
                m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
            }
            10 if i % 64 == 10 => m[(2, 2)] = f64::NAN,
            11 if i % 64 == 11 => m[(0, 0)] *= 1.01, // not orthonormal
            12 => {
                // The wrist point onto the shoulder axis of an a2 = a3 arm: only a nearby pose.
                m[(2, 3)] = arm.dh().d1 + 1e-13;
            }
            _ => {}
        }
        targets.extend((0..16).map(|k| m[(k / 4, k % 4)]));
        let current = if kind == 13 {
            q // from the solution itself
        } else {
            Joints::from_fn(|j, _| rng.range(bound(lo[j], -PI), bound(hi[j], PI)))
        };
        currents.extend(current.iter().copied());
    }
    (targets, currents)
}

/// `ik_batch` (the SIMD lanes where they are certain) against `ik_with` row by row: the same
/// rows solved, the same joints to the bit (so the same candidate). Returns the rows solved.
fn ik_batch_against_scalar(arm: &Arm, n: usize, seed: u64) -> usize {
    let (targets, currents) = mixed_poses(arm, n, seed);
    let options = IkOptions::default();
    let (mut q, mut ok) = (vec![0.0; n * 5], vec![false; n]);
    let solved = arm
        .ik_batch(&targets, &currents, options, &mut q, &mut ok)
        .unwrap();
    for i in 0..n {
        let t = nalgebra::Matrix4::from_row_slice(&targets[i * POSE_LEN..(i + 1) * POSE_LEN]);
        let current = Joints::from_column_slice(&currents[i * 5..i * 5 + 5]);
        let expected = arm.ik_with(&t, &current, options);
        assert_eq!(
            ok[i],
            expected.is_ok(),
            "row {i} (kind {}): {expected:?}",
            i % 16
        );
        let got = Joints::from_column_slice(&q[i * 5..i * 5 + 5]);
        match expected {
            Ok(s) => assert!(
                got.iter()
                    .zip(s.q.iter())
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "row {i} (kind {}): {got} vs {}",
                i % 16,
                s.q
            ),
            Err(_) => assert!(got.iter().all(|v| v.is_nan()), "row {i}"),
        }
    }
    solved
}

#[test]
fn simd_ik_batch_chooses_as_ik_on_the_lab_volt_over_100k_poses() {
    let arm = Arm::lab_volt_5150();
    let n = 100_003;
    let solved = ik_batch_against_scalar(&arm, n, 7);
    assert!(solved > n / 3 && solved < n, "{solved}");
}

/// The same over 10^6 poses (minutes in a debug build): `cargo test --release -- --ignored`.
#[test]
#[ignore = "10^6 poses: run in release with --ignored"]
fn simd_ik_batch_chooses_as_ik_over_a_million_poses() {
    let arm = Arm::lab_volt_5150();
    let n = 1_000_000;
    let solved = ik_batch_against_scalar(&arm, n, 11);
    assert!(solved > n / 3, "{solved}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn simd_ik_batch_chooses_as_ik_on_the_family(arm in family_member(), seed in any::<u64>()) {
        ik_batch_against_scalar(&arm, 2_001, seed);
    }
}

/// The baseline SIMD build and the one detected at run time (AVX2 + FMA where the CPU has
/// them) give the same bits, and both those of the scalar calls: FK, IK and the map.
#[test]
fn both_simd_builds_give_the_same_bits() {
    use lv5150_kin::batch::{SimdLevel, force_baseline_simd, simd_level};
    let arm = Arm::lab_volt_5150();
    let q = rows(4_003, 4.0 * PI, 3);
    let (targets, currents) = mixed_poses(&arm, 20_003, 5);
    let run = |baseline: bool| {
        force_baseline_simd(baseline);
        let mut poses = vec![0.0; q.len() / 5 * POSE_LEN];
        arm.fk_batch(&q, &mut poses).unwrap();
        let n = targets.len() / POSE_LEN;
        let (mut out, mut ok) = (vec![0.0; n * 5], vec![false; n]);
        arm.ik_batch(&targets, &currents, IkOptions::default(), &mut out, &mut ok)
            .unwrap();
        let map = arm.reachability_map(0.05, 20, false, None).unwrap();
        assert_eq!(fk_batch_against_scalar(&arm, &q), 0);
        ik_batch_against_scalar(&arm, 2_001, 9);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        (bits(&poses), bits(&out), ok, map.fractions)
    };
    let baseline = run(true);
    force_baseline_simd(false);
    if simd_level() == SimdLevel::Avx2Fma {
        assert!(
            run(false) == baseline,
            "the AVX2 build differs from the baseline"
        );
    } else {
        eprintln!("no AVX2 + FMA on this CPU: the baseline build only");
    }
    force_baseline_simd(false);
}
