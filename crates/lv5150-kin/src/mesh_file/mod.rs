//! Mesh files (STL binary and ASCII, Collada DAE, Wavefront OBJ) read into triangles with
//! stated bounds: STL and OBJ through the [mesh-loader](https://crates.io/crates/mesh-loader)
//! crate, Collada by a bounded reader of our own on roxmltree (`collada/`); one loading path
//! for the viewer's mesh visuals and the collision hulls.
//!
//! Bounds, checked before and after parsing so that a hostile file is a clear error, never a
//! hang, an allocation of gigabytes or a crash:
//! - a file larger than [`MAX_MESH_BYTES`] (64 MiB) is refused from its size, unread;
//! - a binary STL whose header claims more triangles than the file holds is refused
//!   (truncated), before the parser sees it;
//! - a Collada file is bounded as XML before its tree is built (nesting, elements,
//!   attributes, no DTD: [`collada::MAX_DEPTH`] and the others), and its reader allocates
//!   only by what the text holds, never by a count it claims, and checks every index;
//! - more than [`MAX_MESH_TRIANGLES`] (2 million) triangles in a file is refused;
//! - a file with no triangle, a face index out of range or a vertex that is not finite or
//!   beyond [`crate::arm::MAX_LENGTH`] after scaling is refused.
//!
//! Collada node transforms (parent first) and `<unit meter>` are applied by the reader, so
//! positions are in the file's frame in metres; STL and OBJ have no unit and are taken as they are (the URDF's
//! `scale` converts them).

use std::path::Path;

use crate::error::ModelError;

pub mod collada;
mod prescan;

use prescan::stl_body;

/// Largest mesh file read (bytes).
pub const MAX_MESH_BYTES: u64 = 64 << 20;
/// Largest triangle count of one mesh file.
pub const MAX_MESH_TRIANGLES: usize = 2_000_000;

/// The formats read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// Collada (`.dae`).
    Collada,
    /// Wavefront OBJ (its `.mtl` materials from the same folder when reading a file).
    Obj,
}

impl MeshFormat {
    /// The format of a file name by its extension (case-insensitive), if it is one read here.
    #[must_use]
    pub fn from_name(name: &str) -> Option<MeshFormat> {
        let ext = Path::new(name).extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Some(MeshFormat::Stl),
            "dae" => Some(MeshFormat::Collada),
            "obj" => Some(MeshFormat::Obj),
            _ => None,
        }
    }
}

/// One part of a mesh file (a Collada geometry, an OBJ group, the whole of an STL): indexed
/// triangles in the file's frame, with the part's own colour if the file gives one.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPart {
    /// Vertex positions, file frame (metres for Collada; file units otherwise).
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals, one per position, or empty when the file has none.
    pub normals: Vec<[f32; 3]>,
    /// Triangle indices into `positions`, three per triangle.
    pub indices: Vec<u32>,
    /// The part's diffuse colour (linear RGBA in 0..=1 as written), if the file gives one.
    pub rgba: Option<[f32; 4]>,
}

impl MeshPart {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// A mesh file's triangles, by part.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshData {
    /// The parts with at least one triangle.
    pub parts: Vec<MeshPart>,
}

impl MeshData {
    /// Number of triangles in all parts.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(MeshPart::triangle_count).sum()
    }

    /// Every vertex of every part, scaled per axis.
    pub fn scaled_points(
        &self,
        scale: &nalgebra::Vector3<f64>,
    ) -> impl Iterator<Item = nalgebra::Point3<f64>> + '_ {
        let scale = *scale;
        self.parts.iter().flat_map(move |p| {
            p.positions.iter().map(move |v| {
                nalgebra::Point3::new(
                    f64::from(v[0]) * scale.x,
                    f64::from(v[1]) * scale.y,
                    f64::from(v[2]) * scale.z,
                )
            })
        })
    }
}

fn mesh_error(file: &str, reason: impl Into<String>) -> ModelError {
    ModelError::MeshFile {
        file: file.to_owned(),
        reason: reason.into(),
    }
}

/// Reads a mesh file (its format from the extension), within the bounds of the module.
/// An OBJ's material library is read only from the OBJ's own folder.
///
/// # Errors
/// [`ModelError::MeshFile`] naming the file: missing or unreadable, an extension that is not
/// `.stl`, `.dae` or `.obj`, too large, malformed, truncated, no triangles, too many,
/// indices out of range, vertices not finite.
pub fn read_mesh_file(path: &Path) -> Result<MeshData, ModelError> {
    let file = path.display().to_string();
    let format = MeshFormat::from_name(&file).ok_or_else(|| {
        mesh_error(
            &file,
            "not a mesh file read here (give an .stl, .dae or .obj)",
        )
    })?;
    let size = std::fs::metadata(path)
        .map_err(|e| mesh_error(&file, e.to_string()))?
        .len();
    check_size(&file, size)?;
    let bytes = std::fs::read(path).map_err(|e| mesh_error(&file, e.to_string()))?;
    parse(&bytes, &file, format, path.parent())
}

/// Reads a mesh from its bytes (`name` gives the format by its extension and names the mesh
/// in errors); an OBJ's material library is not read (its parts have no colour).
///
/// # Errors
/// As [`read_mesh_file`].
pub fn parse_mesh_bytes(bytes: &[u8], name: &str) -> Result<MeshData, ModelError> {
    let format = MeshFormat::from_name(name).ok_or_else(|| {
        mesh_error(
            name,
            "not a mesh file read here (give an .stl, .dae or .obj)",
        )
    })?;
    check_size(name, bytes.len() as u64)?;
    parse(bytes, name, format, None)
}

fn check_size(file: &str, size: u64) -> Result<(), ModelError> {
    if size > MAX_MESH_BYTES {
        return Err(mesh_error(
            file,
            format!("{size} bytes, more than the {MAX_MESH_BYTES} accepted"),
        ));
    }
    Ok(())
}

/// Reads an OBJ's companion files (materials) as mesh files are read: from `folder` only
/// (its name's last component; a symbolic link leading out of the folder is refused), a
/// regular file only (a FIFO would block, a device never end), within the size bound.
fn companion_reader(
    folder: Option<&Path>,
) -> impl FnMut(&Path) -> std::io::Result<Vec<u8>> + use<'_> {
    move |wanted: &Path| {
        use std::io::Read as _;
        let refuse = |why: &str| std::io::Error::new(std::io::ErrorKind::NotFound, why.to_owned());
        let folder = folder.ok_or_else(|| refuse("no folder to read companion files from"))?;
        let name = wanted
            .file_name()
            .ok_or_else(|| refuse("not a file name"))?;
        let root = std::fs::canonicalize(folder)?;
        let path = std::fs::canonicalize(folder.join(name))?;
        if !path.starts_with(&root) {
            return Err(refuse("a companion file outside the mesh's folder"));
        }
        let meta = std::fs::metadata(&path)?;
        if !meta.is_file() {
            return Err(refuse("a companion file that is not a regular file"));
        }
        if meta.len() > MAX_MESH_BYTES {
            return Err(refuse("companion file too large"));
        }
        let mut bytes = Vec::new();
        std::fs::File::open(&path)?
            .take(MAX_MESH_BYTES)
            .read_to_end(&mut bytes)?;
        Ok(bytes)
    }
}

fn parse(
    bytes: &[u8],
    file: &str,
    format: MeshFormat,
    folder: Option<&Path>,
) -> Result<MeshData, ModelError> {
    let loader = mesh_loader::Loader::default();
    let unreadable =
        |what: &str, e: std::io::Error| mesh_error(file, format!("not a readable {what}: {e}"));
    let scene = match format {
        MeshFormat::Stl => loader
            .load_stl_from_slice(&stl_body(bytes, file)?, file)
            .map_err(|e| unreadable("STL", e))?,
        MeshFormat::Collada => return checked(collada::read_collada(bytes, file)?, file),
        MeshFormat::Obj => loader
            .load_obj_from_slice_with_reader(bytes, file, companion_reader(folder))
            .map_err(|e| unreadable("OBJ file", e))?,
    };
    let mut parts = Vec::new();
    let mut triangles = 0_usize;
    for (i, mesh) in scene.meshes.into_iter().enumerate() {
        triangles = triangles.saturating_add(mesh.faces.len());
        if triangles > MAX_MESH_TRIANGLES {
            return Err(too_many(file));
        }
        let rgba = scene.materials.get(i).and_then(|m| m.color.diffuse);
        parts.push(MeshPart {
            positions: mesh.vertices,
            normals: mesh.normals,
            indices: mesh.faces.into_iter().flatten().collect(),
            rgba,
        });
    }
    checked(parts, file)
}

fn too_many(file: &str) -> ModelError {
    mesh_error(
        file,
        format!("more than the {MAX_MESH_TRIANGLES} triangles accepted"),
    )
}

/// The parts with triangles, each checked: indices in range, vertices finite; normals kept
/// only when there is a finite one per vertex, colours only when finite (clamped to 0..=1).
fn checked(parts: Vec<MeshPart>, file: &str) -> Result<MeshData, ModelError> {
    let mut out = Vec::new();
    let mut triangles = 0_usize;
    for mut part in parts {
        triangles = triangles.saturating_add(part.triangle_count());
        if triangles > MAX_MESH_TRIANGLES {
            return Err(too_many(file));
        }
        if part.indices.is_empty() {
            continue;
        }
        let n = part.positions.len();
        if let Some(face) = part.indices.chunks(3).find(|f| {
            f.len() < 3
                || f.iter()
                    .any(|&v| usize::try_from(v).map_or(true, |v| v >= n))
        }) {
            return Err(mesh_error(
                file,
                format!("a triangle refers to vertex {face:?} of {n}"),
            ));
        }
        if let Some(v) = part
            .positions
            .iter()
            .find(|v| v.iter().any(|c| !c.is_finite()))
        {
            return Err(mesh_error(file, format!("vertex {v:?} is not finite")));
        }
        if part.normals.len() != n || !part.normals.iter().flatten().all(|c| c.is_finite()) {
            part.normals = Vec::new();
        }
        part.rgba = part
            .rgba
            .filter(|c| c.iter().all(|v| v.is_finite()))
            .map(|c| c.map(|v| v.clamp(0.0, 1.0)));
        out.push(part);
    }
    if out.is_empty() {
        return Err(mesh_error(file, "the file holds no triangles"));
    }
    Ok(MeshData { parts: out })
}

/// The vertices of a mesh file, scaled, every one finite and within [`crate::arm::MAX_LENGTH`].
///
/// # Errors
/// As [`read_mesh_file`], and [`ModelError::MeshFile`] for a vertex beyond the length bound.
pub fn mesh_points(
    path: &Path,
    scale: &nalgebra::Vector3<f64>,
) -> Result<Vec<nalgebra::Point3<f64>>, ModelError> {
    let data = read_mesh_file(path)?;
    let file = path.display().to_string();
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for p in data.scaled_points(scale) {
        if !p
            .coords
            .iter()
            .all(|c| c.is_finite() && c.abs() <= crate::arm::MAX_LENGTH)
        {
            return Err(mesh_error(
                &file,
                format!(
                    "vertex {:?} is not finite or too large after scaling",
                    p.coords.as_slice()
                ),
            ));
        }
        if seen.insert([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]) {
            out.push(p);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
