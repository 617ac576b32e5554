//! The data a URDF loads into: options, joints, links, geometry, the model and its FK.

use std::collections::BTreeMap;
use std::path::PathBuf;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::UrdfWarning;
use crate::arm::Arm;
use crate::arm::Joints;
use crate::dynamics::Inertial;
use crate::fk::LinkFrames;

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
    /// The folder relative mesh paths resolve against, for [`load_urdf_str`](super::load_urdf_str); a file's own
    /// folder otherwise.
    pub base_dir: Option<PathBuf>,
    /// Largest deviation accepted from the family's structure: the sine of the angle
    /// between axes that must be parallel or perpendicular, and the offset (m) of the roll
    /// axis from the arm's plane. Default [`UrdfOptions::DEFAULT_TOLERANCE`]; a file within
    /// it loads as the nearest family member, its fit measured ([`Arm::urdf_fit`]) and its IK
    /// made exact to the file by refinement.
    pub tolerance: f64,
    /// Refuse a file whose links' `<inertial>` are not rigid bodies'
    /// ([`UrdfError::BadInertia`](crate::UrdfError::BadInertia)) instead of loading it with a
    /// [`UrdfWarning::Inertia`](super::UrdfWarning::Inertia). Off by default: kinematics does
    /// not need inertias, and real files carry doubtful ones.
    pub strict_inertia: bool,
    /// The arguments of a xacro file (`$(arg name)`), over its `<xacro:arg>` defaults.
    pub xacro_args: BTreeMap<String, String>,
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
            strict_inertia: false,
            xacro_args: BTreeMap::new(),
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

    /// The options refusing doubtful inertias (see [`UrdfOptions::strict_inertia`]).
    #[must_use]
    pub fn with_strict_inertia(mut self, strict: bool) -> Self {
        self.strict_inertia = strict;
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

    /// The options with one more xacro argument (`name:=value` on the command line).
    #[must_use]
    pub fn with_xacro_arg(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.xacro_args.insert(name.into(), value.into());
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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Mimic {
    /// Index of the joint followed, in [`UrdfModel::joints`].
    pub joint: usize,
    /// Factor.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// A URDF joint, validated.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Collision {
    /// Its name, if any.
    pub name: Option<String>,
    /// `link_from_geometry`.
    pub link_from_geometry: Isometry3<f64>,
    /// The shape.
    pub geometry: Geometry,
}

/// A URDF link, and where it sits on the arm.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
    /// What the file says that loads but is doubtful (links whose inertias are not rigid
    /// bodies'), each naming the element and the defect.
    pub warnings: Vec<UrdfWarning>,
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
