//! The dynamics model of a loaded URDF: the links' `<inertial>` lumped per joint.

use super::UrdfModel;
use crate::dynamics::{Dynamics, RigidBody};

impl Dynamics {
    /// The model of a loaded URDF on its arm's chain ([`crate::Arm::chain`]): each link's
    /// `<inertial>` lumped into the body of the joint it rides on, the gripper's links at
    /// `gripper` values (by joint name; zero when not given), effort limits from
    /// `<limit effort>` (none where it is 0 or missing). A link whose `<inertial>` is not a
    /// rigid body's is lumped as the file gives it and named in
    /// [`Dynamics::doubtful_links`].
    #[must_use]
    pub fn from_model(model: &UrdfModel, gripper: &[(&str, f64)]) -> Dynamics {
        let chain = model.arm.chain();
        let zero = crate::arm::Joints::zeros();
        let values = model.joint_values(&zero, gripper);
        let base_from_link = model.chain_fk(&values);
        let base_from_joint = chain.joint_frames(&zero);
        let mut bodies: [RigidBody; 5] = std::array::from_fn(|_| RigidBody::massless());
        let mut massless_links = Vec::new();
        let mut doubtful = Vec::new();
        for (i, link) in model.links.iter().enumerate() {
            if link.dh_frame == 0 {
                continue;
            }
            if link.inertial.is_massless() {
                massless_links.push(link.name.clone());
                continue;
            }
            if super::warning::inertia_problem(&link.inertial).is_some() {
                doubtful.push(link.name.clone());
            }
            let k = link.dh_frame.min(5) - 1;
            let joint_from_link = base_from_joint[k].inverse() * base_from_link[i];
            let part = RigidBody::from_inertial(&link.inertial).transformed(&joint_from_link);
            bodies[k] = bodies[k].lumped(&part);
        }
        let effort = model.arm_joints.map(|j| {
            let e = model.joints[j].effort;
            if e > 0.0 { e } else { f64::INFINITY }
        });
        let mut sources = vec![format!(
            "masses and inertias from the <inertial> elements of the URDF of {:?}",
            model.name
        )];
        if !doubtful.is_empty() {
            sources.push(format!(
                "the inertias of links {doubtful:?} are not rigid bodies' and are used as the file gives them: the torques are doubtful"
            ));
        }
        Dynamics::from_parts(chain, bodies, effort, massless_links, sources, doubtful)
    }
}
