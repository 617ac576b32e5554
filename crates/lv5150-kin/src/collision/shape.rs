//! Collision shapes: primitives and convex hulls, their parry form, and the points of a
//! collision mesh reduced to a bounded hull.

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

use crate::error::ModelError;

/// A collision shape, in its own frame. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Shape {
    /// A box centred on the origin.
    Cuboid {
        /// Half the size along x, y, z (m).
        half_extents: Vector3<f64>,
    },
    /// A cylinder along z, centred on the origin (as in URDF).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A capsule along z, centred on the origin: `length` between the centres of its caps.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Distance between the cap centres (m).
        length: f64,
    },
    /// The convex hull of points (a mesh is checked as its hull).
    ConvexHull {
        /// The points (m).
        points: Vec<Point3<f64>>,
    },
}

impl Shape {
    pub(super) fn to_parry(&self, what: &str) -> Result<SharedShape, ModelError> {
        let bad = |reason: String| ModelError::InvalidCollisionShape {
            body: what.to_string(),
            reason,
        };
        let positive = |name: &str, v: f64| {
            // At least a nanometre: below, halving a size can round it to zero.
            if v.is_finite() && (1e-9..=crate::arm::MAX_LENGTH).contains(&v) {
                Ok(v)
            } else {
                Err(bad(format!(
                    "{name} must be a finite length from 1e-9 to {:e} m, got {v:e}",
                    crate::arm::MAX_LENGTH
                )))
            }
        };
        Ok(match self {
            Shape::Cuboid { half_extents: h } => SharedShape::cuboid(
                positive("half_extents.x", h.x)?,
                positive("half_extents.y", h.y)?,
                positive("half_extents.z", h.z)?,
            ),
            Shape::Cylinder { radius, length } => {
                positive("radius", *radius)?;
                positive("length", *length)?;
                // parry's cylinder runs along y; ours along z: rotate it once here.
                let turn = Pose::from_parts(
                    Vector::ZERO,
                    glamx::DRot3::from_rotation_x(std::f64::consts::FRAC_PI_2),
                );
                SharedShape::compound(vec![(turn, SharedShape::cylinder(0.5 * length, *radius))])
            }
            Shape::Sphere { radius } => SharedShape::ball(positive("radius", *radius)?),
            Shape::Capsule { radius, length } => {
                positive("radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0) {
                    return Err(bad(format!("length must be finite and >= 0, got {length}")));
                }
                SharedShape::capsule_z(0.5 * length, *radius)
            }
            Shape::ConvexHull { points } => {
                if points.len() < 4 || points.len() > 100_000 {
                    return Err(bad(format!(
                        "a convex hull needs 4 to 100000 points, got {}",
                        points.len()
                    )));
                }
                if let Some(p) = points
                    .iter()
                    .find(|p| !p.coords.iter().all(|v| v.is_finite() && v.abs() <= 1e3))
                {
                    return Err(bad(format!("point {p} is not finite or too large")));
                }
                if !spans_volume(points) {
                    return Err(bad("the points span no volume (flat or coincident)".into()));
                }
                let pts: Vec<Vector> = hull_support_points(points)
                    .iter()
                    .map(|p| Vector::new(p.x, p.y, p.z))
                    .collect();
                SharedShape::convex_hull(&pts)
                    .ok_or_else(|| bad("the points span no volume (flat or coincident)".into()))?
            }
        })
    }
}

/// The parry hulls of a model's convex-hull shapes by their points: shapes with the same
/// points (a mesh file named by several links or collision elements) share one hull, made
/// once (a model of 512 references to one file made 512 hulls).
#[derive(Default)]
pub(super) struct HullCache<'a> {
    by_hash: std::collections::HashMap<u64, Vec<Hull<'a>>>,
}

/// A hull made, with the points it was made from.
type Hull<'a> = (&'a [Point3<f64>], SharedShape);

impl<'a> HullCache<'a> {
    /// The parry form of `shape`: for a convex hull, the one made for the same points before
    /// (an `Arc` of it), else made now and kept.
    pub(super) fn parry(
        &mut self,
        shape: &'a Shape,
        what: &str,
    ) -> Result<SharedShape, ModelError> {
        let Shape::ConvexHull { points } = shape else {
            return shape.to_parry(what);
        };
        let hash = {
            use std::hash::{Hash as _, Hasher as _};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            for p in points {
                p.coords.iter().for_each(|c| c.to_bits().hash(&mut h));
            }
            h.finish()
        };
        let same = self.by_hash.entry(hash).or_default();
        if let Some((_, hull)) = same.iter().find(|(p, _)| *p == points.as_slice()) {
            return Ok(hull.clone());
        }
        let hull = shape.to_parry(what)?;
        same.push((points.as_slice(), hull.clone()));
        Ok(hull)
    }
}

/// Above this many points a hull is computed from its support points in
/// [`HULL_DIRECTIONS`] directions: quickhull's memory grows with the square of the points on
/// a circle (a cone's or a cylinder's rim), 1.2 GB for 4,000 of them.
pub const HULL_POINT_BUDGET: usize = 1000;
/// Directions (a Fibonacci sphere) whose support points stand for a large point set: the
/// hull of those lies inside the true hull by at most 0.2 % of its size.
pub const HULL_DIRECTIONS: usize = 384;

/// The points a hull is computed from: all of them up to [`HULL_POINT_BUDGET`], else the
/// extreme point in each of [`HULL_DIRECTIONS`] directions (each once), which are vertices of
/// the hull.
#[must_use]
pub fn hull_support_points(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    if points.len() <= HULL_POINT_BUDGET {
        return points.to_vec();
    }
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut chosen: Vec<usize> = (0..HULL_DIRECTIONS)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / HULL_DIRECTIONS as f64;
            let r = (1.0 - z * z).sqrt();
            let (s, c) = (golden * k as f64).sin_cos();
            let d = Vector3::new(r * c, r * s, z);
            let mut best = (f64::NEG_INFINITY, 0);
            for (i, p) in points.iter().enumerate() {
                let v = p.coords.dot(&d);
                if v > best.0 {
                    best = (v, i);
                }
            }
            best.1
        })
        .collect();
    chosen.sort_unstable();
    chosen.dedup();
    chosen.into_iter().map(|i| points[i]).collect()
}

/// Whether points span a volume: the largest tetrahedron found greedily (farthest point,
/// farthest from that line, farthest from that plane) is not flat.
fn spans_volume(points: &[Point3<f64>]) -> bool {
    let p0 = points[0];
    let far = |key: &dyn Fn(&Point3<f64>) -> f64| {
        points
            .iter()
            .copied()
            .max_by(|a, b| key(a).total_cmp(&key(b)))
            .unwrap_or(p0)
    };
    let p1 = far(&|p| (p - p0).norm());
    let size = (p1 - p0).norm();
    if size <= 1e-9 {
        return false;
    }
    let axis = (p1 - p0) / size;
    let off_line = |p: &Point3<f64>| (p - p0).cross(&axis).norm();
    let p2 = far(&off_line);
    let normal = (p1 - p0).cross(&(p2 - p0));
    let n = normal.norm();
    if n <= 1e-9 * size * size {
        return false;
    }
    let normal = normal / n;
    let p3 = far(&|p| (p - p0).dot(&normal).abs());
    (p3 - p0).dot(&normal).abs() > 1e-9 * size
}

/// The vertices of a collision mesh (STL, Collada or OBJ, read by [`crate::mesh_file`]),
/// scaled, each once, with the file's size and triangle count bounded and every vertex
/// checked.
///
/// # Errors
/// [`ModelError::InvalidCollisionShape`] naming the body and the file for a file that is
/// missing, too large, not a mesh, or has vertices that are not finite or too large.
pub fn stl_points(
    body: &str,
    path: &std::path::Path,
    scale: &Vector3<f64>,
) -> Result<Vec<Point3<f64>>, ModelError> {
    crate::mesh_file::mesh_points(path, scale).map_err(|e| ModelError::InvalidCollisionShape {
        body: body.to_string(),
        reason: match e {
            ModelError::MeshFile { file, reason } => format!("{file}: {reason}"),
            other => other.to_string(),
        },
    })
}
