//! A robot handed to the page as files: a dropped or picked folder, a `.zip`, or a robot file
//! and what it needs fetched next to it (`?urdf=URL`, [`super::robot_fetch`]). The robot is
//! the set's URDF, xacro (expanded by the core, its includes and `$(find pkg)` read from the
//! set) or MuJoCo model (an `.xml` whose root is `<mujoco>`, its `<include>`s from the set):
//! the one nearest the root, a URDF before a `.urdf.xacro` before an MJCF before another
//! `.xacro` at the same depth (see [`RobotFiles::entry`]). Its mesh references are looked up
//! in the set, by the native loader's rules (no `..`, no absolute paths, no backslashes):
//!
//! - a relative path, against the robot file's folder;
//! - `package://NAME/REST`, as `NAME/REST` in the robot file's folder or one of its parents,
//!   then as any file whose path ends in `NAME/REST`, then as `REST` in a parent folder of
//!   the robot file named `NAME` (a URDF kept inside its own package);
//! - `file:///P` (what `file://$(find pkg)/…` expands to in a set), as `P` in the set.
//!
//! The core's loader cannot resolve meshes without a file system, so it lists them as
//! missing; [`with_file_meshes`] puts back those the set holds, with their origin, scale and
//! material as the URDF gives them (read again with urdf-rs, after the loader accepted the
//! text). Bounds: [`MAX_FILES`] files, [`MAX_TOTAL_BYTES`] in all, each at most
//! [`lv5150_kin::mesh_file::MAX_MESH_BYTES`]; beyond them a file is refused with a sentence.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::Read as _;
use std::path::Path;

use lv5150_kin::urdf::{MemoryFiles, UrdfOptions};

use super::file_meshes::{FileSetMeshes, with_file_meshes};
use crate::app::AppError;
use crate::app::state::AppState;
use crate::app::urdf_visuals::LoadSummary;

/// Most files in one robot's set.
pub const MAX_FILES: usize = 4096;
/// Most bytes in one robot's set (all files, uncompressed).
pub const MAX_TOTAL_BYTES: u64 = 512 << 20;

/// A robot's files by path (`/`-separated, relative to the folder or archive's root).
#[derive(Clone, Debug, Default)]
pub struct RobotFiles {
    files: BTreeMap<String, Vec<u8>>,
    total_bytes: u64,
    /// The robot file, when named (a robot fetched by URL); else [`RobotFiles::entry`].
    pub entry: Option<String>,
}

/// A path made relative and `/`-separated, `.` removed and `..` applied; `None` when it
/// climbs above the root.
pub(super) fn normalise(path: &str) -> Option<String> {
    let mut parts: Vec<&str> = Vec::new();
    for part in path.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            p => parts.push(p),
        }
    }
    (!parts.is_empty()).then(|| parts.join("/"))
}

impl RobotFiles {
    /// An empty set.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file.
    ///
    /// # Errors
    /// A sentence when the path is not a relative file path, the file is too large, or the
    /// set would hold too many files or bytes.
    pub fn add(&mut self, path: &str, bytes: Vec<u8>) -> Result<(), String> {
        let key = normalise(path).ok_or_else(|| format!("{path}: not a file path in the set"))?;
        let size = bytes.len() as u64;
        if size > lv5150_kin::mesh_file::MAX_MESH_BYTES {
            return Err(format!(
                "{path}: {size} bytes, more than the {} accepted per file",
                lv5150_kin::mesh_file::MAX_MESH_BYTES
            ));
        }
        if self.files.len() >= MAX_FILES {
            return Err(format!("more than {MAX_FILES} files"));
        }
        if self.total_bytes + size > MAX_TOTAL_BYTES {
            return Err(format!("more than {MAX_TOTAL_BYTES} bytes in all"));
        }
        self.total_bytes += size;
        self.files.insert(key, bytes);
        Ok(())
    }

    /// The files of a `.zip` archive (stored or deflated), within the bounds; folders and
    /// links are skipped.
    ///
    /// # Errors
    /// A sentence when it is not a readable zip, or breaks a bound.
    pub fn from_zip(bytes: &[u8]) -> Result<Self, String> {
        let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes))
            .map_err(|e| format!("not a readable zip: {e}"))?;
        let mut set = Self::new();
        for i in 0..archive.len() {
            let mut entry = archive
                .by_index(i)
                .map_err(|e| format!("zip entry {i}: {e}"))?;
            if !entry.is_file() {
                continue;
            }
            let name = entry
                .name()
                .map_err(|e| format!("zip entry {i}: a name that is not text: {e}"))?
                .into_owned();
            if entry.size() > lv5150_kin::mesh_file::MAX_MESH_BYTES {
                return Err(format!(
                    "{name}: {} bytes, more than the {} accepted per file",
                    entry.size(),
                    lv5150_kin::mesh_file::MAX_MESH_BYTES
                ));
            }
            let mut data = Vec::new();
            // Read one byte past the bound: a size the header understates is caught too.
            (&mut entry)
                .take(lv5150_kin::mesh_file::MAX_MESH_BYTES + 1)
                .read_to_end(&mut data)
                .map_err(|e| format!("{name}: cannot unpack: {e}"))?;
            set.add(&name, data)?;
        }
        Ok(set)
    }

    /// Number of files.
    #[must_use]
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// A file's bytes by its path in the set.
    #[must_use]
    pub fn get(&self, path: &str) -> Option<&[u8]> {
        self.files.get(path).map(Vec::as_slice)
    }

    /// The robot file of the set and its kind: the one nearest the root; at the same depth
    /// a `.urdf` before a `.urdf.xacro` before an MJCF model before another `.xacro`, then
    /// by name. With it, how many other robot files there are.
    #[must_use]
    pub fn entry(&self) -> Option<(&str, RobotKind, usize)> {
        let mut found: Vec<(&str, RobotKind)> = self
            .files
            .iter()
            .filter_map(|(k, bytes)| RobotKind::of(k, bytes).map(|kind| (k.as_str(), kind)))
            .collect();
        found.sort_by_key(|(k, kind)| (k.matches('/').count(), *kind, *k));
        found.first().map(|(k, kind)| (*k, *kind, found.len() - 1))
    }

    /// The path in the set a mesh reference of the robot file at `entry` names, if the set
    /// holds it (the rules of the module documentation).
    #[must_use]
    pub fn resolve(&self, entry: &str, reference: &str) -> Option<String> {
        let held = |k: Option<String>| k.filter(|k| self.files.contains_key(k));
        match Reference::parse(reference)? {
            Reference::Relative(rel) => held(join(parent(entry), rel)),
            Reference::Absolute(path) => held(normalise(path)),
            Reference::Package(package, rel) => {
                let wanted = format!("{package}/{rel}");
                let ancestors = ancestors(parent(entry));
                if let Some(k) = ancestors.iter().find_map(|a| held(join(a, &wanted))) {
                    return Some(k);
                }
                let suffix = format!("/{wanted}");
                if let Some(k) = self.files.keys().find(|k| k.ends_with(&suffix)) {
                    return Some(k.clone());
                }
                ancestors
                    .iter()
                    .filter(|a| Path::new(a).file_name().is_some_and(|n| n == package))
                    .find_map(|a| held(join(a, rel)))
            }
        }
    }
}

impl MemoryFiles for RobotFiles {
    fn file(&self, path: &str) -> Option<&[u8]> {
        self.get(path)
    }

    fn paths(&self) -> Vec<&str> {
        self.files.keys().map(String::as_str).collect()
    }
}

/// What a robot file of a set is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum RobotKind {
    /// A `.urdf`.
    Urdf,
    /// A `.urdf.xacro` (ranked before other xacro files, which are often only macros).
    UrdfXacro,
    /// A MuJoCo model: an `.xml` (or `.mjcf`) whose root is `<mujoco>`.
    Mjcf,
    /// Another `.xacro`.
    Xacro,
}

impl RobotKind {
    /// The kind of the file at `path` with these bytes, if it is a robot file.
    #[must_use]
    pub fn of(path: &str, bytes: &[u8]) -> Option<Self> {
        let ext = |p: &Path| {
            p.extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
        };
        let path = Path::new(path);
        let inner = path.file_stem().map(Path::new).and_then(ext);
        match ext(path).as_deref() {
            Some("urdf") => Some(Self::Urdf),
            Some("xacro") if inner.as_deref() == Some("urdf") => Some(Self::UrdfXacro),
            Some("xacro") => Some(Self::Xacro),
            // A file of classes or assets included by the model is not the model.
            Some("xml" | "mjcf")
                if lv5150_kin::mjcf::is_mjcf_text(bytes)
                    && bytes.windows(10).any(|w| w == b"<worldbody") =>
            {
                Some(Self::Mjcf)
            }
            _ => None,
        }
    }
}

/// A mesh or texture reference, as the native loader accepts it.
pub(super) enum Reference<'a> {
    /// A plain relative path (no `..`).
    Relative(&'a str),
    /// `package://NAME/REST` (REST a plain relative path).
    Package(&'a str, &'a str),
    /// `file:///P` (P absolute, no `..`): from `file://$(find pkg)/…`.
    Absolute(&'a str),
}

impl<'a> Reference<'a> {
    /// The reference, or `None` when the native loader refuses it (`..`, an absolute path
    /// that is no `file://`, a backslash, another scheme).
    pub(super) fn parse(reference: &'a str) -> Option<Self> {
        let plain = |p: &str| {
            !p.is_empty()
                && !p.contains('\\')
                && p.split('/').all(|c| c != "..")
                && p.split('/').any(|c| !c.is_empty() && c != ".")
        };
        if let Some(rest) = reference.strip_prefix("package://") {
            let (package, rel) = rest.split_once('/')?;
            let named = !package.is_empty() && package != "." && package != "..";
            return (named && !package.contains('\\') && !rel.starts_with('/') && plain(rel))
                .then_some(Self::Package(package, rel));
        }
        if let Some(path) = reference.strip_prefix("file://") {
            return (path.starts_with('/') && plain(path)).then_some(Self::Absolute(path));
        }
        (!reference.contains("://") && !reference.starts_with('/') && plain(reference))
            .then_some(Self::Relative(reference))
    }
}

/// The folder of a set path (`""` at the root).
pub(super) fn parent(path: &str) -> &str {
    path.rsplit_once('/').map_or("", |(d, _)| d)
}

/// A folder and its ancestors, the folder first, the root (`""`) last.
pub(super) fn ancestors(dir: &str) -> Vec<String> {
    Path::new(dir)
        .ancestors()
        .map(|a| a.to_string_lossy().into_owned())
        .collect()
}

/// `a/b`, normalised.
pub(super) fn join(a: &str, b: &str) -> Option<String> {
    normalise(&format!("{a}/{b}"))
}

/// A set that notes the files read from it, and those asked for that it does not hold.
pub(super) struct Recorder<'a> {
    pub files: &'a RobotFiles,
    pub read: RefCell<Vec<String>>,
    pub missed: RefCell<Vec<String>>,
}

impl<'a> Recorder<'a> {
    pub(super) fn new(files: &'a RobotFiles) -> Self {
        Self {
            files,
            read: RefCell::new(Vec::new()),
            missed: RefCell::new(Vec::new()),
        }
    }

    /// The URDF text of the robot file at `path` of kind `kind`: a URDF as it is, a xacro
    /// expanded, an MJCF model converted, their includes read from the set.
    pub(super) fn urdf_text(&self, path: &str, kind: RobotKind) -> Result<String, String> {
        let options = UrdfOptions {
            use_ros_package_path: false,
            ..UrdfOptions::default()
        };
        match kind {
            RobotKind::Urdf => std::str::from_utf8(self.files.get(path).unwrap_or_default())
                .map(str::to_owned)
                .map_err(|e| format!("not UTF-8 text: {e}")),
            RobotKind::UrdfXacro | RobotKind::Xacro => {
                lv5150_kin::urdf::expand_xacro_in(self, path, &options).map_err(|e| e.to_string())
            }
            RobotKind::Mjcf => {
                lv5150_kin::mjcf::mjcf_to_urdf_in(self, path).map_err(|e| e.to_string())
            }
        }
    }
}

impl MemoryFiles for Recorder<'_> {
    fn file(&self, path: &str) -> Option<&[u8]> {
        let found = self.files.get(path);
        let list = if found.is_some() {
            &self.read
        } else {
            &self.missed
        };
        list.borrow_mut().push(path.to_owned());
        found
    }

    fn paths(&self) -> Vec<&str> {
        self.files.paths()
    }
}

/// The URDF text of the set's robot file (a xacro expanded, an MJCF model converted, with
/// includes from the set), the file's path, and how many other robot files there are (not
/// counting those it includes).
///
/// # Errors
/// [`AppError::Urdf`]: no robot file in the set, not UTF-8, or the expander's reason.
pub fn robot_text(files: &RobotFiles) -> Result<(String, &str, usize), AppError> {
    let chosen = match files.entry.as_deref() {
        Some(e) => files
            .get(e)
            .and_then(|b| RobotKind::of(e, b))
            .map(|kind| (e, kind)),
        None => files.entry().map(|(e, kind, _)| (e, kind)),
    };
    let Some((path, kind)) = chosen else {
        return Err(AppError::Urdf {
            path: "(the files given)".into(),
            reason: format!(
                "no .urdf, .xacro or MuJoCo .xml file among the {} files",
                files.len()
            ),
        });
    };
    let recorder = Recorder::new(files);
    let text = recorder
        .urdf_text(path, kind)
        .map_err(|reason| AppError::Urdf {
            path: path.into(),
            reason,
        })?;
    let read = recorder.read.into_inner();
    let others = files
        .files
        .iter()
        .filter(|(k, b)| *k != path && !read.contains(k) && RobotKind::of(k, b).is_some())
        .count();
    Ok((text, path, others))
}

/// Replaces the viewer's arm by the robot a file set holds (its URDF, xacro or MuJoCo model
/// and meshes), keeping the view options and the camera's direction. On error the state is
/// unchanged.
///
/// # Errors
/// [`AppError::Urdf`]: no robot file in the set, not UTF-8, or the loader's reason.
pub fn load_robot_files(state: &mut AppState, files: &RobotFiles) -> Result<LoadSummary, AppError> {
    let (xml, path, others) = robot_text(files)?;
    let options = UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    };
    let model = lv5150_kin::urdf::load_urdf_str(&xml, &options).map_err(|e| AppError::Urdf {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let model = with_file_meshes(model, &xml, files, path);
    let name = Path::new(path)
        .file_name()
        .map_or_else(|| path.to_owned(), |n| n.to_string_lossy().into_owned());
    let mut summary = state.replace_with_model(&model, &name, &mut FileSetMeshes(files))?;
    if others > 0 {
        summary
            .visuals
            .skipped
            .push(format!("{others} other robot file(s) in the set not used"));
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(paths: &[&str]) -> RobotFiles {
        let mut s = RobotFiles::new();
        for p in paths {
            s.add(p, b"x".to_vec()).unwrap();
        }
        s
    }

    #[test]
    fn references_resolve_by_the_documented_rules() {
        let s = set(&[
            "wx250/wx250.urdf",
            "wx250/pkg/meshes/a.stl",
            "so101/so101.urdf",
            "so101/assets/b.stl",
            "mypkg/urdf/r.urdf",
            "mypkg/meshes/c.dae",
        ]);
        assert_eq!(
            s.resolve("wx250/wx250.urdf", "package://pkg/meshes/a.stl")
                .as_deref(),
            Some("wx250/pkg/meshes/a.stl")
        );
        assert_eq!(
            s.resolve("so101/so101.urdf", "assets/b.stl").as_deref(),
            Some("so101/assets/b.stl")
        );
        assert_eq!(
            s.resolve("so101/so101.urdf", "./assets/b.stl").as_deref(),
            Some("so101/assets/b.stl")
        );
        // `..` is refused as the native loader refuses it, even inside the set.
        assert_eq!(
            s.resolve("so101/so101.urdf", "./assets/../assets/b.stl"),
            None
        );
        assert_eq!(s.resolve("mypkg/urdf/r.urdf", "../meshes/c.dae"), None);
        assert_eq!(s.resolve("so101/so101.urdf", "/so101/assets/b.stl"), None);
        assert_eq!(
            s.resolve("mypkg/urdf/r.urdf", "file:///mypkg/meshes/c.dae")
                .as_deref(),
            Some("mypkg/meshes/c.dae")
        );
        assert_eq!(
            s.resolve("mypkg/urdf/r.urdf", "package://mypkg/meshes/c.dae")
                .as_deref(),
            Some("mypkg/meshes/c.dae")
        );
        assert_eq!(s.resolve("so101/so101.urdf", "../../../etc/passwd"), None);
        assert_eq!(s.resolve("so101/so101.urdf", "file:///etc/passwd"), None);
        assert_eq!(s.resolve("so101/so101.urdf", "assets/missing.stl"), None);
        assert_eq!(s.entry(), Some(("so101/so101.urdf", RobotKind::Urdf, 2)));
    }

    #[test]
    fn the_bounds_of_a_set_hold() {
        let mut s = RobotFiles::new();
        assert!(s.add("../x", vec![]).is_err());
        assert!(s.add("/", vec![]).is_err());
        let big = vec![0_u8; usize::try_from(lv5150_kin::mesh_file::MAX_MESH_BYTES).unwrap() + 1];
        assert!(s.add("big.stl", big).unwrap_err().contains("more than"));
        assert!(
            RobotFiles::from_zip(b"not a zip")
                .unwrap_err()
                .contains("zip")
        );
    }

    #[test]
    fn a_zip_unpacks_into_a_set() {
        use std::io::Write as _;
        let mut bytes = Vec::new();
        {
            let mut w = zip::ZipWriter::new(std::io::Cursor::new(&mut bytes));
            let options = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Stored);
            w.add_directory("robot/", options).unwrap();
            w.start_file("robot/r.urdf", options).unwrap();
            w.write_all(b"<robot name='r'/>").unwrap();
            w.finish().unwrap();
        }
        let s = RobotFiles::from_zip(&bytes).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s.get("robot/r.urdf"), Some(&b"<robot name='r'/>"[..]));
    }
}

#[cfg(test)]
pub(crate) mod robot_file_tests {
    //! Robots of every kind from a set of files: our own xacro and MJCF fixtures (in
    //! lv5150-kin's tests), with meshes generated here.
    use super::*;

    fn fixture(rel: &str) -> Vec<u8> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lv5150-kin/tests");
        std::fs::read(root.join(rel)).unwrap()
    }

    /// A binary STL of an axis-aligned box with half-sizes `h`.
    fn stl_box(h: [f32; 3]) -> Vec<u8> {
        let mut out = vec![0_u8; 80];
        let corner = |i: usize| [0, 1, 2].map(|k| if i >> k & 1 == 1 { h[k] } else { -h[k] });
        let faces = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        out.extend(12_u32.to_le_bytes());
        for f in faces {
            for tri in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
                out.extend([0_u8; 12]);
                for v in tri {
                    for c in corner(v) {
                        out.extend(c.to_le_bytes());
                    }
                }
                out.extend([0_u8; 2]);
            }
        }
        out
    }

    /// A description package: a top xacro including our WidowX-250 xacro through
    /// `$(find pkg)` with meshes on, a `package.xml`, a generated mesh for every part.
    pub(crate) fn xacro_package() -> RobotFiles {
        let pkg = "zip/interbotix_xsarm_descriptions";
        let mut s = RobotFiles::new();
        s.add(
            &format!("{pkg}/package.xml"),
            b"<package><name>interbotix_xsarm_descriptions</name></package>".to_vec(),
        )
        .unwrap();
        s.add(
            &format!("{pkg}/urdf/robot.urdf.xacro"),
            br#"<robot name="wx250" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="meshes" default="true"/>
  <xacro:include filename="$(find interbotix_xsarm_descriptions)/urdf/wx250.urdf.xacro"/>
</robot>"#
                .to_vec(),
        )
        .unwrap();
        s.add(
            &format!("{pkg}/urdf/wx250.urdf.xacro"),
            fixture("xacro/arms/wx250.urdf.xacro"),
        )
        .unwrap();
        for part in [
            "1_base",
            "2_shoulder",
            "3_upper_arm",
            "4_forearm",
            "5_wrist",
            "6_gripper",
            "7_gripper_prop",
            "8_gripper_bar",
            "9_gripper_finger",
        ] {
            s.add(
                &format!("{pkg}/meshes/wx250_meshes/wx250_{part}.stl"),
                stl_box([20.0, 15.0, 10.0]),
            )
            .unwrap();
        }
        s
    }

    #[test]
    fn a_xacro_package_loads_with_its_include_and_meshes() {
        let s = xacro_package();
        let (path, kind, others) = s.entry().unwrap();
        assert_eq!(
            (path, kind, others),
            (
                "zip/interbotix_xsarm_descriptions/urdf/robot.urdf.xacro",
                RobotKind::UrdfXacro,
                1
            )
        );
        let mut state = AppState::new(lv5150_kin::Arm::lab_volt_5150()).unwrap();
        let summary = load_robot_files(&mut state, &s).unwrap();
        // The included xacro is no other robot file.
        assert!(summary.visuals.skipped.is_empty(), "{summary}");
        assert!(summary.visuals.meshes >= 9, "{summary}");
        assert_eq!(state.robot_name, "wx250");
        let reference = lv5150_kin::urdf::expand_xacro_str(
            std::str::from_utf8(&fixture("xacro/arms/wx250.urdf.xacro")).unwrap(),
            &UrdfOptions::default(),
        )
        .unwrap();
        let arm = lv5150_kin::Arm::from_urdf_str(&reference, &UrdfOptions::default()).unwrap();
        let q = lv5150_kin::joints_from_deg([30.0, 20.0, -40.0, 10.0, 50.0]);
        let d = state.arm.fk(&q).translation.vector - arm.fk(&q).translation.vector;
        assert!(d.norm() < 1e-12, "{d}");
        // Without the included file: the expander names it, the arm stays.
        let mut broken = RobotFiles::new();
        for (k, v) in &s.files {
            if !k.ends_with("wx250.urdf.xacro") {
                broken.add(k, v.clone()).unwrap();
            }
        }
        let err = load_robot_files(&mut state, &broken)
            .unwrap_err()
            .to_string();
        assert!(err.contains("urdf/wx250.urdf.xacro"), "{err}");
        assert_eq!(state.robot_name, "wx250");
    }

    #[test]
    fn an_mjcf_model_loads_with_its_include_and_mesh() {
        let model = String::from_utf8(fixture("mjcf/wx250.xml"))
            .unwrap()
            .replace(
                r#"autolimits="true"/>"#,
                r#"autolimits="true" meshdir="assets"/><asset><mesh name="base" file="base.stl"/></asset>"#,
            )
            .replace(
                r#"<geom type="cylinder" size="0.05 0.02" pos="0 0 0.02"/>"#,
                r#"<geom type="mesh" mesh="base"/>"#,
            );
        let mut s = RobotFiles::new();
        s.add("mj/wx250.xml", model.into_bytes()).unwrap();
        s.add("mj/wx250_defaults.xml", fixture("mjcf/wx250_defaults.xml"))
            .unwrap();
        s.add("mj/assets/base.stl", stl_box([0.05, 0.05, 0.02]))
            .unwrap();
        assert_eq!(s.entry(), Some(("mj/wx250.xml", RobotKind::Mjcf, 0)));
        let mut state = AppState::new(lv5150_kin::Arm::lab_volt_5150()).unwrap();
        let summary = load_robot_files(&mut state, &s).unwrap();
        assert_eq!(summary.visuals.meshes, 1, "{summary}");
        assert!(summary.visuals.skipped.is_empty(), "{summary}");
    }
}
