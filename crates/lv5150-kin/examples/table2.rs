//! Solves the paper's Table 2: FK of the four joint vectors against the table, then IK of each
//! pose with its eight candidates and the choice. `cargo run -p lv5150-kin --example table2`

use std::fmt::Write as _;

use lv5150_kin::paper::TABLE_2;
use lv5150_kin::{Arm, IkError, joints_from_deg, joints_to_deg};

fn main() -> Result<(), IkError> {
    let arm = Arm::lab_volt_5150();
    println!("{}: FK of Table 2 (mm), table-top frame\n", arm.name());
    println!(
        "case  θ1..θ5 (deg)                          FK x, y, z             table x, y, z          max |Δ|"
    );
    for case in TABLE_2 {
        let p = arm.fk(&joints_from_deg(case.joints_deg)).translation.vector * 1e3;
        let d = (0..3)
            .map(|k| (p[k] - case.virtual_mm[k]).abs())
            .fold(0.0, f64::max);
        println!(
            "{:>4}  {:<38} {:>7.2} {:>7.2} {:>7.2}   {:>7.2} {:>7.2} {:>7.2}   {d:.2}",
            case.case,
            format!("{:?}", case.joints_deg),
            p.x,
            p.y,
            p.z,
            case.virtual_mm[0],
            case.virtual_mm[1],
            case.virtual_mm[2],
        );
    }
    println!("\nIK of each pose from home, the eight candidates (deg) and the choice:");
    for case in TABLE_2 {
        let target = arm.fk(&joints_from_deg(case.joints_deg));
        let all = arm.ik_candidates(&target, &arm.home())?;
        let chosen = all.best();
        println!("\ncase {}", case.case);
        for c in &all.candidates {
            let q = c.q.map_or_else(
                || "              (none)".to_string(),
                |q| {
                    joints_to_deg(&q).iter().fold(String::new(), |mut out, v| {
                        let _ = write!(out, "{v:8.2}");
                        out
                    })
                },
            );
            let mark = if chosen.is_some_and(|s| s.index == c.index) {
                "<- chosen"
            } else {
                ""
            };
            println!(
                "  {} {:<5} {:<8} {:<4} {q}  {:<15} {mark}",
                c.index,
                format!("{:?}", c.branch.shoulder),
                format!("S234{}", if c.index & 2 == 0 { "-" } else { "+" }),
                format!("{:?}", c.branch.elbow()),
                c.status.name(),
            );
        }
        if chosen.is_none() {
            println!("  no feasible solution: {}", all.failure());
        }
    }
    Ok(())
}
