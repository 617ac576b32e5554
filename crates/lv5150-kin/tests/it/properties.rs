//! Property tests of the invariants: FK(IK(T)) = T, the original configuration is among the
//! solutions, no candidate is wrongly rejected, and `ik` returns the nearest solution.

use std::f64::consts::PI;

use lv5150_kin::limits::{LIMIT_CLAMP_TOLERANCE, POSITION_TOLERANCE, ROTATION_TOLERANCE};
use lv5150_kin::{Arm, CandidateStatus, Candidates, Joints};
use proptest::prelude::*;

use crate::common::{config_within, family_member, residual, same_mod_2pi};

/// Checks every invariant of one solve; returns a message on failure.
fn check(arm: &Arm, q: &Joints, current: &Joints, all: &Candidates) -> Result<(), TestCaseError> {
    let target = arm.fk(q);
    let mut found = false;
    for c in &all.candidates {
        match (c.status, c.q) {
            (CandidateStatus::Solution, Some(qc)) => {
                let (dp, dr) = residual(arm, &qc, &target);
                // A solution clamped onto a limit reproduces the target to the clamp's lever.
                let tol = if c.clamped.is_empty() {
                    1e-9
                } else {
                    LIMIT_CLAMP_TOLERANCE * (1.0 + arm.scale())
                };
                prop_assert!(
                    dp <= tol && dr <= tol,
                    "candidate {} residual {dp:e} m {dr:e} rad",
                    c.index
                );
                prop_assert!((dp - c.position_error).abs() <= 1e-9);
                for j in c.clamped.iter() {
                    let joint = &arm.joints()[j];
                    prop_assert!(
                        [joint.lower, joint.upper]
                            .iter()
                            .any(|b| b.to_bits() == qc[j].to_bits())
                    );
                }
                prop_assert!(arm.limit_violations(&qc).is_empty());
                let mut q_alt = *q;
                if c.roll_flipped {
                    q_alt[4] += PI;
                }
                found |= same_mod_2pi(&qc, q, 1e-6) || same_mod_2pi(&qc, &q_alt, 1e-6);
            }
            (CandidateStatus::NotASolution, Some(qc)) => {
                let (dp, dr) = residual(arm, &qc, &target);
                prop_assert!(
                    dp > 0.5 * POSITION_TOLERANCE || dr > 0.5 * ROTATION_TOLERANCE,
                    "candidate {} wrongly rejected: residual {dp:e} m {dr:e} rad",
                    c.index
                );
            }
            (CandidateStatus::OutOfReach { .. }, None) => {}
            (CandidateStatus::OutsideLimits { joints }, Some(qc)) => {
                prop_assert!(!joints.is_empty());
                let (dp, dr) = residual(arm, &qc, &target);
                prop_assert!(dp <= 1e-9 && dr <= 1e-9);
            }
            (s, qc) => prop_assert!(false, "inconsistent candidate {s:?} {qc:?}"),
        }
    }
    prop_assert!(
        found,
        "original {q:?} not among the solutions: {:#?}",
        all.candidates
    );

    // `ik` is the nearest solution, ties to the first, by an independent computation.
    let chosen = arm
        .ik(&target, current)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let weights: Vec<f64> = arm.joints().iter().map(|j| j.weight).collect();
    let mut best = (f64::INFINITY, usize::MAX);
    for c in all.solutions() {
        let qc = c.q.unwrap();
        let d: f64 = (0..5)
            .map(|i| weights[i] * (qc[i] - current[i]).abs())
            .sum();
        if d < best.0 {
            best = (d, c.index);
        }
    }
    prop_assert_eq!(chosen.index, best.1);
    prop_assert!((chosen.displacement - best.0).abs() <= 1e-12 * (1.0 + best.0));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn lab_volt_round_trips(
        q in config_within(&Arm::lab_volt_5150()),
        current in config_within(&Arm::lab_volt_5150()),
    ) {
        let arm = Arm::lab_volt_5150();
        let all = arm.ik_candidates(&arm.fk(&q), &current).unwrap();
        check(&arm, &q, &current, &all)?;
    }

    #[test]
    fn family_round_trips(
        arm in family_member(),
        q in prop::array::uniform5(-PI..PI),
        current in prop::array::uniform5(-PI..PI),
    ) {
        let (q, current) = (Joints::from(q), Joints::from(current));
        let all = arm.ik_candidates(&arm.fk(&q), &current).unwrap();
        check(&arm, &q, &current, &all)?;
    }

    /// A target given as a slightly noisy 4×4 matrix (float32 rounding) is still accepted.
    #[test]
    fn matrix_targets_with_f32_rounding(q in config_within(&Arm::lab_volt_5150())) {
        let arm = Arm::lab_volt_5150();
        // Rounding to f32 moves the point by ~1e-8 m: keep clear of the reach boundary and
        // of the base axis, where that is a real difference.
        prop_assume!(q[2].abs() > 0.01 && q[2].abs() < PI - 0.01);
        prop_assume!(arm.fk(&q).translation.vector.xy().norm() > 1e-3);
        let m = arm.fk_matrix(&q).map(|v| f64::from(v as f32));
        let all = arm.ik_candidates(&m, &q).unwrap();
        prop_assert!(all.plane_angle < 1e-6);
        let (solution, reached, moved) = arm.ik_nearest(&m, &q).unwrap();
        prop_assert!(moved < 1e-6);
        prop_assert!((arm.fk(&solution.q).translation.vector - reached.translation.vector).norm() < 1e-9);
    }
}
