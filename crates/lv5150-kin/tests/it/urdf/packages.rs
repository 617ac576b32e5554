//! Where meshes are found: `package://` names in the URDF's own package, ROS packages above
//! it and the search path, paths relative to its folder; never outside those roots (no `..`,
//! no symbolic link out, no climbing package name). What does not resolve is left out and
//! listed, and the arm still loads.

use std::path::PathBuf;

use lv5150_kin::urdf::{UrdfOptions, load_urdf, load_urdf_str};

use super::workspace;

fn corpus() -> PathBuf {
    workspace().join("tests/urdf_corpus")
}

/// A ROS workspace for the mesh-resolution tests, in a folder of its own per test: the
/// package `my_arm` (with `package.xml`, `meshes/l2.stl` and `urdf/arm.urdf`), a package
/// `other_pkg` reachable only through the search path `elsewhere/`, and `secret.stl`
/// outside both. Returns the folder, the package and the URDF written with three meshes
/// (`l4`'s through `..`).
fn mesh_roots(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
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
    (root, pkg, urdf)
}

/// The workspace of [`mesh_roots`] with `l4`'s mesh named through its package, not `..`.
fn mesh_roots_fixed(name: &str) -> (PathBuf, PathBuf, PathBuf, String) {
    let (root, pkg, urdf) = mesh_roots(name);
    let fixed = std::fs::read_to_string(&urdf)
        .unwrap()
        .replace("../meshes/l2.stl", "package://my_arm/meshes/l2.stl");
    std::fs::write(&urdf, &fixed).unwrap();
    (root, pkg, urdf, fixed)
}

/// `package://` meshes resolve below the URDF's folder, in ROS packages above it and in the
/// search path; `..` is refused even when it would stay in the package (that mesh is left
/// out and listed), and the arm still loads.
#[test]
fn package_meshes_resolve_inside_their_roots() {
    let (root, _, urdf) = mesh_roots("urdf_mesh_roots_dotdot");
    let options = UrdfOptions::default().with_package_path(root.join("elsewhere"));
    let r = load_urdf(&urdf, &options).unwrap();
    assert!(
        r.missing_meshes
            .iter()
            .any(|m| m.link == "l4" && m.collision && m.reason.contains("..")),
        "{:?}",
        r.missing_meshes
    );
    std::fs::remove_dir_all(&root).unwrap();
}

/// A package outside the URDF's workspace is found only through the search path; with it,
/// every mesh resolves to its canonical file, with its scale.
#[test]
fn package_meshes_resolve_through_the_search_path() {
    let (root, pkg, urdf, _) = mesh_roots_fixed("urdf_mesh_roots_search");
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
    let options = UrdfOptions::default().with_package_path(root.join("elsewhere"));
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
    std::fs::remove_dir_all(&root).unwrap();
}

/// A symbolic link from inside the package to outside it is refused: the mesh is left out.
#[cfg(unix)]
#[test]
fn package_meshes_do_not_follow_links_out() {
    let (root, pkg, urdf, fixed) = mesh_roots_fixed("urdf_mesh_roots_link");
    std::os::unix::fs::symlink(root.join("secret.stl"), pkg.join("meshes/link.stl")).unwrap();
    let linked = fixed.replace(
        "package://my_arm/meshes/l2.stl\" scale",
        "package://my_arm/meshes/link.stl\" scale",
    );
    std::fs::write(&urdf, linked).unwrap();
    let options = UrdfOptions::default().with_package_path(root.join("elsewhere"));
    let r = load_urdf(&urdf, &options).unwrap();
    assert!(
        r.missing_meshes
            .iter()
            .any(|m| m.link == "l2" && m.reason.contains("symbolic")),
        "{:?}",
        r.missing_meshes
    );
    std::fs::remove_dir_all(&root).unwrap();
}

/// Relative mesh paths resolve against the URDF's folder; from a string, against
/// `base_dir` (and without one, the mesh is left out saying so).
#[test]
fn relative_meshes_resolve_against_the_base_folder() {
    let (root, pkg, _) = mesh_roots("urdf_mesh_roots_relative");
    let minimal = std::fs::read_to_string(corpus().join("valid_minimal.urdf")).unwrap();
    let relative = minimal.replace(
        r#"<link name="l2"/>"#,
        r#"<link name="l2"><visual><geometry><mesh filename="meshes/l2.stl"/></geometry></visual></link>"#,
    );
    let from_text = load_urdf_str(&relative, &UrdfOptions::default()).unwrap();
    assert!(from_text.missing_meshes[0].reason.contains("base folder"));
    let model = load_urdf_str(&relative, &UrdfOptions::default().with_base_dir(&pkg)).unwrap();
    assert!(model.source.is_none());
    assert!(
        model.missing_meshes.is_empty(),
        "{:?}",
        model.missing_meshes
    );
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
