//! The scene of the arm: visuals posed by the link frames, ghosts of the other IK candidates,
//! target, trail, floor, axes and the reachable-workspace outline.
//!
//! Everything here is plain data in, [`Scene`] out: no window, no GUI, so the same code
//! serves the viewer, `lv5150 render`, the tests and a browser build.

use std::f64::consts::TAU;
use std::sync::Arc;

use lv5150_kin::{Arm, CandidateStatus, Candidates, Joints, LinkFrames};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::{Instance, Lighting, Mesh, Rgba, Scene, VizError};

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
const FINGER_HALF_THICKNESS_M: f64 = 0.004;

impl ArmVisuals {
    /// Primitive visuals (boxes and cylinders) sized from the arm's DH lengths: a Lab-Volt
    /// look-alike that works for any arm of the family.
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] only if the DH lengths make a primitive degenerate, which a
    /// valid [`Arm`] does not.
    #[allow(
        clippy::too_many_lines,
        reason = "one table of parts, base to tool, reads best unbroken"
    )]
    pub fn primitives(arm: &Arm) -> Result<Self, VizError> {
        let dh = arm.dh();
        let unit_box = Arc::new(Mesh::cuboid(&Vector3::repeat(0.5))?);
        let unit_cylinder = Arc::new(Mesh::cylinder(0.5, 1.0, 32)?);
        let along_z = Isometry3::identity();
        let boxed = |frame, center: Vector3<f64>, size: Vector3<f64>, kind| VisualPart {
            frame,
            frame_from_mesh: Isometry3::from_parts(
                Translation3::from(center),
                UnitQuaternion::identity(),
            ),
            mesh: Arc::clone(&unit_box),
            scale: size,
            kind,
            finger_side: None,
            symmetric: true,
            color: None,
            joint_steps: Vec::new(),
        };
        let cylinder =
            |frame, pose: Isometry3<f64>, radius_m: f64, length_m: f64, kind| VisualPart {
                frame,
                frame_from_mesh: pose,
                mesh: Arc::clone(&unit_cylinder),
                scale: Vector3::new(2.0 * radius_m, 2.0 * radius_m, length_m),
                kind,
                finger_side: None,
                symmetric: true,
                color: None,
                joint_steps: Vec::new(),
            };
        let pedestal_height_m = (0.25 * dh.d1).clamp(0.0, 0.06);
        let column_m = (dh.d1 - pedestal_height_m).max(0.01);
        let link_width = |len: f64| (0.22 * len).clamp(0.02, 0.06);
        let mut parts = vec![
            cylinder(
                FrameRef::Base,
                Isometry3::translation(0.0, 0.0, pedestal_height_m / 2.0),
                0.09,
                pedestal_height_m.max(0.005),
                PartKind::Pedestal,
            ),
            // Frame 1: x radial, y up (the base's z), z the shoulder axis.
            boxed(
                FrameRef::Link(0),
                Vector3::new(dh.a1 / 2.0, -column_m / 2.0, 0.0),
                Vector3::new(0.10 + dh.a1.abs(), column_m, 0.10),
                PartKind::Turntable,
            ),
            cylinder(
                FrameRef::Link(0),
                along_z,
                0.035,
                0.115,
                PartKind::Turntable,
            ),
            // Frame 2 sits at the elbow; the upper arm runs along its x from −a2 to 0.
            boxed(
                FrameRef::Link(1),
                Vector3::new(-dh.a2 / 2.0, 0.0, 0.0),
                Vector3::new(dh.a2, link_width(dh.a2) * 0.8, link_width(dh.a2)),
                PartKind::UpperArm,
            ),
            cylinder(FrameRef::Link(1), along_z, 0.03, 0.085, PartKind::UpperArm),
            // Frame 3 sits at the wrist; the forearm runs along its x from −a3 to 0.
            boxed(
                FrameRef::Link(2),
                Vector3::new(-dh.a3 / 2.0, 0.0, 0.0),
                Vector3::new(dh.a3, link_width(dh.a3) * 0.65, link_width(dh.a3) * 0.85),
                PartKind::Forearm,
            ),
            cylinder(FrameRef::Link(2), along_z, 0.024, 0.07, PartKind::Forearm),
        ];
        // Frame 4: z is the approach (roll) axis; the roll housing runs along it.
        let housing_m = (0.5 * dh.d5).clamp(0.01, 0.06);
        parts.push(cylinder(
            FrameRef::Link(3),
            Isometry3::translation(dh.a4 * 0.0, 0.0, housing_m / 2.0),
            0.022,
            housing_m,
            PartKind::Wrist,
        ));
        // Frame 5 is the tool point; the palm sits behind it and the fingers reach it.
        let finger_len_m = (0.3 * dh.d5).clamp(0.01, 0.04);
        let palm_z = -finger_len_m - 0.01;
        let behind_palm_m = (dh.d5 - housing_m - finger_len_m - 0.02).max(0.0);
        if behind_palm_m > 0.0 {
            parts.push(boxed(
                FrameRef::Link(4),
                Vector3::new(0.0, 0.0, palm_z - 0.01 - behind_palm_m / 2.0),
                Vector3::new(0.03, 0.03, behind_palm_m),
                PartKind::Gripper,
            ));
        }
        parts.push(boxed(
            FrameRef::Link(4),
            Vector3::new(0.0, 0.0, palm_z),
            Vector3::new(0.03, 0.085, 0.02),
            PartKind::Gripper,
        ));
        for side in [-1.0, 1.0] {
            let mut finger = boxed(
                FrameRef::Link(4),
                Vector3::new(0.0, 0.0, -finger_len_m / 2.0 + 0.001),
                Vector3::new(0.02, 2.0 * FINGER_HALF_THICKNESS_M, finger_len_m + 0.002),
                PartKind::Gripper,
            );
            finger.finger_side = Some(side);
            parts.push(finger);
        }
        Ok(Self {
            parts,
            gripper_joints: Vec::new(),
        })
    }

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

/// The ghost colour of a candidate by its status: green for a solution, orange outside the
/// limits, red for a spurious candidate; translucent.
#[must_use]
pub fn status_color(status: &CandidateStatus) -> Rgba {
    match status {
        CandidateStatus::Solution => Rgba::new(0.1, 0.75, 0.25, 0.28),
        CandidateStatus::OutsideLimits { .. } => Rgba::new(1.0, 0.55, 0.0, 0.28),
        _ => Rgba::new(0.9, 0.1, 0.1, 0.22),
    }
}

/// Tool-point positions along a joint-space move from `from` to `to` (both included),
/// `samples` points in all (at least 2): the trail of a planned move.
#[must_use]
pub fn joint_path(arm: &Arm, from: &Joints, to: &Joints, samples: usize) -> Vec<Point3<f64>> {
    let n = samples.max(2);
    (0..n)
        .map(|k| {
            let s = k as f64 / (n - 1) as f64;
            let q = from + (to - from) * s;
            Point3::from(arm.fk(&q).translation.vector)
        })
        .collect()
}

/// Outline segments of the tool positions reachable with approach pitch `pitch_rad`, in the
/// vertical plane through the base axis at azimuth `azimuth_rad`, from the closed form.
///
/// The wrist can be anywhere in the annulus `|a2 − a3| ≤ |w − s| ≤ a2 + a3` around the
/// shoulder `s`; with the approach fixed by the pitch, the tool point is the wrist plus
/// `d5` along the approach, so the reachable tool points are that annulus moved by
/// `d5 (cos pitch, sin pitch)` (in radial/vertical coordinates), kept on its own side of the
/// base axis (behind the axis the approach points the other way). Circles are sampled with
/// `segments` segments each. Returns `(start, end)` pairs in the root frame.
#[must_use]
pub fn workspace_outline(
    arm: &Arm,
    azimuth_rad: f64,
    pitch_rad: f64,
    segments: usize,
) -> Vec<(Point3<f64>, Point3<f64>)> {
    let dh = arm.dh();
    let outer = dh.a2 + dh.a3;
    let inner = (dh.a2 - dh.a3).abs();
    let (sp, cp) = pitch_rad.sin_cos();
    let (s1, c1) = azimuth_rad.sin_cos();
    let base = arm.link_frames(&arm.home()).base;
    let to_world = |r: f64, z: f64| base * Point3::new(r * c1, r * s1, z);
    let n = segments.max(8);
    let mut out = Vec::new();
    // side = +1: tool in front of the base axis, approach outward; −1: behind it.
    for side in [1.0_f64, -1.0] {
        let center_r = side * (dh.a1 + dh.d5 * cp);
        let center_z = dh.d1 + dh.d5 * sp;
        for radius in [outer, inner] {
            if radius < 1e-9 {
                continue;
            }
            for k in 0..n {
                let t0 = k as f64 / n as f64 * TAU;
                let t1 = (k + 1) as f64 / n as f64 * TAU;
                let (r0, z0) = (center_r + radius * t0.cos(), center_z + radius * t0.sin());
                let (r1, z1) = (center_r + radius * t1.cos(), center_z + radius * t1.sin());
                // Keep the part on this side of the axis, cut exactly at r = 0.
                let (f0, f1) = (side * r0, side * r1);
                if f0 < 0.0 && f1 < 0.0 {
                    continue;
                }
                let (mut a, mut b) = ((r0, z0), (r1, z1));
                if f0 < 0.0 || f1 < 0.0 {
                    let t = f0 / (f0 - f1);
                    let cut = (0.0, z0 + t * (z1 - z0));
                    if f0 < 0.0 {
                        a = cut;
                    } else {
                        b = cut;
                    }
                }
                out.push((to_world(a.0, a.1), to_world(b.0, b.1)));
            }
        }
        // The straight edge on the base axis: where the outer circle meets r = 0, minus
        // the hole of the inner one.
        let d = center_r.abs();
        if d < outer {
            let h_out = (outer * outer - d * d).sqrt();
            let (lo, hi) = (center_z - h_out, center_z + h_out);
            if inner > d {
                let h_in = (inner * inner - d * d).sqrt();
                out.push((to_world(0.0, lo), to_world(0.0, center_z - h_in)));
                out.push((to_world(0.0, center_z + h_in), to_world(0.0, hi)));
            } else {
                out.push((to_world(0.0, lo), to_world(0.0, hi)));
            }
        }
    }
    out
}

/// What to draw besides the solid arm.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(
    clippy::struct_excessive_bools,
    reason = "independent switches of the view, as a person sees them"
)]
pub struct SceneOptions {
    /// The floor grid (table top).
    pub floor_grid: bool,
    /// The base frame's axes.
    pub base_axes: bool,
    /// The tool frame's axes.
    pub tool_axes: bool,
    /// The target marker.
    pub target_marker: bool,
    /// Which IK candidates are drawn besides the chosen one (as translucent ghosts).
    pub candidates: ShownCandidates,
    /// The trail of the planned move.
    pub trail: bool,
    /// The reachable-workspace outline for the current pitch.
    pub workspace: bool,
    /// Flat, unshaded colours (ambient light only): for pixel tests.
    pub flat_lighting: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            floor_grid: true,
            base_axes: true,
            tool_axes: true,
            target_marker: true,
            candidates: ShownCandidates::Solutions,
            trail: true,
            workspace: false,
            flat_lighting: false,
        }
    }
}

impl SceneOptions {
    /// Only the arm, with flat colours: what pixel tests compare.
    #[must_use]
    pub fn arm_only_flat() -> Self {
        Self {
            floor_grid: false,
            base_axes: false,
            tool_axes: false,
            target_marker: false,
            candidates: ShownCandidates::Chosen,
            trail: false,
            workspace: false,
            flat_lighting: true,
        }
    }
}

/// Which IK candidates the 3D view draws as ghosts besides the chosen (solid) one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShownCandidates {
    /// Only the chosen solution, solid.
    Chosen,
    /// Also the other exact solutions within the limits (green).
    #[default]
    Solutions,
    /// Every candidate with joint values: solutions, outside the limits (orange), not a
    /// solution (red).
    All,
}

impl ShownCandidates {
    /// Whether a candidate of `status` is drawn.
    #[must_use]
    pub fn shows(self, status: &CandidateStatus) -> bool {
        match self {
            ShownCandidates::Chosen => false,
            ShownCandidates::Solutions => matches!(status, CandidateStatus::Solution),
            ShownCandidates::All => true,
        }
    }

    /// A short name for a control.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ShownCandidates::Chosen => "chosen",
            ShownCandidates::Solutions => "solutions",
            ShownCandidates::All => "all candidates",
        }
    }
}

/// Two configurations closer than this in every joint (rad) are drawn once.
pub const SAME_CONFIGURATION_RAD: f64 = 1e-6;

/// The candidates drawn as ghosts: those `shown` lets through with joint values, not the
/// solid arm's configuration `solid_q`, each configuration once (the first, in candidate
/// order, of a set of identical ones: a vertical approach gives pairs).
#[must_use]
pub fn ghost_candidates<'a>(
    candidates: &'a Candidates,
    shown: ShownCandidates,
    chosen: Option<usize>,
    solid_q: &Joints,
) -> Vec<(&'a Joints, &'a CandidateStatus)> {
    let mut out: Vec<(&Joints, &CandidateStatus)> = Vec::new();
    for c in &candidates.candidates {
        let Some(q) = &c.q else { continue };
        let same = |other: &Joints| (q - other).amax() < SAME_CONFIGURATION_RAD;
        if Some(c.index) == chosen
            || !shown.shows(&c.status)
            || same(solid_q)
            || out.iter().any(|(other, _)| same(other))
        {
            continue;
        }
        out.push((q, &c.status));
    }
    out
}

/// Where the reachable-workspace outline is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceSlice {
    /// Azimuth of the arm's vertical plane about the base axis (rad).
    pub azimuth_rad: f64,
    /// Approach pitch (rad).
    pub pitch_rad: f64,
}

/// Everything the arm scene shows, as data.
#[derive(Clone, Copy, Debug)]
pub struct ArmSceneInput<'a> {
    /// The arm.
    pub arm: &'a Arm,
    /// Its visuals.
    pub visuals: &'a ArmVisuals,
    /// The configuration of the solid arm (rad).
    pub q: &'a Joints,
    /// How far the gripper is open.
    pub gripper: Gripper,
    /// The target pose, if any.
    pub target: Option<&'a Isometry3<f64>>,
    /// The IK candidates; each with joint values is drawn as a ghost, except `chosen`.
    pub candidates: Option<&'a Candidates>,
    /// The index of the candidate drawn solid (not as a ghost).
    pub chosen: Option<usize>,
    /// A configuration drawn as a grey ghost (where the arm is before a move).
    pub ghost_of: Option<&'a Joints>,
    /// The tool-point path of the planned move.
    pub trail: &'a [Point3<f64>],
    /// The workspace outline's plane and pitch.
    pub workspace: Option<WorkspaceSlice>,
}

/// Colour of the workspace outline.
pub const WORKSPACE_COLOR: Rgba = Rgba::new(0.1, 0.45, 0.95, 0.9);
/// Colour of the trail.
pub const TRAIL_COLOR: Rgba = Rgba::new(0.85, 0.1, 0.75, 1.0);
/// Colour of the target marker: cyan, a hue no ghost, link or line of the scene uses (red
/// is the ghosts' "not a solution").
pub const TARGET_COLOR: Rgba = Rgba::new(0.0, 0.72, 0.9, 1.0);

/// Builds the whole scene of the arm.
#[must_use]
pub fn build_scene(input: &ArmSceneInput<'_>, options: &SceneOptions) -> Scene {
    let mut scene = Scene::new();
    if options.flat_lighting {
        scene.lighting = Lighting {
            directional_intensity: 0.0,
            ambient_intensity: 1.0,
            specular_intensity: 0.0,
            ..Lighting::default()
        };
    }
    let arm = input.arm;
    let frames = arm.link_frames(input.q);
    if options.floor_grid {
        scene.add_grid(&frames.base, 0.5, 0.05, Rgba::opaque(0.72, 0.73, 0.76));
    }
    if options.base_axes {
        scene.add_axes(&frames.base, 0.12);
    }
    input
        .visuals
        .add_to_scene(&mut scene, &frames, input.gripper, None);
    if options.tool_axes {
        scene.add_axes(&frames.tool, 0.06);
    }
    if let Some(candidates) = input.candidates {
        for (q, status) in ghost_candidates(candidates, options.candidates, input.chosen, input.q) {
            input.visuals.add_parts(
                &mut scene,
                &arm.link_frames(q),
                input.gripper,
                Some(status_color(status)),
                Some(&frames),
            );
        }
    }
    if let Some(q) = input.ghost_of {
        input.visuals.add_parts(
            &mut scene,
            &arm.link_frames(q),
            input.gripper,
            Some(Rgba::new(0.5, 0.5, 0.55, 0.2)),
            Some(&frames),
        );
    }
    if let (true, Some(target)) = (options.target_marker, input.target) {
        let p = Point3::from(target.translation.vector);
        scene.add_marker(&p, 0.05, TARGET_COLOR);
        let approach = target.rotation * Vector3::z();
        scene.add_line(p - approach * 0.07, p, TARGET_COLOR);
    }
    if options.trail && input.trail.len() >= 2 {
        scene.add_polyline(input.trail, TRAIL_COLOR);
    }
    if let (true, Some(slice)) = (options.workspace, input.workspace) {
        for (a, b) in workspace_outline(arm, slice.azimuth_rad, slice.pitch_rad, 96) {
            scene.add_line(a, b, WORKSPACE_COLOR);
        }
    }
    scene
}

/// The camera target that frames the Lab-Volt nicely: above the base, a little forward.
#[must_use]
pub fn default_camera_target(arm: &Arm) -> Point3<f64> {
    let dh = arm.dh();
    Point3::new(0.2 * (dh.a2 + dh.a3), 0.0, 0.75 * dh.d1)
}

/// The default camera distance for an arm (m).
#[must_use]
pub fn default_camera_distance(arm: &Arm) -> f64 {
    let dh = arm.dh();
    1.5 * (dh.a2 + dh.a3 + dh.d5).max(0.1) + 0.5 * dh.d1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workspace_outline_points_are_reachable_at_that_pitch() {
        let arm = Arm::lab_volt_5150();
        let pitch = -0.6;
        let outline = workspace_outline(&arm, 0.4, pitch, 64);
        assert!(!outline.is_empty());
        let dh = arm.dh();
        for (a, _) in outline {
            // Tool point on the outer circle (or the axis edge) ⇒ wrist at most a2 + a3
            // from the shoulder.
            let r = a.x.hypot(a.y);
            let side = if (a.x * 0.4_f64.cos() + a.y * 0.4_f64.sin()) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let wrist_r = side * r - side * dh.d5 * pitch.cos();
            let wrist_z = a.z - dh.d5 * pitch.sin();
            let d = (wrist_r).hypot(wrist_z - dh.d1);
            assert!(d <= dh.a2 + dh.a3 + 1e-9, "{d}");
        }
    }

    #[test]
    fn primitives_ride_on_every_moving_frame() {
        let arm = Arm::lab_volt_5150();
        let Ok(visuals) = ArmVisuals::primitives(&arm) else {
            return;
        };
        for i in 0..5 {
            assert!(
                visuals.parts.iter().any(|p| p.frame == FrameRef::Link(i)),
                "no part on link {i}"
            );
        }
    }
}
