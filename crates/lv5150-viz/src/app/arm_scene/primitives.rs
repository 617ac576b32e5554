//! The built-in look of an arm: boxes and cylinders sized from its DH lengths.

use std::sync::Arc;

use lv5150_kin::{Arm, DhParams};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::visuals::{ArmVisuals, FINGER_HALF_THICKNESS_M, FrameRef, PartKind, VisualPart};
use crate::error::VizError;
use crate::mesh::Mesh;

impl ArmVisuals {
    /// Primitive visuals (boxes and cylinders) sized from the arm's DH lengths: a Lab-Volt
    /// look-alike that works for any arm of the family.
    ///
    /// # Errors
    /// [`VizError::InvalidMesh`] only if the DH lengths make a primitive degenerate, which a
    /// valid [`Arm`] does not.
    pub fn primitives(arm: &Arm) -> Result<Self, VizError> {
        let dh = arm.dh();
        let shapes = Shapes::new()?;
        let mut parts = body_parts(&shapes, dh);
        parts.extend(wrist_and_gripper_parts(&shapes, dh));
        Ok(Self {
            parts,
            gripper_joints: Vec::new(),
        })
    }
}

/// The two unit meshes every primitive part scales: a box and a cylinder along z.
struct Shapes {
    unit_box: Arc<Mesh>,
    unit_cylinder: Arc<Mesh>,
}

impl Shapes {
    fn new() -> Result<Self, VizError> {
        Ok(Self {
            unit_box: Arc::new(Mesh::cuboid(&Vector3::repeat(0.5))?),
            unit_cylinder: Arc::new(Mesh::cylinder(0.5, 1.0, 32)?),
        })
    }

    /// A box of `size` centred at `center` in `frame`.
    fn boxed(
        &self,
        frame: FrameRef,
        center: Vector3<f64>,
        size: Vector3<f64>,
        kind: PartKind,
    ) -> VisualPart {
        VisualPart {
            frame,
            frame_from_mesh: Isometry3::from_parts(
                Translation3::from(center),
                UnitQuaternion::identity(),
            ),
            mesh: Arc::clone(&self.unit_box),
            scale: size,
            kind,
            finger_side: None,
            symmetric: true,
            color: None,
            joint_steps: Vec::new(),
        }
    }

    /// A cylinder of `radius_m` and `length_m` along the z axis of `pose` in `frame`.
    fn cylinder(
        &self,
        frame: FrameRef,
        pose: Isometry3<f64>,
        radius_m: f64,
        length_m: f64,
        kind: PartKind,
    ) -> VisualPart {
        VisualPart {
            frame,
            frame_from_mesh: pose,
            mesh: Arc::clone(&self.unit_cylinder),
            scale: Vector3::new(2.0 * radius_m, 2.0 * radius_m, length_m),
            kind,
            finger_side: None,
            symmetric: true,
            color: None,
            joint_steps: Vec::new(),
        }
    }
}

/// The pedestal, turntable, upper arm and forearm, each with its joint's cylinder.
fn body_parts(shapes: &Shapes, dh: &DhParams) -> Vec<VisualPart> {
    let along_z = Isometry3::identity();
    let pedestal_height_m = (0.25 * dh.d1).clamp(0.0, 0.06);
    let column_m = (dh.d1 - pedestal_height_m).max(0.01);
    let link_width = |len: f64| (0.22 * len).clamp(0.02, 0.06);
    vec![
        shapes.cylinder(
            FrameRef::Base,
            Isometry3::translation(0.0, 0.0, pedestal_height_m / 2.0),
            0.09,
            pedestal_height_m.max(0.005),
            PartKind::Pedestal,
        ),
        // Frame 1: x radial, y up (the base's z), z the shoulder axis.
        shapes.boxed(
            FrameRef::Link(0),
            Vector3::new(dh.a1 / 2.0, -column_m / 2.0, 0.0),
            Vector3::new(0.10 + dh.a1.abs(), column_m, 0.10),
            PartKind::Turntable,
        ),
        shapes.cylinder(
            FrameRef::Link(0),
            along_z,
            0.035,
            0.115,
            PartKind::Turntable,
        ),
        // Frame 2 sits at the elbow; the upper arm runs along its x from −a2 to 0.
        shapes.boxed(
            FrameRef::Link(1),
            Vector3::new(-dh.a2 / 2.0, 0.0, 0.0),
            Vector3::new(dh.a2, link_width(dh.a2) * 0.8, link_width(dh.a2)),
            PartKind::UpperArm,
        ),
        shapes.cylinder(FrameRef::Link(1), along_z, 0.03, 0.085, PartKind::UpperArm),
        // Frame 3 sits at the wrist; the forearm runs along its x from −a3 to 0.
        shapes.boxed(
            FrameRef::Link(2),
            Vector3::new(-dh.a3 / 2.0, 0.0, 0.0),
            Vector3::new(dh.a3, link_width(dh.a3) * 0.65, link_width(dh.a3) * 0.85),
            PartKind::Forearm,
        ),
        shapes.cylinder(FrameRef::Link(2), along_z, 0.024, 0.07, PartKind::Forearm),
    ]
}

/// The wrist's roll housing, the gripper's palm (and what sits behind it) and its two
/// fingers, which the gripper opening moves apart.
fn wrist_and_gripper_parts(shapes: &Shapes, dh: &DhParams) -> Vec<VisualPart> {
    let mut parts = Vec::new();
    // Frame 4: z is the approach (roll) axis; the roll housing runs along it.
    let housing_m = (0.5 * dh.d5).clamp(0.01, 0.06);
    parts.push(shapes.cylinder(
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
        parts.push(shapes.boxed(
            FrameRef::Link(4),
            Vector3::new(0.0, 0.0, palm_z - 0.01 - behind_palm_m / 2.0),
            Vector3::new(0.03, 0.03, behind_palm_m),
            PartKind::Gripper,
        ));
    }
    parts.push(shapes.boxed(
        FrameRef::Link(4),
        Vector3::new(0.0, 0.0, palm_z),
        Vector3::new(0.03, 0.085, 0.02),
        PartKind::Gripper,
    ));
    for side in [-1.0, 1.0] {
        let mut finger = shapes.boxed(
            FrameRef::Link(4),
            Vector3::new(0.0, 0.0, -finger_len_m / 2.0 + 0.001),
            Vector3::new(0.02, 2.0 * FINGER_HALF_THICKNESS_M, finger_len_m + 0.002),
            PartKind::Gripper,
        );
        finger.finger_side = Some(side);
        parts.push(finger);
    }
    parts
}

#[cfg(test)]
mod tests {
    use lv5150_kin::Arm;

    use super::*;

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
