//! The collision model of a URDF arm.

use nalgebra::Point3;

use super::{CollisionModel, LinkShape, Shape, hull_support_points, stl_points};
use crate::error::ModelError;

impl CollisionModel {
    /// The collision model of a URDF arm: every link's collision elements on the DH frame it
    /// rides on (fingers at their closed position), boxes, cylinders, spheres and capsules as
    /// they are, STL meshes as their convex hulls; the table at the root's `z = 0` when
    /// `table` is true.
    ///
    /// ```
    /// use lv5150_kin::{CollisionModel, urdf};
    ///
    /// // The Lab-Volt's URDF (boxes and cylinders), a copy shipped with the crate.
    /// let xml = include_str!("../../data/lv5150.urdf");
    /// let model = urdf::load_urdf_str(xml, &urdf::UrdfOptions::default())?;
    /// let collision = CollisionModel::from_urdf(&model, true)?;
    /// let arm = model.arm.with_collision(collision);
    /// let report = arm.collision().unwrap().check(&arm, &arm.home());
    /// assert!(!report.is_colliding(), "{report:?}");
    /// # Ok::<(), lv5150_kin::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// [`ModelError::InvalidCollisionShape`] for a shape that cannot be used, or a collision
    /// mesh that the loader could not resolve (naming the link and the reference).
    pub fn from_urdf(
        model: &crate::urdf::UrdfModel,
        table: bool,
    ) -> Result<CollisionModel, ModelError> {
        use crate::urdf::Geometry;
        if let Some(m) = model.missing_meshes.iter().find(|m| m.collision) {
            return Err(ModelError::InvalidCollisionShape {
                body: m.link.clone(),
                reason: format!("collision mesh {:?} is {}", m.reference, m.reason),
            });
        }
        let mut shapes = Vec::new();
        // Each mesh file is read and reduced once, however many links name it.
        let mut hulls: std::collections::HashMap<(&std::path::Path, [u64; 3]), Vec<Point3<f64>>> =
            std::collections::HashMap::new();
        for link in &model.links {
            for c in &link.collisions {
                let shape = match &c.geometry {
                    Geometry::Box { size } => Shape::Cuboid {
                        half_extents: size * 0.5,
                    },
                    Geometry::Cylinder { radius, length } => Shape::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    Geometry::Capsule { radius, length } => Shape::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
                    Geometry::Mesh { path, scale, .. } => {
                        let key = (
                            path.as_path(),
                            [scale.x, scale.y, scale.z].map(f64::to_bits),
                        );
                        let points = if let Some(p) = hulls.get(&key) {
                            p.clone()
                        } else {
                            let p = hull_support_points(&stl_points(&link.name, path, scale)?);
                            hulls.insert(key, p.clone());
                            p
                        };
                        Shape::ConvexHull { points }
                    }
                };
                shapes.push(LinkShape {
                    link: link.name.clone(),
                    frame: link.dh_frame,
                    frame_from_shape: link.dh_frame_from_link * c.link_from_geometry,
                    shape,
                });
            }
        }
        CollisionModel::new(&model.arm, &shapes, table)
    }
}
