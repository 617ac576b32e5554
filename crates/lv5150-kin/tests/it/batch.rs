//! The batch kernels against the scalar calls, row by row.

use lv5150_kin::{Arm, Joints, POSE_LEN};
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
    let q = rows(20_003, 4.0 * std::f64::consts::PI, 1);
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
