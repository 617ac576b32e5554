//! URDF loading: the assets, generated family members, the hostile corpus.

mod allowed;
mod assets;
mod corpus;
mod hostile;
mod memory;
mod packages;
mod properties;
mod real;
mod real_files;
mod writer;
mod xacro;

use lv5150_kin::Joints;
use lv5150_kin::urdf::UrdfModel;
use nalgebra::Isometry3;

/// The workspace root.
pub fn workspace() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Largest difference between two poses: translation (m) and rotation (rad).
pub fn pose_diff(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    dp.max(dr)
}

/// Checks, for one configuration, that the analytic model is the URDF chain: the tool by
/// `Arm::fk` and every link by `world_from_links`, against the generic chain FK.
pub fn check_model_is_chain(model: &UrdfModel, q: &Joints, fingers: f64, tol: f64) {
    let others: Vec<(&str, f64)> = model
        .joints
        .iter()
        .filter(|j| j.arm_joint.is_none() && j.mimic.is_none())
        .map(|j| (j.name.as_str(), fingers))
        .collect();
    let values = model.joint_values(q, &others);
    let chain = model.chain_fk(&values);
    let analytic = model.world_from_links(q, &values);
    let tool = model.arm.fk(q);
    let d = pose_diff(&chain[model.tool_link], &tool);
    assert!(
        d <= tol,
        "tool: analytic FK differs from the chain by {d:e} at {q:?}"
    );
    for (i, link) in model.links.iter().enumerate() {
        let d = pose_diff(&chain[i], &analytic[i]);
        assert!(d <= tol, "link {}: differs by {d:e} at {q:?}", link.name);
    }
}
