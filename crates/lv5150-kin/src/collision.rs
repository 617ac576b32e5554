//! Collision checking with parry3d: the arm's links against each other, the table the base
//! stands on, and obstacles a user adds.
//!
//! A [`CollisionModel`] holds each link's shapes on the DH frame the link rides on, the pairs
//! worth checking (not adjacent, not always or never touching within the joint limits —
//! found once by sampling, overridable), the table as a half-space at the base plane, named
//! obstacles, and a safety margin. [`CollisionModel::check`] poses it with the arm's link
//! frames. Attach a model to an [`Arm`] with [`Arm::with_collision`] and IK then rejects
//! solutions that collide.

use std::sync::Arc;

use nalgebra::{Isometry3, IsometryMatrix3, Point3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;
use serde::{Deserialize, Serialize};

use crate::{Arm, Joints, ModelError};

/// A collision shape, in its own frame. Lengths in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    fn to_parry(&self, what: &str) -> Result<SharedShape, ModelError> {
        let bad = |reason: String| ModelError::InvalidCollisionShape {
            body: what.to_string(),
            reason,
        };
        let positive = |name: &str, v: f64| {
            // At least a nanometre: below, halving a size can round it to zero.
            if v.is_finite() && (1e-9..=crate::MAX_LENGTH).contains(&v) {
                Ok(v)
            } else {
                Err(bad(format!(
                    "{name} must be a finite length from 1e-9 to {:e} m, got {v:e}",
                    crate::MAX_LENGTH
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

/// One shape of a link, on the DH frame the link rides on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    /// A unique name, used in reports.
    pub name: String,
    /// `root_from_shape`.
    pub root_from_shape: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// A pair of things that collide (distance at or below the margin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CollidingPair {
    /// First body: a link name.
    pub a: String,
    /// Second body: a link name, `table`, or an obstacle's name.
    pub b: String,
    /// Their distance (m); 0 when they touch or overlap.
    pub distance: f64,
}

/// The result of [`CollisionModel::check`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

/// A pair waiting for its exact distance in [`CollisionModel::check`].
#[derive(Debug, Clone, Copy)]
enum Pending {
    Link(usize, usize),
    Table(usize),
    Obstacle(usize, usize),
}

/// The one place where nalgebra poses become parry's (glam) poses.
fn to_pose(m: &IsometryMatrix3<f64>) -> Pose {
    let iso = Isometry3::from_parts(
        m.translation,
        UnitQuaternion::from_rotation_matrix(&m.rotation),
    );
    Pose::from(iso)
}

fn iso_to_pose(m: &Isometry3<f64>) -> Pose {
    Pose::from(*m)
}

/// How many configurations the pair search samples, and the distance above which a pair
/// that never came closer is taken as never touching.
const PAIR_SAMPLES: usize = 4000;
/// Largest number of collision shapes in a model: the pair search checks the shapes of two
/// links against each other in every sample.
pub const MAX_SHAPES: usize = 512;
const NEVER_TOUCH_M: f64 = 0.01;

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
        let pairs = model.find_pairs(arm);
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
            let shape = s.shape.to_parry(&s.link)?;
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

    /// Samples the joint limits (a fixed seed, so the result is reproducible) and keeps the
    /// pairs that touch in some samples but not all, and come within 1 cm at least once.
    fn find_pairs(&self, arm: &Arm) -> PairSet {
        let n = self.bodies.len();
        let candidates: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| self.bodies[i].frame.abs_diff(self.bodies[j].frame) > 1)
            .collect();
        let mut min_link = vec![f64::INFINITY; candidates.len()];
        let mut hits_link = vec![0usize; candidates.len()];
        let mut min_table = vec![f64::INFINITY; n];
        let mut hits_table = vec![0usize; n];
        let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
        let mut state: u64 = 0x1234_5678_9abc_def0;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..PAIR_SAMPLES {
            let q = Joints::from_fn(|i, _| {
                let (l, h) = (
                    lo[i].max(-std::f64::consts::PI),
                    hi[i].min(std::f64::consts::PI),
                );
                l + (h - l) * next()
            });
            let poses = Self::poses(arm, &q);
            let frames = arm.link_frames_m(&q);
            for (k, &(i, j)) in candidates.iter().enumerate() {
                // Bounding spheres first: farther apart than "never touching", the exact
                // distance cannot change what is kept.
                let (bi, bj) = (&self.bodies[i], &self.bodies[j]);
                let ci = frames[bi.frame] * Point3::from(bi.sphere_center);
                let cj = frames[bj.frame] * Point3::from(bj.sphere_center);
                let bound = (ci - cj).norm() - bi.sphere_radius - bj.sphere_radius;
                if bound > NEVER_TOUCH_M {
                    min_link[k] = min_link[k].min(bound);
                    continue;
                }
                let d = self.body_distance(
                    (i, &poses[bi.frame], &frames[bi.frame]),
                    (j, &poses[bj.frame], &frames[bj.frame]),
                );
                min_link[k] = min_link[k].min(d);
                if d <= 0.0 {
                    hits_link[k] += 1;
                }
            }
            if let Some(t) = &self.table {
                for i in 0..n {
                    let d = self.fixed_distance(i, &poses[self.bodies[i].frame], t);
                    min_table[i] = min_table[i].min(d);
                    if d <= 0.0 {
                        hits_table[i] += 1;
                    }
                }
            }
        }
        let keep = |min: f64, hits: usize| hits < PAIR_SAMPLES && min <= NEVER_TOUCH_M;
        PairSet {
            links: candidates
                .iter()
                .enumerate()
                .filter(|&(k, _)| keep(min_link[k], hits_link[k]))
                .map(|(_, &p)| p)
                .collect(),
            table: if self.table.is_some() {
                (0..n)
                    .filter(|&i| keep(min_table[i], hits_table[i]))
                    .collect()
            } else {
                Vec::new()
            },
        }
    }

    fn poses(arm: &Arm, q: &Joints) -> [Pose; 7] {
        let frames = arm.link_frames_m(q);
        std::array::from_fn(|i| to_pose(&frames[i]))
    }

    /// Distance between two links (m), each given as (index, frame pose for parry, frame):
    /// part pairs whose bounding spheres are farther apart than the best so far are skipped.
    fn body_distance(
        &self,
        (i, pi, fi): (usize, &Pose, &IsometryMatrix3<f64>),
        (j, pj, fj): (usize, &Pose, &IsometryMatrix3<f64>),
    ) -> f64 {
        let (bi, bj) = (&self.bodies[i], &self.bodies[j]);
        let exact = |(oi, si): &(Pose, SharedShape), (oj, sj): &(Pose, SharedShape)| {
            query::distance(&(*pi * *oi), si.as_ref(), &(*pj * *oj), sj.as_ref())
                .map_or(f64::INFINITY, |d| d.distance)
        };
        if bi.parts.len() == 1 && bj.parts.len() == 1 {
            return exact(&bi.parts[0], &bj.parts[0]);
        }
        // Several parts: the world centres of the second link's spheres once, then every
        // pair whose spheres could be nearer than the best so far.
        let centres: Vec<Point3<f64>> = bj
            .part_spheres
            .iter()
            .map(|(c, _)| fj * Point3::from(*c))
            .collect();
        let mut best = f64::INFINITY;
        for (part_i, (c, r)) in bi.parts.iter().zip(&bi.part_spheres) {
            let ci = fi * Point3::from(*c);
            for ((part_j, (_, rj)), cj) in bj.parts.iter().zip(&bj.part_spheres).zip(&centres) {
                if (ci - cj).norm() - r - rj < best {
                    best = best.min(exact(part_i, part_j));
                }
            }
        }
        best
    }

    fn fixed_distance(&self, i: usize, pi: &Pose, f: &Fixed) -> f64 {
        let mut best = f64::INFINITY;
        for (oi, si) in &self.bodies[i].parts {
            let wi = *pi * *oi;
            if let Ok(d) = query::distance(&wi, si.as_ref(), &f.pose, f.shape.as_ref()) {
                best = best.min(d.distance);
            }
        }
        best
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

    /// Every checked pair at or below the margin, and the smallest distance with its pair.
    #[must_use]
    pub fn check(&self, arm: &Arm, q: &Joints) -> CollisionReport {
        let mut report = CollisionReport {
            colliding: Vec::new(),
            min_distance: f64::INFINITY,
            closest: None,
        };
        self.visit(arm, q, false, &mut |a, b, d, min| {
            if d <= self.margin {
                report.colliding.push(CollidingPair {
                    a: a.to_string(),
                    b: b.to_string(),
                    distance: d,
                });
            }
            if min {
                report.min_distance = d;
                report.closest = Some((a.to_string(), b.to_string()));
            }
        });
        report
    }

    /// The smallest distance over all checked pairs (m): [`CollisionModel::check`] without
    /// the list of pairs.
    #[must_use]
    pub fn clearance(&self, arm: &Arm, q: &Joints) -> f64 {
        let mut best = f64::INFINITY;
        self.visit(arm, q, false, &mut |_, _, d, _| best = best.min(d));
        best
    }

    /// Whether any checked pair is at or below the margin; stops at the first one.
    #[must_use]
    pub fn collides(&self, arm: &Arm, q: &Joints) -> bool {
        let mut hit = false;
        self.visit(arm, q, true, &mut |_, _, d, _| hit |= d <= self.margin);
        hit
    }

    /// Calls `f(a, b, distance, is_new_minimum)` for every pair that may be at or below the
    /// margin or below the smallest distance so far; pairs whose bounding spheres are farther
    /// apart than both are skipped (their exact distance cannot matter).
    fn visit(
        &self,
        arm: &Arm,
        q: &Joints,
        stop_at_hit: bool,
        f: &mut dyn FnMut(&str, &str, f64, bool),
    ) {
        let frames = arm.link_frames_m(q);
        let centre = |b: &Body| frames[b.frame] * Point3::from(b.sphere_center);
        // Every pair with a lower bound from the bounding spheres, nearest first: once a
        // bound exceeds both the margin and the best distance so far, nothing after it can
        // matter, so most pairs never reach the exact (GJK) distance.
        let centres: Vec<Point3<f64>> = self.bodies.iter().map(centre).collect();
        let mut pending: Vec<(f64, Pending)> = Vec::with_capacity(
            self.pairs.links.len()
                + self.pairs.table.len()
                + self.obstacles.len() * self.bodies.len(),
        );
        for &(i, j) in &self.pairs.links {
            let lb = (centres[i] - centres[j]).norm()
                - self.bodies[i].sphere_radius
                - self.bodies[j].sphere_radius;
            pending.push((lb, Pending::Link(i, j)));
        }
        if self.table.is_some() {
            for &i in &self.pairs.table {
                pending.push((
                    centres[i].z - self.bodies[i].sphere_radius,
                    Pending::Table(i),
                ));
            }
        }
        for (k, o) in self.obstacles.iter().enumerate() {
            for (i, b) in self.bodies.iter().enumerate() {
                let lb = match o.sphere {
                    Some((c, r)) => (centres[i].coords - c).norm() - b.sphere_radius - r,
                    None => f64::NEG_INFINITY,
                };
                pending.push((lb, Pending::Obstacle(k, i)));
            }
        }
        pending.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut poses: [Option<Pose>; 7] = [None; 7];
        let mut pose_of =
            |i: usize| -> Pose { *poses[i].get_or_insert_with(|| to_pose(&frames[i])) };
        let mut best = f64::INFINITY;
        for (lb, pair) in pending {
            if lb > self.margin && lb >= best {
                break;
            }
            let (a, b, d) = match pair {
                Pending::Link(i, j) => {
                    let (fi, fj) = (self.bodies[i].frame, self.bodies[j].frame);
                    let (pi, pj) = (pose_of(fi), pose_of(fj));
                    let d = self.body_distance((i, &pi, &frames[fi]), (j, &pj, &frames[fj]));
                    (
                        self.bodies[i].name.as_str(),
                        self.bodies[j].name.as_str(),
                        d,
                    )
                }
                Pending::Table(i) => {
                    let Some(t) = &self.table else { continue };
                    let p = pose_of(self.bodies[i].frame);
                    (
                        self.bodies[i].name.as_str(),
                        t.name.as_str(),
                        self.fixed_distance(i, &p, t),
                    )
                }
                Pending::Obstacle(k, i) => {
                    let o = &self.obstacles[k];
                    let p = pose_of(self.bodies[i].frame);
                    (
                        self.bodies[i].name.as_str(),
                        o.name.as_str(),
                        self.fixed_distance(i, &p, o),
                    )
                }
            };
            let new_min = d < best;
            if new_min {
                best = d;
            }
            f(a, b, d, new_min);
            if d <= self.margin && stop_at_hit {
                return;
            }
        }
    }
}

pub use crate::mesh_file::{MAX_MESH_BYTES, MAX_MESH_TRIANGLES};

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

impl CollisionModel {
    /// The collision model of a URDF arm: every link's collision elements on the DH frame it
    /// rides on (fingers at their closed position), boxes, cylinders, spheres and capsules as
    /// they are, STL meshes as their convex hulls; the table at the root's `z = 0` when
    /// `table` is true.
    ///
    /// ```
    /// use lv5150_kin::{CollisionModel, urdf};
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/lv5150/lv5150.urdf");
    /// let model = urdf::load_urdf(path, &urdf::UrdfOptions::default())?;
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
