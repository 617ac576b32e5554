//! The tracker's stream benchmark: every shared robot (and the Lab-Volt) through each
//! teleoperation stream, one `Tracker::step` a tick, timed one by one. Prints the latency
//! (median, p99, max), the largest step of any joint and the steps over 20°, the tracking
//! error, and the states.
//!
//! `cargo run --release -p lv5150-kin --example teleop_streams -- [ticks per stream]`
//! (default 3,600: 60 s at 60 Hz; the adversarial stream runs ten times that).

#[path = "../benches/common/streams.rs"]
mod streams;

use std::path::PathBuf;
use std::time::Instant;

use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, TrackState, Tracker, TrackerOptions};
use nalgebra::Isometry3;
use streams::{DT, Rng, glitched, phone, smooth};

fn robots() -> Vec<Arm> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/robots");
    let mut arms = vec![Arm::lab_volt_5150()];
    for rel in [
        "so101/so101.urdf",
        "wx250/wx250.urdf",
        "youbot_arm/youbot_arm.urdf",
    ] {
        match load_urdf(dir.join(rel), &UrdfOptions::default()) {
            Ok(m) => arms.push(m.arm),
            Err(e) => eprintln!("{rel}: {e} (skipped)"),
        }
    }
    arms
}

/// Random poses anywhere within 1.5 times the reach, a new one every tick: every tick a
/// glitch, most out of reach, many behind the base or over it.
fn adversarial(arm: &Arm, ticks: usize, seed: u64) -> Vec<Isometry3<f64>> {
    let mut rng = Rng::new(seed);
    let reach = arm.scale();
    (0..ticks)
        .map(|_| {
            let p = nalgebra::Vector3::new(
                rng.range(-1.5, 1.5) * reach,
                rng.range(-1.5, 1.5) * reach,
                rng.range(-0.5, 1.5) * reach,
            );
            let r = nalgebra::UnitQuaternion::from_euler_angles(
                rng.range(-3.1, 3.1),
                rng.range(-1.5, 1.5),
                rng.range(-3.1, 3.1),
            );
            Isometry3::from_parts(p.into(), r)
        })
        .collect()
}

struct Row {
    latencies_ns: Vec<f64>,
    largest_step_deg: f64,
    over_20: usize,
    mean_error_mm: f64,
    exact: usize,
    clamped: usize,
}

fn run(arm: &Arm, stream: &[Isometry3<f64>]) -> Result<Row, lv5150_kin::ModelError> {
    let mut tracker = Tracker::new(arm, &arm.home(), TrackerOptions::for_arm(arm))?;
    let mut prev = arm.home();
    let mut row = Row {
        latencies_ns: Vec::with_capacity(stream.len()),
        largest_step_deg: 0.0,
        over_20: 0,
        mean_error_mm: 0.0,
        exact: 0,
        clamped: 0,
    };
    for target in stream {
        let t0 = Instant::now();
        let step = tracker.step(arm, target, DT);
        row.latencies_ns.push(t0.elapsed().as_nanos() as f64);
        let largest = (step.q - prev).amax().to_degrees();
        row.largest_step_deg = row.largest_step_deg.max(largest);
        row.over_20 += usize::from(largest > 20.0);
        let reached = arm.fk(&step.q).translation.vector;
        row.mean_error_mm += (reached - target.translation.vector).norm() * 1e3;
        row.exact += usize::from(step.status.state == TrackState::Exact);
        row.clamped += usize::from(step.status.state == TrackState::Clamped);
        prev = step.q;
    }
    row.mean_error_mm /= stream.len() as f64;
    Ok(row)
}

/// The value at `per_mille`/1000 of a sorted, non-empty list.
fn percentile(sorted: &[f64], per_mille: usize) -> f64 {
    sorted[(sorted.len() - 1) * per_mille.min(1000) / 1000]
}

fn main() {
    let ticks: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3600);
    println!(
        "| robot | stream | ticks | median µs | p99 µs | max µs | largest step ° | steps > 20° | mean error mm | exact | clamped |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut worst: f64 = 0.0;
    for arm in robots() {
        let (_, smooth_poses) = smooth(&arm, ticks, 0.35, 7);
        let phone_poses = phone(&arm, ticks, 1);
        let streams: [(&str, Vec<Isometry3<f64>>); 4] = [
            ("smooth, reachable", smooth_poses),
            ("phone 6-D, in and out of reach", phone_poses.clone()),
            ("phone with 10-20 cm glitches", glitched(&phone_poses, 1)),
            (
                "adversarial (a random pose a tick)",
                adversarial(&arm, 10 * ticks, 5),
            ),
        ];
        for (name, stream) in streams {
            let mut row = match run(&arm, &stream) {
                Ok(row) => row,
                Err(e) => {
                    eprintln!("{}: {e}", arm.name());
                    continue;
                }
            };
            row.latencies_ns.sort_by(f64::total_cmp);
            let l = &row.latencies_ns;
            worst = worst.max(l[l.len() - 1]);
            println!(
                "| {} | {name} | {} | {:.2} | {:.2} | {:.1} | {:.2} | {} | {:.1} | {} | {} |",
                arm.name(),
                stream.len(),
                percentile(l, 500) * 1e-3,
                percentile(l, 990) * 1e-3,
                l[l.len() - 1] * 1e-3,
                row.largest_step_deg,
                row.over_20,
                row.mean_error_mm,
                row.exact,
                row.clamped,
            );
        }
    }
    println!("\nslowest tick of all: {:.1} µs", worst * 1e-3);
}
