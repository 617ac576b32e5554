//! Inputs made to break the loader: unbounded work, unbounded messages, files that are not
//! files, text after the robot. Each is bounded, named, or refused.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use lv5150_kin::ModelError;
use lv5150_kin::UrdfError;
use lv5150_kin::urdf::{UrdfOptions, load_urdf, load_urdf_str};

use super::workspace;

fn minimal() -> String {
    std::fs::read_to_string(workspace().join("tests/urdf_corpus/valid_minimal.urdf")).unwrap()
}

/// A chain of `n` fixed joints hanging below the tool: loading was quadratic in it.
#[test]
fn a_long_chain_of_fixed_links_loads_in_linear_time() {
    let n = 20_000;
    let mut extra = String::new();
    for i in 0..n {
        let parent = if i == 0 {
            "tool".to_owned()
        } else {
            format!("x{}", i - 1)
        };
        write!(
            extra,
            r#"<link name="x{i}"/><joint name="jx{i}" type="fixed"><parent link="{parent}"/><child link="x{i}"/></joint>"#
        )
        .unwrap();
    }
    let xml = minimal().replace("</robot>", &format!("{extra}</robot>"));
    let start = Instant::now();
    let model = load_urdf_str(&xml, &UrdfOptions::default().with_tool_link("tool")).unwrap();
    // A hang guard, not a benchmark: quadratic work took minutes here.
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
    assert_eq!(model.links.len(), 7 + n);
    assert_eq!(model.links.last().unwrap().dh_frame, 5);
}

#[test]
fn messages_stay_short_whatever_the_input() {
    // Thousands of roots.
    let mut many = String::from(r#"<robot name="r">"#);
    for i in 0..5000 {
        write!(many, r#"<link name="root{i}"/>"#).unwrap();
    }
    many.push_str("</robot>");
    let e = load_urdf_str(&many, &UrdfOptions::default()).unwrap_err();
    let text = e.to_string();
    assert!(text.len() < 400, "{} bytes", text.len());
    assert!(
        text.contains("5000") && text.contains("the first 10"),
        "{text}"
    );
    // A megabyte of garbage in a number the parser echoes.
    let junk = "9".repeat(1 << 20);
    let xml = minimal().replacen(r#"xyz="0 0 0.1""#, &format!(r#"xyz="0 0 {junk}x""#), 1);
    let text = load_urdf_str(&xml, &UrdfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(text.len() < 1000, "{} bytes", text.len());
}

#[test]
fn text_after_the_robot_is_refused() {
    let xml = format!("{}trailing words", minimal());
    let e = load_urdf_str(&xml, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&e, ModelError::Urdf { error: UrdfError::Syntax { reason, .. }, .. } if reason.contains("after the closing")),
        "{e}"
    );
    // Comments and white space after it are fine.
    assert!(
        load_urdf_str(
            &format!("{}\n<!-- end -->\n", minimal()),
            &UrdfOptions::default()
        )
        .is_ok()
    );
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_instead_of_blocking() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("urdf_fifo");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("arm.urdf");
    let status = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !status.is_ok_and(|s| s.success()) {
        eprintln!("no mkfifo here: skipped");
        return;
    }
    let r = load_urdf(&fifo, &UrdfOptions::default());
    assert!(
        matches!(&r, Err(ModelError::Urdf { error: UrdfError::Io { reason, .. }, .. }) if reason.contains("not a regular file")),
        "{r:?}"
    );
    // A FIFO as a mesh is left out, said to be no regular file, and the arm loads.
    let mesh = dir.join("mesh.stl");
    std::process::Command::new("mkfifo")
        .arg(&mesh)
        .status()
        .unwrap();
    let xml = minimal().replace(
        r#"<link name="l2"/>"#,
        r#"<link name="l2"><visual><geometry><mesh filename="mesh.stl"/></geometry></visual></link>"#,
    );
    let model = load_urdf_str(&xml, &UrdfOptions::default().with_base_dir(&dir)).unwrap();
    assert_eq!(model.missing_meshes.len(), 1);
    assert!(
        model.missing_meshes[0]
            .reason
            .contains("not a regular file"),
        "{:?}",
        model.missing_meshes
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
