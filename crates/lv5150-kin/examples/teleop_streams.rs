//! The tracker's stream benchmark: every shared robot (and the Lab-Volt) through each
//! teleoperation stream, one `Tracker::step` a tick, timed one by one. Prints the latency
//! (median, p99, max), the largest step of any joint and the steps over 20°, the tracking
//! error, and the states.
//!
//! `cargo run --release -p lv5150-kin --example teleop_streams -- [ticks per stream]`
//! (default 3,600: 60 s at 60 Hz; the adversarial stream runs ten times that).

#[path = "../benches/common/streams.rs"]
mod streams;

use std::time::Instant;

use lv5150_kin::{Arm, Joints, TrackState, Tracker, TrackerOptions};
use nalgebra::Isometry3;
use streams::{DT, Rng, glitched, phone, robots, smooth};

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
    /// The slowest ticks timed again, each the least of [`RETRIES`] runs from the state it
    /// started in: the tick's own work, without the waits of a shared machine.
    worst_work_ns: f64,
    largest_step_deg: f64,
    over_20: usize,
    mean_error_mm: f64,
    exact: usize,
    clamped: usize,
}

fn run(
    arm: &Arm,
    start: &Joints,
    stream: &[Isometry3<f64>],
) -> Result<Row, lv5150_kin::ModelError> {
    let mut tracker = Tracker::new(arm, start, TrackerOptions::for_arm(arm))?;
    let mut prev = *start;
    let mut slowest: Vec<(f64, Tracker, usize)> = Vec::new();
    let mut row = Row {
        latencies_ns: Vec::with_capacity(stream.len()),
        worst_work_ns: 0.0,
        largest_step_deg: 0.0,
        over_20: 0,
        mean_error_mm: 0.0,
        exact: 0,
        clamped: 0,
    };
    for (k, target) in stream.iter().enumerate() {
        let before = tracker.clone();
        let t0 = Instant::now();
        let step = tracker.step(arm, target, DT);
        let ns = t0.elapsed().as_nanos() as f64;
        row.latencies_ns.push(ns);
        keep_slowest(&mut slowest, ns, before, k);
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
    for (_, state, k) in &slowest {
        let least = (0..RETRIES)
            .map(|_| {
                let mut again = state.clone();
                let t0 = Instant::now();
                let _ = again.step(arm, &stream[*k], DT);
                t0.elapsed().as_nanos() as f64
            })
            .fold(f64::INFINITY, f64::min);
        row.worst_work_ns = row.worst_work_ns.max(least);
    }
    Ok(row)
}

/// Ticks re-timed, and how often each.
const SLOWEST: usize = 100;
const RETRIES: usize = 20;

/// Keeps the [`SLOWEST`] ticks with the state each started from.
fn keep_slowest(slowest: &mut Vec<(f64, Tracker, usize)>, ns: f64, before: Tracker, k: usize) {
    if slowest.len() < SLOWEST {
        slowest.push((ns, before, k));
    } else if let Some((i, _)) = slowest
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
        .filter(|(_, s)| s.0 < ns)
    {
        slowest[i] = (ns, before, k);
    }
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
        "| robot | stream | ticks | median µs | p99 µs | max µs | slowest tick's work µs | largest step ° | steps > 20° | mean error mm | exact | clamped |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut worst: f64 = 0.0;
    for arm in robots() {
        // The smooth stream starts where its path does; the others at home.
        let (path, smooth_poses) = smooth(&arm, ticks, 0.35, 7);
        let home = arm.home();
        let phone_poses = phone(&arm, ticks, 1);
        let streams: [(&str, &Joints, Vec<Isometry3<f64>>); 4] = [
            ("smooth, reachable", &path[0], smooth_poses),
            ("phone 6-D, in and out of reach", &home, phone_poses.clone()),
            (
                "phone with 10-20 cm glitches",
                &home,
                glitched(&phone_poses, 1),
            ),
            (
                "adversarial (a random pose a tick)",
                &home,
                adversarial(&arm, 10 * ticks, 5),
            ),
        ];
        for (name, start, stream) in streams {
            let mut row = match run(&arm, start, &stream) {
                Ok(row) => row,
                Err(e) => {
                    eprintln!("{}: {e}", arm.name());
                    continue;
                }
            };
            row.latencies_ns.sort_by(f64::total_cmp);
            let l = &row.latencies_ns;
            worst = worst.max(row.worst_work_ns);
            println!(
                "| {} | {name} | {} | {:.2} | {:.2} | {:.1} | {:.2} | {:.2} | {} | {:.1} | {} | {} |",
                arm.name(),
                stream.len(),
                percentile(l, 500) * 1e-3,
                percentile(l, 990) * 1e-3,
                l[l.len() - 1] * 1e-3,
                row.worst_work_ns * 1e-3,
                row.largest_step_deg,
                row.over_20,
                row.mean_error_mm,
                row.exact,
                row.clamped,
            );
        }
    }
    println!("\nthe slowest tick's work of all: {:.1} µs", worst * 1e-3);
}
