//! Collision checking with parry3d: the arm's links against each other, the table the base
//! stands on, and obstacles a user adds.
//!
//! A [`CollisionModel`] holds each link's shapes on the DH frame the link rides on, the pairs
//! worth checking (not adjacent, not always or never touching within the joint limits —
//! found once by sampling, overridable), the table as a half-space at the base plane, named
//! obstacles, and a safety margin. [`CollisionModel::check`] poses it with the arm's link
//! frames. Attach a model to an [`Arm`] with [`Arm::with_collision`] and IK then rejects
//! solutions that collide.

mod checks;
mod pairs;
mod shape;
#[cfg(test)]
mod tests;
#[cfg(feature = "urdf")]
mod urdf;

use std::sync::Arc;

use nalgebra::{Isometry3, IsometryMatrix3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

use crate::arm::Arm;
use crate::error::ModelError;
use crate::vocabulary::CollidingPair;

pub use shape::{HULL_DIRECTIONS, HULL_POINT_BUDGET, Shape, hull_support_points, stl_points};

/// One shape of a link, on the DH frame the link rides on.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LinkShape {
    /// The link's name (all shapes of a link share it; pairs are between links).
    pub link: String,
    /// The frame the link rides on: 0 the base, 1–5 DH frames 1–5 (turntable … gripper),
    /// 6 the tool frame.
    pub frame: usize,
    /// `frame_from_shape`.
    pub frame_from_shape: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// A named obstacle, fixed in the root frame.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Obstacle {
    /// A unique name, used in reports.
    pub name: String,
    /// `root_from_shape`.
    pub root_from_shape: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// The result of [`CollisionModel::check`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CollisionReport {
    /// Every pair at or below the margin.
    pub colliding: Vec<CollidingPair>,
    /// The smallest distance over all checked pairs (m), `+inf` when nothing is checked.
    pub min_distance: f64,
    /// The pair attaining it.
    pub closest: Option<(String, String)>,
}

impl CollisionReport {
    /// Whether anything collides.
    #[must_use]
    pub fn is_colliding(&self) -> bool {
        !self.colliding.is_empty()
    }
}

#[derive(Debug, Clone)]
struct Body {
    name: String,
    frame: usize,
    /// Shapes with `frame_from_shape` (parry pose) and the bounding sphere in the frame.
    parts: Vec<(Pose, SharedShape)>,
    /// Each part's bounding sphere in the frame (centre, radius), to skip part pairs.
    part_spheres: Vec<(Vector3<f64>, f64)>,
    sphere_center: Vector3<f64>,
    sphere_radius: f64,
}

#[derive(Debug, Clone)]
struct Fixed {
    name: String,
    pose: Pose,
    shape: SharedShape,
    /// Bounding sphere in the root frame; `None` for the table (a half-space).
    sphere: Option<(Vector3<f64>, f64)>,
}

/// Which body pairs are checked. Indices into the model's links (in the order given) and,
/// for environment pairs, into [`CollisionModel::environment_names`].
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PairSet {
    /// Link–link pairs `(i, j)`, `i < j`.
    pub links: Vec<(usize, usize)>,
    /// Links checked against the table.
    pub table: Vec<usize>,
}

/// Collision geometry of an arm and its environment. See the module documentation.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    bodies: Vec<Body>,
    pairs: PairSet,
    table: Option<Fixed>,
    obstacles: Vec<Fixed>,
    margin: f64,
    /// What the model was built from, to serialise it (see [`CollisionSpec`]).
    spec: CollisionSpec,
}

/// A collision model as plain data: what [`CollisionModel::from_spec`] rebuilds it from
/// (without sampling again), and what serialises with an arm (the Python bindings pickle it).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CollisionSpec {
    /// The link shapes.
    pub shapes: Vec<LinkShape>,
    /// Whether the table is part of the environment.
    pub table: bool,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The safety margin (m).
    pub margin: f64,
    /// The pairs that are checked.
    pub pairs: PairSet,
}

/// The table the base stands on: the half-space below the root's `z = 0`.
fn table_fixed() -> Fixed {
    Fixed {
        name: "table".into(),
        pose: Pose::IDENTITY,
        shape: SharedShape::halfspace(Vector::Z),
        sphere: None,
    }
}

/// Largest number of collision shapes in a model: the pair search checks the shapes of two
/// links against each other in every sample.
pub const MAX_SHAPES: usize = 512;

/// The one place where nalgebra poses become parry's (glam) poses.
pub(crate) fn to_pose(m: &IsometryMatrix3<f64>) -> Pose {
    let iso = Isometry3::from_parts(
        m.translation,
        UnitQuaternion::from_rotation_matrix(&m.rotation),
    );
    Pose::from(iso)
}

pub(crate) fn iso_to_pose(m: &Isometry3<f64>) -> Pose {
    Pose::from(*m)
}

impl CollisionModel {
    /// A model from link shapes (grouped into links by name), with the table at the base
    /// plane (`z = 0` of the root frame) when `table` is true. The pairs to check are found by
    /// sampling `arm`'s joint limits: links on the same or adjacent frames are skipped, and so
    /// are pairs that touch in every sample or never come within 1 cm.
    ///
    /// # Errors
    /// [`ModelError::InvalidCollisionShape`] for a shape that is not finite, has a size that
    /// is not positive, or a frame index above 6.
    pub fn new(arm: &Arm, shapes: &[LinkShape], table: bool) -> Result<CollisionModel, ModelError> {
        let bodies = Self::bodies(shapes)?;
        let table = table.then(table_fixed);
        let mut model = CollisionModel {
            bodies,
            pairs: PairSet::default(),
            spec: CollisionSpec {
                shapes: shapes.to_vec(),
                table: table.is_some(),
                obstacles: Vec::new(),
                margin: 0.0,
                pairs: PairSet::default(),
            },
            table,
            obstacles: Vec::new(),
            margin: 0.0,
        };
        let pairs = model.find_pairs(arm)?;
        model.pairs = pairs.clone();
        model.spec.pairs = pairs;
        Ok(model)
    }

    /// The model as plain data.
    #[must_use]
    pub fn spec(&self) -> &CollisionSpec {
        &self.spec
    }

    /// Rebuilds a model from its plain data, with the stored pairs (no sampling).
    ///
    /// # Errors
    /// As [`CollisionModel::new`], [`CollisionModel::add_obstacle`],
    /// [`CollisionModel::with_margin`] and [`CollisionModel::set_pairs`].
    pub fn from_spec(spec: &CollisionSpec) -> Result<CollisionModel, ModelError> {
        let bodies = Self::bodies(&spec.shapes)?;
        let mut model = CollisionModel {
            bodies,
            pairs: PairSet::default(),
            table: spec.table.then(table_fixed),
            obstacles: Vec::new(),
            margin: 0.0,
            spec: CollisionSpec {
                shapes: spec.shapes.clone(),
                table: spec.table,
                obstacles: Vec::new(),
                margin: 0.0,
                pairs: PairSet::default(),
            },
        };
        model.set_pairs(spec.pairs.clone())?;
        for o in &spec.obstacles {
            model.add_obstacle(o)?;
        }
        model.with_margin(spec.margin)
    }

    /// Groups shapes into links by name, each with its parry shapes and bounding sphere.
    fn bodies(shapes: &[LinkShape]) -> Result<Vec<Body>, ModelError> {
        if shapes.len() > MAX_SHAPES {
            return Err(ModelError::InvalidCollisionShape {
                body: shapes[MAX_SHAPES].link.clone(),
                reason: format!(
                    "the model has {} collision shapes, more than the {MAX_SHAPES} accepted \
                     (merge small parts into primitives or one mesh per link)",
                    shapes.len()
                ),
            });
        }
        let mut bodies: Vec<Body> = Vec::new();
        let mut hulls = shape::HullCache::default();
        for s in shapes {
            if s.frame > 6 {
                return Err(ModelError::InvalidCollisionShape {
                    body: s.link.clone(),
                    reason: format!("frame {} is not 0 to 6", s.frame),
                });
            }
            crate::arm::check_rigid("collision shape", &s.frame_from_shape).map_err(|e| {
                ModelError::InvalidCollisionShape {
                    body: s.link.clone(),
                    reason: e.to_string(),
                }
            })?;
            let shape = hulls.parry(&s.shape, &s.link)?;
            let pose = iso_to_pose(&s.frame_from_shape);
            let local = shape.compute_bounding_sphere(&pose);
            let c = local.center();
            let part_center = Vector3::new(c.x, c.y, c.z);
            let part_radius = local.radius();
            match bodies.iter_mut().find(|b| b.name == s.link) {
                Some(b) if b.frame == s.frame => {
                    // Grow the body's sphere to hold this part.
                    let d = (part_center - b.sphere_center).norm();
                    if d + part_radius > b.sphere_radius {
                        let r = 0.5 * (d + part_radius + b.sphere_radius);
                        if d > 0.0 {
                            b.sphere_center +=
                                (part_center - b.sphere_center) * ((r - b.sphere_radius) / d);
                        }
                        b.sphere_radius = r;
                    }
                    b.parts.push((pose, shape));
                    b.part_spheres.push((part_center, part_radius));
                }
                Some(_) => {
                    return Err(ModelError::InvalidCollisionShape {
                        body: s.link.clone(),
                        reason: "shapes of one link must ride on one frame".into(),
                    });
                }
                None => bodies.push(Body {
                    name: s.link.clone(),
                    frame: s.frame,
                    parts: vec![(pose, shape)],
                    part_spheres: vec![(part_center, part_radius)],
                    sphere_center: part_center,
                    sphere_radius: part_radius,
                }),
            }
        }
        Ok(bodies)
    }

    /// The same model with a safety margin: a pair closer than `margin` (m) collides.
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] for a margin that is negative or not finite.
    pub fn with_margin(mut self, margin: f64) -> Result<CollisionModel, ModelError> {
        if !(margin.is_finite() && (0.0..=1.0).contains(&margin)) {
            return Err(ModelError::NotFinite {
                field: "collision margin".into(),
                value: margin,
                max: 1.0,
            });
        }
        self.margin = margin;
        self.spec.margin = margin;
        Ok(self)
    }

    /// The safety margin (m).
    #[must_use]
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// Replaces the pairs that are checked (for example to re-enable a pair the sampling
    /// dropped).
    ///
    /// # Errors
    /// [`ModelError::InvalidCollisionShape`] when an index is out of range.
    pub fn set_pairs(&mut self, pairs: PairSet) -> Result<(), ModelError> {
        let n = self.bodies.len();
        if let Some(&(i, j)) = pairs
            .links
            .iter()
            .find(|&&(i, j)| i >= n || j >= n || i == j)
        {
            return Err(ModelError::InvalidCollisionShape {
                body: format!("pair ({i}, {j})"),
                reason: format!("link indices must be distinct and below {n}"),
            });
        }
        if let Some(&i) = pairs.table.iter().find(|&&i| i >= n) {
            return Err(ModelError::InvalidCollisionShape {
                body: format!("table pair {i}"),
                reason: format!("link index must be below {n}"),
            });
        }
        self.spec.pairs = pairs.clone();
        self.pairs = pairs;
        Ok(())
    }

    /// The pairs that are checked.
    #[must_use]
    pub fn pairs(&self) -> &PairSet {
        &self.pairs
    }

    /// The link names, in index order.
    #[must_use]
    pub fn link_names(&self) -> Vec<&str> {
        self.bodies.iter().map(|b| b.name.as_str()).collect()
    }

    /// The names of the environment: `table` (when present) and the obstacles.
    #[must_use]
    pub fn environment_names(&self) -> Vec<&str> {
        self.table
            .iter()
            .chain(&self.obstacles)
            .map(|f| f.name.as_str())
            .collect()
    }

    /// Adds an obstacle, checked against every link; replaces one with the same name.
    ///
    /// # Errors
    /// [`ModelError::InvalidCollisionShape`] for a bad shape or pose, or the reserved name
    /// `table`.
    pub fn add_obstacle(&mut self, obstacle: &Obstacle) -> Result<(), ModelError> {
        if obstacle.name.trim().is_empty() {
            return Err(ModelError::InvalidCollisionShape {
                body: obstacle.name.clone(),
                reason: "an obstacle needs a name (this one is empty)".into(),
            });
        }
        if obstacle.name == "table" {
            return Err(ModelError::InvalidCollisionShape {
                body: obstacle.name.clone(),
                reason: "`table` is the name of the table plane; give the obstacle another".into(),
            });
        }
        crate::arm::check_rigid("obstacle", &obstacle.root_from_shape).map_err(|e| {
            ModelError::InvalidCollisionShape {
                body: obstacle.name.clone(),
                reason: e.to_string(),
            }
        })?;
        let shape = obstacle.shape.to_parry(&obstacle.name)?;
        let pose = iso_to_pose(&obstacle.root_from_shape);
        let s = shape.compute_bounding_sphere(&pose);
        let c = s.center();
        let fixed = Fixed {
            name: obstacle.name.clone(),
            pose,
            shape,
            sphere: Some((Vector3::new(c.x, c.y, c.z), s.radius())),
        };
        self.remove_obstacle(&obstacle.name);
        self.obstacles.push(fixed);
        self.spec.obstacles.push(obstacle.clone());
        Ok(())
    }

    /// Removes the obstacle named `name`; returns whether there was one.
    pub fn remove_obstacle(&mut self, name: &str) -> bool {
        let before = self.obstacles.len();
        self.obstacles.retain(|o| o.name != name);
        self.spec.obstacles.retain(|o| o.name != name);
        before != self.obstacles.len()
    }
}

impl Arm {
    /// The same arm with a collision model attached: [`Arm::ik`] then rejects colliding
    /// solutions (status [`crate::CandidateStatus::Collision`]) unless the call turns the
    /// check off ([`crate::IkOptions`]).
    #[must_use]
    pub fn with_collision(&self, model: CollisionModel) -> Arm {
        let mut arm = self.clone();
        arm.collision = Some(Arc::new(model));
        arm
    }

    /// The same arm without a collision model.
    #[must_use]
    pub fn without_collision(&self) -> Arm {
        let mut arm = self.clone();
        arm.collision = None;
        arm
    }

    /// The attached collision model, if any.
    #[must_use]
    pub fn collision(&self) -> Option<&CollisionModel> {
        self.collision.as_deref()
    }
}
