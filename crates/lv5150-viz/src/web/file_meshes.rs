//! The meshes of a robot handed to the page as files, put back into the model the core's
//! loader made from its text (which, without a file system, lists them as missing): with
//! their origin, scale and material as the URDF gives them, read again with urdf-rs after
//! the loader accepted the text. Also the references a URDF text makes, for the page to
//! fetch.

use std::path::{Path, PathBuf};

use lv5150_kin::urdf::{Collision, Geometry, Material, UrdfModel, Visual};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::robot_files::RobotFiles;
use crate::app::mesh_source::{MAX_TEXTURE_BYTES, MeshSource};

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
/// holds their file (`urdf_path` is the robot file's path in the set, `xml` the URDF text
/// it gave).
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
