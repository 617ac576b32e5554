//! A robot handed to the page as files: a dropped or picked folder, a `.zip`, or a URDF and
//! the meshes fetched next to it (`?urdf=URL`). The URDF is the set's `.urdf` file; its mesh
//! references are looked up in the set:
//!
//! - a relative path, against the URDF's folder;
//! - `package://NAME/REST`, as `NAME/REST` in the URDF's folder or one of its parents, then
//!   as any file whose path ends in `NAME/REST`, then as `REST` in a parent folder of the
//!   URDF named `NAME` (a URDF kept inside its own package).
//!
//! The core's loader cannot resolve meshes without a file system, so it lists them as
//! missing; [`with_file_meshes`] puts back those the set holds, with their origin, scale and
//! material as the URDF gives them (read again with urdf-rs, after the loader accepted the
//! text). Bounds: [`MAX_FILES`] files, [`MAX_TOTAL_BYTES`] in all, each at most
//! [`lv5150_kin::mesh_file::MAX_MESH_BYTES`]; beyond them a file is refused with a sentence.

use std::collections::BTreeMap;
use std::io::Read as _;
use std::path::{Path, PathBuf};

use lv5150_kin::urdf::{Collision, Geometry, Material, UrdfModel, UrdfOptions, Visual};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::app::AppError;
use crate::app::mesh_source::{MAX_TEXTURE_BYTES, MeshSource};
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
}

/// A path made relative and `/`-separated, `.` removed and `..` applied; `None` when it
/// climbs above the root.
fn normalise(path: &str) -> Option<String> {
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

    /// The URDF of the set: the `.urdf` file nearest the root (the first by name among
    /// equals), and how many others there are.
    #[must_use]
    pub fn urdf(&self) -> Option<(&str, usize)> {
        let mut urdfs: Vec<&str> = self
            .files
            .keys()
            .map(String::as_str)
            .filter(|k| {
                Path::new(k)
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
            })
            .collect();
        urdfs.sort_by_key(|k| (k.matches('/').count(), *k));
        urdfs.first().map(|k| (*k, urdfs.len() - 1))
    }

    /// The path in the set a mesh reference of the URDF at `urdf_path` names, if the set
    /// holds it (the rules of the module documentation).
    #[must_use]
    pub fn resolve(&self, urdf_path: &str, reference: &str) -> Option<String> {
        let dir = Path::new(urdf_path)
            .parent()
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_default();
        let ancestors: Vec<String> = Path::new(&dir)
            .ancestors()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        let join = |a: &str, b: &str| normalise(&format!("{a}/{b}"));
        let held = |k: Option<String>| k.filter(|k| self.files.contains_key(k));
        if let Some(rest) = reference.strip_prefix("package://") {
            let (package, rel) = rest.split_once('/')?;
            let wanted = normalise(rest)?;
            if let Some(k) = ancestors.iter().find_map(|a| held(join(a, &wanted))) {
                return Some(k);
            }
            let suffix = format!("/{wanted}");
            if let Some(k) = self.files.keys().find(|k| k.ends_with(&suffix)) {
                return Some(k.clone());
            }
            return ancestors
                .iter()
                .filter(|a| Path::new(a).file_name().is_some_and(|n| n == package))
                .find_map(|a| held(join(a, rel)));
        }
        if reference.contains("://") {
            return None;
        }
        held(join(&dir, reference))
    }
}

/// Meshes and textures read from a [`RobotFiles`] set, by their path in the set.
#[derive(Clone, Copy, Debug)]
pub struct FileSetMeshes<'a>(pub &'a RobotFiles);

impl MeshSource for FileSetMeshes<'_> {
    fn mesh(
        &mut self,
        path: &Path,
        reference: &str,
    ) -> Result<lv5150_kin::mesh_file::MeshData, String> {
        let key = path.to_string_lossy();
        let bytes = self
            .0
            .get(&key)
            .ok_or_else(|| format!("{reference}: not among the files given"))?;
        lv5150_kin::mesh_file::parse_mesh_bytes(bytes, &key).map_err(|e| e.to_string())
    }

    fn texture(&mut self, path: &Path, _reference: &str) -> Option<Vec<u8>> {
        let bytes = self.0.get(&path.to_string_lossy())?;
        (bytes.len() as u64 <= MAX_TEXTURE_BYTES).then(|| bytes.to_vec())
    }
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// The mesh geometry of a URDF element, if the set holds its file and its numbers are sane.
fn mesh_geometry(
    files: &RobotFiles,
    urdf_path: &str,
    geometry: &urdf_rs::Geometry,
) -> Option<Geometry> {
    let urdf_rs::Geometry::Mesh { filename, scale } = geometry else {
        return None;
    };
    let path = files.resolve(urdf_path, filename)?;
    let scale = scale.map_or(Vector3::repeat(1.0), |s| Vector3::new(s[0], s[1], s[2]));
    if !scale.iter().all(|s| s.is_finite() && *s > 0.0 && *s <= 1e6) {
        return None;
    }
    Some(Geometry::Mesh {
        path: PathBuf::from(path),
        reference: filename.clone(),
        scale,
    })
}

fn material(m: Option<&urdf_rs::Material>, robot: &urdf_rs::Robot) -> Option<Material> {
    let m = m?;
    let named = robot.materials.iter().find(|r| r.name == m.name);
    let rgba = m
        .color
        .as_ref()
        .or_else(|| named.and_then(|n| n.color.as_ref()))
        .map(|c| c.rgba.0)
        .filter(|c| c.iter().all(|v| v.is_finite()));
    let texture = m
        .texture
        .as_ref()
        .or_else(|| named.and_then(|n| n.texture.as_ref()))
        .map(|t| t.filename.clone());
    Some(Material {
        name: m.name.clone(),
        rgba,
        texture,
    })
}

/// `model` with the mesh elements its loader listed as missing put back where `files`
/// holds their file (`urdf_path` is the URDF's path in the set, `xml` its text).
#[must_use]
pub fn with_file_meshes(
    mut model: UrdfModel,
    xml: &str,
    files: &RobotFiles,
    urdf_path: &str,
) -> UrdfModel {
    let Ok(robot) = urdf_rs::read_from_string(xml) else {
        return model;
    };
    let missing = std::mem::take(&mut model.missing_meshes);
    let is_missing = |link: &str, reference: &str, collision: bool| {
        missing
            .iter()
            .any(|m| m.link == link && m.reference == reference && m.collision == collision)
    };
    for source in &robot.links {
        let Some(li) = model.link_index(&source.name) else {
            continue;
        };
        for v in &source.visual {
            if let urdf_rs::Geometry::Mesh { filename, .. } = &v.geometry
                && is_missing(&source.name, filename, false)
                && let Some(geometry) = mesh_geometry(files, urdf_path, &v.geometry)
            {
                model.links[li].visuals.push(Visual {
                    name: v.name.clone(),
                    link_from_geometry: pose(&v.origin),
                    geometry,
                    material: material(v.material.as_ref(), &robot),
                });
            }
        }
        for c in &source.collision {
            if let urdf_rs::Geometry::Mesh { filename, .. } = &c.geometry
                && is_missing(&source.name, filename, true)
                && let Some(geometry) = mesh_geometry(files, urdf_path, &c.geometry)
            {
                model.links[li].collisions.push(Collision {
                    name: c.name.clone(),
                    link_from_geometry: pose(&c.origin),
                    geometry,
                });
            }
        }
    }
    model.missing_meshes = missing
        .into_iter()
        .filter(|m| files.resolve(urdf_path, &m.reference).is_none())
        .collect();
    model
}

/// The mesh and texture references of a URDF text (for the page to fetch them next to it),
/// each once, in the order written.
#[must_use]
pub fn file_references(xml: &str) -> Vec<String> {
    let Ok(robot) = urdf_rs::read_from_string(xml) else {
        return Vec::new();
    };
    let mut out: Vec<String> = Vec::new();
    let mut push = |r: &str| {
        if !out.iter().any(|o| o == r) {
            out.push(r.to_owned());
        }
    };
    for link in &robot.links {
        let geometries = link
            .visual
            .iter()
            .map(|v| &v.geometry)
            .chain(link.collision.iter().map(|c| &c.geometry));
        for g in geometries {
            if let urdf_rs::Geometry::Mesh { filename, .. } = g {
                push(filename);
            }
        }
        for v in &link.visual {
            if let Some(t) = v.material.as_ref().and_then(|m| m.texture.as_ref()) {
                push(&t.filename);
            }
        }
    }
    for m in &robot.materials {
        if let Some(t) = &m.texture {
            push(&t.filename);
        }
    }
    out
}

/// Replaces the viewer's arm by the robot a file set holds (its URDF and meshes), keeping
/// the view options and the camera's direction. On error the state is unchanged.
///
/// # Errors
/// [`AppError::Urdf`]: no URDF in the set, not UTF-8, or the loader's reason.
pub fn load_robot_files(state: &mut AppState, files: &RobotFiles) -> Result<LoadSummary, AppError> {
    let Some((urdf_path, others)) = files.urdf() else {
        return Err(AppError::Urdf {
            path: "(the files given)".into(),
            reason: format!("no .urdf file among the {} files", files.len()),
        });
    };
    let urdf_error = |reason: String| AppError::Urdf {
        path: urdf_path.into(),
        reason,
    };
    let xml = std::str::from_utf8(files.get(urdf_path).unwrap_or_default())
        .map_err(|e| urdf_error(format!("not UTF-8 text: {e}")))?;
    let options = UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    };
    let model =
        lv5150_kin::urdf::load_urdf_str(xml, &options).map_err(|e| urdf_error(e.to_string()))?;
    let model = with_file_meshes(model, xml, files, urdf_path);
    let name = Path::new(urdf_path).file_name().map_or_else(
        || urdf_path.to_owned(),
        |n| n.to_string_lossy().into_owned(),
    );
    let mut summary = state.replace_with_model(&model, &name, &mut FileSetMeshes(files))?;
    if others > 0 {
        summary
            .visuals
            .skipped
            .push(format!("{others} other .urdf file(s) in the set not used"));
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
            s.resolve("so101/so101.urdf", "./assets/../assets/b.stl")
                .as_deref(),
            Some("so101/assets/b.stl")
        );
        assert_eq!(
            s.resolve("mypkg/urdf/r.urdf", "package://mypkg/meshes/c.dae")
                .as_deref(),
            Some("mypkg/meshes/c.dae")
        );
        assert_eq!(s.resolve("so101/so101.urdf", "../../../etc/passwd"), None);
        assert_eq!(s.resolve("so101/so101.urdf", "file:///etc/passwd"), None);
        assert_eq!(s.resolve("so101/so101.urdf", "assets/missing.stl"), None);
        assert_eq!(s.urdf(), Some(("so101/so101.urdf", 2)));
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
