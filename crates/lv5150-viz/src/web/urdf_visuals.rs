//! Another arm from a URDF text: the kinematics from the core's loader, the visuals from the
//! links' primitives, each on the DH frame its link rides on.
//!
//! Mesh visuals are skipped (a browser has no file system to resolve them against); the
//! summary says how many. A URDF whose visuals are all meshes keeps the primitive look-alike
//! of [`ArmVisuals::primitives`] sized from its own DH lengths.

use std::sync::Arc;

use lv5150_kin::urdf::{Geometry, UrdfModel, UrdfOptions, load_urdf_str};
use nalgebra::Vector3;

use crate::app::AppError;
use crate::app::arm_scene::{ArmVisuals, FrameRef, PartKind, VisualPart};
use crate::app::state::AppState;
use crate::{Mesh, VizError};

/// What loading a URDF gave.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadSummary {
    /// The robot's name.
    pub robot: String,
    /// Primitive visuals drawn.
    pub primitives: usize,
    /// Mesh visuals left out.
    pub meshes_skipped: usize,
}

impl std::fmt::Display for LoadSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} primitive visuals", self.robot, self.primitives)?;
        if self.meshes_skipped > 0 {
            write!(
                f,
                ", {} mesh visuals not drawn (meshes are not loaded in the browser)",
                self.meshes_skipped
            )?;
        }
        if self.primitives == 0 {
            write!(f, "; showing primitives sized from its DH lengths")?;
        }
        Ok(())
    }
}

/// The visuals of `model`'s links that are primitives (box, cylinder, capsule, sphere), each
/// on its DH frame, coloured by the part of the arm it belongs to; and how many mesh visuals
/// were left out.
///
/// # Errors
/// [`VizError::InvalidMesh`] for a primitive whose size the renderer refuses (the loader
/// already rejects non-positive and huge sizes, so in practice never).
pub fn visuals_from_model(model: &UrdfModel) -> Result<(ArmVisuals, usize), VizError> {
    let unit_box = Arc::new(Mesh::cuboid(&Vector3::repeat(0.5))?);
    let unit_cylinder = Arc::new(Mesh::cylinder(0.5, 1.0, 32)?);
    let unit_sphere = Arc::new(Mesh::sphere(0.5, 24, 12)?);
    let mut parts = Vec::new();
    let mut skipped = 0;
    for link in &model.links {
        let (frame, kind) = match link.dh_frame {
            0 => (FrameRef::Base, PartKind::Pedestal),
            1 => (FrameRef::Link(0), PartKind::Turntable),
            2 => (FrameRef::Link(1), PartKind::UpperArm),
            3 => (FrameRef::Link(2), PartKind::Forearm),
            4 => (FrameRef::Link(3), PartKind::Wrist),
            5 => (FrameRef::Link(4), PartKind::Gripper),
            _ => (FrameRef::Tool, PartKind::Gripper),
        };
        for visual in &link.visuals {
            let frame_from_mesh = link.dh_frame_from_link * visual.link_from_geometry;
            let (mesh, scale) = match &visual.geometry {
                Geometry::Box { size } => (Arc::clone(&unit_box), *size),
                Geometry::Cylinder { radius, length } => (
                    Arc::clone(&unit_cylinder),
                    Vector3::new(2.0 * radius, 2.0 * radius, *length),
                ),
                Geometry::Capsule { radius, length } => (
                    Arc::new(Mesh::capsule(*radius, *length, 24, 8)?),
                    Vector3::repeat(1.0),
                ),
                Geometry::Sphere { radius } => {
                    (Arc::clone(&unit_sphere), Vector3::repeat(2.0 * radius))
                }
                Geometry::Mesh { .. } => {
                    skipped += 1;
                    continue;
                }
            };
            parts.push(VisualPart {
                frame,
                frame_from_mesh,
                mesh,
                scale,
                kind,
                finger_side: None,
                symmetric: !matches!(visual.geometry, Geometry::Capsule { .. }),
            });
        }
    }
    if parts.is_empty() {
        return Ok((ArmVisuals::primitives(&model.arm)?, skipped));
    }
    Ok((ArmVisuals { parts }, skipped))
}

/// Replaces the viewer's arm by the one `xml` describes (`name` is the file's name, for
/// messages), keeping the view options and the camera's direction. On error the state is
/// unchanged.
///
/// # Errors
/// [`AppError::Urdf`] with the loader's reason: malformed XML, not an arm of the family,
/// meshes that cannot be resolved, too large.
pub fn load_urdf_text(
    state: &mut AppState,
    name: &str,
    xml: &str,
) -> Result<LoadSummary, AppError> {
    let urdf_error = |reason: String| AppError::Urdf {
        path: name.into(),
        reason,
    };
    let options = UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    };
    let model = load_urdf_str(xml, &options).map_err(|e| urdf_error(e.to_string()))?;
    let (visuals, meshes_skipped) = visuals_from_model(&model)?;
    let summary = LoadSummary {
        robot: model.name.clone(),
        primitives: if has_primitives(&model) {
            visuals.parts.len()
        } else {
            0
        },
        meshes_skipped,
    };
    let mut next = AppState::new(model.arm)?;
    next.visuals = visuals;
    next.model_source = format!("{name} ({summary})");
    next.options = state.options;
    next.mode = state.mode;
    next.gripper_mm = state.gripper_mm;
    next.camera.yaw_rad = state.camera.yaw_rad;
    next.camera.pitch_rad = state.camera.pitch_rad;
    if next.mode == crate::app::state::Mode::Ik {
        next.solve();
    }
    *state = next;
    Ok(summary)
}

fn has_primitives(model: &UrdfModel) -> bool {
    model
        .links
        .iter()
        .flat_map(|l| &l.visuals)
        .any(|v| !matches!(v.geometry, Geometry::Mesh { .. }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lv5150_kin::Arm;

    const LV5150: &str = include_str!("../../../../assets/lv5150/lv5150.urdf");

    #[test]
    fn the_shipped_urdf_loads_with_its_primitives() {
        let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
        let summary = load_urdf_text(&mut state, "lv5150.urdf", LV5150).unwrap();
        assert!(summary.primitives > 5, "{summary}");
        assert!(state.model_source.contains("lv5150.urdf"));
        let q = state.q();
        let preset = Arm::lab_volt_5150();
        let d = state.arm.fk(&q).translation.vector - preset.fk(&q).translation.vector;
        assert!(d.norm() < 1e-9);
        assert!(!state.scene().instances.is_empty());
    }

    #[test]
    fn a_bad_urdf_is_an_error_and_leaves_the_state() {
        let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
        let before = state.model_source.clone();
        for text in ["", "<robot", "<robot name='x'/>", "\u{0}\u{ffff}"] {
            assert!(load_urdf_text(&mut state, "bad.urdf", text).is_err());
        }
        assert_eq!(state.model_source, before);
    }
}
