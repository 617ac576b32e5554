//! What the state draws: the scene of the arm with its target, candidates and trail, the
//! visuals shown, and the camera (zoom, fit to the arm).

use nalgebra::Point3;

use super::{AppState, MAX_VIEW_DISTANCE_FACTOR, Mode};
use crate::app::arm_scene::{
    self, ArmSceneInput, ArmVisuals, Gripper, SceneOptions, WorkspaceSlice, default_camera_distance,
};
use crate::color::Rgba;
use crate::scene::Scene;

/// Colour of the Teleop target's trail: the target marker's cyan, a little darker (the
/// tool's trail is the scene's magenta).
pub const TELEOP_TARGET_TRAIL_COLOR: Rgba = Rgba::new(0.0, 0.55, 0.75, 1.0);

impl AppState {
    /// The trail of the planned move (tool points), when there is one.
    #[must_use]
    pub fn trail(&self) -> Vec<Point3<f64>> {
        if let Some(a) = &self.animation {
            return a.tool_path(&self.arm, 96);
        }
        match (self.mode, &self.plan) {
            (Mode::Ik, Some(Ok(plan))) => plan.tool_path(&self.arm, 96),
            (Mode::Teleop, _) => self.teleop.trail.iter().map(|p| p.tool).collect(),
            _ => Vec::new(),
        }
    }

    /// The scene to draw now.
    #[must_use]
    pub fn scene(&self) -> Scene {
        let q = self.shown_q();
        let trail = self.trail();
        let ik_mode = self.mode == Mode::Ik;
        let ik = self.ik.as_ref().filter(|_| ik_mode);
        let current = self.q();
        let show_current_ghost = ik_mode && (q - current).amax() > 1e-6;
        let teleop = self.mode == Mode::Teleop;
        let (azimuth_rad, pitch_rad) = if ik_mode {
            let t = self.target.to_xyzpr();
            (t.position.y.atan2(t.position.x), t.pitch)
        } else if teleop {
            let p = self.teleop.target.translation.vector;
            let approach = self.teleop.target.rotation * nalgebra::Vector3::z();
            let horizontal = approach.x.hypot(approach.y);
            (p.y.atan2(p.x), approach.z.atan2(horizontal))
        } else {
            let x = self.arm.fk_xyzpr(&q);
            (x.position.y.atan2(x.position.x), x.pitch)
        };
        let input = ArmSceneInput {
            arm: &self.arm,
            visuals: self.shown_visuals(),
            q: &q,
            gripper: Gripper {
                opening_m: self.gripper_mm * 1e-3,
                fraction: self.gripper_fraction,
            },
            target: if teleop {
                Some(&self.teleop.target)
            } else {
                ik.map(|v| &v.pose)
            },
            candidates: ik.map(|v| &v.candidates),
            chosen: if self.animation.is_some() {
                None
            } else {
                self.selected()
            },
            ghost_of: show_current_ghost.then_some(&current),
            trail: &trail,
            workspace: Some(WorkspaceSlice {
                azimuth_rad,
                pitch_rad,
            }),
        };
        let mut scene = arm_scene::build_scene(&input, &self.options);
        if teleop && self.options.trail {
            // The target's trail beside the tool's (the scene's trail).
            let targets: Vec<Point3<f64>> = self.teleop.trail.iter().map(|p| p.target).collect();
            scene.add_polyline(&targets, TELEOP_TARGET_TRAIL_COLOR);
        }
        self.reach.add_to_scene(&mut scene, &self.camera); // the reachability overlay
        scene
    }

    /// The visuals drawn now: the collision geometry's when asked for and known.
    #[must_use]
    pub fn shown_visuals(&self) -> &ArmVisuals {
        match (&self.collision_visuals, self.show_collision) {
            (Some(c), true) => c,
            _ => &self.visuals,
        }
    }

    /// Whether a gripper control applies (the primitive fingers or the file's gripper joints).
    #[must_use]
    pub fn has_gripper(&self) -> bool {
        let v = self.shown_visuals();
        v.has_primitive_fingers() || !v.gripper_joints.is_empty()
    }

    /// Zooms the camera by `factor` (above 1: farther), at most ×1.5 or ÷1.5 a call (one
    /// fast wheel flick), and never farther than [`MAX_VIEW_DISTANCE_FACTOR`] times the
    /// arm's framing distance (so the arm cannot shrink to a few pixels).
    pub fn zoom_view(&mut self, factor: f64) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        self.camera.zoom(factor.clamp(1.0 / 1.5, 1.5));
        let max = MAX_VIEW_DISTANCE_FACTOR * default_camera_distance(&self.arm);
        self.camera.distance_m = self.camera.distance_m.min(max);
    }

    /// Frames the solid arm in the camera (for a view `aspect` = width / height), keeping
    /// the camera's direction.
    pub fn fit_camera(&mut self, aspect: f64) {
        let mut options = SceneOptions::arm_only_flat();
        options.flat_lighting = false;
        let mut only_arm = self.clone();
        only_arm.options = options;
        only_arm.mode = Mode::Fk;
        only_arm.animation = None;
        if let Some((min, max)) = only_arm.scene().bounds() {
            self.camera.fit_box(&min, &max, aspect);
        }
    }
}

#[cfg(test)]
mod tests {
    use lv5150_kin::Arm;

    use super::*;

    #[test]
    fn zooming_out_is_bounded() {
        let Ok(mut state) = AppState::new(Arm::lab_volt_5150()) else {
            return;
        };
        let start = state.camera.distance_m;
        state.zoom_view(100.0);
        assert!((state.camera.distance_m - 1.5 * start).abs() < 1e-12);
        for _ in 0..100 {
            state.zoom_view(100.0);
        }
        let max = MAX_VIEW_DISTANCE_FACTOR * default_camera_distance(&state.arm);
        assert!((state.camera.distance_m - max).abs() < 1e-12);
        state.zoom_view(f64::NAN);
        assert!((state.camera.distance_m - max).abs() < 1e-12);
    }
}
