//! Random family members written as URDF with disguised frames: they load, the loaded model
//! is the written arm and its chain, and its IK round-trips.

use std::f64::consts::PI;

use lv5150_kin::Joints;
use lv5150_kin::urdf::{UrdfOptions, load_urdf_str};
use proptest::prelude::*;

use super::writer::{Disguise, urdf_of};
use super::{check_model_is_chain, pose_diff};
use crate::common::{family_member, residual, same_mod_2pi};

fn disguise() -> impl Strategy<Value = Disguise> {
    (
        prop::array::uniform5(prop::array::uniform3(-3.0..3.0f64)),
        prop::array::uniform5(-0.2..0.2f64),
        (
            prop::array::uniform3(-0.1..0.1f64),
            prop::array::uniform3(-3.0..3.0f64),
        ),
    )
        .prop_map(|(spins, shifts, fixed)| Disguise {
            spins,
            shifts,
            fixed,
            digits: None,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_family_members_load_and_round_trip(
        arm in family_member(),
        d in disguise(),
        q in prop::array::uniform5(-PI..PI),
        current in prop::array::uniform5(-PI..PI),
    ) {
        let (q, current) = (Joints::from(q), Joints::from(current));
        let xml = urdf_of(&arm, &d);
        let model = load_urdf_str(&xml, &UrdfOptions::default())
            .map_err(|e| TestCaseError::fail(format!("{e}\n{xml}")))?;
        let loaded = &model.arm;
        // The same kinematics as the arm written, and as its own chain.
        prop_assert!(pose_diff(&loaded.fk(&q), &arm.fk(&q)) <= 1e-12, "{:?}", loaded.spec());
        check_model_is_chain(&model, &q, 0.0, 1e-12);
        // IK of the loaded arm: every solution exact, the original among them.
        let target = loaded.fk(&q);
        let all = loaded.ik_candidates(&target, &current).unwrap();
        let mut found = false;
        for c in all.solutions() {
            let qc = c.q.unwrap();
            let (dp, dr) = residual(loaded, &qc, &target);
            // A solution clamped onto a limit reproduces the target to the clamp's lever.
            let tol = if c.clamped.is_empty() {
                1e-9
            } else {
                lv5150_kin::limits::LIMIT_CLAMP_TOLERANCE * (1.0 + loaded.scale())
            };
            prop_assert!(dp <= tol && dr <= tol, "residual {dp:e} m {dr:e} rad");
            prop_assert!(pose_diff(&loaded.fk(&qc), &target) <= tol);
            found |= same_mod_2pi(&qc, &q, 1e-6);
        }
        prop_assert!(found, "{q:?} not among the solutions {:#?}", all.candidates);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// Family members written with every number rounded to 4 or 5 decimals, joints tip
    /// first: they load with no options as the nearest family member, report a fit of the
    /// size the rounding implies, and solve exactly to the file's own chain.
    #[test]
    fn rounded_family_members_load_as_fits_and_solve_exactly_to_the_file(
        arm in family_member(),
        d in disguise(),
        digits in 4usize..=5,
        q in prop::array::uniform5(-PI..PI),
        current in prop::array::uniform5(-PI..PI),
    ) {
        let (q, current) = (Joints::from(q), Joints::from(current));
        let xml = urdf_of(&arm, &Disguise { digits: Some(digits), ..d });
        let model = load_urdf_str(&xml, &UrdfOptions::default())
            .map_err(|e| TestCaseError::fail(format!("{e}\n{xml}")))?;
        let loaded = &model.arm;
        let fit = loaded.urdf_fit().unwrap();
        prop_assert!(!fit.is_exact(), "{fit:?}");
        // Rounding moves each of ~7 origins by half a unit of the last digit, over lever arms
        // of about a metre.
        let unit = 10f64.powi(-i32::try_from(digits).unwrap());
        prop_assert!(fit.position_m <= 60.0 * unit && fit.rotation_rad <= 60.0 * unit, "{fit:?}");
        // FK of the loaded arm is the file's.
        let values = model.joint_values(&q, &[]);
        let file = model.chain_fk(&values)[model.tool_link];
        prop_assert!(pose_diff(&loaded.fk(&q), &file) <= 1e-12);
        // IK: every solution reproduces the target by the file's FK, the original among them.
        let all = loaded.ik_candidates(&file, &current).unwrap();
        let mut found = false;
        for c in all.solutions() {
            let qc = c.q.unwrap();
            let reached = model.chain_fk(&model.joint_values(&qc, &[]))[model.tool_link];
            prop_assert!(pose_diff(&reached, &file) <= 1e-10, "{:e}", pose_diff(&reached, &file));
            found |= same_mod_2pi(&qc, &q, 1e-6);
        }
        prop_assert!(found, "{q:?} not among the solutions {:#?}", all.candidates);
    }
}
