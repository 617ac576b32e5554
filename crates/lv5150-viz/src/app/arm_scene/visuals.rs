//! The arm's look as data: parts (a mesh each) on the arm's frames, the file's gripper
//! joints that move some of them, and posing it all into a [`Scene`] (solid, or as a ghost).

use std::sync::Arc;

use lv5150_kin::LinkFrames;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::color::Rgba;
use crate::mesh::Mesh;
use crate::scene::{Instance, Scene};

/// The frame a visual part rides on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameRef {
    /// The arm's DH base frame (its mount), fixed.
    Base,
    /// DH frame `i + 1`, moved by joint `i` (`0..5`): turntable, upper arm, forearm, wrist,
    /// gripper.
    Link(usize),
    /// The tool frame.
    Tool,
}

/// What a part is; it decides the part's colour on the solid arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PartKind {
    /// The fixed base on the table.
    Pedestal,
    /// The body turned by the waist joint.
    Turntable,
    /// The upper arm (shoulder to elbow).
    UpperArm,
    /// The forearm (elbow to wrist).
    Forearm,
    /// The wrist pitch/roll housing.
    Wrist,
    /// Gripper palm and fingers.
    Gripper,
}

impl PartKind {
    /// Every kind, base to tool.
    pub const ALL: [Self; 6] = [
        Self::Pedestal,
        Self::Turntable,
        Self::UpperArm,
        Self::Forearm,
        Self::Wrist,
        Self::Gripper,
    ];

    /// The colour of the part on the solid arm: distinct hues so that a test (or a person)
    /// can tell the links apart.
    #[must_use]
    pub fn color(self) -> Rgba {
        match self {
            Self::Pedestal => Rgba::opaque(0.36, 0.37, 0.40),
            Self::Turntable => Rgba::opaque(0.22, 0.38, 0.72),
            Self::UpperArm => Rgba::opaque(0.96, 0.60, 0.12),
            Self::Forearm => Rgba::opaque(0.16, 0.66, 0.56),
            Self::Wrist => Rgba::opaque(0.58, 0.36, 0.78),
            Self::Gripper => Rgba::opaque(0.15, 0.15, 0.17),
        }
    }
}

/// One visual of the arm: a mesh on a frame, with a fixed transform and scale.
#[derive(Clone, Debug)]
pub struct VisualPart {
    /// The frame it rides on.
    pub frame: FrameRef,
    /// Pose of the mesh in that frame.
    pub frame_from_mesh: Isometry3<f64>,
    /// The mesh (shared).
    pub mesh: Arc<Mesh>,
    /// Per-axis scale of the mesh.
    pub scale: Vector3<f64>,
    /// What it is.
    pub kind: PartKind,
    /// For a gripper finger, the side (`+1` or `−1` along the frame's y axis) it moves
    /// towards when the gripper opens; `None` for rigid parts.
    pub finger_side: Option<f64>,
    /// The mesh looks the same after a half turn about any of its own axes (a centred box or
    /// cylinder), so a ghost part placed so is hidden behind the solid one.
    pub symmetric: bool,
    /// Its own colour (the URDF material, or the mesh file's); `None`: its kind's colour.
    pub color: Option<Rgba>,
    /// Gripper joints between the frame and the mesh, outermost first: the part sits at
    /// `frame · steps[0](v) · … · frame_from_mesh` (a finger of the file's gripper).
    pub joint_steps: Vec<JointStep>,
}

impl VisualPart {
    /// A rigid part on `frame` with its kind's colour.
    #[must_use]
    pub fn rigid(
        frame: FrameRef,
        frame_from_mesh: Isometry3<f64>,
        mesh: Arc<Mesh>,
        scale: Vector3<f64>,
        kind: PartKind,
    ) -> Self {
        Self {
            frame,
            frame_from_mesh,
            mesh,
            scale,
            kind,
            finger_side: None,
            symmetric: false,
            color: None,
            joint_steps: Vec::new(),
        }
    }

    /// `frame_from_mesh` with the gripper joints at `values` (indexed as
    /// [`ArmVisuals::gripper_joints`]) and a primitive finger moved by `opening_m`.
    #[must_use]
    pub fn pose_in_frame(&self, values: &[f64], opening_m: f64) -> Isometry3<f64> {
        let mut pose = Isometry3::identity();
        for step in &self.joint_steps {
            pose *= step.transform(values);
        }
        let mut frame_from_mesh = self.frame_from_mesh;
        if let Some(side) = self.finger_side {
            frame_from_mesh.translation.vector.y +=
                side * (opening_m / 2.0 + FINGER_HALF_THICKNESS_M);
        }
        pose * frame_from_mesh
    }
}

/// One joint of a gripper chain: a fixed transform, then a motion about or along `axis`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointStep {
    /// The transform before the motion (the joint's origin, with any fixed links before it).
    pub before: Isometry3<f64>,
    /// The unit axis, in the joint frame.
    pub axis: nalgebra::Unit<Vector3<f64>>,
    /// Translation along the axis (prismatic) instead of rotation about it.
    pub prismatic: bool,
    /// The value is `multiplier · values[driver] + offset` (a mimic joint; 1 and 0 otherwise).
    pub driver: usize,
    /// See `driver`.
    pub multiplier: f64,
    /// See `driver`.
    pub offset: f64,
}

impl JointStep {
    /// The step's transform with the gripper joints at `values`.
    #[must_use]
    pub fn transform(&self, values: &[f64]) -> Isometry3<f64> {
        let v = self.multiplier * values.get(self.driver).copied().unwrap_or(0.0) + self.offset;
        let v = if v.is_finite() { v } else { 0.0 };
        let motion = if self.prismatic {
            Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * v),
                UnitQuaternion::identity(),
            )
        } else {
            Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, v),
            )
        };
        self.before * motion
    }
}

/// A gripper joint of a URDF arm, driven by the gripper control.
#[derive(Clone, Debug, PartialEq)]
pub struct GripperJoint {
    /// Its name in the file.
    pub name: String,
    /// Its value with the gripper closed (rad or m): the limit nearer zero.
    pub closed: f64,
    /// Its value with the gripper open (rad or m): the other limit.
    pub open: f64,
    /// Translation (m) rather than rotation (rad).
    pub prismatic: bool,
}

impl GripperJoint {
    /// The joint's value at an opening `fraction` (0 closed, 1 open).
    #[must_use]
    pub fn value_at(&self, fraction: f64) -> f64 {
        let t = if fraction.is_finite() {
            fraction.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.closed + t * (self.open - self.closed)
    }
}

/// The visuals of an arm, each on a DH frame (or the tool frame).
#[derive(Clone, Debug, Default)]
pub struct ArmVisuals {
    /// The parts, base to tool.
    pub parts: Vec<VisualPart>,
    /// The file's gripper joints the gripper control drives (empty for primitives).
    pub gripper_joints: Vec<GripperJoint>,
}

/// Half the thickness of a gripper finger (m).
pub(super) const FINGER_HALF_THICKNESS_M: f64 = 0.004;

impl ArmVisuals {
    /// Whether the primitive gripper's fingers (moved by an opening in metres) are drawn.
    #[must_use]
    pub fn has_primitive_fingers(&self) -> bool {
        self.parts.iter().any(|p| p.finger_side.is_some())
    }

    /// The gripper joints' values at an opening `fraction` (0 closed, 1 open).
    #[must_use]
    pub fn gripper_values(&self, fraction: f64) -> Vec<f64> {
        self.gripper_joints
            .iter()
            .map(|j| j.value_at(fraction))
            .collect()
    }

    /// Adds the arm posed at `frames` to the scene, with the gripper opened by `gripper`.
    /// `tint` colours every part alike (for a ghost); `None` gives each part its colour.
    pub fn add_to_scene(
        &self,
        scene: &mut Scene,
        frames: &LinkFrames,
        gripper: Gripper,
        tint: Option<Rgba>,
    ) {
        self.add_parts(scene, frames, gripper, tint, None);
    }

    /// As [`ArmVisuals::add_to_scene`], but leaves out the parts whose frame is where it is
    /// in `skip_where_same` (a ghost then shows only the links that differ from the solid
    /// arm, instead of fighting with it for the same pixels).
    pub fn add_parts(
        &self,
        scene: &mut Scene,
        frames: &LinkFrames,
        gripper: Gripper,
        tint: Option<Rgba>,
        skip_where_same: Option<&LinkFrames>,
    ) {
        let frame_of = |frames: &LinkFrames, frame: FrameRef| match frame {
            FrameRef::Base => frames.base,
            FrameRef::Link(i) => frames.links[i.min(4)],
            FrameRef::Tool => frames.tool,
        };
        let opening = if gripper.opening_m.is_finite() {
            gripper.opening_m.clamp(0.0, 0.2)
        } else {
            0.0
        };
        let values = self.gripper_values(gripper.fraction);
        for part in &self.parts {
            let world_from_frame = frame_of(frames, part.frame);
            let frame_from_mesh = part.pose_in_frame(&values, opening);
            if let Some(other) = skip_where_same {
                let solid = frame_of(other, part.frame) * frame_from_mesh;
                let ghost = world_from_frame * frame_from_mesh;
                // Within a tenth of a millimetre and a few thousandths of a degree: closer
                // than that, a translucent ghost would only fight the solid for its pixels.
                let same_place =
                    (solid.translation.vector - ghost.translation.vector).norm() < 1e-4;
                let relative = (solid.rotation.inverse() * ghost.rotation).to_rotation_matrix();
                let same_look = if part.symmetric {
                    // Identity or a half turn about a mesh axis: a diagonal of ±1.
                    let m = relative.matrix();
                    (0..3).all(|r| {
                        (0..3).all(|c| (m[(r, c)].abs() - f64::from(u8::from(r == c))).abs() < 1e-4)
                    })
                } else {
                    relative.angle() < 1e-4
                };
                if same_place && same_look {
                    continue;
                }
            }
            scene.add_instance(
                Instance::new(
                    Arc::clone(&part.mesh),
                    world_from_frame * frame_from_mesh,
                    tint.unwrap_or_else(|| part.color.unwrap_or_else(|| part.kind.color())),
                )
                .with_scale(part.scale),
            );
        }
    }
}

/// How far the gripper is open: the primitive fingers by a distance, the file's gripper
/// joints by a fraction of their range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gripper {
    /// Distance between the primitive fingers (m).
    pub opening_m: f64,
    /// The file's gripper joints, 0 closed to 1 open.
    pub fraction: f64,
}

impl Gripper {
    /// Closed.
    pub const CLOSED: Gripper = Gripper {
        opening_m: 0.0,
        fraction: 0.0,
    };
}
