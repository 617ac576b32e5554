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
            prop_assert!(dp <= 1e-9 && dr <= 1e-9, "residual {dp:e} m {dr:e} rad");
            prop_assert!(pose_diff(&loaded.fk(&qc), &target) <= 1e-9);
            found |= same_mod_2pi(&qc, &q, 1e-6);
        }
        prop_assert!(found, "{q:?} not among the solutions {:#?}", all.candidates);
    }
}
