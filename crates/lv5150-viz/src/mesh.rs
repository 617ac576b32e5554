//! Triangle meshes: arbitrary ones and primitives generated here.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::Vector3;

use crate::convert::to_f32;
use crate::error::VizError;

static NEXT_MESH_ID: AtomicU64 = AtomicU64::new(1);

/// An indexed triangle list with one normal per vertex, in the mesh's own frame, metres.
///
/// Triangles wind counter-clockwise seen from outside (the normals' side). The renderer
/// lights both sides, so meshes with inconsistent winding still look right.
///
/// A mesh is immutable once built; share it between instances with [`std::sync::Arc`]. The
/// renderer uploads each mesh once and keeps it on the GPU while instances use it.
///
/// ```
/// use lv5150_viz::Mesh;
/// use nalgebra::Vector3;
///
/// let cube = Mesh::cuboid(&Vector3::new(0.05, 0.05, 0.05))?;
/// assert_eq!(cube.triangle_count(), 12);
/// let stick = Mesh::cylinder(0.01, 0.2, 16)?;
/// assert!((stick.bounding_radius_m() - (0.01_f64.hypot(0.1))).abs() < 1e-6);
/// # Ok::<(), lv5150_viz::VizError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Mesh {
    id: u64,
    positions_m: Vec<[f32; 3]>,
    unit_normals: Vec<[f32; 3]>,
    indices: Vec<u32>,
    bounding_radius_m: f64,
}

impl Mesh {
    /// A mesh from vertex positions (metres, mesh frame), unit normals (one per vertex) and
    /// triangle indices (three per triangle).
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] if it has no triangles, the lengths disagree, an index is out
    /// of range or a value is not finite.
    pub fn new(
        positions_in_mesh_m: Vec<[f32; 3]>,
        normals_in_mesh: Vec<[f32; 3]>,
        indices: Vec<u32>,
    ) -> Result<Self, VizError> {
        let invalid = |reason: String| Err(VizError::InvalidMesh { reason });
        if indices.is_empty() || !indices.len().is_multiple_of(3) {
            return invalid(format!(
                "{} indices: need a positive multiple of 3",
                indices.len()
            ));
        }
        if positions_in_mesh_m.len() != normals_in_mesh.len() {
            return invalid(format!(
                "{} positions but {} normals",
                positions_in_mesh_m.len(),
                normals_in_mesh.len()
            ));
        }
        if let Some(&bad) = indices
            .iter()
            .find(|&&i| usize::try_from(i).map_or(true, |i| i >= positions_in_mesh_m.len()))
        {
            return invalid(format!(
                "index {bad} out of range for {} vertices",
                positions_in_mesh_m.len()
            ));
        }
        if positions_in_mesh_m
            .iter()
            .chain(&normals_in_mesh)
            .flatten()
            .any(|v| !v.is_finite())
        {
            return invalid("a position or normal is not finite".to_owned());
        }
        let bounding_radius_m = positions_in_mesh_m
            .iter()
            .map(|p| Vector3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])).norm())
            .fold(0.0, f64::max);
        Ok(Self {
            id: NEXT_MESH_ID.fetch_add(1, Ordering::Relaxed),
            positions_m: positions_in_mesh_m,
            unit_normals: normals_in_mesh,
            indices,
            bounding_radius_m,
        })
    }

    /// A mesh from a triangle soup (three positions per triangle, as in an STL file), each
    /// triangle given its own flat normal from its counter-clockwise winding.
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] if there are no triangles, the count is not a multiple of 3,
    /// or a value is not finite.
    pub fn from_triangle_soup(positions_in_mesh_m: &[[f32; 3]]) -> Result<Self, VizError> {
        let mut normals = Vec::with_capacity(positions_in_mesh_m.len());
        for tri in positions_in_mesh_m.chunks(3) {
            let n = if let [a, b, c] = tri {
                let a = Vector3::from(*a);
                let n = (Vector3::from(*b) - a).cross(&(Vector3::from(*c) - a));
                n.try_normalize(0.0).unwrap_or_else(Vector3::z)
            } else {
                Vector3::z()
            };
            normals.extend(std::iter::repeat_n([n.x, n.y, n.z], tri.len()));
        }
        let count =
            u32::try_from(positions_in_mesh_m.len()).map_err(|_| VizError::InvalidMesh {
                reason: format!(
                    "{} vertices do not fit u32 indices",
                    positions_in_mesh_m.len()
                ),
            })?;
        Self::new(positions_in_mesh_m.to_vec(), normals, (0..count).collect())
    }

    /// An axis-aligned box centred on the mesh origin, with the given half extents (metres).
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] if a half extent is negative or not finite.
    pub fn cuboid(half_extents_m: &Vector3<f64>) -> Result<Self, VizError> {
        check_sizes(&[half_extents_m.x, half_extents_m.y, half_extents_m.z])?;
        let h = half_extents_m.map(to_f32);
        let mut positions = Vec::with_capacity(24);
        let mut normals = Vec::with_capacity(24);
        let mut indices = Vec::with_capacity(36);
        // For each face: outward normal axis, and two in-plane axes (u, v) with u × v = normal.
        for axis in 0..3 {
            for sign in [1.0_f32, -1.0] {
                let mut n = [0.0_f32; 3];
                n[axis] = sign;
                let (ua, va) = ((axis + 1) % 3, (axis + 2) % 3);
                let base = u32::try_from(positions.len()).unwrap_or(0);
                for (su, sv) in [(-1.0_f32, -1.0_f32), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    let mut p = [0.0_f32; 3];
                    p[axis] = sign * h[axis];
                    // Swap the in-plane orientation on the negative face to keep CCW outward.
                    p[ua] = su * sign * h[ua];
                    p[va] = sv * h[va];
                    positions.push(p);
                    normals.push(n);
                }
                indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
        Self::new(positions, normals, indices)
    }

    /// A cylinder along the mesh's z axis, centred on the origin (the URDF convention), with
    /// flat end caps.
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] if a size is negative or not finite.
    pub fn cylinder(radius_m: f64, length_m: f64, segments: u32) -> Result<Self, VizError> {
        check_sizes(&[radius_m, length_m])?;
        let half = length_m / 2.0;
        lathe(
            &[
                ProfilePoint::new(0.0, half, 0.0, 1.0),
                ProfilePoint::new(radius_m, half, 0.0, 1.0),
                ProfilePoint::new(radius_m, half, 1.0, 0.0),
                ProfilePoint::new(radius_m, -half, 1.0, 0.0),
                ProfilePoint::new(radius_m, -half, 0.0, -1.0),
                ProfilePoint::new(0.0, -half, 0.0, -1.0),
            ],
            segments,
        )
    }

    /// A UV sphere centred on the origin.
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] if the radius is negative or not finite.
    pub fn sphere(radius_m: f64, segments: u32, rings: u32) -> Result<Self, VizError> {
        check_sizes(&[radius_m])?;
        let rings = rings.max(2);
        let profile: Vec<_> = (0..=rings)
            .map(|i| {
                let polar = PI * f64::from(i) / f64::from(rings);
                let (s, c) = polar.sin_cos();
                ProfilePoint::new(radius_m * s, radius_m * c, s, c)
            })
            .collect();
        lathe(&profile, segments)
    }

    /// A capsule along the mesh's z axis, centred on the origin: a cylinder of `length_m`
    /// between the centres of its two hemispherical ends (total length `length_m + 2 radius_m`).
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] if a size is negative or not finite.
    pub fn capsule(
        radius_m: f64,
        length_m: f64,
        segments: u32,
        rings: u32,
    ) -> Result<Self, VizError> {
        check_sizes(&[radius_m, length_m])?;
        let half = length_m / 2.0;
        let rings_per_cap = rings.max(2).div_ceil(2);
        let cap = |i: u32, z_offset: f64, from_polar: f64| {
            let polar = from_polar + FRAC_PI_2 * f64::from(i) / f64::from(rings_per_cap);
            let (s, c) = polar.sin_cos();
            ProfilePoint::new(radius_m * s, radius_m * c + z_offset, s, c)
        };
        let profile: Vec<_> = (0..=rings_per_cap)
            .map(|i| cap(i, half, 0.0))
            .chain((0..=rings_per_cap).map(|i| cap(i, -half, FRAC_PI_2)))
            .collect();
        lathe(&profile, segments)
    }

    /// Vertex positions in the mesh frame, metres.
    #[must_use]
    pub fn positions_in_mesh_m(&self) -> &[[f32; 3]] {
        &self.positions_m
    }

    /// Unit vertex normals in the mesh frame.
    #[must_use]
    pub fn normals_in_mesh(&self) -> &[[f32; 3]] {
        &self.unit_normals
    }

    /// Triangle indices, three per triangle.
    #[must_use]
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Radius of the smallest origin-centred sphere holding every vertex, metres.
    #[must_use]
    pub fn bounding_radius_m(&self) -> f64 {
        self.bounding_radius_m
    }

    /// A process-unique identity, used by the renderer to cache the GPU copy.
    pub(crate) fn id(&self) -> u64 {
        self.id
    }
}

fn check_sizes(sizes_m: &[f64]) -> Result<(), VizError> {
    match sizes_m.iter().find(|s| !s.is_finite() || **s < 0.0) {
        Some(bad) => Err(VizError::InvalidMesh {
            reason: format!("primitive size {bad} m must be finite and non-negative"),
        }),
        None => Ok(()),
    }
}

/// A point of a surface-of-revolution profile: radius and height, and the outward normal's
/// radial and z components.
#[derive(Clone, Copy)]
struct ProfilePoint {
    radius_m: f64,
    z_m: f64,
    normal_radial: f64,
    normal_z: f64,
}

impl ProfilePoint {
    fn new(radius_m: f64, z_m: f64, normal_radial: f64, normal_z: f64) -> Self {
        Self {
            radius_m,
            z_m,
            normal_radial,
            normal_z,
        }
    }
}

/// Revolves a profile (listed from top to bottom) around the z axis.
fn lathe(profile: &[ProfilePoint], segments: u32) -> Result<Mesh, VizError> {
    let segments = segments.max(3);
    let ring = segments + 1; // the seam is duplicated so each ring closes on itself
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for p in profile {
        for j in 0..ring {
            let (s, c) = (TAU * f64::from(j) / f64::from(segments)).sin_cos();
            positions.push([
                to_f32(p.radius_m * c),
                to_f32(p.radius_m * s),
                to_f32(p.z_m),
            ]);
            normals.push([
                to_f32(p.normal_radial * c),
                to_f32(p.normal_radial * s),
                to_f32(p.normal_z),
            ]);
        }
    }
    let rows = u32::try_from(profile.len()).map_err(|_| VizError::InvalidMesh {
        reason: "profile too long".to_owned(),
    })?;
    let mut indices = Vec::new();
    for i in 0..rows.saturating_sub(1) {
        for j in 0..segments {
            let a = i * ring + j;
            let b = a + ring;
            let (c, d) = (b + 1, a + 1);
            indices.extend([a, b, c, a, c, d]);
        }
    }
    Mesh::new(positions, normals, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all_primitives() -> Vec<(&'static str, Mesh)> {
        vec![
            (
                "box",
                Mesh::cuboid(&Vector3::new(0.1, 0.2, 0.3)).unwrap_or_else(|e| fail(&e)),
            ),
            (
                "cylinder",
                Mesh::cylinder(0.05, 0.4, 12).unwrap_or_else(|e| fail(&e)),
            ),
            (
                "sphere",
                Mesh::sphere(0.1, 16, 8).unwrap_or_else(|e| fail(&e)),
            ),
            (
                "capsule",
                Mesh::capsule(0.05, 0.3, 16, 8).unwrap_or_else(|e| fail(&e)),
            ),
        ]
    }

    #[allow(clippy::panic, reason = "test helper")]
    fn fail(e: &VizError) -> Mesh {
        panic!("primitive failed: {e}")
    }

    fn v(p: [f32; 3]) -> Vector3<f64> {
        Vector3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))
    }

    #[test]
    fn normals_are_unit_length() {
        for (name, mesh) in all_primitives() {
            for n in mesh.normals_in_mesh() {
                assert!((v(*n).norm() - 1.0).abs() < 1e-5, "{name}: normal {n:?}");
            }
        }
    }

    #[test]
    fn triangles_wind_counter_clockwise_seen_from_their_normals() {
        for (name, mesh) in all_primitives() {
            for tri in mesh.indices().chunks(3) {
                let [a, b, c] = [0, 1, 2].map(|k| tri[k] as usize);
                let p = mesh.positions_in_mesh_m();
                let face = (v(p[b]) - v(p[a])).cross(&(v(p[c]) - v(p[a])));
                if face.norm() < 1e-9 {
                    continue; // degenerate triangle at a pole
                }
                let n = mesh.normals_in_mesh();
                let mean = v(n[a]) + v(n[b]) + v(n[c]);
                assert!(
                    face.dot(&mean) > 0.0,
                    "{name}: triangle {tri:?} winds inwards"
                );
            }
        }
    }

    #[test]
    fn primitives_have_the_requested_extent() {
        let extent = |m: &Mesh, axis: usize| {
            m.positions_in_mesh_m()
                .iter()
                .map(|p| f64::from(p[axis]))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let cuboid = Mesh::cuboid(&Vector3::new(0.1, 0.2, 0.3)).unwrap_or_else(|e| fail(&e));
        assert!((extent(&cuboid, 0) - 0.1).abs() < 1e-6);
        assert!((extent(&cuboid, 1) - 0.2).abs() < 1e-6);
        assert!((extent(&cuboid, 2) - 0.3).abs() < 1e-6);
        let capsule = Mesh::capsule(0.05, 0.3, 16, 8).unwrap_or_else(|e| fail(&e));
        assert!((extent(&capsule, 2) - 0.2).abs() < 1e-6);
        assert!((extent(&capsule, 0) - 0.05).abs() < 1e-6);
        let cylinder = Mesh::cylinder(0.05, 0.4, 12).unwrap_or_else(|e| fail(&e));
        assert!((extent(&cylinder, 2) - 0.2).abs() < 1e-6);
    }

    #[test]
    fn invalid_meshes_are_rejected() {
        assert!(Mesh::new(vec![[0.0; 3]; 3], vec![[0.0, 0.0, 1.0]; 3], vec![0, 1, 3]).is_err());
        assert!(Mesh::new(vec![[0.0; 3]; 3], vec![[0.0, 0.0, 1.0]; 2], vec![0, 1, 2]).is_err());
        assert!(Mesh::new(vec![[f32::NAN; 3]; 3], vec![[0.0; 3]; 3], vec![0, 1, 2]).is_err());
        assert!(Mesh::cylinder(-1.0, 1.0, 8).is_err());
        assert!(Mesh::sphere(f64::INFINITY, 8, 8).is_err());
    }

    #[test]
    fn triangle_soup_gets_flat_normals() {
        let soup = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let mesh = Mesh::from_triangle_soup(&soup).unwrap_or_else(|e| fail(&e));
        assert_eq!(mesh.normals_in_mesh(), &[[0.0, 0.0, 1.0]; 3]);
        assert_ne!(
            mesh.id(),
            Mesh::from_triangle_soup(&soup)
                .unwrap_or_else(|e| fail(&e))
                .id()
        );
    }
}
