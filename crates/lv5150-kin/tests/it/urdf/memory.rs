//! Robot files in memory (the page's dropped folders and zips): our xacro and MJCF fixtures
//! read from a map of their bytes expand as they do from the disk, `$(find pkg)` resolves in
//! the set, and nothing outside the set is read.

use std::collections::BTreeMap;
use std::path::Path;

use lv5150_kin::mjcf::{is_mjcf_text, mjcf_to_urdf, mjcf_to_urdf_in};
use lv5150_kin::urdf::{UrdfOptions, expand_xacro, expand_xacro_in};

fn tests_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests")
}

/// Every file below `dir`, by its path from `dir`'s parent (`dir`'s name first).
fn set_of(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let parent = dir.parent().unwrap();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let key = p
                    .strip_prefix(parent)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.insert(key, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn no_ros() -> UrdfOptions {
    UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    }
}

#[test]
fn a_xacro_package_in_memory_expands_as_on_disk() {
    let dir = tests_dir().join("xacro/xacro_test");
    let mut files = set_of(&dir);
    // Under a folder of its own, as a zip of the package would hold it.
    files = files
        .into_iter()
        .map(|(k, v)| (format!("zip/{k}"), v))
        .collect();
    let top = "zip/xacro_test/urdf/constructs.urdf.xacro";
    let options = no_ros().with_xacro_arg("prefix", "m_");
    let memory = expand_xacro_in(&files, top, &options).unwrap();
    let disk = expand_xacro(dir.join("urdf/constructs.urdf.xacro"), &options).unwrap();
    let disk_root = dir.canonicalize().unwrap().display().to_string();
    assert_eq!(memory, disk.replace(&disk_root, "/zip/xacro_test"));
    assert!(memory.contains("m_"), "the argument is used");
    assert!(
        memory.contains(r#"from="find""#),
        "the $(find) include was read"
    );
}

#[test]
fn a_missing_include_names_the_file_and_nothing_is_read_from_disk() {
    let dir = tests_dir().join("xacro/xacro_test");
    let mut files = set_of(&dir);
    files.remove("xacro_test/urdf/inc/leaf.xacro");
    let err = expand_xacro_in(&files, "xacro_test/urdf/constructs.urdf.xacro", &no_ros())
        .unwrap_err()
        .to_string();
    assert!(err.contains("xacro_test/urdf/inc/leaf.xacro"), "{err}");
    assert!(err.contains("not among the files given"), "{err}");
    // A find of a package the set does not hold, and an absolute include, stay in the set.
    let mut files = BTreeMap::new();
    files.insert(
        "r.xacro".to_owned(),
        br#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
        <xacro:include filename="$(find nothing)/x.xacro"/></robot>"#
            .to_vec(),
    );
    let err = expand_xacro_in(&files, "r.xacro", &no_ros())
        .unwrap_err()
        .to_string();
    assert!(err.contains("$(find nothing)"), "{err}");
    files.insert(
        "r.xacro".to_owned(),
        br#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
        <xacro:include filename="/etc/hostname"/></robot>"#
            .to_vec(),
    );
    let err = expand_xacro_in(&files, "r.xacro", &no_ros())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("etc/hostname: not among the files given"),
        "{err}"
    );
    assert!(expand_xacro_in(&files, "absent.xacro", &no_ros()).is_err());
}

#[test]
fn an_mjcf_model_in_memory_reads_its_include() {
    let dir = tests_dir().join("mjcf");
    let files: BTreeMap<String, Vec<u8>> = set_of(&dir)
        .into_iter()
        .map(|(k, v)| (format!("robot/{k}"), v))
        .collect();
    let top = "robot/mjcf/wx250.xml";
    assert!(is_mjcf_text(&files[top]));
    assert!(!is_mjcf_text(b"<robot name='r'/>"));
    let memory = mjcf_to_urdf_in(&files, top).unwrap();
    assert_eq!(memory, mjcf_to_urdf(dir.join("wx250.xml")).unwrap());
    // The include must be in the set, inside the model's folder.
    let mut files = files;
    files.remove("robot/mjcf/wx250_defaults.xml");
    files.insert("robot/wx250_defaults.xml".into(), Vec::new());
    let err = mjcf_to_urdf_in(&files, top).unwrap_err().to_string();
    assert!(err.contains("wx250_defaults.xml"), "{err}");
    let mut files = BTreeMap::new();
    files.insert(
        "m/a.xml".to_owned(),
        b"<mujoco><include file='../b.xml'/></mujoco>".to_vec(),
    );
    files.insert("b.xml".to_owned(), b"<mujoco/>".to_vec());
    let err = mjcf_to_urdf_in(&files, "m/a.xml").unwrap_err().to_string();
    assert!(err.contains("outside the model's folder"), "{err}");
}
