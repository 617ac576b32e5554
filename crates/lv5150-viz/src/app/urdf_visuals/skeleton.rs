//! The look of a robot whose meshes could not be read: each link a capsule from its origin
//! (the joint it hangs on) to each child link's origin, on the link's DH frame, all of one
//! radius sized from the arm's length. The same on the desktop and the page, and in
//! proportion to the arm (not the Lab-Volt's blocks).

use std::sync::Arc;

use lv5150_kin::urdf::UrdfModel;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::frame_and_kind;
use crate::app::arm_scene::VisualPart;
use crate::error::VizError;
use crate::mesh::Mesh;

/// A link shorter than this (m) between two joints gets no capsule (coincident frames).
const MIN_SEGMENT_M: f64 = 1e-3;

/// The capsules' radius as a fraction of the arm's length (the sum of its segments)…
const RADIUS_FRACTION: f64 = 0.025;
/// … within these bounds (m).
const RADIUS_RANGE_M: (f64, f64) = (0.003, 0.03);

/// Why the capsules are shown and how to supply the meshes, for the summary.
#[cfg(target_arch = "wasm32")]
pub const HOW_TO_SUPPLY_MESHES: &str = "its meshes could not be read, so its links are drawn as \
     capsules between the joints: drop the robot's folder or a .zip of it (the URDF with its \
     meshes) on the page";
/// Why the capsules are shown and how to supply the meshes, for the summary.
#[cfg(not(target_arch = "wasm32"))]
pub const HOW_TO_SUPPLY_MESHES: &str = "its meshes could not be read, so its links are drawn as \
     capsules between the joints: open the URDF where its mesh paths point (relative paths \
     next to the file, package:// in the file's package folder or under ROS_PACKAGE_PATH)";

/// One segment: the DH frame it rides on and its ends in that frame.
struct Segment {
    dh_frame: usize,
    from: Point3<f64>,
    to: Point3<f64>,
}

/// The capsules of `model`'s rigid links, one per joint from the parent link's origin to the
/// child's; empty when every link has its origin in one place.
///
/// # Errors
/// [`VizError::InvalidMesh`] never in practice (the radius and lengths are finite and
/// positive).
pub(super) fn skeleton_parts(model: &UrdfModel) -> Result<Vec<VisualPart>, VizError> {
    let segments: Vec<Segment> = model
        .joints
        .iter()
        .filter_map(|joint| {
            let parent = model.links.get(joint.parent)?;
            let child = model.links.get(joint.child)?;
            if !parent.moving_joints.is_empty() || !child.moving_joints.is_empty() {
                return None; // a finger on a gripper joint
            }
            let from = parent.dh_frame_from_link * Point3::origin();
            let to = parent.dh_frame_from_link
                * Point3::from(joint.parent_from_joint.translation.vector);
            ((to - from).norm() >= MIN_SEGMENT_M).then_some(Segment {
                dh_frame: parent.dh_frame,
                from,
                to,
            })
        })
        .collect();
    let arm_length: f64 = segments.iter().map(|s| (s.to - s.from).norm()).sum();
    let radius = (RADIUS_FRACTION * arm_length).clamp(RADIUS_RANGE_M.0, RADIUS_RANGE_M.1);
    segments
        .iter()
        .map(|s| {
            let along = s.to - s.from;
            let length = along.norm();
            let rotation =
                UnitQuaternion::rotation_between(&Vector3::z(), &along).unwrap_or_else(|| {
                    // Antiparallel to z: a half turn about x.
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                });
            let centre = Translation3::from(nalgebra::center(&s.from, &s.to).coords);
            let (frame, kind) = frame_and_kind(s.dh_frame);
            Ok(VisualPart::rigid(
                frame,
                Isometry3::from_parts(centre, rotation),
                Arc::new(Mesh::capsule(radius, length, 16, 6)?),
                Vector3::repeat(1.0),
                kind,
            ))
        })
        .collect()
}
