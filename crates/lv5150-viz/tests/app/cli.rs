//! The command line against the core library.

use std::process::Command;

use approx::assert_abs_diff_eq;
use lv5150_kin::{Arm, Xyzpr, joints_from_deg, joints_to_deg};

use crate::common::{bin, scratch};

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(bin())
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (ok, stdout, stderr) = run(args);
    assert!(ok, "{args:?} failed: {stderr}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

#[test]
fn fk_json_matches_the_library() {
    let arm = Arm::lab_volt_5150();
    for case in lv5150_kin::paper::TABLE_2 {
        let d = case.joints_deg;
        let arg = format!("{},{},{},{},{}", d[0], d[1], d[2], d[3], d[4]);
        let v = json(&["fk", "--joints-deg", &arg, "--json"]);
        let q = joints_from_deg(d);
        let m = arm.fk_matrix(&q);
        for r in 0..4 {
            for c in 0..4 {
                assert_abs_diff_eq!(
                    v["base_from_tool"][r][c].as_f64().unwrap(),
                    m[(r, c)],
                    epsilon = 1e-12
                );
            }
        }
        let x = arm.fk_xyzpr(&q);
        assert_abs_diff_eq!(
            v["xyz_mm"][0].as_f64().unwrap(),
            x.position.x * 1e3,
            epsilon = 1e-9
        );
        assert_abs_diff_eq!(
            v["pitch_deg"].as_f64().unwrap(),
            x.pitch.to_degrees(),
            epsilon = 1e-9
        );
    }
    let (ok, text, _) = run(&["fk", "--joints-deg", "45,24,-128,104,0"]);
    assert!(ok && text.contains("tool point (mm)") && text.contains("base_from_tool"));
}

#[test]
fn ik_json_lists_the_eight_candidates_and_the_library_choice() {
    let arm = Arm::lab_volt_5150();
    let current = [10.0, 80.0, -80.0, 0.0, 0.0];
    let v = json(&[
        "ik",
        "--xyz-mm",
        "250,40,100",
        "--pitch-deg",
        "-60",
        "--roll-deg",
        "15",
        "--current-deg",
        "10,80,-80,0,0",
        "--json",
    ]);
    let target = Xyzpr::from_mm_deg([250.0, 40.0, 100.0], -60.0, 15.0);
    let q0 = joints_from_deg(current);
    let pose = arm.pose_from_xyzpr(&target, &q0).unwrap();
    let all = arm.ik_candidates(&pose, &q0).unwrap();
    let best = all.best().unwrap();
    assert_eq!(v["candidates"].as_array().unwrap().len(), 8);
    assert_eq!(
        v["chosen"].as_u64().unwrap(),
        u64::try_from(best.index).unwrap()
    );
    for (i, d) in joints_to_deg(&best.q).iter().enumerate() {
        assert_abs_diff_eq!(v["chosen_q_deg"][i].as_f64().unwrap(), *d, epsilon = 1e-9);
    }
    for (c, lib) in v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&all.candidates)
    {
        assert_eq!(c["status"].as_str().unwrap(), lib.status.name());
    }
    // Out of reach: no choice, a reason, still success.
    let v = json(&[
        "ik",
        "--xyz-mm",
        "900,0,100",
        "--pitch-deg",
        "0",
        "--roll-deg",
        "0",
        "--json",
    ]);
    assert!(v["chosen"].is_null());
    assert!(v["failure"].as_str().unwrap().contains("out of reach"));
    let (ok, text, _) = run(&[
        "ik",
        "--xyz-mm",
        "250,40,100",
        "--pitch-deg",
        "-60",
        "--roll-deg",
        "15",
    ]);
    assert!(ok && text.contains("chosen: candidate"));
}

#[test]
fn bad_arguments_are_explained_not_panicked() {
    let (ok, _, err) = run(&["fk", "--joints-deg", "1,2,three,4,5"]);
    assert!(!ok && err.contains("not a number") && !err.contains("panicked"));
    let (ok, _, err) = run(&[
        "render",
        "--joints-deg",
        "0,90,-90,0,0",
        "--size",
        "0x5",
        "--out",
        "x.png",
    ]);
    assert!(!ok && err.contains("--size"));
}

#[test]
fn without_a_display_the_viewer_points_to_render() {
    let (ok, _, err) = run(&["view"]);
    assert!(!ok);
    assert!(err.contains("lv5150 render"), "{err}");
    assert!(!err.contains("panicked"));
}

#[test]
fn csv_round_trip_keeps_every_row_and_explains_the_bad_one() {
    let dir = scratch("csv");
    let input = dir.join("poses.csv");
    let output = dir.join("joints.csv");
    std::fs::write(
        &input,
        "x_mm,y_mm,z_mm,pitch_deg,roll_deg\n250,0,100,-90,0\n250,oops,100,-90,0\n\
         900,0,100,0,0\n200,60,120,-70,10\n",
    )
    .unwrap();
    let (ok, stdout, stderr) = run(&[
        "ik",
        "--in",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("4 rows: 2 solved, 1 unreachable, 1 invalid"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&output).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let headers = reader.headers().unwrap().clone();
    assert_eq!(&headers[5], "q1_deg");
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    assert_eq!(&rows[1][11], "invalid");
    assert!(rows[1][12].contains("y_mm"));
    assert_eq!(&rows[2][11], "unreachable");
    // The solved rows reproduce their targets through FK.
    let arm = Arm::lab_volt_5150();
    for row in [&rows[0], &rows[3]] {
        assert_eq!(&row[11], "ok");
        let q: Vec<f64> = (5..10).map(|i| row[i].parse().unwrap()).collect();
        let q = joints_from_deg([q[0], q[1], q[2], q[3], q[4]]);
        let p = arm.fk(&q).translation.vector * 1e3;
        let x: f64 = row[0].parse().unwrap();
        let z: f64 = row[2].parse().unwrap();
        assert_abs_diff_eq!(p.x, x, epsilon = 1e-3);
        assert_abs_diff_eq!(p.z, z, epsilon = 1e-3);
    }
}

/// `lv5150 torque` prints the core's gravity torques and the file's effort limits.
#[test]
fn torque_reports_the_gravity_torques_against_the_limits() {
    let wx = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots/wx250/wx250.urdf");
    if wx.is_file() {
        let wx = wx.to_str().unwrap();
        let v = json(&[
            "torque",
            "--urdf",
            wx,
            "--joints-deg",
            "0,30,-30,0,0",
            "--json",
        ]);
        let model =
            lv5150_kin::urdf::load_urdf(wx, &lv5150_kin::urdf::UrdfOptions::default()).unwrap();
        let d = model.arm.dynamics().unwrap();
        let g = d.gravity_torques(&joints_from_deg([0.0, 30.0, -30.0, 0.0, 0.0]));
        for k in 0..5 {
            let j = &v["joints"][k];
            assert_abs_diff_eq!(j["gravity_nm"].as_f64().unwrap(), g[k], epsilon = 1e-12);
            let limit = j["effort_limit_nm"].as_f64().unwrap();
            assert_abs_diff_eq!(limit, d.effort_limits()[k], epsilon = 1e-12);
        }
        assert!(v["joints"][1]["fraction"].as_f64().unwrap() > 0.05);
        // A payload adds to the shoulder's torque.
        let heavy = json(&[
            "torque",
            "--urdf",
            wx,
            "--joints-deg",
            "0,30,-30,0,0",
            "--payload-kg",
            "0.25",
            "--json",
        ]);
        let (a, b) = (
            v["joints"][1]["gravity_nm"].as_f64().unwrap(),
            heavy["joints"][1]["gravity_nm"].as_f64().unwrap(),
        );
        assert!(b.abs() > a.abs(), "{a} {b}");
    }
    // The preset: its masses are an estimate, and the report says so.
    let (ok, text, _) = run(&["torque", "--joints-deg", "0,90,-90,0,0"]);
    assert!(
        ok && text.contains("shoulder") && text.contains("ESTIMATE"),
        "{text}"
    );
    let (ok, _, err) = run(&[
        "torque",
        "--joints-deg",
        "0,90,-90,0,0",
        "--payload-kg",
        "nan",
    ]);
    assert!(!ok && err.contains("payload"), "{err}");
}

/// A file from the core's URDF corpus (`tests/urdf_corpus/`).
fn corpus(name: &str) -> String {
    format!(
        "{}/../../tests/urdf_corpus/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn a_file_with_doubtful_inertias_loads_and_says_so_on_stderr() {
    // Issue 25: refused before ("inertia ... is refused").
    for (file, link, defect) in [
        ("inertia_triangle", "\"l3\"", "triangle inequality"),
        (
            "inertia_not_pd_fixed",
            "\"base_plate\"",
            "not positive definite",
        ),
    ] {
        let path = corpus(file);
        let (ok, stdout, stderr) = run(&["fk", "--urdf", &path, "--joints-deg", "0,20,-40,20,0"]);
        assert!(ok, "{file}: {stderr}");
        assert!(stdout.contains("tool point"), "{stdout}");
        assert!(
            stderr.contains("warning") && stderr.contains(link) && stderr.contains(defect),
            "{file}: {stderr}"
        );
    }
}

#[test]
fn the_files_zero_pose_reads_roll_zero_on_the_command_line() {
    // Issue 25: an SO-100-like file read roll -180 deg at its zero pose.
    let path = corpus("zero_on_limits");
    let v = json(&["fk", "--urdf", &path, "--joints-deg", "0,0,0,0,0", "--json"]);
    let text = v.to_string();
    let roll = v["roll_deg"]
        .as_f64()
        .or_else(|| v["tool"]["roll_deg"].as_f64())
        .unwrap_or_else(|| panic!("{text}"));
    assert!(roll.abs() < 1e-9, "{text}");
}
