//! Reachability maps: every voxel's fraction is exactly that of `ik_xyzpr(..).is_ok()` over
//! the pitches (the kernel's shortcut changes no answer), for family members, the Lab-Volt
//! with its limits and collision geometry, and a real URDF refined on its own chain.

use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, CollisionModel, ReachGrid, ReachabilityMap, Xyzpr};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::family_member;

/// The fractions by a loop of `ik_xyzpr` from home, voxel by voxel.
fn by_ik_xyzpr(arm: &Arm, map: &ReachabilityMap, check_collisions: bool) -> Vec<f32> {
    let arm = if check_collisions {
        arm.clone()
    } else {
        arm.without_collision()
    };
    let (lo, hi) = (
        map.origin,
        map.origin + Vector3::from_fn(|a, _| map.shape[a] as f64 * map.resolution),
    );
    let grid = ReachGrid::new(lo, hi, map.resolution, map.pitches, check_collisions).unwrap();
    assert_eq!(grid.shape, map.shape);
    let [nx, ny, nz] = map.shape;
    let mut out = Vec::with_capacity(nx * ny * nz);
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let c = grid.centre([i, j, k]);
                let ok = (0..grid.pitches)
                    .filter(|&p| {
                        let x = Xyzpr::new(c, grid.pitch(p), 0.0);
                        arm.ik_xyzpr(&x, &arm.home()).is_ok()
                    })
                    .count();
                out.push((ok as f64 / grid.pitches as f64) as f32);
            }
        }
    }
    out
}

fn assert_same(map: &ReachabilityMap, expected: &[f32]) {
    let differ: Vec<usize> = (0..expected.len())
        .filter(|&i| map.fractions[i].to_bits() != expected[i].to_bits())
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} voxels differ, first {:?}",
        differ.len(),
        expected.len(),
        &differ[..differ.len().min(5)]
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn map_is_ik_xyzpr_on_family_members(arm in family_member(), cells in 3.0..6.0f64, pitches in 1usize..9) {
        let (lo, hi) = arm.reach_bounds();
        let res = (hi.x - lo.x) / cells;
        let map = arm.reachability_map(res, pitches, false, None).unwrap();
        assert_same(&map, &by_ik_xyzpr(&arm, &map, false));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    /// The map's pitches on the IK lanes (four at a time, across the voxels of a column)
    /// give the fractions of the scalar per-pitch path, to the bit.
    #[test]
    fn map_on_lanes_is_the_scalar_map_on_family_members(arm in family_member(), cells in 4.0..9.0f64, pitches in 1usize..40) {
        let (lo, hi) = arm.reach_bounds();
        let res = (hi.x - lo.x) / cells;
        let map = arm.reachability_map(res, pitches, false, None).unwrap();
        let scalar = arm.reachability_map_scalar(res, pitches, None).unwrap();
        assert_eq!(map.shape, scalar.shape);
        assert_same(&map, &scalar.fractions);
    }
}

#[test]
fn lab_volt_map_on_lanes_is_the_scalar_map_at_36_pitches() {
    let arm = Arm::lab_volt_5150();
    let map = arm.reachability_map(0.04, 36, false, None).unwrap();
    let scalar = arm.reachability_map_scalar(0.04, 36, None).unwrap();
    assert_same(&map, &scalar.fractions);
    let partial = map
        .fractions
        .iter()
        .filter(|&&f| f > 0.0 && f < 1.0)
        .count();
    assert!(partial > map.fractions.len() / 10, "{partial}");
}

#[test]
fn lab_volt_map_is_ik_xyzpr_with_limits_and_collisions() {
    let path = crate::urdf::workspace().join("assets/lv5150/lv5150.urdf");
    let model = load_urdf(path, &UrdfOptions::default()).unwrap();
    let collision = CollisionModel::from_urdf(&model, true).unwrap();
    let arm = model.arm.with_collision(collision);
    let preset = Arm::lab_volt_5150();
    let map = preset.reachability_map(0.06, 12, false, None).unwrap();
    assert_same(&map, &by_ik_xyzpr(&preset, &map, false));
    let reached = map.fractions.iter().filter(|&&f| f > 0.0).count();
    assert!(reached > map.fractions.len() / 10, "{reached}");
    // With collisions: a coarser grid (each solve checks the meshes), a fraction never
    // above the free one.
    let bounds = Some((Vector3::new(-0.3, -0.3, 0.0), Vector3::new(0.3, 0.3, 0.6)));
    let free = arm.reachability_map(0.1, 6, false, bounds).unwrap();
    let walled = arm.reachability_map(0.1, 6, true, bounds).unwrap();
    assert_same(&walled, &by_ik_xyzpr(&arm, &walled, true));
    assert_same(&free, &by_ik_xyzpr(&arm, &free, false));
    assert!(
        free.fractions
            .iter()
            .zip(&walled.fractions)
            .all(|(f, w)| w <= f)
    );
    assert!(
        free.fractions != walled.fractions,
        "no voxel lost to a collision"
    );
}

#[test]
fn refined_urdf_map_is_ik_xyzpr() {
    let dir = crate::urdf::workspace().join("../shared/robots");
    if !dir.is_dir() {
        eprintln!("no ../shared/robots beside the checkout: skipped");
        return;
    }
    let model = load_urdf(dir.join("so101/so101.urdf"), &UrdfOptions::default()).unwrap();
    let arm = model.arm;
    let (lo, hi) = arm.reach_bounds();
    let map = arm
        .reachability_map((hi.x - lo.x) / 5.0, 6, false, None)
        .unwrap();
    assert_same(&map, &by_ik_xyzpr(&arm, &map, false));
    assert!(map.fractions.iter().any(|&f| f > 0.0));
}

/// Set in the child process of `a_block_the_allocator_cannot_give_is_an_error_not_an_abort`.
const HUGE_BLOCK_CHILD: &str = "LV5150_HUGE_BLOCK_CHILD";

/// A block of `MAX_VOXELS` (4 GiB of fractions, an accepted grid) in a process whose address
/// space is limited to 3 GB (`ulimit -v`): the allocation fails, and the block is
/// `ModelError::OutOfMemory` with its voxels and bytes (it was `vec![0.0; n]`: an abort).
#[test]
fn a_block_the_allocator_cannot_give_is_an_error_not_an_abort() {
    if std::env::var_os(HUGE_BLOCK_CHILD).is_some() {
        let arm = Arm::lab_volt_5150();
        let lower = Vector3::new(-0.5, -0.5, 0.0);
        let grid = ReachGrid::new(lower, lower + Vector3::repeat(1.024), 1e-3, 1, false).unwrap();
        assert_eq!(grid.len(), lv5150_kin::limits::MAX_VOXELS);
        // Were the block allocated, its first column would end the process (status 3).
        let result = arm.reachability_block(&grid, [0; 3], grid.shape, &|_| std::process::exit(3));
        let err = result.map(|v| v.len()).unwrap_err();
        assert!(
            matches!(err, lv5150_kin::ModelError::OutOfMemory { count, bytes, .. }
                if count == 1 << 30 && bytes == 1 << 32),
            "{err:?}"
        );
        println!("child: {err}");
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 3000000 && exec \"$0\" --exact reach::a_block_the_allocator_cannot_give_is_an_error_not_an_abort --nocapture --test-threads 1")
        .arg(exe)
        .env(HUGE_BLOCK_CHILD, "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success()
            && stdout.contains("child: reachability block of 1073741824 values (4294967296 bytes)"),
        "{:?}\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}
