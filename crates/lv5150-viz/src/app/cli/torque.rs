//! `lv5150 torque`: the gravity torques of a pose against the joints' effort limits.

use std::io::Write;

use clap::Args;
use lv5150_kin::{Arm, Joints, Payload, joints_from_deg};
use nalgebra::Vector3;
use serde::Serialize;

use lv5150_kin::format::Sig;

use crate::app::AppError;
use crate::app::args::{RobotArgs, parse_list};
use crate::app::torque::numbers::no_masses_reason;
use crate::app::wording::{degrees, fixed};

/// `lv5150 torque`.
#[derive(Debug, Args)]
pub struct TorqueArgs {
    /// The arm.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint values in degrees, `q1,q2,q3,q4,q5`.
    #[arg(long, value_name = "DEG,...", allow_hyphen_values = true)]
    pub joints_deg: String,
    /// A payload at the tool point (kg).
    #[arg(
        long,
        value_name = "KG",
        default_value = "0",
        allow_negative_numbers = true
    )]
    pub payload_kg: f64,
    /// Prints JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One joint's line of the report.
#[derive(Debug, Serialize)]
pub struct JointTorque {
    /// The joint's name.
    pub name: String,
    /// The torque that holds the pose against gravity (N·m).
    pub gravity_nm: f64,
    /// The joint's effort limit (N·m); `None` when the model gives none.
    pub effort_limit_nm: Option<f64>,
    /// `|gravity| / limit`; `None` without a limit.
    pub fraction: Option<f64>,
}

/// What `lv5150 torque` prints.
#[derive(Debug, Serialize)]
pub struct TorqueReport {
    /// The arm's name.
    pub robot: String,
    /// The configuration (deg).
    pub joints_deg: [f64; 5],
    /// The payload at the tool point (kg).
    pub payload_kg: f64,
    /// Per joint.
    pub joints: Vec<JointTorque>,
    /// Links that carry no `<inertial>` (massless).
    pub massless_links: Vec<String>,
    /// Where the masses come from (an estimate says so).
    pub sources: Vec<String>,
}

impl TorqueReport {
    /// The report of `arm` at `q` with `payload_kg` at the tool point.
    ///
    /// # Errors
    /// [`AppError::InvalidArgument`] for an arm without a dynamics model or a payload that
    /// is not a finite mass from 0 to 1000 kg.
    pub fn new(arm: &Arm, q: &Joints, payload_kg: f64) -> Result<TorqueReport, AppError> {
        let bad_payload = |reason: &str| AppError::InvalidArgument {
            what: "--payload-kg",
            value: Sig(payload_kg).to_string(),
            reason: reason.into(),
        };
        if !(payload_kg.is_finite() && (0.0..=1000.0).contains(&payload_kg)) {
            return Err(bad_payload("the payload must be a mass from 0 to 1000 kg"));
        }
        // As the viewer says it: zeros from massless links are no torques.
        let massless = no_masses_reason(arm);
        if let (Some(why), true) = (&massless, payload_kg <= 0.0) {
            return Err(AppError::InvalidArgument {
                what: "--urdf",
                value: arm.name().to_owned(),
                reason: why.trim_start_matches("No torques: ").to_owned(),
            });
        }
        let arm = if payload_kg > 0.0 {
            arm.with_payload(Payload::point(payload_kg, Vector3::zeros()))
                .map_err(|e| bad_payload(&e.to_string()))?
        } else {
            arm.clone()
        };
        let Some(d) = arm.dynamics() else {
            return Err(AppError::InvalidArgument {
                what: "--urdf",
                value: arm.name().to_owned(),
                reason: "this arm has no masses (its URDF has no <inertial>)".into(),
            });
        };
        let g = d.gravity_torques(q);
        let limits = d.effort_limits();
        let joints = (0..5)
            .map(|k| {
                let limit = limits[k].is_finite().then_some(limits[k]);
                JointTorque {
                    name: arm.joints()[k].name.clone(),
                    gravity_nm: g[k],
                    effort_limit_nm: limit,
                    fraction: limit.map(|l| g[k].abs() / l),
                }
            })
            .collect();
        let sources = if massless.is_some() {
            vec!["the payload only: the arm's links carry no masses".to_owned()]
        } else {
            d.sources().to_vec()
        };
        Ok(TorqueReport {
            robot: arm.name().to_owned(),
            joints_deg: std::array::from_fn(|k| degrees(q[k])),
            payload_kg,
            joints,
            massless_links: d.massless_links().to_vec(),
            sources,
        })
    }

    /// The report as a table a person reads.
    #[must_use]
    pub fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let deg: Vec<String> = self.joints_deg.iter().map(|d| fixed(*d, 3)).collect();
        let _ = writeln!(
            s,
            "{}: gravity torques at ({}) deg",
            self.robot,
            deg.join(", ")
        );
        if self.payload_kg > 0.0 {
            let _ = writeln!(s, "payload: {} kg at the tool point", self.payload_kg);
        }
        let _ = writeln!(
            s,
            "\n  {:<16} {:>12} {:>16} {:>8}",
            "joint", "torque (N·m)", "limit (N·m)", "of limit"
        );
        for j in &self.joints {
            let limit = j
                .effort_limit_nm
                .map_or_else(|| "none".to_owned(), |l| fixed(l, 3));
            let fraction = j
                .fraction
                .map_or_else(|| "-".to_owned(), |f| format!("{:.1} %", 100.0 * f));
            let _ = writeln!(
                s,
                "  {:<16} {:>12} {:>16} {:>8}",
                j.name,
                fixed(j.gravity_nm, 4),
                limit,
                fraction
            );
        }
        if !self.massless_links.is_empty() {
            let _ = writeln!(
                s,
                "\nlinks without <inertial> (massless): {}",
                self.massless_links.join(", ")
            );
        }
        for source in &self.sources {
            let _ = writeln!(s, "masses: {source}");
        }
        s
    }
}

/// Runs `lv5150 torque`.
///
/// # Errors
/// As [`TorqueReport::new`], and [`AppError::Io`] when the output cannot be written.
pub fn run(args: &TorqueArgs, out: &mut dyn Write) -> Result<(), AppError> {
    let q = joints_from_deg(parse_list::<5>("--joints-deg", &args.joints_deg)?);
    args.robot.warn_unused_collision("torque");
    let report = TorqueReport::new(&args.robot.arm()?, &q, args.payload_kg)?;
    let text = if args.json {
        serde_json::to_string_pretty(&report)?
    } else {
        report.to_text().trim_end().to_owned()
    };
    writeln!(out, "{text}").map_err(|source| AppError::Io {
        action: "write",
        path: "<stdout>".into(),
        source,
    })
}
