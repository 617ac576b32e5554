//! The paper's Table 2 and the eight candidates of its four poses.

use lv5150_kin::paper::TABLE_2;
use lv5150_kin::{Arm, CandidateStatus, joints_from_deg, joints_to_deg};

use crate::common::same_mod_2pi;

#[test]
fn fk_matches_the_virtual_column_within_0_3_mm() {
    let arm = Arm::lab_volt_5150();
    for case in TABLE_2 {
        let p_mm = arm.fk(&joints_from_deg(case.joints_deg)).translation.vector * 1e3;
        for k in 0..3 {
            let d = (p_mm[k] - case.virtual_mm[k]).abs();
            assert!(
                d <= 0.3,
                "case {} axis {k}: FK {:.3} mm vs table {:.3} mm",
                case.case,
                p_mm[k],
                case.virtual_mm[k]
            );
        }
    }
}

#[test]
fn ik_of_each_case_has_the_tables_angles_among_its_solutions() {
    let arm = Arm::lab_volt_5150();
    for case in TABLE_2 {
        let q = joints_from_deg(case.joints_deg);
        let all = arm.ik_candidates(&arm.fk(&q), &arm.home()).unwrap();
        let found = all
            .solutions()
            .any(|c| same_mod_2pi(&c.q.unwrap(), &q, 1e-9));
        assert!(found, "case {}: {:#?}", case.case, all.candidates);
        // And the choice, starting from the table's own angles, is the table's angles.
        let chosen = arm.ik(&arm.fk(&q), &q).unwrap();
        assert!(
            (chosen.q - q).amax() < 1e-9,
            "case {}: chose {:?}",
            case.case,
            joints_to_deg(&chosen.q)
        );
        assert!(chosen.displacement < 1e-8);
    }
}

#[test]
fn at_most_four_distinct_solutions_for_reachable_poses() {
    let arm = Arm::lab_volt_5150().with_limits(0, -10.0, 10.0).unwrap();
    let arm = (1..5).fold(arm, |a, j| a.with_limits(j, -10.0, 10.0).unwrap());
    for case in TABLE_2 {
        let q = joints_from_deg(case.joints_deg);
        let all = arm.ik_candidates(&arm.fk(&q), &q).unwrap();
        let mut distinct: Vec<_> = Vec::new();
        for c in all.solutions() {
            let qc = c.q.unwrap();
            if !distinct.iter().any(|d| same_mod_2pi(d, &qc, 1e-9)) {
                distinct.push(qc);
            }
        }
        assert_eq!(distinct.len(), 4, "case {}", case.case);
        assert!(
            all.candidates
                .iter()
                .any(|c| c.status == CandidateStatus::NotASolution)
                || case.joints_deg[1] + case.joints_deg[2] + case.joints_deg[3] == 0.0
        );
    }
}

/// Degrees for the snapshot: rounded to 1e-3, with −0 and −180 (a tie broken by rounding
/// noise between two representatives equally near the current value) shown as 0 and 180.
fn display_deg(v: f64) -> f64 {
    let r = (v * 1e3).round() / 1e3 + 0.0;
    if (r + 180.0).abs() < 1e-9 { 180.0 } else { r }
}

/// A person-readable table of the eight candidates of each case, in mm and degrees.
#[test]
fn snapshot_of_the_eight_candidates() {
    let arm = Arm::lab_volt_5150();
    let mut out = String::new();
    for case in TABLE_2 {
        let q = joints_from_deg(case.joints_deg);
        let all = arm.ik_candidates(&arm.fk(&q), &arm.home()).unwrap();
        out += &format!(
            "case {} (plane angle {:.1e} rad)\n",
            case.case, all.plane_angle
        );
        for c in &all.candidates {
            let angles = c.q.map_or_else(
                || "-".to_string(),
                |q| {
                    joints_to_deg(&q)
                        .iter()
                        .map(|v| format!("{:8.3}", display_deg(*v)))
                        .collect::<Vec<_>>()
                        .join(" ")
                },
            );
            let small = |e: f64| {
                if e < 1e-9 {
                    "<1e-9".to_string()
                } else {
                    format!("{e:.3e}")
                }
            };
            out += &format!(
                "  {} {:?}/{:?}/{:?} {:<15} q_deg [{angles}] pos {} rot {}\n",
                c.index,
                c.branch.shoulder,
                c.branch.wrist,
                c.branch.elbow(),
                c.status.name(),
                small(c.position_error),
                small(c.rotation_error),
            );
        }
    }
    insta::assert_snapshot!(out);
}
