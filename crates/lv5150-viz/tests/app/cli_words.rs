//! What the command line says where it used to stay silent or speak of something else: an
//! unreachable `render --target`, `--help`, `render` without a pose, `fk` beyond a joint
//! limit, and the orientation error in the `ik` table.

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

#[test]
fn an_unreachable_render_target_is_an_error_and_writes_nothing() {
    let out = scratch("cli_words").join("unreachable.png");
    let _ = std::fs::remove_file(&out);
    let (code, _, err) = run(&[
        "render",
        "--target",
        "900,0,100,-60,0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(code, Some(0), "{err}");
    assert!(
        err.contains("--target") && err.contains("out of reach"),
        "{err}"
    );
    assert!(
        !out.exists(),
        "an image was written for an unreachable target"
    );
}

#[test]
fn help_describes_the_program() {
    let (code, text, _) = run(&["--help"]);
    assert_eq!(code, Some(0));
    assert!(text.contains("viewer") && text.contains("5-DOF"), "{text}");
    assert!(!text.contains("knows nothing of windows"), "{text}");
}

#[test]
fn render_without_a_pose_names_every_pose_option() {
    let (code, _, err) = run(&["render", "--out", "x.png"]);
    assert_ne!(code, Some(0));
    assert!(
        err.contains("--joints-deg") && err.contains("--target"),
        "{err}"
    );
}

#[test]
fn fk_beyond_a_joint_limit_warns_with_the_tables_numbering() {
    let (code, text, err) = run(&["fk", "--joints-deg", "400,0,0,0,0"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(text.contains("tool point"), "{text}");
    assert!(
        err.contains("warning: q1 = 400") && err.contains("outside"),
        "{err}"
    );
    let (_, _, quiet) = run(&["fk", "--joints-deg", "0,0,0,0,0"]);
    assert!(!quiet.contains("warning"), "{quiet}");
}

#[test]
fn the_ik_table_shows_the_orientation_error_of_each_candidate() {
    let (code, text, err) = run(&["ik", "--xyz-mm", "250,40,100", "--pitch-deg", "-60"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(text.contains("rot err(deg)"), "{text}");
    // A "not a solution" row carries its (large) orientation error next to the tiny
    // position one.
    let row = text
        .lines()
        .find(|l| l.contains("not a solution"))
        .unwrap_or_else(|| panic!("no spurious candidate:\n{text}"));
    let numbers: Vec<f64> = row
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let rot = numbers.last().copied().unwrap();
    assert!(rot > 1.0, "orientation error {rot} deg in `{row}`");
    assert!(!text.contains(" -0.000"), "{text}");
}
