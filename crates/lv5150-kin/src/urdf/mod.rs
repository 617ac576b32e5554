//! Loading an arm of the family from URDF (with urdf-rs), and the links' geometry for the
//! viewer and the collision checks.
//!
//! [`Arm::from_urdf_file`] and [`Arm::from_urdf_str`] give the [`Arm`];
//! [`load_urdf`] and [`load_urdf_str`] give a [`UrdfModel`]: the arm, and for every URDF link
//! its visual and collision geometry, its materials, and the DH frame it rides on.
//!
//! The text is checked before urdf-rs parses it (size, nesting, no DTD, so no entity
//! expansion), and the parsed robot is validated for everything urdf-rs accepts silently:
//! joints naming missing links, cycles, links with two parents, revolute joints without
//! limits, NaN or huge numbers, zero axes, non-positive sizes, mesh paths leaving their roots.
//! The arm's chain (root to tool link) must have five revolute joints: a yaw axis, three
//! parallel pitch axes perpendicular to it, and a roll axis in the arm's plane perpendicular
//! to them; the family's DH parameters, joint offsets and directions, the mount and the tool
//! transform are derived from the joint origins and axes. A model that is not of the family
//! gets a [`ModelError`] naming the joint and the condition, never an approximation.

mod family;
mod inertial;
mod mesh;
mod scan;
mod select;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::Serialize;

use crate::{Arm, Joints, LinkFrames, MAX_JOINT_MAGNITUDE, MAX_LENGTH, ModelError};

pub use inertial::{Inertial, MAX_MASS, TRIANGLE_TOLERANCE, physical_problem, tensor};
pub use scan::{MAX_BYTES, MAX_DEPTH, MAX_ELEMENTS};

/// How to load a URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfOptions {
    /// The link whose frame is the tool frame. `None`: chosen by the rule of the module
    /// documentation (a link fixed to the fifth joint whose name says it is the tool point,
    /// else the deepest such link that is not a sensor frame).
    pub tool_link: Option<String>,
    /// The link whose frame poses are given in and the chain starts from. `None`: the
    /// URDF's root link. A link other than the root must hang from it by fixed joints only.
    pub base_link: Option<String>,
    /// Folders to look in for `package://NAME/...` meshes (each holding packages, or a
    /// package itself), after the URDF's folder and its parents.
    pub package_paths: Vec<PathBuf>,
    /// Also look in the folders of the `ROS_PACKAGE_PATH` environment variable.
    pub use_ros_package_path: bool,
    /// The folder relative mesh paths resolve against, for [`load_urdf_str`]; a file's own
    /// folder otherwise.
    pub base_dir: Option<PathBuf>,
    /// Largest deviation accepted from the family's structure: the sine of the angle
    /// between axes that must be parallel or perpendicular, and the offset (m) of the roll
    /// axis from the arm's plane. Default [`UrdfOptions::DEFAULT_TOLERANCE`]; a file within
    /// it loads as the nearest family member, its fit measured ([`Arm::urdf_fit`]) and its IK
    /// made exact to the file by refinement.
    pub tolerance: f64,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions {
            tool_link: None,
            base_link: None,
            package_paths: Vec::new(),
            use_ros_package_path: true,
            base_dir: None,
            tolerance: UrdfOptions::DEFAULT_TOLERANCE,
        }
    }
}

impl UrdfOptions {
    /// The default tolerance, 1e-3: a milliradian between axes (as a sine) and a millimetre
    /// of offset. CAD exports round angles to 4–6 digits (1.5708 is 3.7e-6 rad from π/2) and
    /// place frames to a few micrometres; a real misalignment of a degree (0.017) or a
    /// centimetre is refused as not of the family.
    pub const DEFAULT_TOLERANCE: f64 = 1e-3;
    /// The strict tolerance, 1e-9: only files whose geometry is of the family to rounding.
    pub const STRICT_TOLERANCE: f64 = 1e-9;

    /// The options with the base link named.
    #[must_use]
    pub fn with_base_link(mut self, link: impl Into<String>) -> Self {
        self.base_link = Some(link.into());
        self
    }

    /// The options with another tolerance (see [`UrdfOptions::tolerance`]).
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The options with the tool link named.
    #[must_use]
    pub fn with_tool_link(mut self, link: impl Into<String>) -> Self {
        self.tool_link = Some(link.into());
        self
    }

    /// The options with one more package search folder.
    #[must_use]
    pub fn with_package_path(mut self, path: impl Into<PathBuf>) -> Self {
        self.package_paths.push(path.into());
        self
    }

    /// The options with the folder relative mesh paths resolve against.
    #[must_use]
    pub fn with_base_dir(mut self, path: impl Into<PathBuf>) -> Self {
        self.base_dir = Some(path.into());
        self
    }
}

/// A URDF joint type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
    /// No motion.
    Fixed,
    /// Six degrees of freedom (kept as data, never moved).
    Floating,
    /// Motion in the plane perpendicular to the axis (kept as data, never moved).
    Planar,
    /// Rotation about a point (kept as data, never moved).
    Spherical,
}

impl JointKind {
    /// Whether the joint moves with a single value (revolute, continuous, prismatic).
    #[must_use]
    pub fn is_single_dof(self) -> bool {
        matches!(
            self,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        )
    }

    /// The URDF name of the type.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
            JointKind::Floating => "floating",
            JointKind::Planar => "planar",
            JointKind::Spherical => "spherical",
        }
    }
}

/// A joint that follows another: `value = multiplier · value(joint) + offset`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mimic {
    /// Index of the joint followed, in [`UrdfModel::joints`].
    pub joint: usize,
    /// Factor.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// A URDF joint, validated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UrdfJoint {
    /// Its name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// Index of the parent link in [`UrdfModel::links`].
    pub parent: usize,
    /// Index of the child link in [`UrdfModel::links`].
    pub child: usize,
    /// `parent_link_from_joint`: the joint's `<origin>`.
    pub parent_from_joint: Isometry3<f64>,
    /// The unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower limit (rad or m); `-inf` for none.
    pub lower: f64,
    /// Upper limit (rad or m); `+inf` for none.
    pub upper: f64,
    /// Speed limit from `<limit velocity>` (rad/s or m/s); `+inf` or 0 when not given.
    pub velocity: f64,
    /// Acceleration limit from `<limit acceleration>` (URDF 1.2); `+inf` when not given.
    pub acceleration: f64,
    /// Torque (N·m) or force (N) limit from `<limit effort>`; 0 when not given.
    pub effort: f64,
    /// The joint it follows, if any (a gripper's second finger).
    pub mimic: Option<Mimic>,
    /// Which of the arm's five joints it is (0 to 4), if it is one.
    pub arm_joint: Option<usize>,
}

impl UrdfJoint {
    /// `parent_link_from_child_link` at joint value `value` (rad or m; ignored for joints
    /// that are not revolute, continuous or prismatic).
    #[must_use]
    pub fn parent_from_child(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => {
                self.parent_from_joint * UnitQuaternion::from_axis_angle(&self.axis, value)
            }
            JointKind::Prismatic => {
                self.parent_from_joint * Translation3::from(self.axis.into_inner() * value)
            }
            _ => self.parent_from_joint,
        }
    }
}

/// A shape, in metres.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// A box centred on its frame.
    Box {
        /// Edge lengths along x, y, z.
        size: Vector3<f64>,
    },
    /// A cylinder along z, centred on its frame.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// A capsule along z (a cylinder of `length` with hemispheres), centred on its frame.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylindrical part along z.
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file.
    Mesh {
        /// The file, resolved and canonical.
        path: PathBuf,
        /// The reference as written in the URDF.
        reference: String,
        /// Scale along x, y, z (> 0).
        scale: Vector3<f64>,
    },
}

/// A material: a name and a colour (and a texture file as written, unresolved).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// Its name (may be empty).
    pub name: String,
    /// Red, green, blue, alpha in 0..=1; from the robot's named materials when the visual
    /// gives only a name.
    pub rgba: Option<[f64; 4]>,
    /// The texture reference as written, if any.
    pub texture: Option<String>,
}

/// A visual element of a link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Visual {
    /// Its name, if any.
    pub name: Option<String>,
    /// `link_from_geometry`.
    pub link_from_geometry: Isometry3<f64>,
    /// The shape.
    pub geometry: Geometry,
    /// Its material, if any.
    pub material: Option<Material>,
}

/// A collision element of a link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Collision {
    /// Its name, if any.
    pub name: Option<String>,
    /// `link_from_geometry`.
    pub link_from_geometry: Isometry3<f64>,
    /// The shape.
    pub geometry: Geometry,
}

/// A URDF link, and where it sits on the arm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UrdfLink {
    /// Its name.
    pub name: String,
    /// Index of the joint whose child it is (`None` for the root).
    pub parent_joint: Option<usize>,
    /// The DH frame it rides on: 0 (the base, before the first joint) to 5 (after the roll).
    pub dh_frame: usize,
    /// `dh_frame_from_link`, with every joint in [`UrdfLink::moving_joints`] at zero: for a
    /// rigid link `root_from_link = frame(link_frames(q), dh_frame) * dh_frame_from_link`.
    pub dh_frame_from_link: Isometry3<f64>,
    /// The joints that are not arm joints between the DH frame and this link (a finger's
    /// prismatic joint); empty for a link rigid on its DH frame.
    pub moving_joints: Vec<usize>,
    /// Visual elements.
    pub visuals: Vec<Visual>,
    /// Collision elements.
    pub collisions: Vec<Collision>,
    /// Mass, centre of mass and inertia (massless for a link without `<inertial>`).
    pub inertial: Inertial,
}

/// A mesh reference that could not be resolved: the geometry is left out, the rest loads.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct MissingMesh {
    /// The link it belongs to.
    pub link: String,
    /// The reference as written in the URDF.
    pub reference: String,
    /// Whether it is a `<collision>` (else a `<visual>`).
    pub collision: bool,
    /// Why it is missing, a sentence for a person.
    pub reason: String,
}

/// An arm loaded from URDF, with every link's geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UrdfModel {
    /// The arm (its root frame is the base link's frame).
    pub arm: Arm,
    /// The robot's name.
    pub name: String,
    /// The file it was loaded from, if any.
    pub source: Option<PathBuf>,
    /// The links, parents before children; the root is `links[0]`.
    pub links: Vec<UrdfLink>,
    /// The joints.
    pub joints: Vec<UrdfJoint>,
    /// Indices in [`UrdfModel::joints`] of the arm's five joints, base to roll.
    pub arm_joints: [usize; 5],
    /// Index of the tool link.
    pub tool_link: usize,
    /// Index of the base link: poses are in its frame.
    pub base_link: usize,
    /// `base_from_root`: the URDF root link in the base link's frame (identity when the base
    /// link is the root).
    pub base_from_root: Isometry3<f64>,
    /// Driven joints below the arm's fifth joint, left out of the chain (a gripper's jaw or
    /// fingers; mimic joints are not listed, they follow these), indices in
    /// [`UrdfModel::joints`].
    pub gripper_joints: Vec<usize>,
    /// Other links the default tool-link rule could have picked as well (empty when the
    /// choice was clear, or the tool link was named): name one in
    /// [`UrdfOptions::tool_link`] to choose it.
    pub tool_link_alternatives: Vec<String>,
    /// Mesh references that could not be resolved, left out of the visuals and collisions.
    pub missing_meshes: Vec<MissingMesh>,
}

/// `root_from_frame` of DH frame `k` (0 base, 1–5 links, anything larger the tool).
#[must_use]
pub fn dh_frame(frames: &LinkFrames, k: usize) -> Isometry3<f64> {
    match k {
        0 => frames.base,
        1..=5 => frames.links[k - 1],
        _ => frames.tool,
    }
}

impl UrdfModel {
    /// Index of the link named `name`.
    #[must_use]
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint named `name`.
    #[must_use]
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The value of every joint (in [`UrdfModel::joints`] order): the arm's from `q`, the
    /// others from `others` by name (zero when not given), then mimic joints from the joints
    /// they follow. Names that are not joints are ignored.
    #[must_use]
    pub fn joint_values(&self, q: &Joints, others: &[(&str, f64)]) -> Vec<f64> {
        let mut v = vec![0.0; self.joints.len()];
        for (name, value) in others {
            if let Some(i) = self.joint_index(name) {
                v[i] = *value;
            }
        }
        for (k, &i) in self.arm_joints.iter().enumerate() {
            v[i] = q[k];
        }
        // Mimic joints, in as many passes as there are joints (chains of mimics).
        for _ in 0..self.joints.len() {
            let mut changed = false;
            for (i, j) in self.joints.iter().enumerate() {
                if let Some(m) = &j.mimic {
                    let value = m.multiplier * v[m.joint] + m.offset;
                    if value.to_bits() != v[i].to_bits() {
                        v[i] = value;
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        v
    }

    /// `base_from_link` of every link by the generic URDF chain: each joint's origin times
    /// its motion about (or along) its axis, composed from the root. The file's own FK, which
    /// the analytic model is checked against. `values` as from [`UrdfModel::joint_values`];
    /// missing values are zero.
    #[must_use]
    pub fn chain_fk(&self, values: &[f64]) -> Vec<Isometry3<f64>> {
        let mut out = vec![self.base_from_root; self.links.len()];
        for (i, link) in self.links.iter().enumerate() {
            if let Some(ji) = link.parent_joint {
                let j = &self.joints[ji];
                out[i] =
                    out[j.parent] * j.parent_from_child(values.get(ji).copied().unwrap_or(0.0));
            }
        }
        out
    }

    /// `base_from_link` of every link by the analytic model: rigid links from
    /// [`Arm::link_frames`] and [`UrdfLink::dh_frame_from_link`], moving ones (fingers) from
    /// their parent and their joint. `values` as from [`UrdfModel::joint_values`] (only the
    /// values of moving joints are read; the arm's come from `q`). For an arm the family
    /// fits only within the tolerance, the file's own chain ([`UrdfModel::chain_fk`]).
    #[must_use]
    pub fn world_from_links(&self, q: &Joints, values: &[f64]) -> Vec<Isometry3<f64>> {
        if self.arm.spec().chain.is_some() {
            let mut all = values.to_vec();
            all.resize(self.joints.len(), 0.0);
            for (k, &i) in self.arm_joints.iter().enumerate() {
                all[i] = q[k];
            }
            return self.chain_fk(&all);
        }
        let frames = self.arm.link_frames(q);
        let mut out = vec![Isometry3::identity(); self.links.len()];
        for (i, link) in self.links.iter().enumerate() {
            out[i] = match (link.moving_joints.is_empty(), link.parent_joint) {
                (false, Some(ji)) => {
                    let j = &self.joints[ji];
                    out[j.parent] * j.parent_from_child(values.get(ji).copied().unwrap_or(0.0))
                }
                _ => dh_frame(&frames, link.dh_frame) * link.dh_frame_from_link,
            };
        }
        out
    }
}

/// How a URDF given as text is named in messages.
const STRING_SOURCE: &str = "the URDF text";

/// Loads a URDF file: the arm and every link's geometry.
///
/// # Errors
/// [`ModelError`]: the file cannot be read, is too large or malformed, is not a valid URDF,
/// is not an arm of the family, or names meshes that are missing or outside their roots.
pub fn load_urdf(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    use std::io::Read;
    let path = path.as_ref();
    let file = path.display().to_string();
    let io = |e: std::io::Error| ModelError::UrdfIo {
        file: file.clone(),
        reason: e.to_string(),
    };
    let too_large = |size: u64| ModelError::UrdfTooLarge {
        file: file.clone(),
        what: "bytes",
        size,
        max: MAX_BYTES,
    };
    // Regular files only: opening a FIFO blocks until a writer comes, a device never ends.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ModelError::UrdfIo {
            file: file.clone(),
            reason: "not a regular file".into(),
        });
    }
    let f = std::fs::File::open(path).map_err(io)?;
    let meta = f.metadata().map_err(io)?;
    if meta.len() > MAX_BYTES {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::new();
    f.take(MAX_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    let text = String::from_utf8(bytes).map_err(|e| ModelError::UrdfSyntax {
        file: file.clone(),
        reason: format!("not UTF-8: {e}"),
    })?;
    let base_dir = options
        .base_dir
        .clone()
        .or_else(|| path.parent().map(Path::to_path_buf));
    let mut model = load(&text, &file, base_dir, options)?;
    model.source = Some(path.to_path_buf());
    Ok(model)
}

/// Loads a URDF from a string: the arm and every link's geometry. Relative mesh paths
/// resolve against [`UrdfOptions::base_dir`].
///
/// # Errors
/// As [`load_urdf`].
pub fn load_urdf_str(xml: &str, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    load(xml, STRING_SOURCE, options.base_dir.clone(), options)
}

impl Arm {
    /// The arm described by a URDF file (see the [`urdf`](crate::urdf) module).
    ///
    /// ```
    /// use lv5150_kin::Arm;
    /// use lv5150_kin::urdf::UrdfOptions;
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/lv5150/lv5150.urdf");
    /// let arm = Arm::from_urdf_file(path, &UrdfOptions::default())?;
    /// let preset = Arm::lab_volt_5150();
    /// let q = lv5150_kin::joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
    /// let d = arm.fk(&q).translation.vector - preset.fk(&q).translation.vector;
    /// assert!(d.norm() < 1e-12);
    /// # Ok::<(), lv5150_kin::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// As [`load_urdf`].
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &UrdfOptions,
    ) -> Result<Arm, ModelError> {
        load_urdf(path, options).map(|m| m.arm)
    }

    /// The arm described by a URDF string.
    ///
    /// # Errors
    /// As [`load_urdf`].
    pub fn from_urdf_str(xml: &str, options: &UrdfOptions) -> Result<Arm, ModelError> {
        load_urdf_str(xml, options).map(|m| m.arm)
    }
}

fn load(
    text: &str,
    file: &str,
    base_dir: Option<PathBuf>,
    options: &UrdfOptions,
) -> Result<UrdfModel, ModelError> {
    scan::prescan(text, file)?;
    // urdf-rs is a third-party parser of untrusted text: contain a panic of it as an error.
    let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(text));
    let robot = match parsed {
        Ok(Ok(robot)) => robot,
        Ok(Err(e)) => {
            return Err(ModelError::UrdfSyntax {
                file: file.to_owned(),
                reason: bounded(&e.to_string(), 300),
            });
        }
        Err(_) => {
            return Err(ModelError::UrdfSyntax {
                file: file.to_owned(),
                reason: "the URDF parser failed on this input".into(),
            });
        }
    };
    let mut search = options.package_paths.clone();
    if options.use_ros_package_path
        && let Some(p) = std::env::var_os("ROS_PACKAGE_PATH")
    {
        search.extend(std::env::split_paths(&p).filter(|p| !p.as_os_str().is_empty()));
    }
    let roots = mesh::MeshRoots {
        file,
        base_dir,
        search,
    };
    let tree = Tree::build(&robot, file, &roots)?;
    let mut model = family::derive(tree, &robot.name, file, options)?;
    model.arm = model
        .arm
        .with_dynamics(crate::Dynamics::from_model(&model, &[]));
    Ok(model)
}

/// `text` cut to at most `max` characters (the parser echoes the offending input, which
/// can be megabytes), with the length said when cut.
fn bounded(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((end, _)) => format!(
            "{}… ({} characters in all)",
            &text[..end],
            text.chars().count()
        ),
        None => text.to_owned(),
    }
}

/// The validated tree, links ordered parents first.
pub(crate) struct Tree {
    pub links: Vec<UrdfLink>,
    pub joints: Vec<UrdfJoint>,
    pub missing: Vec<MissingMesh>,
}

fn bad(
    file: &str,
    element: String,
    field: &'static str,
    value: f64,
    condition: &str,
) -> ModelError {
    ModelError::UrdfBadValue {
        file: file.to_owned(),
        element,
        field,
        value,
        condition: condition.to_owned(),
    }
}

fn check_values(
    file: &str,
    element: &dyn Fn() -> String,
    field: &'static str,
    values: &[f64],
    max: f64,
    positive: bool,
) -> Result<(), ModelError> {
    for &v in values {
        if !v.is_finite() {
            return Err(bad(file, element(), field, v, "must be a finite number"));
        }
        if v.abs() > max {
            return Err(bad(
                file,
                element(),
                field,
                v,
                &format!("must be at most {max:e} in magnitude"),
            ));
        }
        if positive && v <= 0.0 {
            return Err(bad(file, element(), field, v, "must be positive"));
        }
    }
    Ok(())
}

fn pose(
    file: &str,
    element: &dyn Fn() -> String,
    p: &urdf_rs::Pose,
) -> Result<Isometry3<f64>, ModelError> {
    check_values(file, element, "origin xyz", &p.xyz.0, MAX_LENGTH, false)?;
    check_values(
        file,
        element,
        "origin rpy",
        &p.rpy.0,
        MAX_JOINT_MAGNITUDE,
        false,
    )?;
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    ))
}

fn geometry(
    file: &str,
    element: &dyn Fn() -> String,
    link: &str,
    g: &urdf_rs::Geometry,
    roots: &mesh::MeshRoots<'_>,
) -> Result<Geometry, ModelError> {
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            check_values(file, element, "box size", &size.0, MAX_LENGTH, true)?;
            Geometry::Box {
                size: Vector3::from(size.0),
            }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            check_values(
                file,
                element,
                "cylinder radius",
                &[*radius],
                MAX_LENGTH,
                true,
            )?;
            check_values(
                file,
                element,
                "cylinder length",
                &[*length],
                MAX_LENGTH,
                true,
            )?;
            Geometry::Cylinder {
                radius: *radius,
                length: *length,
            }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            check_values(
                file,
                element,
                "capsule radius",
                &[*radius],
                MAX_LENGTH,
                true,
            )?;
            check_values(
                file,
                element,
                "capsule length",
                &[*length],
                MAX_LENGTH,
                true,
            )?;
            Geometry::Capsule {
                radius: *radius,
                length: *length,
            }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            check_values(file, element, "sphere radius", &[*radius], MAX_LENGTH, true)?;
            Geometry::Sphere { radius: *radius }
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map_or([1.0; 3], |s| s.0);
            check_values(file, element, "mesh scale", &scale, 1e6, true)?;
            Geometry::Mesh {
                path: roots.resolve(link, filename)?,
                reference: filename.clone(),
                scale: Vector3::from(scale),
            }
        }
    })
}

fn material(
    file: &str,
    element: &dyn Fn() -> String,
    m: &urdf_rs::Material,
    named: &HashMap<&str, &urdf_rs::Material>,
) -> Result<Material, ModelError> {
    let color = m
        .color
        .as_ref()
        .or_else(|| named.get(m.name.as_str()).and_then(|g| g.color.as_ref()));
    let rgba = match color {
        Some(c) => {
            for &v in &c.rgba.0 {
                if !(0.0..=1.0).contains(&v) {
                    return Err(bad(file, element(), "material rgba", v, "must be in 0..=1"));
                }
            }
            Some(c.rgba.0)
        }
        None => None,
    };
    let texture = m
        .texture
        .as_ref()
        .or_else(|| named.get(m.name.as_str()).and_then(|g| g.texture.as_ref()))
        .map(|t| t.filename.clone());
    Ok(Material {
        name: m.name.clone(),
        rgba,
        texture,
    })
}

impl Tree {
    #[allow(clippy::too_many_lines)] // the checks in the order a reader expects them
    fn build(
        robot: &urdf_rs::Robot,
        file: &str,
        roots: &mesh::MeshRoots<'_>,
    ) -> Result<Tree, ModelError> {
        let f = || file.to_owned();
        // Links and joints: unique, non-empty names.
        let link_index = unique_names(robot.links.iter().map(|l| l.name.as_str()), "link", file)?;
        if robot.links.is_empty() {
            return Err(ModelError::UrdfRoot {
                file: f(),
                roots: Vec::new(),
                count: 0,
            });
        }
        let joint_index =
            unique_names(robot.joints.iter().map(|j| j.name.as_str()), "joint", file)?;
        // Joints: links exist, one parent per link, values sane.
        let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut joints = Vec::with_capacity(robot.joints.len());
        for (ji, j) in robot.joints.iter().enumerate() {
            let element = || format!("joint {:?}", j.name);
            let find = |role: &'static str, link: &str| {
                link_index
                    .get(link)
                    .copied()
                    .ok_or_else(|| ModelError::UrdfDanglingJoint {
                        file: f(),
                        joint: j.name.clone(),
                        role,
                        link: link.to_owned(),
                    })
            };
            let parent = find("parent link", &j.parent.link)?;
            let child = find("child link", &j.child.link)?;
            if parent == child {
                return Err(ModelError::UrdfCycle {
                    file: f(),
                    link: j.child.link.clone(),
                });
            }
            if let Some(first) = parent_of[child] {
                return Err(ModelError::UrdfTwoParents {
                    file: f(),
                    link: j.child.link.clone(),
                    first: robot.joints[first].name.clone(),
                    second: j.name.clone(),
                });
            }
            parent_of[child] = Some(ji);
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                urdf_rs::JointType::Floating => JointKind::Floating,
                urdf_rs::JointType::Planar => JointKind::Planar,
                urdf_rs::JointType::Spherical => JointKind::Spherical,
            };
            let parent_from_joint = pose(file, &element, &j.origin)?;
            let axis = joint_axis(file, j, kind)?;
            let (lower, upper) = match kind {
                JointKind::Revolute | JointKind::Prismatic => {
                    let (lo, hi) = (j.limit.lower, j.limit.upper);
                    for (field, x) in [("limit lower", lo), ("limit upper", hi)] {
                        if x.is_nan() || (x.is_finite() && x.abs() > MAX_JOINT_MAGNITUDE) {
                            return Err(bad(
                                file,
                                element(),
                                field,
                                x,
                                &format!(
                                    "must be a number of at most {MAX_JOINT_MAGNITUDE:e} in magnitude, or infinite"
                                ),
                            ));
                        }
                    }
                    #[allow(clippy::float_cmp)] // urdf-rs gives exactly 0, 0 for a missing <limit>
                    if lo == hi {
                        return Err(ModelError::UrdfMissingLimits {
                            file: f(),
                            joint: j.name.clone(),
                            kind: kind.name(),
                            value: lo,
                        });
                    }
                    if lo > hi {
                        return Err(bad(
                            file,
                            element(),
                            "limit lower",
                            lo,
                            &format!("must be below the upper limit {hi}"),
                        ));
                    }
                    (lo, hi)
                }
                JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                _ => (0.0, 0.0),
            };
            for (field, x) in [
                ("limit velocity", j.limit.velocity),
                ("limit acceleration", j.limit.acceleration),
                ("limit effort", j.limit.effort),
            ] {
                // +inf is how urdf-rs reports a missing acceleration; a finite value above
                // 1e6 (rad/s, m/s, per second) is no real joint's.
                if x.is_nan() || x < 0.0 || (x.is_finite() && x > 1e6) {
                    return Err(bad(
                        file,
                        element(),
                        field,
                        x,
                        "must be a number from 0 (not given) to 1e6",
                    ));
                }
            }
            let mimic = match &j.mimic {
                Some(m) => {
                    let joint = joint_index.get(m.joint.as_str()).copied().ok_or_else(|| {
                        ModelError::UrdfDanglingJoint {
                            file: f(),
                            joint: j.name.clone(),
                            role: "mimicked joint",
                            link: m.joint.clone(),
                        }
                    })?;
                    let multiplier = m.multiplier.unwrap_or(1.0);
                    let offset = m.offset.unwrap_or(0.0);
                    check_values(
                        file,
                        &element,
                        "mimic multiplier",
                        &[multiplier],
                        1e6,
                        false,
                    )?;
                    check_values(
                        file,
                        &element,
                        "mimic offset",
                        &[offset],
                        MAX_JOINT_MAGNITUDE,
                        false,
                    )?;
                    Some(Mimic {
                        joint,
                        multiplier,
                        offset,
                    })
                }
                None => None,
            };
            joints.push(UrdfJoint {
                name: j.name.clone(),
                kind,
                parent,
                child,
                parent_from_joint,
                axis,
                lower,
                upper,
                velocity: j.limit.velocity,
                acceleration: j.limit.acceleration,
                effort: j.limit.effort,
                mimic,
                arm_joint: None,
            });
        }
        check_mimic_cycles(&joints, file)?;
        // One root, every link reachable from it (else a cycle).
        let root_links: Vec<usize> = (0..robot.links.len())
            .filter(|&i| parent_of[i].is_none())
            .collect();
        if root_links.is_empty() {
            return Err(ModelError::UrdfCycle {
                file: f(),
                link: robot.links[0].name.clone(),
            });
        }
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (ji, j) in joints.iter().enumerate() {
            children[j.parent].push(ji);
        }
        let mut order = Vec::with_capacity(robot.links.len());
        let mut reached = vec![false; robot.links.len()];
        for &r in &root_links {
            let mut stack = vec![r];
            while let Some(l) = stack.pop() {
                if reached[l] {
                    continue;
                }
                reached[l] = true;
                order.push(l);
                for &ji in children[l].iter().rev() {
                    stack.push(joints[ji].child);
                }
            }
        }
        if let Some(l) = reached.iter().position(|r| !r) {
            return Err(ModelError::UrdfCycle {
                file: f(),
                link: robot.links[l].name.clone(),
            });
        }
        if root_links.len() > 1 {
            return Err(ModelError::UrdfRoot {
                file: f(),
                roots: root_links
                    .iter()
                    .take(10)
                    .map(|&i| robot.links[i].name.clone())
                    .collect(),
                count: root_links.len(),
            });
        }
        // Renumber links parents first.
        let mut new_index = vec![0; robot.links.len()];
        for (new, &old) in order.iter().enumerate() {
            new_index[old] = new;
        }
        for j in &mut joints {
            j.parent = new_index[j.parent];
            j.child = new_index[j.child];
        }
        let named: HashMap<&str, &urdf_rs::Material> = robot
            .materials
            .iter()
            .map(|m| (m.name.as_str(), m))
            .collect();
        let mut links = Vec::with_capacity(order.len());
        let mut missing = Vec::new();
        for &old in &order {
            let l = &robot.links[old];
            let mut visuals = Vec::new();
            for (k, v) in l.visual.iter().enumerate() {
                let element = || format!("link {:?} visual {k}", l.name);
                let found = geometry(file, &element, &l.name, &v.geometry, roots);
                let Some(geometry) =
                    keep_missing(found, &l.name, &v.geometry, false, &mut missing)?
                else {
                    continue;
                };
                visuals.push(Visual {
                    name: v.name.clone(),
                    link_from_geometry: pose(file, &element, &v.origin)?,
                    geometry,
                    material: v
                        .material
                        .as_ref()
                        .map(|m| material(file, &element, m, &named))
                        .transpose()?,
                });
            }
            let mut collisions = Vec::new();
            for (k, c) in l.collision.iter().enumerate() {
                let element = || format!("link {:?} collision {k}", l.name);
                let found = geometry(file, &element, &l.name, &c.geometry, roots);
                let Some(geometry) = keep_missing(found, &l.name, &c.geometry, true, &mut missing)?
                else {
                    continue;
                };
                collisions.push(Collision {
                    name: c.name.clone(),
                    link_from_geometry: pose(file, &element, &c.origin)?,
                    geometry,
                });
            }
            links.push(UrdfLink {
                name: l.name.clone(),
                parent_joint: parent_of[old],
                dh_frame: 0,
                dh_frame_from_link: Isometry3::identity(),
                moving_joints: Vec::new(),
                visuals,
                collisions,
                inertial: inertial::parse(file, l)?,
            });
        }
        Ok(Tree {
            links,
            joints,
            missing,
        })
    }
}

/// Refuses mimic joints that follow each other in a circle (no value would satisfy them).
fn check_mimic_cycles(joints: &[UrdfJoint], file: &str) -> Result<(), ModelError> {
    // 0: not visited, 1: on the current path, 2: done (leads to a joint that is not a mimic).
    let mut state = vec![0u8; joints.len()];
    for start in 0..joints.len() {
        let mut path = Vec::new();
        let mut i = start;
        while state[i] == 0 {
            state[i] = 1;
            path.push(i);
            match &joints[i].mimic {
                Some(m) => i = m.joint,
                None => break,
            }
        }
        if state[i] == 1 && joints[i].mimic.is_some() && path.contains(&i) {
            return Err(ModelError::UrdfMimicCycle {
                file: file.to_owned(),
                joint: joints[i].name.clone(),
            });
        }
        for p in path {
            state[p] = 2;
        }
    }
    Ok(())
}

/// A resolved geometry, or `None` with the mesh listed in `missing` when its reference
/// cannot be resolved (kinematics needs no mesh); other errors pass through.
fn keep_missing(
    found: Result<Geometry, ModelError>,
    link: &str,
    g: &urdf_rs::Geometry,
    collision: bool,
    missing: &mut Vec<MissingMesh>,
) -> Result<Option<Geometry>, ModelError> {
    let reason = match found {
        Ok(g) => return Ok(Some(g)),
        Err(ModelError::UrdfMeshNotFound { searched, .. }) => {
            if searched.is_empty() {
                "not found: a URDF given as text resolves meshes only with a base folder".into()
            } else {
                let mut list = searched
                    .iter()
                    .take(4)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ");
                if searched.len() > 4 {
                    list = format!("{list} and {} more", searched.len() - 4);
                }
                format!("not found (looked for {list})")
            }
        }
        Err(ModelError::UrdfMeshOutsideRoots { condition, .. }) => format!("refused: {condition}"),
        Err(e) => return Err(e),
    };
    let reference = match g {
        urdf_rs::Geometry::Mesh { filename, .. } => filename.clone(),
        _ => String::new(),
    };
    missing.push(MissingMesh {
        link: link.to_owned(),
        reference,
        collision,
        reason,
    });
    Ok(None)
}

/// The unit axis of a joint: as given for a movable joint (URDF's default is x), refused
/// when zero; ignored (x) for a fixed joint, whose axis means nothing.
fn joint_axis(
    file: &str,
    j: &urdf_rs::Joint,
    kind: JointKind,
) -> Result<Unit<Vector3<f64>>, ModelError> {
    if !kind.is_single_dof() {
        return Ok(Vector3::x_axis());
    }
    let a = j.axis.xyz.0;
    let element = || format!("joint {:?}", j.name);
    check_values(file, &element, "axis", &a, 1e6, false)?;
    let v = Vector3::from(a);
    let norm = v.norm();
    if norm.is_nan() || norm <= 1e-9 {
        return Err(ModelError::UrdfZeroAxis {
            file: file.to_owned(),
            joint: j.name.clone(),
            axis: a,
        });
    }
    Ok(Unit::new_normalize(v))
}

/// Index of each name, refusing an empty name or one given twice (`element`: `link` or
/// `joint`).
fn unique_names<'a>(
    names: impl Iterator<Item = &'a str>,
    element: &'static str,
    file: &str,
) -> Result<HashMap<&'a str, usize>, ModelError> {
    let mut index = HashMap::new();
    for (i, name) in names.enumerate() {
        if name.trim().is_empty() {
            return Err(ModelError::UrdfMissingAttribute {
                file: file.to_owned(),
                element: element.into(),
                attribute: "name",
                offset: 0,
            });
        }
        if index.insert(name, i).is_some() {
            return Err(ModelError::UrdfDuplicateName {
                file: file.to_owned(),
                kind: element,
                name: name.to_owned(),
            });
        }
    }
    Ok(index)
}
