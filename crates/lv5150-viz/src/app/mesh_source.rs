//! Where a robot's mesh files and textures come from: the file system next to the URDF (the
//! desktop, [`FileMeshes`]), nowhere ([`NoMeshes`]: a URDF text alone), or the files of a
//! folder or zip the page was given (`crate::web::robot_files`). And the mean colour of a
//! material's texture, the one thing of a texture the viewer draws.

use std::collections::HashMap;
use std::path::Path;

use lv5150_kin::mesh_file::MeshData;
use lv5150_kin::urdf::{Geometry, UrdfModel};

use crate::color::Rgba;

/// Where mesh files come from.
pub trait MeshSource {
    /// The triangles of the mesh a URDF geometry names (`path` resolved by the loader,
    /// `reference` as written in the file), or why not.
    ///
    /// # Errors
    /// A sentence saying why the mesh cannot be had.
    fn mesh(&mut self, path: &Path, reference: &str) -> Result<MeshData, String>;

    /// The bytes of a material's texture image (`path` resolved as the meshes of its
    /// package are, `reference` as written), if it can be had; used for its mean colour.
    fn texture(&mut self, path: &Path, reference: &str) -> Option<Vec<u8>> {
        let _ = (path, reference);
        None
    }
}

/// Largest texture image read for a material's colour (bytes).
pub const MAX_TEXTURE_BYTES: u64 = 16 << 20;

/// Mesh files read from the file system, at the paths the loader resolved.
#[derive(Debug, Default, Clone, Copy)]
pub struct FileMeshes;

impl MeshSource for FileMeshes {
    fn mesh(&mut self, path: &Path, _reference: &str) -> Result<MeshData, String> {
        lv5150_kin::mesh_file::read_mesh_file(path).map_err(|e| e.to_string())
    }

    fn texture(&mut self, path: &Path, _reference: &str) -> Option<Vec<u8>> {
        if std::fs::metadata(path).ok()?.len() > MAX_TEXTURE_BYTES {
            return None;
        }
        std::fs::read(path).ok()
    }
}

/// The folder each `package://NAME` stands for, learnt from the meshes the loader resolved
/// (a mesh `package://NAME/a/b.stl` found at `/x/NAME/a/b.stl` makes `/x/NAME` its root).
pub(super) fn package_roots(model: &UrdfModel) -> HashMap<String, std::path::PathBuf> {
    let mut roots = HashMap::new();
    let geometries = model.links.iter().flat_map(|l| {
        l.visuals
            .iter()
            .map(|v| &v.geometry)
            .chain(l.collisions.iter().map(|c| &c.geometry))
    });
    for g in geometries {
        if let Geometry::Mesh {
            path, reference, ..
        } = g
            && let Some((package, rel)) = reference
                .strip_prefix("package://")
                .and_then(|r| r.split_once('/'))
            && let Some(root) = path.ancestors().nth(Path::new(rel).components().count())
        {
            roots
                .entry(package.to_owned())
                .or_insert_with(|| root.to_path_buf());
        }
    }
    roots
}

/// The mean colour of a material's texture, when the texture is a `package://` image of a
/// package whose folder is known, inside that folder, and decodes.
pub(super) fn texture_color(
    reference: &str,
    roots: &HashMap<String, std::path::PathBuf>,
    source: &mut dyn MeshSource,
) -> Option<Rgba> {
    let (package, rel) = reference.strip_prefix("package://")?.split_once('/')?;
    let rel_path = Path::new(rel);
    if rel_path
        .components()
        .any(|c| !matches!(c, std::path::Component::Normal(_)))
    {
        return None;
    }
    let path = roots.get(package)?.join(rel_path);
    let bytes = source.texture(&path, reference)?;
    let image = image::load_from_memory(&bytes).ok()?.into_rgba8();
    let n = f64::from(image.width()) * f64::from(image.height());
    if n < 1.0 {
        return None;
    }
    let mut sum = [0.0_f64; 3];
    for p in image.pixels() {
        for (s, c) in sum.iter_mut().zip(p.0) {
            *s += f64::from(c);
        }
    }
    #[allow(clippy::cast_possible_truncation, reason = "a colour channel in 0..=1")]
    let channel = |s: f64| (s / n / 255.0) as f32;
    Some(Rgba::new(
        channel(sum[0]),
        channel(sum[1]),
        channel(sum[2]),
        1.0,
    ))
}

/// No mesh files at all (a URDF text without its folder).
#[derive(Debug, Default, Clone, Copy)]
pub struct NoMeshes;

impl MeshSource for NoMeshes {
    fn mesh(&mut self, _path: &Path, reference: &str) -> Result<MeshData, String> {
        Err(format!(
            "{reference}: no mesh files were given with the URDF"
        ))
    }
}
