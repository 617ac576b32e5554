//! Collada (`.dae`) read by a bounded reader of our own on roxmltree, for the subset robot
//! description files use: `<geometry>`/`<mesh>` with `<source>`/`<float_array>`/accessors,
//! `<vertices>`, `<triangles>`, `<polylist>`, `<polygons>`, `<tristrips>`, `<trifans>`; the
//! visual scene's nodes with `<matrix>`, `<translate>`, `<rotate>`, `<scale>`; materials'
//! diffuse colours; `<asset><unit meter>`. (Why not mesh-loader: docs/hardening.md.)
//!
//! Parts:
//! - `xml.rs`: the text decoded and bounded (depth, elements, attributes, namespaces, no
//!   DTD) before roxmltree builds the tree;
//! - `sources.rs`: elements by id, number lists, accessors checked against their arrays;
//! - `primitives.rs`: a geometry's triangles, indices checked, counted before stored;
//! - `scene.rs`: the instances of the visual scene, their transforms and colours.
//!
//! Nothing here recurses, allocates by a count the file claims, or panics; a file the
//! reader cannot use is an error naming what is wrong.

mod primitives;
mod scene;
mod sources;
mod xml;

use std::collections::HashMap;
use std::collections::hash_map::Entry;

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use super::{MAX_MESH_TRIANGLES, MeshPart, mesh_error};
use crate::error::ModelError;
use primitives::Built;
use scene::Instance;
use sources::{Doc, child};

pub use xml::{MAX_ATTRIBUTES, MAX_DEPTH, MAX_ELEMENTS, MAX_NAMESPACES};

/// The parts of a Collada file: one per drawn geometry (every geometry untransformed when
/// the file has no visual scene drawing one), positions in metres.
pub(super) fn read_collada(bytes: &[u8], file: &str) -> Result<Vec<MeshPart>, ModelError> {
    let text = xml::decode(bytes, file)?;
    let tree = xml::parse(&text, file)?;
    let unreadable = |e: String| mesh_error(file, format!("not a readable Collada file: {e}"));
    let mut doc = Doc::new(&tree).map_err(unreadable)?;
    let unit = unit(&doc).map_err(|e| mesh_error(file, e))?;
    let mut drawn = scene::instances(&doc).map_err(unreadable)?;
    if drawn.is_empty() {
        drawn = every_geometry(&doc);
    }
    // Every drawn geometry built once, and all counted, before any part is made.
    let mut built: HashMap<roxmltree::NodeId, Built> = HashMap::new();
    let mut triangles = 0_usize;
    for instance in &drawn {
        let count = match built.entry(instance.geometry.id()) {
            Entry::Occupied(b) => b.get().triangle_count(),
            Entry::Vacant(slot) => slot
                .insert(
                    primitives::build(&mut doc, instance.geometry, MAX_MESH_TRIANGLES)
                        .map_err(unreadable)?,
                )
                .triangle_count(),
        };
        triangles = triangles.saturating_add(count);
        if triangles > MAX_MESH_TRIANGLES {
            return Err(mesh_error(
                file,
                format!("more than the {MAX_MESH_TRIANGLES} triangles accepted"),
            ));
        }
    }
    let parts = drawn
        .iter()
        .filter_map(|instance| {
            let geometry = built.get(&instance.geometry.id())?;
            (geometry.triangle_count() > 0).then(|| part(&doc, instance, geometry, unit))
        })
        .collect();
    Ok(parts)
}

/// Every `<geometry>` of the file, untransformed, no material bound.
fn every_geometry<'a, 'input>(doc: &Doc<'a, 'input>) -> Vec<Instance<'a, 'input>> {
    child(doc.root, "library_geometries")
        .into_iter()
        .flat_map(|l| sources::children(l, "geometry"))
        .map(|geometry| Instance {
            geometry,
            scene_from_geometry: Matrix4::identity(),
            materials: HashMap::new(),
        })
        .collect()
}

/// The file's unit (metres per unit) from the `<unit>` of the root's `<asset>`, 1 if none.
fn unit(doc: &Doc<'_, '_>) -> Result<f64, String> {
    let Some(meter) = child(doc.root, "asset")
        .and_then(|a| child(a, "unit"))
        .and_then(|u| u.attribute("meter"))
    else {
        return Ok(1.0);
    };
    meter
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|u| u.is_finite() && *u > 0.0)
        .ok_or_else(|| format!("a unit of {meter:?} metres is not a positive number"))
}

/// The part one instance draws: positions moved into the scene and scaled to metres,
/// normals turned with them (dropped when the transform is singular).
fn part(
    doc: &Doc<'_, '_>,
    instance: &Instance<'_, '_>,
    geometry: &Built<'_>,
    unit: f64,
) -> MeshPart {
    let m = instance.scene_from_geometry;
    #[allow(clippy::cast_possible_truncation)]
    let positions = geometry
        .positions
        .iter()
        .map(|p| {
            let v = m * Vector4::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]), 1.0);
            [
                (v.x * unit) as f32,
                (v.y * unit) as f32,
                (v.z * unit) as f32,
            ]
        })
        .collect();
    let linear: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let normal_matrix = linear.try_inverse().map(|inv| inv.transpose());
    #[allow(clippy::cast_possible_truncation)]
    let normals = match (&geometry.normals, normal_matrix) {
        (Some(normals), Some(nm)) => normals
            .iter()
            .map(|n| {
                let v = nm * Vector3::new(f64::from(n[0]), f64::from(n[1]), f64::from(n[2]));
                let v = v.try_normalize(0.0).unwrap_or(v);
                [v.x as f32, v.y as f32, v.z as f32]
            })
            .collect(),
        _ => Vec::new(),
    };
    let n = u32::try_from(geometry.positions.len()).unwrap_or(u32::MAX);
    MeshPart {
        positions,
        normals,
        indices: (0..n).collect(),
        rgba: scene::colour(doc, instance, &geometry.materials),
    }
}
