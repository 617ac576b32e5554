//! `lv5150 track`: a stream of targets in, one bounded joint command a row out, the input's
//! columns kept, a bad row held with its reason.

use std::path::Path;
use std::process::{Command, Output};

use lv5150_kin::{Arm, TrackerOptions};

use super::common::{bin, scratch};

/// A 6-D stream (gripper down) that rises out of reach and comes back, with a one-row glitch
/// and a bad row; each row tagged in an extra column.
fn stream() -> String {
    let mut rows = vec!["t_s,x_mm,y_mm,z_mm,qw,qx,qy,qz,tag".to_string()];
    for k in 0..240 {
        let t = f64::from(k) / 60.0;
        let z = if k == 120 {
            900.0
        } else {
            150.0 + 350.0 * (0.8 * t).sin()
        };
        rows.push(format!(
            "{t:.5},{:.3},{:.3},{z:.3},0,0,1,0,row{k}",
            200.0 + 60.0 * (0.5 * t).sin(),
            40.0 * (0.3 * t).sin()
        ));
    }
    rows.push("4.0,abc,0,0,0,0,1,0,bad".into());
    rows.join("\n") + "\n"
}

/// `lv5150 track --in input --out output` with `extra` arguments.
fn track(input: &Path, output: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "track",
        "--in",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    Command::new(bin()).args(args).output().unwrap()
}

fn cell<'a>(header: &[&str], row: &'a [&'a str], name: &str) -> &'a str {
    row[header.iter().position(|h| *h == name).unwrap()]
}

#[test]
fn track_writes_a_bounded_command_a_row_and_keeps_the_input_columns() {
    let dir = scratch("track_cli");
    let input = dir.join("targets.csv");
    let output = dir.join("commands.csv");
    std::fs::write(&input, stream()).unwrap();
    let run = track(&input, &output, &[]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        stdout.contains("241 rows") && stdout.contains("1 held"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&output).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 242);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..9],
        &["t_s", "x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz", "tag"]
    );
    let arm = Arm::lab_volt_5150();
    let cap_deg = TrackerOptions::for_arm(&arm)
        .max_velocity
        .map(f64::to_degrees);
    let mut prev: Option<[f64; 5]> = Some(lv5150_kin::joints_to_deg(&arm.home()));
    let mut prev_t: Option<f64> = None;
    let mut states = std::collections::BTreeSet::new();
    for (k, line) in lines[1..241].iter().enumerate() {
        let row: Vec<&str> = line.split(',').collect();
        assert_eq!(cell(&header, &row, "tag"), format!("row{k}"));
        let q: [f64; 5] = std::array::from_fn(|i| {
            cell(&header, &row, &format!("q{}_deg", i + 1))
                .parse()
                .unwrap()
        });
        let t: f64 = cell(&header, &row, "t_s").parse().unwrap();
        // The first row is a tick of 1/60 s; the others are as long as the file says.
        let dt = prev_t.map_or(1.0 / 60.0, |p| t - p);
        prev_t = Some(t);
        if let Some(p) = prev {
            for i in 0..5 {
                assert!(
                    (q[i] - p[i]).abs() <= cap_deg[i] * dt + 1e-5,
                    "row {k}: q{} moved {}°",
                    i + 1,
                    q[i] - p[i]
                );
            }
        }
        prev = Some(q);
        states.insert(cell(&header, &row, "state").to_string());
    }
    assert!(
        states.contains("exact") && states.contains("clamped"),
        "{states:?}"
    );
    let last: Vec<&str> = lines[241].split(',').collect();
    assert_eq!(cell(&header, &last, "state"), "held");
    assert!(
        cell(&header, &last, "reason").contains("x_mm = `abc`"),
        "{}",
        lines[241]
    );
    assert_eq!(
        &last[9..14],
        &lines[240].split(',').collect::<Vec<_>>()[9..14]
    );
}

#[test]
fn track_refuses_a_stream_without_positions_and_a_zero_rate() {
    let dir = scratch("track_cli_refusals");
    let input = dir.join("no_xyz.csv");
    std::fs::write(&input, "t_s,a,b\n0,1,2\n").unwrap();
    let output = dir.join("out.csv");
    let run = track(&input, &output, &[]);
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("x_mm, y_mm, z_mm"));
    assert!(!output.exists(), "no output for a refused input");
    let run = track(&input, &output, &["--rate-hz", "0"]);
    assert!(String::from_utf8_lossy(&run.stderr).contains("--rate-hz"));
}

#[test]
fn track_reads_task_space_and_position_only_streams() {
    use lv5150_viz::app::cli::track::track_csv;
    let arm = Arm::lab_volt_5150();
    for (header, row) in [
        ("x_mm,y_mm,z_mm,pitch_deg,roll_deg", "250,0,100,-90,0"),
        ("x_mm,y_mm,z_mm", "250,0,100"),
    ] {
        let input = format!("{header}\n{}\n", vec![row; 400].join("\n"));
        let mut tracker =
            lv5150_kin::Tracker::new(&arm, &arm.home(), TrackerOptions::for_arm(&arm)).unwrap();
        let mut out = Vec::new();
        let summary = track_csv(
            &arm,
            &mut tracker,
            input.as_bytes(),
            &mut out,
            Path::new("t.csv"),
            1.0 / 60.0,
        )
        .unwrap();
        assert_eq!(summary.rows, 400);
        // Arrived: the last rows are exact and no longer rate limited.
        let text = String::from_utf8(out).unwrap();
        let last = text.lines().last().unwrap();
        assert!(
            last.contains(",exact,") && last.contains(",0,0,"),
            "{header}: {last}"
        );
        let reached = arm.fk(&tracker.command()).translation.vector * 1e3;
        assert!(
            (reached - nalgebra::Vector3::new(250.0, 0.0, 100.0)).norm() < 1e-6,
            "{header}: {reached}"
        );
    }
}
