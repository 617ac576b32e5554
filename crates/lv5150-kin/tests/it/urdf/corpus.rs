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
    // Issue 25: real files' defects that must not block kinematics (see urdf/real_files.rs).
    ("inertia_triangle", |m| {
        m.warnings.len() == 1
            && m.warnings[0].to_string().contains("\"l3\"")
            && m.warnings[0].to_string().contains("triangle inequality")
    }),
    ("inertia_not_pd_fixed", |m| {
        m.warnings.len() == 1
            && m.warnings[0].to_string().contains("\"base_plate\"")
            && m.warnings[0].to_string().contains("not positive definite")
    }),
    ("limits_pi", |m| m.warnings.is_empty()),
    ("zero_on_limits", |m| m.warnings.is_empty()),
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
        matches!(&r, Err(ModelError::Urdf { error: UrdfError::UnknownLink { link, .. }, .. }) if link == "nowhere")
    );
    // The message lists the links there are, so the user can pick one.
    let text = r.map(|_| ()).unwrap_err().to_string();
    assert!(
        text.contains("\"nowhere\"")
            && text.contains("the file's links are")
            && text.contains("\"tool\""),
        "{text}"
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
