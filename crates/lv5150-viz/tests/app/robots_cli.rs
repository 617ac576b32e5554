//! The command line on real robots from `../shared/robots/`: `fk`, `ik` and `render` with
//! `--urdf` agree with the library, a bad tool link is explained, and a CSV of targets is
//! solved for a URDF arm. Without the robots these tests fail unless `LV5150_SKIP_ROBOTS=1`.

use std::fmt::Write as _;

use lv5150_kin::joints_from_deg;
use lv5150_viz::app::UrdfRequest;

use crate::common::bin;
use crate::robots::robot;

/// Runs `lv5150` without a display; its standard output, after checking it succeeded.
pub(crate) fn run(args: &[&str]) -> String {
    let out = std::process::Command::new(bin())
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn fk_and_ik_take_a_urdf_and_agree_with_the_library() {
    let Some(path) = robot("wx250/wx250.urdf") else {
        return;
    };
    let model = lv5150_viz::app::load_urdf_model(&UrdfRequest {
        path: path.clone(),
        ..UrdfRequest::default()
    })
    .unwrap();
    let urdf = path.to_str().unwrap();
    let fk: serde_json::Value = serde_json::from_str(&run(&[
        "fk",
        "--urdf",
        urdf,
        "--joints-deg",
        "10,-20,30,40,50",
        "--json",
    ]))
    .unwrap();
    let q = joints_from_deg([10.0, -20.0, 30.0, 40.0, 50.0]);
    let m = model.arm.fk_matrix(&q);
    for r in 0..4 {
        for c in 0..4 {
            let v = fk["base_from_tool"][r][c].as_f64().unwrap();
            assert!(
                (v - m[(r, c)]).abs() < 1e-12,
                "({r},{c}): {v} vs {}",
                m[(r, c)]
            );
        }
    }
    let x = model.arm.fk_xyzpr(&q);
    let target = format!(
        "{},{},{}",
        x.position.x * 1e3,
        x.position.y * 1e3,
        x.position.z * 1e3
    );
    let ik: serde_json::Value = serde_json::from_str(&run(&[
        "ik",
        "--urdf",
        urdf,
        "--xyz-mm",
        &target,
        "--pitch-deg",
        &x.pitch.to_degrees().to_string(),
        "--roll-deg",
        &x.roll.to_degrees().to_string(),
        "--json",
    ]))
    .unwrap();
    let chosen: Vec<f64> = ik["chosen_q_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let back = model
        .arm
        .fk(&joints_from_deg(chosen.clone().try_into().unwrap()));
    assert!(
        (back.translation.vector - x.position).norm() < 1e-9,
        "{chosen:?}"
    );
}

#[test]
fn render_takes_a_urdf_and_a_bad_tool_link_is_explained() {
    let Some(path) = robot("wx250/wx250.urdf") else {
        return;
    };
    let urdf = path.to_str().unwrap();
    let dir = crate::common::scratch("robots");
    let png = dir.join("wx250.png");
    run(&[
        "render",
        "--urdf",
        urdf,
        "--joints-deg",
        "0,0,0,0,0",
        "--size",
        "320x200",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(image::open(&png).unwrap().width(), 320);
    // A tool link that is not in the file is refused with the loader's reason.
    let out = std::process::Command::new(bin())
        .args([
            "fk",
            "--urdf",
            urdf,
            "--tool-link",
            "nope",
            "--joints-deg",
            "0,0,0,0,0",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope"));
}

#[test]
fn a_csv_of_targets_is_solved_for_a_urdf_arm() {
    let Some(path) = robot("youbot_arm/youbot_arm.urdf") else {
        return;
    };
    let model = lv5150_viz::app::load_urdf_model(&UrdfRequest {
        path: path.clone(),
        ..UrdfRequest::default()
    })
    .unwrap();
    let arm = &model.arm;
    let dir = crate::common::scratch("robots");
    let (input, output) = (dir.join("yb_poses.csv"), dir.join("yb_joints.csv"));
    let mut csv = String::from("x_mm,y_mm,z_mm,pitch_deg,roll_deg\n");
    let configs = [
        [169.0, 80.0, -120.0, 160.0, 169.0],
        [150.0, 60.0, -100.0, 150.0, 100.0],
    ];
    for q in configs {
        let x = arm.fk_xyzpr(&joints_from_deg(q));
        _ = writeln!(
            csv,
            "{},{},{},{},{}",
            x.position.x * 1e3,
            x.position.y * 1e3,
            x.position.z * 1e3,
            x.pitch.to_degrees(),
            x.roll.to_degrees()
        );
    }
    csv.push_str("1e6,0,0,0,0\n");
    std::fs::write(&input, csv).unwrap();
    run(&[
        "ik",
        "--urdf",
        path.to_str().unwrap(),
        "--in",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&output).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3, "{text}");
    for (row, q) in rows.iter().zip(configs) {
        assert_eq!(row[11], "ok", "{text}");
        let solved: [f64; 5] = std::array::from_fn(|k| row[5 + k].parse().unwrap());
        let (a, b) = (
            arm.fk(&joints_from_deg(solved)),
            arm.fk(&joints_from_deg(q)),
        );
        assert!(
            (a.translation.vector - b.translation.vector).norm() < 1e-6,
            "{text}"
        );
    }
    assert_eq!(rows[2][11], "unreachable", "{text}");
}

#[test]
fn fk_takes_a_xacro_with_arguments_and_agrees_with_its_urdf() {
    let Some(path) = robot("wx250/wx250.urdf") else {
        return;
    };
    let xacro = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../lv5150-kin/tests/xacro/arms/wx250.urdf.xacro");
    let fk = |args: &[&str]| -> serde_json::Value {
        let mut all = vec!["fk", "--joints-deg", "10,-20,30,40,50", "--json"];
        all.extend_from_slice(args);
        serde_json::from_str(&run(&all)).unwrap()
    };
    let file = fk(&["--urdf", path.to_str().unwrap()]);
    let ours = fk(&[
        "--urdf",
        xacro.to_str().unwrap(),
        "--xacro-arg",
        "robot_name:=arm2",
        "--xacro-arg",
        "meshes:=false",
    ]);
    for r in 0..4 {
        for c in 0..4 {
            let (a, b) = (
                file["base_from_tool"][r][c].as_f64().unwrap(),
                ours["base_from_tool"][r][c].as_f64().unwrap(),
            );
            assert!((a - b).abs() < 1e-12, "({r},{c}): {a} vs {b}");
        }
    }
    let out = std::process::Command::new(bin())
        .args([
            "fk",
            "--urdf",
            xacro.to_str().unwrap(),
            "--xacro-arg",
            "meshes",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("NAME:=VALUE"));
}

#[test]
fn fk_takes_a_mujoco_model_and_agrees_with_the_urdf() {
    let Some(path) = robot("wx250/wx250.urdf") else {
        return;
    };
    let mjcf =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../lv5150-kin/tests/mjcf/wx250.xml");
    let fk = |flag: &str, file: &std::path::Path| -> serde_json::Value {
        let args = [
            "fk",
            flag,
            file.to_str().unwrap(),
            "--joints-deg",
            "10,-20,30,40,50",
            "--json",
        ];
        serde_json::from_str(&run(&args)).unwrap()
    };
    let (file, ours) = (fk("--urdf", &path), fk("--mjcf", &mjcf));
    for r in 0..4 {
        for c in 0..4 {
            let (a, b) = (
                file["base_from_tool"][r][c].as_f64().unwrap(),
                ours["base_from_tool"][r][c].as_f64().unwrap(),
            );
            assert!((a - b).abs() < 1e-12, "({r},{c}): {a} vs {b}");
        }
    }
}
