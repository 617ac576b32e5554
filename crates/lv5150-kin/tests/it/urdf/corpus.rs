//! The malformed and hostile corpus of `tests/urdf_corpus/`: each file gives its own
//! `ModelError`, quickly, and nothing panics.
#![allow(
    clippy::float_cmp,
    reason = "the values are parsed exactly from the files"
)]

use std::path::PathBuf;
use std::time::{Duration, Instant};

use lv5150_kin::ModelError;
use lv5150_kin::UrdfError;
use lv5150_kin::urdf::{MAX_BYTES, UrdfOptions, load_urdf, load_urdf_str};

use super::workspace;

fn corpus() -> PathBuf {
    workspace().join("tests/urdf_corpus")
}

type Expect = fn(&ModelError) -> bool;

/// Every file of the corpus and the error it must give.
const CASES: &[(&str, Expect)] = &[
    ("not_xml", |e| {
        matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::Syntax { .. },
                ..
            }
        )
    }),
    (
        "unclosed_tags",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::Syntax { reason, .. }, .. } if reason.contains("never closed")),
    ),
    (
        "mismatched_tags",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::Syntax { reason, .. }, .. } if reason.contains("does not match")),
    ),
    (
        "missing_link_name",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::MissingAttribute { element, attribute: "name", .. }, .. } if element == "link"),
    ),
    (
        "missing_joint_name",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::MissingAttribute { element, attribute: "name", .. }, .. } if element == "joint"),
    ),
    (
        "unknown_joint_type",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::UnknownJointType { joint, value, .. }, .. } if joint == "j3" && value == "hinge"),
    ),
    (
        "duplicate_link",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::DuplicateName { kind: "link", name, .. }, .. } if name == "l2"),
    ),
    ("cycle", |e| {
        matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::Cycle { .. },
                ..
            }
        )
    }),
    (
        "two_parents",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::TwoParents { link, second, .. }, .. } if link == "l3" && second == "again"),
    ),
    (
        "dangling_joint",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::DanglingJoint { joint, link, role: "child link", .. }, .. } if joint == "ghost_joint" && link == "ghost"),
    ),
    (
        "two_roots",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::Root { roots, .. }, .. } if roots.len() == 2),
    ),
    (
        "nan_origin",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::BadValue { element, field: "origin xyz", value, .. }, .. } if element.contains("j3") && value.is_nan()),
    ),
    (
        "huge_origin",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::BadValue { field: "origin xyz", value, .. }, .. } if *value == 1e308),
    ),
    (
        "infinite_rpy",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::BadValue { field: "origin rpy", value, .. }, .. } if value.is_infinite()),
    ),
    (
        "zero_axis",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::ZeroAxis { joint, .. }, .. } if joint == "j4"),
    ),
    (
        "revolute_without_limits",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::MissingLimits { joint, kind: "revolute", .. }, .. } if joint == "j1"),
    ),
    (
        "negative_box_size",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::BadValue { field: "box size", value, .. }, .. } if *value == -0.2),
    ),
    ("zero_sphere_radius", |e| {
        matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::BadValue {
                    field: "sphere radius",
                    ..
                },
                ..
            }
        )
    }),
    ("four_joints", |e| {
        matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::JointCount { count: 4, .. },
                ..
            }
        )
    }),
    (
        "prismatic_in_chain",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::NotFamily { joint, condition, .. }, .. } if joint == "j3" && condition.contains("prismatic")),
    ),
    (
        "pitch_not_parallel",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::NotFamily { joint, condition, .. }, .. } if joint == "j3" && condition.contains("parallel")),
    ),
    (
        "yaw_not_perpendicular",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::NotFamily { joint, condition, .. }, .. } if joint == "j2" && condition.contains("perpendicular")),
    ),
    (
        "roll_out_of_plane",
        |e| matches!(e, ModelError::Urdf { error: UrdfError::NotFamily { joint, condition, value, .. }, .. } if joint == "j5" && condition.contains("plane") && (value.abs() - 0.03).abs() < 1e-12),
    ),
    ("deeply_nested", |e| {
        matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::TooDeep { .. },
                ..
            }
        )
    }),
    ("entity_bomb", |e| {
        matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::Doctype { .. },
                ..
            }
        )
    }),
];

type Loads = fn(&lv5150_kin::urdf::UrdfModel) -> bool;

fn missing_reason(m: &lv5150_kin::urdf::UrdfModel, link: &str, text: &str) -> bool {
    m.missing_meshes
        .iter()
        .any(|x| x.link == link && x.reason.contains(text))
}

/// Corpus files that load (kinematics needs no mesh; a joint after the fifth is a gripper's),
/// and what the model must say.
const LOADS: &[(&str, Loads)] = &[
    ("six_joints", |m| {
        m.gripper_joints.len() == 1 && m.joints[m.gripper_joints[0]].name == "j6"
    }),
    ("mesh_parent_dir", |m| missing_reason(m, "l2", "..")),
    ("mesh_package_parent_dir", |m| {
        m.missing_meshes.iter().any(|x| x.reason.contains(".."))
    }),
    ("mesh_absolute", |m| {
        m.missing_meshes
            .iter()
            .any(|x| x.reason.contains("absolute"))
    }),
    ("mesh_file_uri", |m| {
        m.missing_meshes
            .iter()
            .any(|x| x.reason.contains("file://"))
    }),
    ("mesh_missing", |m| {
        m.missing_meshes
            .iter()
            .any(|x| x.reason.contains("not found"))
    }),
];

#[test]
fn corpus_files_that_load_say_what_they_left_out() {
    for (name, check) in LOADS {
        let (r, _) = load_timed(&corpus().join(format!("{name}.urdf")));
        let model = r.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(check(&model), "{name}: {:?}", model.missing_meshes);
    }
}

fn load_timed(
    path: &std::path::Path,
) -> (Result<lv5150_kin::urdf::UrdfModel, ModelError>, Duration) {
    let start = Instant::now();
    let r = std::panic::catch_unwind(|| load_urdf(path, &UrdfOptions::default()))
        .unwrap_or_else(|_| panic!("{} panicked", path.display()));
    (r, start.elapsed())
}

#[test]
fn valid_minimal_loads() {
    let (r, _) = load_timed(&corpus().join("valid_minimal.urdf"));
    let model = r.unwrap();
    assert_eq!(model.links[model.tool_link].name, "tool");
}

#[test]
fn every_corpus_file_gives_its_error() {
    let mut files: Vec<String> = std::fs::read_dir(corpus())
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".urdf").map(str::to_owned)
        })
        .filter(|n| n != "valid_minimal")
        .collect();
    files.sort();
    let mut listed: Vec<String> = CASES
        .iter()
        .map(|(n, _)| *n)
        .chain(LOADS.iter().map(|(n, _)| *n))
        .map(str::to_owned)
        .collect();
    listed.sort();
    assert_eq!(
        files, listed,
        "every corpus file has an expected error, and back"
    );
    let mut report = String::new();
    for (name, expect) in CASES {
        let (r, took) = load_timed(&corpus().join(format!("{name}.urdf")));
        let e = r.err().unwrap_or_else(|| panic!("{name} loaded"));
        assert!(expect(&e), "{name}: unexpected error {e:?}");
        assert!(took < Duration::from_secs(2), "{name} took {took:?}");
        // Every message names the file.
        assert!(e.to_string().contains(name), "{name}: {e}");
        report.push_str(&format!("{name}: {e}\n"));
    }
    println!("{report}");
}

#[test]
fn a_file_over_the_limit_is_refused_before_reading() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join("urdf_too_large.urdf");
    let mut text = String::from("<robot name=\"big\"><!--");
    let filler = "x".repeat(1 << 20);
    while (text.len() as u64) <= MAX_BYTES {
        text.push_str(&filler);
    }
    text.push_str("--><link name=\"a\"/></robot>");
    std::fs::write(&path, &text).unwrap();
    let (r, took) = load_timed(&path);
    assert!(
        matches!(
            r,
            Err(ModelError::Urdf {
                error: UrdfError::TooLarge {
                    what: "bytes",
                    max: MAX_BYTES,
                    ..
                },
                ..
            })
        ),
        "{r:?}"
    );
    assert!(took < Duration::from_secs(2));
    let r = load_urdf_str(&text, &UrdfOptions::default());
    assert!(matches!(
        r,
        Err(ModelError::Urdf {
            error: UrdfError::TooLarge { .. },
            ..
        })
    ));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn many_small_elements_are_refused() {
    let text = format!("<robot name=\"r\">{}</robot>", "<a/>".repeat(300_000));
    let start = Instant::now();
    let r = load_urdf_str(&text, &UrdfOptions::default());
    assert!(
        matches!(
            r,
            Err(ModelError::Urdf {
                error: UrdfError::TooLarge {
                    what: "elements",
                    ..
                },
                ..
            })
        ),
        "{r:?}"
    );
    assert!(start.elapsed() < Duration::from_secs(2));
}

#[test]
fn an_unknown_tool_link_is_named() {
    let options = UrdfOptions::default().with_tool_link("nowhere");
    let r = load_urdf(corpus().join("valid_minimal.urdf"), &options);
    assert!(
        matches!(r, Err(ModelError::Urdf { error: UrdfError::UnknownLink { link, .. }, .. }) if link == "nowhere")
    );
}

#[test]
fn missing_file_is_an_io_error() {
    let r = load_urdf(corpus().join("no_such_file.urdf"), &UrdfOptions::default());
    assert!(
        matches!(
            r,
            Err(ModelError::Urdf {
                error: UrdfError::Io { .. },
                ..
            })
        ),
        "{r:?}"
    );
}

/// `package://` meshes resolve below the URDF's folder, in ROS packages above it and in the
/// search path; what does not resolve (or a symbolic link out of the package) is left out
/// and listed, and the arm still loads.
#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one fixture tree and its cases read best together; over the 80-line bar since clippy.toml lowered it"
)]
fn package_meshes_resolve_inside_their_roots() {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("urdf_mesh_roots");
    let _ = std::fs::remove_dir_all(&root);
    let pkg = root.join("ws/src/my_arm");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::create_dir_all(root.join("elsewhere/other_pkg/meshes")).unwrap();
    std::fs::write(pkg.join("meshes/l2.stl"), "solid l2\nendsolid l2\n").unwrap();
    // The URDF's package is found above its folder only as a ROS package of that name.
    std::fs::write(
        pkg.join("package.xml"),
        "<package format=\"3\">\n  <name>my_arm</name>\n</package>\n",
    )
    .unwrap();
    std::fs::write(
        root.join("elsewhere/other_pkg/meshes/l3.stl"),
        "solid\nendsolid\n",
    )
    .unwrap();
    std::fs::write(root.join("secret.stl"), "solid\nendsolid\n").unwrap();
    let minimal = std::fs::read_to_string(corpus().join("valid_minimal.urdf")).unwrap();
    let with_meshes = minimal
        .replace(
            r#"<link name="l2"/>"#,
            r#"<link name="l2"><visual><geometry><mesh filename="package://my_arm/meshes/l2.stl" scale="0.001 0.001 0.001"/></geometry></visual></link>"#,
        )
        .replace(
            r#"<link name="l3"/>"#,
            r#"<link name="l3"><visual><geometry><mesh filename="package://other_pkg/meshes/l3.stl"/></geometry></visual></link>"#,
        )
        .replace(
            r#"<link name="l4"/>"#,
            r#"<link name="l4"><collision><geometry><mesh filename="../meshes/l2.stl"/></geometry></collision></link>"#,
        );
    let urdf = pkg.join("urdf/arm.urdf");
    std::fs::write(&urdf, &with_meshes).unwrap();
    let options = UrdfOptions::default().with_package_path(root.join("elsewhere"));
    // `..` is refused even when it would stay in the package: that mesh is left out.
    let r = load_urdf(&urdf, &options).unwrap();
    assert!(
        r.missing_meshes
            .iter()
            .any(|m| m.link == "l4" && m.collision && m.reason.contains("..")),
        "{:?}",
        r.missing_meshes
    );
    let fixed = with_meshes.replace("../meshes/l2.stl", "package://my_arm/meshes/l2.stl");
    std::fs::write(&urdf, &fixed).unwrap();
    // other_pkg is found only through the search path.
    let r = load_urdf(
        &urdf,
        &UrdfOptions {
            use_ros_package_path: false,
            ..UrdfOptions::default()
        },
    );
    let r = r.unwrap();
    assert!(
        r.missing_meshes
            .iter()
            .any(|m| m.reference.contains("other_pkg") && m.reason.contains("not found")),
        "{:?}",
        r.missing_meshes
    );
    let model = load_urdf(&urdf, &options).unwrap();
    assert!(
        model.missing_meshes.is_empty(),
        "{:?}",
        model.missing_meshes
    );

    let l2 = &model.links[model.link_index("l2").unwrap()];
    let lv5150_kin::urdf::Geometry::Mesh { path, scale, .. } = &l2.visuals[0].geometry else {
        panic!("mesh")
    };
    assert_eq!(path, &pkg.join("meshes/l2.stl").canonicalize().unwrap());
    assert!((scale.x - 0.001).abs() < 1e-15);
    // A symbolic link from inside the package to outside it is refused.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(root.join("secret.stl"), pkg.join("meshes/link.stl")).unwrap();
        let linked = fixed.replace(
            "package://my_arm/meshes/l2.stl\" scale",
            "package://my_arm/meshes/link.stl\" scale",
        );
        std::fs::write(&urdf, linked).unwrap();
        let r = load_urdf(&urdf, &options).unwrap();
        assert!(
            r.missing_meshes
                .iter()
                .any(|m| m.link == "l2" && m.reason.contains("symbolic")),
            "{:?}",
            r.missing_meshes
        );
    }
    // Relative paths resolve against the URDF's folder; from a string, against base_dir.
    let relative = minimal.replace(
        r#"<link name="l2"/>"#,
        r#"<link name="l2"><visual><geometry><mesh filename="meshes/l2.stl"/></geometry></visual></link>"#,
    );
    let from_text = load_urdf_str(&relative, &UrdfOptions::default()).unwrap();
    assert!(from_text.missing_meshes[0].reason.contains("base folder"));
    let model = load_urdf_str(&relative, &UrdfOptions::default().with_base_dir(&pkg)).unwrap();
    assert!(model.source.is_none());
    std::fs::remove_dir_all(&root).unwrap();
}

/// An ancestor of the URDF's folder is a package root only as a ROS package of that name;
/// `package://etc/...` reaches nothing, and the reason lists no path outside the roots.
#[test]
fn package_names_do_not_climb_out() {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("urdf_mesh_escape");
    let _ = std::fs::remove_dir_all(&root);
    let pkg = root.join("my_arm");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::write(pkg.join("meshes/l2.stl"), "solid l2\nendsolid l2\n").unwrap();
    let minimal = std::fs::read_to_string(corpus().join("valid_minimal.urdf")).unwrap();
    let text = minimal
        .replace(
            r#"<link name="l2"/>"#,
            r#"<link name="l2"><visual><geometry><mesh filename="package://my_arm/meshes/l2.stl"/></geometry></visual></link>"#,
        )
        .replace(
            r#"<link name="l3"/>"#,
            r#"<link name="l3"><visual><geometry><mesh filename="package://etc/passwd"/></geometry></visual></link>"#,
        );
    let urdf = pkg.join("urdf/arm.urdf");
    std::fs::write(&urdf, &text).unwrap();
    let options = UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    };
    let r = load_urdf(&urdf, &options).unwrap();
    assert!(
        r.missing_meshes.iter().any(|m| m.link == "l2"),
        "{:?}",
        r.missing_meshes
    );
    let m = r.missing_meshes.iter().find(|m| m.link == "l3").unwrap();
    let listed = m
        .reason
        .trim_start_matches("not found (looked for ")
        .trim_end_matches(')');
    for path in listed.split(", ") {
        assert!(path.starts_with(root.to_str().unwrap()), "{m:?}");
    }
    std::fs::write(
        pkg.join("package.xml"),
        "<package format=\"3\"><name>my_arm</name></package>",
    )
    .unwrap();
    let r = load_urdf(&urdf, &options).unwrap();
    assert!(
        !r.missing_meshes.iter().any(|m| m.link == "l2"),
        "{:?}",
        r.missing_meshes
    );
    std::fs::remove_dir_all(&root).unwrap();
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

    /// Truncated and corrupted versions of a valid file give errors, never panics.
    #[test]
    fn corrupted_files_never_panic(cut in 0.0..1.0f64, at in 0.0..1.0f64, byte in 0u8..128) {
        let text = std::fs::read_to_string(corpus().join("valid_minimal.urdf")).unwrap();
        let mut bytes = text.into_bytes();
        #[allow(clippy::cast_sign_loss)]
        let i = (at * bytes.len() as f64) as usize % bytes.len();
        bytes[i] = byte;
        #[allow(clippy::cast_sign_loss)]
        bytes.truncate(((cut * 1.2).min(1.0) * bytes.len() as f64) as usize);
        if let Ok(s) = String::from_utf8(bytes) {
            let _ = load_urdf_str(&s, &UrdfOptions::default());
        }
    }
}
