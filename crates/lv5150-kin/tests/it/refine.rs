//! The constrained refinement of a file's chain (`SerialChain::refine_position_first`), on
//! targets whose orientation the chain cannot take: the position exactly, and one call lands
//! where further calls lead (the nearest orientation, not the point the step cap stopped at).

use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Joints};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::urdf::workspace;

fn so101() -> Option<Arm> {
    let path = workspace().join("../shared/robots/so101/so101.urdf");
    if !path.is_file() {
        eprintln!("no {} beside the checkout: skipped", path.display());
        return None;
    }
    Some(load_urdf(&path, &UrdfOptions::default()).unwrap().arm)
}

/// Poses of configurations spread over the limits, each turned by 0.8–1.5 rad about an axis
/// of its own (xorshift, fixed seed): far from any orientation a five-joint arm takes there.
fn turned_targets(arm: &Arm, n: usize) -> Vec<(Joints, Isometry3<f64>)> {
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let chain = arm.chain();
    (0..n)
        .map(|_| {
            let q = Joints::from_fn(|i, _| lo[i] + (0.1 + 0.8 * next()) * (hi[i] - lo[i]));
            let axis = Vector3::new(next() - 0.5, next() - 0.5, next() - 0.5);
            let turn = UnitQuaternion::from_scaled_axis(axis.normalize() * (0.8 + 0.7 * next()));
            let pose = chain.fk(&q);
            (
                q,
                Isometry3::from_parts(pose.translation, turn * pose.rotation),
            )
        })
        .collect()
}

#[test]
fn one_constrained_refinement_lands_where_further_ones_lead() {
    let Some(arm) = so101() else { return };
    let chain = arm.chain();
    let mut worst = (0.0f64, 0.0f64);
    let (mut reached, mut far) = (0, 0);
    for (seed, target) in turned_targets(&arm, 300) {
        let (q, dp, dr) = chain.refine_position_first(&target, &seed);
        if dp > 1e-9 {
            // A seed a turn of a radian away can lead off the position (the first steps are
            // large): not what this test is about (the tracker seeds from the last command).
            continue;
        }
        reached += 1;
        far += usize::from(dr > 0.3);
        // Where the steps lead: the refinement run again from its own result, until still.
        let mut settled = q;
        for _ in 0..20 {
            settled = chain.refine_position_first(&target, &settled).0;
        }
        worst.0 = worst.0.max((q - settled).amax());
        worst.1 = worst.1.max(dp);
    }
    assert!(
        reached >= 100,
        "only {reached} of 300 seeds kept the position"
    );
    assert!(
        far >= 50,
        "only {far} targets keep more than 0.3 rad the chain cannot take"
    );
    assert!(
        worst.0 < 1e-9,
        "one refinement stopped {:.2e} rad short",
        worst.0
    );
    assert!(worst.1 < 1e-12, "position off by {:.2e} m", worst.1);
}
