//! Options that used to do nothing silently, and messages that used to print too much or
//! too little (issue 27 item 9, issue 25 item 10): each is now a warning, a refusal that
//! names what to give, or a number as a person reads it.

use std::path::PathBuf;
use std::process::Command;

use crate::common::{bin, scratch};

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(bin())
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The corpus's smallest family arm: no meshes, no `<inertial>` (so no masses).
fn massless_urdf() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/urdf_corpus/valid_minimal.urdf")
        .display()
        .to_string()
}

/// Whether a render failed only for want of a graphics adapter, with `LV5150_SKIP_GPU=1`.
fn no_gpu(code: Option<i32>, err: &str) -> bool {
    code != Some(0)
        && err.contains("adapter")
        && std::env::var("LV5150_SKIP_GPU").is_ok_and(|v| v == "1")
}

#[test]
fn render_past_a_joint_limit_warns_as_fk_does_and_mesa_stays_quiet() {
    let out = scratch("cli_options").join("limit.png");
    let out = out.to_str().unwrap();
    let (code, _, err) = run(&[
        "render",
        "--joints-deg",
        "400,0,0,0,0",
        "--size",
        "64x48",
        "--out",
        out,
    ]);
    assert!(
        err.contains("warning: q1 = 400") && err.contains("outside its limits"),
        "{err}"
    );
    if no_gpu(code, &err) {
        return;
    }
    assert_eq!(code, Some(0), "{err}");
    // The environment of a service or a container: no runtime folder.
    let quiet = Command::new(bin())
        .args([
            "render",
            "--joints-deg",
            "0,0,0,0,0",
            "--size",
            "64x48",
            "--out",
            out,
        ])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&quiet.stderr);
    assert!(quiet.status.success(), "{err}");
    assert!(!err.contains("XDG_RUNTIME_DIR"), "{err}");
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn a_gripper_option_for_the_other_kind_of_arm_warns() {
    let out = scratch("cli_options").join("gripper.png");
    let out = out.to_str().unwrap();
    let urdf = massless_urdf();
    let (code, _, err) = run(&[
        "render",
        "--urdf",
        &urdf,
        "--joints-deg",
        "0,0,0,0,0",
        "--gripper-mm",
        "30",
        "--size",
        "64x48",
        "--out",
        out,
    ]);
    assert!(
        err.contains("warning: --gripper-mm") && err.contains("--gripper-open"),
        "{err}"
    );
    assert!(code == Some(0) || no_gpu(code, &err), "{err}");
    let (_, _, err) = run(&[
        "render",
        "--joints-deg",
        "0,0,0,0,0",
        "--gripper-open",
        "1",
        "--size",
        "64x48",
        "--out",
        out,
    ]);
    assert!(err.contains("warning: --gripper-open"), "{err}");
}

#[test]
fn collision_on_a_command_that_draws_nothing_warns() {
    let urdf = massless_urdf();
    for command in [
        vec!["fk", "--joints-deg", "0,0,0,0,0"],
        vec!["ik", "--xyz-mm", "200,0,100"],
    ] {
        let mut args = command.clone();
        args.extend(["--urdf", &urdf, "--collision"]);
        let (code, _, err) = run(&args);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(
            err.contains("warning: --collision") && err.contains(&format!("`{}`", command[0])),
            "{err}"
        );
    }
    let (_, _, err) = run(&["fk", "--urdf", &urdf, "--joints-deg", "0,0,0,0,0"]);
    assert!(!err.contains("--collision"), "{err}");
}

#[test]
fn a_folder_given_as_urdf_names_the_robot_files_in_it() {
    let dir = scratch("cli_options").join("robot_folder");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("arm.urdf"), "").unwrap();
    std::fs::write(dir.join("arm.urdf.xacro"), "").unwrap();
    std::fs::write(dir.join("notes.txt"), "").unwrap();
    let folder = dir.to_str().unwrap();
    let (code, _, err) = run(&["fk", "--urdf", folder, "--joints-deg", "0,0,0,0,0"]);
    assert_ne!(code, Some(0));
    assert!(
        err.contains("folder") && err.contains("arm.urdf,") && err.contains("arm.urdf.xacro"),
        "{err}"
    );
    assert!(
        !err.contains("notes.txt") && !err.contains("not a regular file"),
        "{err}"
    );
    let (_, _, err) = run(&["reach", "--urdf", folder, "--out", "m.npz"]);
    assert!(err.contains("arm.urdf,"), "{err}");
    let empty = scratch("cli_options").join("empty_folder");
    std::fs::create_dir_all(&empty).unwrap();
    let (_, _, err) = run(&[
        "fk",
        "--urdf",
        empty.to_str().unwrap(),
        "--joints-deg",
        "0,0,0,0,0",
    ]);
    assert!(err.contains("no .urdf, .xacro or .xml file"), "{err}");
}

#[test]
fn an_unknown_tool_link_lists_the_links_there_are() {
    let urdf = massless_urdf();
    let (code, _, err) = run(&[
        "fk",
        "--urdf",
        &urdf,
        "--tool-link",
        "gripper",
        "--joints-deg",
        "0,0,0,0,0",
    ]);
    assert_ne!(code, Some(0));
    assert!(
        err.contains("\"gripper\"") && err.contains("\"l5\"") && err.contains("\"tool\""),
        "{err}"
    );
}

#[test]
fn torque_on_an_arm_without_masses_says_so() {
    let urdf = massless_urdf();
    let (code, text, err) = run(&["torque", "--urdf", &urdf, "--joints-deg", "0,30,-30,0,0"]);
    assert_ne!(code, Some(0), "{text}");
    assert!(err.contains("no masses"), "{err}");
    assert!(!text.contains("masses:"), "{text}");
}

#[test]
fn reports_echo_the_degrees_typed_and_no_negative_zero() {
    let (code, text, err) = run(&["fk", "--joints-deg", "30,30,-30,0,0", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["joints_deg"][0].as_f64(), Some(30.0), "{text}");
    assert!(!text.contains("29.99999"), "{text}");
    let (code, text, err) = run(&["torque", "--joints-deg", "0,90,-90,0,0", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        !text.contains("89.99999") && !text.contains("90.00000000"),
        "{text}"
    );
    for args in [
        ["torque", "--joints-deg", "0,90,-90,0,0"],
        ["fk", "--joints-deg", "0,90,-90,0,0"],
    ] {
        let (code, text, err) = run(&args);
        assert_eq!(code, Some(0), "{err}");
        assert!(!text.contains("-0.0"), "{args:?}:\n{text}");
    }
}

#[test]
fn negative_numbers_are_values_and_numbers_are_short() {
    let (code, _, err) = run(&["torque", "--joints-deg", "0,0,0,0,0", "--payload-kg", "-1"]);
    assert_ne!(code, Some(0));
    assert!(
        err.contains("--payload-kg") && err.contains("from 0 to 1000 kg"),
        "{err}"
    );
    let (code, _, err) = run(&["reach", "--resolution-mm", "5e-324", "--out", "m.npz"]);
    assert_ne!(code, Some(0));
    assert!(err.contains("4.94066e-324"), "{err}");
    assert!(err.len() < 300 && !err.contains("0000000000"), "{err}");
    let (code, _, err) = run(&["reach", "--resolution-mm", "-5", "--out", "m.npz"]);
    assert_ne!(code, Some(0));
    assert!(
        err.contains("--resolution-mm") && !err.contains("unexpected argument"),
        "{err}"
    );
}
