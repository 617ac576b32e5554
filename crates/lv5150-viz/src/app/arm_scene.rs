//! The scene of the arm: visuals posed by the link frames, ghosts of the other IK candidates,
//! target, trail, floor, axes and the reachable-workspace outline.
//!
//! Everything here is plain data in, [`Scene`] out: no window, no GUI, so the same code
//! serves the viewer, `lv5150 render`, the tests and a browser build.
//!
//! This file holds what the scene shows ([`ArmSceneInput`], [`SceneOptions`]) and
//! [`build_scene`]; the parts:
//!
//! - `visuals`: the arm's look as parts on its frames ([`ArmVisuals`], [`VisualPart`]) and
//!   posing them into a scene;
//! - `primitives`: the built-in look of boxes and cylinders ([`ArmVisuals::primitives`]);
//! - `candidates`: which IK candidates are drawn as ghosts, and their colours;
//! - `workspace`: the reachable-workspace outline ([`workspace_outline`]).

mod candidates;
mod primitives;
mod visuals;
mod workspace;

pub use candidates::{SAME_CONFIGURATION_RAD, ShownCandidates, ghost_candidates, status_color};
pub use visuals::{ArmVisuals, FrameRef, Gripper, GripperJoint, JointStep, PartKind, VisualPart};
pub use workspace::{WorkspaceSlice, workspace_outline};

use lv5150_kin::{Arm, Candidates, Joints};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::color::Rgba;
use crate::scene::{Lighting, Scene};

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
