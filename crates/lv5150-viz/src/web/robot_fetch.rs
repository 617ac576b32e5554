//! A robot fetched by URL (`?urdf=`, the panel's URDF field): which files of the page's own
//! site to fetch for it, asked again after each round of fetches until nothing new is
//! wanted. The set's paths are the site's (`robots/arm/urdf/arm.urdf.xacro` for
//! `/robots/arm/urdf/arm.urdf.xacro`), so an include or a `$(find pkg)` of a xacro file
//! names the file to fetch.
//!
//! Only what the native loader would read is fetched, never another path of the site:
//! mesh references as [`RobotFiles::resolve`] reads them (no `..`, no absolute path, no
//! backslash: `Reference::parse`), next to the robot file or in a package folder
//! (`package://NAME/REST` as `REST` in an ancestor named `NAME`, as `NAME/REST` next to
//! it, or as `/packages/NAME/REST`); includes and `file:///P` references (what `$(find pkg)`
//! gives) only inside an ancestor folder of the robot file's, never at the site's root.

use super::file_meshes::file_references;
use super::robot_files::{
    Recorder, Reference, RobotFiles, RobotKind, ancestors, join, normalise, parent,
};

/// Whether `path` lies inside an ancestor folder of the robot file's folder (the site's
/// root excluded, unless the robot file is there: then its folder is the site).
fn inside_robot_folders(entry: &str, path: &str) -> bool {
    parent(entry).is_empty()
        || ancestors(parent(entry))
            .iter()
            .filter(|a| !a.is_empty())
            .any(|a| path.starts_with(&format!("{a}/")))
}

/// The site paths a mesh or texture reference may be fetched from, in order (the first
/// found wins); none for a reference the native loader refuses.
#[must_use]
pub fn candidates(entry: &str, reference: &str) -> Vec<String> {
    let dir = parent(entry);
    match Reference::parse(reference) {
        None => Vec::new(),
        Some(Reference::Relative(rel)) => join(dir, rel).into_iter().collect(),
        Some(Reference::Package(package, rel)) => {
            // The robot file inside its own package first (the usual layout, so that the
            // common case costs no failed request), then beside it, then /packages/.
            let mut out: Vec<String> = ancestors(dir)
                .iter()
                .filter(|a| a.rsplit('/').next() == Some(package))
                .filter_map(|a| join(a, rel))
                .collect();
            out.extend(join(dir, &format!("{package}/{rel}")));
            out.extend(normalise(&format!("packages/{package}/{rel}")));
            out
        }
        Some(Reference::Absolute(path)) => normalise(path)
            .filter(|p| inside_robot_folders(entry, p))
            .into_iter()
            .collect(),
    }
}

/// What to fetch next for the robot of `files` (its [`RobotFiles::entry`] named): each
/// item the alternatives for one file, in order. First the include a xacro or MJCF file
/// lacks (one a round: the expansion stops there), then, once it expands, the meshes and
/// textures not yet in the set. Empty when nothing more is wanted (or the robot file is
/// refused: loading it then says why).
#[must_use]
pub fn wanted(files: &RobotFiles) -> Vec<Vec<String>> {
    let Some(entry) = files
        .entry
        .clone()
        .or_else(|| files.entry().map(|e| e.0.to_owned()))
    else {
        return Vec::new();
    };
    let Some(kind) = files.get(&entry).and_then(|b| RobotKind::of(&entry, b)) else {
        return Vec::new();
    };
    let recorder = Recorder::new(files);
    let text = recorder.urdf_text(&entry, kind).ok();
    let Some(text) = text else {
        return recorder
            .missed
            .into_inner()
            .into_iter()
            .filter(|p| inside_robot_folders(&entry, p))
            .map(|p| vec![p])
            .collect();
    };
    file_references(&text)
        .iter()
        .filter(|r| files.resolve(&entry, r).is_none())
        .map(|r| candidates(&entry, r))
        .filter(|c| !c.is_empty())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_what_the_native_loader_reads_is_fetched() {
        let e = "robots/arm/urdf/arm.urdf";
        assert_eq!(
            candidates(e, "meshes/a.stl"),
            ["robots/arm/urdf/meshes/a.stl"]
        );
        for refused in [
            "../meshes/a.stl",
            "/etc/passwd",
            "meshes/../../x.stl",
            "meshes\\a.stl",
            "http://example.com/a.stl",
            "file:///../x.stl",
            "package://arm/../../x.stl",
            "package://../x.stl",
            "file:///admin/x.stl",
        ] {
            assert!(candidates(e, refused).is_empty(), "{refused}");
        }
        assert_eq!(
            candidates(e, "package://arm/meshes/a.stl"),
            [
                "robots/arm/meshes/a.stl",
                "robots/arm/urdf/arm/meshes/a.stl",
                "packages/arm/meshes/a.stl"
            ]
        );
        assert_eq!(
            candidates(e, "file:///robots/arm/meshes/a.stl"),
            ["robots/arm/meshes/a.stl"]
        );
    }

    /// The page's loop, against a "site" holding a xacro package: only the entry given,
    /// the include and the meshes are fetched round by round, and the robot then loads.
    #[test]
    fn a_xacro_by_url_fetches_its_include_then_its_meshes() {
        let site = crate::web::robot_files::robot_file_tests::xacro_package();
        let entry = "zip/interbotix_xsarm_descriptions/urdf/robot.urdf.xacro";
        let mut s = RobotFiles::new();
        s.entry = Some(entry.to_owned());
        s.add(entry, site.get(entry).unwrap().to_vec()).unwrap();
        let mut fetched = Vec::new();
        for _ in 0..8 {
            let want = wanted(&s);
            if want.is_empty() {
                break;
            }
            for alternatives in want {
                let found = alternatives.iter().find(|a| site.get(a).is_some());
                let path = found.unwrap_or_else(|| panic!("{alternatives:?}"));
                s.add(path, site.get(path).unwrap().to_vec()).unwrap();
                fetched.push(path.clone());
            }
        }
        assert_eq!(fetched.len(), 1 + 9, "{fetched:?}");
        assert!(fetched[0].ends_with("urdf/wx250.urdf.xacro"), "{fetched:?}");
        assert!(wanted(&s).is_empty());
        let mut state = crate::app::state::AppState::new(lv5150_kin::Arm::lab_volt_5150()).unwrap();
        let summary = crate::web::robot_files::load_robot_files(&mut state, &s).unwrap();
        assert!(summary.visuals.meshes >= 9, "{summary}");
        // An include at the site's root is not fetched.
        let mut evil = RobotFiles::new();
        evil.add(
            "robots/r.xacro",
            br#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
            <xacro:include filename="/admin/x.xacro"/></robot>"#
                .to_vec(),
        )
        .unwrap();
        assert!(wanted(&evil).is_empty());
    }
}
