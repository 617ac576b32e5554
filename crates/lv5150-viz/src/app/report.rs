//! Text and JSON reports of FK and IK: what `lv5150 fk`/`ik` print and the viewer shows.

use std::fmt::Write as _;

use lv5150_kin::{Arm, Branch, Candidate, Candidates, Joints};
use serde::Serialize;

use super::state::AppState;
use super::wording::{degrees, fixed};

/// Joints in degrees as a report gives them: those a person typed come back as typed
/// ([`degrees`]: 30, not 29.999999999999996).
fn joints_deg(q: &Joints) -> [f64; 5] {
    std::array::from_fn(|k| degrees(q[k]))
}

/// Short labels of a branch, the core's names: shoulder `front`/`back`, wrist sign `+`/`-`,
/// elbow `up`/`down`.
#[must_use]
pub fn branch_labels(branch: &Branch) -> (&'static str, &'static str, &'static str) {
    (
        branch.shoulder.name(),
        branch.wrist.symbol(),
        branch.elbow().name(),
    )
}

/// The FK report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FkReport {
    /// The joints (deg).
    pub joints_deg: [f64; 5],
    /// Tool point (mm).
    pub xyz_mm: [f64; 3],
    /// Approach pitch (deg).
    pub pitch_deg: f64,
    /// Roll (deg).
    pub roll_deg: f64,
    /// `base_from_tool`, row-major, translation in metres.
    pub base_from_tool: [[f64; 4]; 4],
    /// Manipulability of the configuration.
    pub manipulability: f64,
}

impl FkReport {
    /// FK of `q`.
    #[must_use]
    pub fn new(arm: &Arm, q: &Joints) -> Self {
        let x = arm.fk_xyzpr(q);
        let m = arm.fk_matrix(q);
        Self {
            joints_deg: joints_deg(q),
            xyz_mm: [x.position.x * 1e3, x.position.y * 1e3, x.position.z * 1e3],
            pitch_deg: x.pitch.to_degrees(),
            roll_deg: x.roll.to_degrees(),
            base_from_tool: std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)])),
            manipulability: arm.manipulability(q),
        }
    }

    /// As a person reads it.
    #[must_use]
    pub fn to_text(&self) -> String {
        let j: Vec<String> = self.joints_deg.iter().map(|v| fixed(*v, 3)).collect();
        let [x, y, z] = self.xyz_mm.map(|v| fixed(v, 3));
        let mut s = format!(
            "joints (deg):    {}\n\
             tool point (mm): x = {x}, y = {y}, z = {z}\n\
             pitch = {} deg, roll = {} deg\n\
             base_from_tool (translation in m):\n",
            j.join(", "),
            fixed(self.pitch_deg, 3),
            fixed(self.roll_deg, 3)
        );
        for row in &self.base_from_tool {
            let [a, b, c, d] = row.map(|v| fixed(v, 6));
            _ = writeln!(s, "  [{a:>10} {b:>10} {c:>10} {d:>10}]");
        }
        _ = writeln!(s, "manipulability:  {:.4e}", self.manipulability);
        s
    }
}

/// One candidate as reported.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CandidateReport {
    /// 0 to 7.
    pub index: usize,
    /// `front` / `back`.
    pub shoulder: &'static str,
    /// `+` / `-`: the sign of S234.
    pub wrist: &'static str,
    /// `up` / `down`.
    pub elbow: &'static str,
    /// Joint values (deg), `None` out of reach.
    pub q_deg: Option<[f64; 5]>,
    /// `solution`, `not_a_solution`, `out_of_reach`, `outside_limits`.
    pub status: &'static str,
    /// Details of the status (distance, joints).
    pub detail: String,
    /// Weighted joint displacement from the current configuration (rad); `None` out of reach.
    pub displacement_rad: Option<f64>,
    /// FK position residual (m).
    pub position_error_m: Option<f64>,
    /// FK rotation residual (rad).
    pub rotation_error_rad: Option<f64>,
}

/// A residual: three decimals from 0.001 up, else scientific (`5.89e-14`, `0`).
fn small_or_fixed(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 {
        format!("{x:.3}")
    } else {
        format!("{x:.2e}")
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl CandidateReport {
    /// From a candidate.
    #[must_use]
    pub fn new(c: &Candidate) -> Self {
        let (shoulder, wrist, elbow) = branch_labels(&c.branch);
        Self {
            index: c.index,
            shoulder,
            wrist,
            elbow,
            q_deg: c.q.as_ref().map(joints_deg),
            status: c.status.name(),
            detail: AppState::describe_status(&c.status),
            displacement_rad: finite(c.displacement),
            position_error_m: finite(c.position_error),
            rotation_error_rad: finite(c.rotation_error),
        }
    }
}

/// The IK report: the eight candidates and the choice.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IkReport {
    /// Target tool point (mm).
    pub target_xyz_mm: [f64; 3],
    /// Target pitch (deg).
    pub target_pitch_deg: f64,
    /// Target roll (deg).
    pub target_roll_deg: f64,
    /// The configuration the choice minimises the displacement from (deg).
    pub current_deg: [f64; 5],
    /// The eight candidates.
    pub candidates: Vec<CandidateReport>,
    /// Index of the chosen candidate.
    pub chosen: Option<usize>,
    /// Its joints (deg).
    pub chosen_q_deg: Option<[f64; 5]>,
    /// Why there is none.
    pub failure: Option<String>,
}

impl IkReport {
    /// From the candidates of a target.
    #[must_use]
    pub fn new(
        target_xyz_mm: [f64; 3],
        pitch_deg: f64,
        roll_deg: f64,
        current: &Joints,
        all: &Candidates,
    ) -> Self {
        let best = all.best();
        Self {
            target_xyz_mm,
            target_pitch_deg: pitch_deg,
            target_roll_deg: roll_deg,
            current_deg: joints_deg(current),
            candidates: all.candidates.iter().map(CandidateReport::new).collect(),
            chosen: best.map(|b| b.index),
            chosen_q_deg: best.map(|b| joints_deg(&b.q)),
            failure: best.is_none().then(|| all.failure().to_string()),
        }
    }

    /// As a table.
    #[must_use]
    pub fn to_text(&self) -> String {
        let [x, y, z] = self.target_xyz_mm.map(|v| fixed(v, 3));
        let c: Vec<String> = self.current_deg.iter().map(|v| fixed(*v, 3)).collect();
        let mut s = format!(
            "target: x = {x} mm, y = {y} mm, z = {z} mm, pitch = {} deg, roll = {} deg\n\
             current (deg): {}\n\n",
            fixed(self.target_pitch_deg, 3),
            fixed(self.target_roll_deg, 3),
            c.join(", ")
        );
        s.push_str(
            "   #  shoulder wrist elbow       q1       q2       q3       q4       q5  displ(rad)  pos err(mm)  rot err(deg)  status\n",
        );
        for r in &self.candidates {
            let mark = if Some(r.index) == self.chosen {
                "*"
            } else {
                " "
            };
            let q = match r.q_deg {
                Some(q) => q
                    .iter()
                    .map(|v| format!("{:>8}", fixed(*v, 3)))
                    .collect::<Vec<_>>()
                    .join(" "),
                None => format!("{:>44}", "-"),
            };
            let d = r
                .displacement_rad
                .map_or_else(|| "-".to_string(), |d| format!("{d:.4}"));
            let e = r
                .position_error_m
                .map_or_else(|| "-".to_string(), |e| small_or_fixed(e * 1e3));
            let o = r
                .rotation_error_rad
                .map_or_else(|| "-".to_string(), |o| small_or_fixed(o.to_degrees()));
            _ = writeln!(
                s,
                "{mark}  {}  {:<8} {:<5} {:<5} {q}  {d:>10}  {e:>11}  {o:>12}  {}",
                r.index, r.shoulder, r.wrist, r.elbow, r.detail
            );
        }
        s.push('\n');
        match (self.chosen, self.chosen_q_deg, &self.failure) {
            (Some(i), Some(q), _) => {
                let q: Vec<String> = q.iter().map(|v| fixed(*v, 3)).collect();
                _ = writeln!(
                    s,
                    "chosen: candidate {i}: {} deg (least weighted displacement)",
                    q.join(", ")
                );
            }
            (_, _, Some(why)) => _ = writeln!(s, "no solution: {why}"),
            _ => s.push_str("no solution\n"),
        }
        s
    }
}
