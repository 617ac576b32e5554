//! Reachability maps: where the gripper gets to, and at how many approach angles.
//!
//! A voxel grid over the arm's workspace; for each voxel the fraction of `pitches` approach
//! angles `p_k = −π + (k + ½)·2π/pitches` (roll 0) at which [`Arm::ik_xyzpr`] of the voxel's
//! centre `origin + (i + ½)·resolution` succeeds from [`Arm::home`], within the limits, and,
//! when asked, without collision. A voxel block ([`Arm::reachability_block`]) is computed on
//! its own, so that a map can be split over processes or machines and gathered.
//!
//! The kernel is exactly `ik_xyzpr(..).is_ok()`; its shortcuts skip a voxel, or a pitch at a
//! voxel, every candidate of which has its wrist point out of the reach of the upper arm and
//! forearm by more than a micron (plus the tool's offset from the flange and a file's fit),
//! where IK fails without a solve.
//!
//! This file holds the grid, the map and the `Arm` methods that make them; `voxel.rs` what one
//! voxel answers (a pitch's IK yes/no, the lanes' column, the out-of-reach shortcuts).

mod voxel;

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::arm::Arm;
use crate::batch::ik_simd::IkKernel;
use crate::error::ModelError;
use crate::format::Sig;
use crate::ik::IkOptions;

/// The most voxels one map or block may have (about 10⁹, 4 GB of fractions; it fits a 32-bit
/// `usize` too): split larger maps into blocks.
pub const MAX_VOXELS: usize = 1 << 30;
/// The most approach angles per voxel.
pub const MAX_PITCHES: usize = 1 << 16;

/// A voxel grid and the question asked of each voxel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachGrid {
    /// The corner of voxel (0, 0, 0), root frame (m).
    pub origin: Vector3<f64>,
    /// The edge of a voxel (m).
    pub resolution: f64,
    /// Voxels along x, y, z.
    pub shape: [usize; 3],
    /// Approach angles per voxel.
    pub pitches: usize,
    /// Count only solutions without collision (when the arm has a collision model).
    pub check_collisions: bool,
}

impl ReachGrid {
    /// A grid covering the box `lower..upper` (root frame, m) with voxels of `resolution`:
    /// `ceil((upper − lower) / resolution)` voxels an axis, at least one.
    ///
    /// # Errors
    /// [`ModelError::InvalidGrid`] for a resolution that is not positive and finite, bounds
    /// that are not finite or not ordered, no pitch or more than [`MAX_PITCHES`], or more than
    /// [`MAX_VOXELS`] voxels.
    pub fn new(
        lower: Vector3<f64>,
        upper: Vector3<f64>,
        resolution: f64,
        pitches: usize,
        check_collisions: bool,
    ) -> Result<ReachGrid, ModelError> {
        let bad = |reason: String| Err(ModelError::InvalidGrid { reason });
        if !(resolution.is_finite() && resolution > 0.0) {
            return bad(format!(
                "resolution {} m must be positive and finite",
                Sig(resolution)
            ));
        }
        if !(lower
            .iter()
            .chain(upper.iter())
            .all(|v| v.abs() <= crate::pose::MAX_COORDINATE))
        {
            return bad(format!(
                "bounds {lower:?} .. {upper:?} must be finite, within {} m",
                crate::pose::MAX_COORDINATE
            ));
        }
        if (0..3).any(|a| lower[a] >= upper[a]) {
            return bad(format!("bounds {lower:?} .. {upper:?} are not ordered"));
        }
        if pitches == 0 || pitches > MAX_PITCHES {
            return bad(format!("pitches {pitches} must be from 1 to {MAX_PITCHES}"));
        }
        let mut shape = [0usize; 3];
        let mut total = 1.0;
        for a in 0..3 {
            // A hair of rounding does not add a layer of voxels.
            let n = ((upper[a] - lower[a]) / resolution * (1.0 - 1e-12))
                .ceil()
                .max(1.0);
            total *= n;
            if total > MAX_VOXELS as f64 {
                return bad(format!(
                    "more than {MAX_VOXELS} voxels at {} m: split the map into blocks",
                    Sig(resolution)
                ));
            }
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            {
                shape[a] = n as usize; // n ≤ MAX_VOXELS, a whole positive number
            }
        }
        Ok(ReachGrid {
            origin: lower,
            resolution,
            shape,
            pitches,
            check_collisions,
        })
    }

    /// The number of voxels.
    #[must_use]
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether the grid has no voxel (never, for a grid made by [`ReachGrid::new`]).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The centre of voxel `(i, j, k)`: `origin + (index + ½)·resolution` (root frame, m).
    #[must_use]
    pub fn centre(&self, index: [usize; 3]) -> Vector3<f64> {
        self.origin + Vector3::from_fn(|a, _| (index[a] as f64 + 0.5) * self.resolution)
    }

    /// Approach angle `k`: `−π + (k + ½)·2π/pitches` (rad).
    #[must_use]
    pub fn pitch(&self, k: usize) -> f64 {
        -PI + (k as f64 + 0.5) * (2.0 * PI / self.pitches as f64)
    }

    /// The map of this grid with `fractions` (C order, `z` fastest; as many as voxels, as
    /// [`Arm::reachability_block`] of the whole grid gives them).
    #[must_use]
    pub fn with_fractions(&self, fractions: Vec<f32>) -> ReachabilityMap {
        ReachabilityMap {
            fractions,
            shape: self.shape,
            origin: self.origin,
            resolution: self.resolution,
            pitches: self.pitches,
        }
    }
}

/// The fractions of a grid's voxels, C order (`z` fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct ReachabilityMap {
    /// Per voxel, the fraction of the approach angles that solve, `index = (i·ny + j)·nz + k`.
    pub fractions: Vec<f32>,
    /// Voxels along x, y, z.
    pub shape: [usize; 3],
    /// The corner of voxel (0, 0, 0), root frame (m).
    pub origin: Vector3<f64>,
    /// The edge of a voxel (m).
    pub resolution: f64,
    /// Approach angles per voxel.
    pub pitches: usize,
}

impl ReachabilityMap {
    /// The fraction of voxel `(i, j, k)`, `None` outside the grid.
    #[must_use]
    pub fn get(&self, index: [usize; 3]) -> Option<f32> {
        let [nx, ny, nz] = self.shape;
        let [i, j, k] = index;
        (i < nx && j < ny && k < nz).then(|| self.fractions[(i * ny + j) * nz + k])
    }
}

impl Arm {
    /// The box (root frame, m) around the arm's reach sphere: centred on the shoulder (the
    /// base axis at height d1, through the mount), radius `|a1| + a2 + a3 + √(a4² + d5²)`
    /// plus the tool point's offset from the flange, plus the fit of a file's chain.
    #[must_use]
    pub fn reach_bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let dh = self.dh();
        let radius = dh.a1.abs() + dh.a2 + dh.a3 + dh.a4.hypot(dh.d5) + self.reach_margin();
        let shoulder = self.spec().mount * nalgebra::Point3::new(0.0, 0.0, dh.d1);
        let r = Vector3::repeat(radius);
        (shoulder.coords - r, shoulder.coords + r)
    }

    /// The map over [`Arm::reach_bounds`] (or `bounds`) at `resolution` (m), `pitches`
    /// approach angles a voxel (see the module documentation), in parallel with the feature
    /// `parallel`.
    ///
    /// ```
    /// use lv5150_kin::Arm;
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let map = arm.reachability_map(0.1, 8, false, None)?;
    /// assert_eq!(map.fractions.len(), map.shape.iter().product::<usize>());
    /// assert!(map.fractions.iter().any(|&f| f > 0.0));
    /// # Ok::<(), lv5150_kin::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// As [`ReachGrid::new`].
    pub fn reachability_map(
        &self,
        resolution: f64,
        pitches: usize,
        check_collisions: bool,
        bounds: Option<(Vector3<f64>, Vector3<f64>)>,
    ) -> Result<ReachabilityMap, ModelError> {
        self.map_with(resolution, pitches, check_collisions, bounds, true)
    }

    /// [`Arm::reachability_map`] without the collision check, every pitch of every voxel by
    /// the scalar path one at a time (no SIMD lanes): the reference the lanes are tested
    /// against, and the benchmarks' in-run baseline. Not part of the stable API.
    ///
    /// # Errors
    /// As [`ReachGrid::new`].
    #[doc(hidden)]
    pub fn reachability_map_scalar(
        &self,
        resolution: f64,
        pitches: usize,
        bounds: Option<(Vector3<f64>, Vector3<f64>)>,
    ) -> Result<ReachabilityMap, ModelError> {
        self.map_with(resolution, pitches, false, bounds, false)
    }

    fn map_with(
        &self,
        resolution: f64,
        pitches: usize,
        check_collisions: bool,
        bounds: Option<(Vector3<f64>, Vector3<f64>)>,
        lanes: bool,
    ) -> Result<ReachabilityMap, ModelError> {
        let (lower, upper) = bounds.unwrap_or_else(|| self.reach_bounds());
        let grid = ReachGrid::new(lower, upper, resolution, pitches, check_collisions)?;
        let fractions = self.block_with(&grid, [0; 3], grid.shape, &|_| {}, lanes)?;
        Ok(grid.with_fractions(fractions))
    }

    /// The fractions of the block of `size` voxels from voxel `start` of `grid`, C order
    /// (`z` fastest), equal to the same voxels of the whole map. `progress` is called with
    /// the number of voxels done since its last call (from any thread).
    ///
    /// # Errors
    /// [`ModelError::InvalidGrid`] for a block that is not within the grid or a grid that
    /// [`ReachGrid::new`] would refuse.
    pub fn reachability_block(
        &self,
        grid: &ReachGrid,
        start: [usize; 3],
        size: [usize; 3],
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Vec<f32>, ModelError> {
        self.block_with(grid, start, size, progress, true)
    }

    /// [`Arm::reachability_block`], on the IK lanes where they apply when `lanes`.
    fn block_with(
        &self,
        grid: &ReachGrid,
        start: [usize; 3],
        size: [usize; 3],
        progress: &(dyn Fn(usize) + Sync),
        lanes: bool,
    ) -> Result<Vec<f32>, ModelError> {
        let upper = grid.origin + Vector3::from_fn(|a, _| grid.shape[a] as f64 * grid.resolution);
        let checked = ReachGrid::new(
            grid.origin,
            upper,
            grid.resolution,
            grid.pitches,
            grid.check_collisions,
        )?;
        if checked.shape != grid.shape
            || (0..3).any(|a| {
                start[a]
                    .checked_add(size[a])
                    .is_none_or(|e| e > grid.shape[a])
            })
        {
            return Err(ModelError::InvalidGrid {
                reason: format!(
                    "block {start:?} + {size:?} is not within the grid {:?}",
                    grid.shape
                ),
            });
        }
        let [_, sy, sz] = size;
        let mut out = zeroed_fractions(size)?;
        if out.is_empty() {
            return Ok(out);
        }
        let home = self.home();
        // Without the collision check, a closed-form arm's pitches go four at a time through
        // the IK lanes (a lane the lanes cannot decide for certain goes to the scalar path).
        let kernel = if grid.check_collisions || !lanes {
            None
        } else {
            IkKernel::new(
                self,
                IkOptions {
                    check_collisions: false,
                },
            )
        };
        let column = |c: usize, col: &mut [f32]| {
            let (i, j) = (start[0] + c / sy, start[1] + c % sy);
            let centre = |k: usize| grid.centre([i, j, start[2] + k]);
            match &kernel {
                Some(kernel) => self.column_on_lanes(grid, kernel, centre, &home, col),
                None => {
                    for (k, f) in col.iter_mut().enumerate() {
                        *f = self.voxel_fraction(grid, centre(k), &home);
                    }
                }
            }
            progress(col.len());
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            out.par_chunks_mut(sz)
                .enumerate()
                .for_each(|(c, col)| column(c, col));
        }
        #[cfg(not(feature = "parallel"))]
        for (c, col) in out.chunks_mut(sz).enumerate() {
            column(c, col);
        }
        Ok(out)
    }
}

/// The zeroed fractions of a block of `size` voxels, allocated fallibly: a block the
/// allocator cannot give is [`ModelError::OutOfMemory`] with its voxels and bytes, not an
/// abort.
fn zeroed_fractions(size: [usize; 3]) -> Result<Vec<f32>, ModelError> {
    let voxels = size.iter().try_fold(1usize, |n, &s| n.checked_mul(s));
    let too_large = || ModelError::OutOfMemory {
        what: "reachability block",
        count: voxels.unwrap_or(usize::MAX),
        bytes: size.iter().fold(4u64, |b, &s| b.saturating_mul(s as u64)),
    };
    let voxels = voxels.ok_or_else(too_large)?;
    let mut out = Vec::new();
    out.try_reserve_exact(voxels).map_err(|_| too_large())?;
    out.resize(voxels, 0.0f32);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;

    #[test]
    fn grid_refuses_bad_input() {
        let (lo, hi) = (Vector3::zeros(), Vector3::repeat(1.0));
        for (res, pitches) in [(0.0, 4), (f64::NAN, 4), (-1.0, 4), (0.1, 0), (1e-4, 4)] {
            assert!(
                matches!(
                    ReachGrid::new(lo, hi, res, pitches, false),
                    Err(ModelError::InvalidGrid { .. })
                ),
                "{res} {pitches}"
            );
        }
        assert!(ReachGrid::new(hi, lo, 0.1, 4, false).is_err());
        let g = ReachGrid::new(lo, hi, 0.1, 4, false).unwrap();
        assert_eq!(g.shape, [10, 10, 10]);
        assert!((g.centre([0, 0, 9]) - Vector3::new(0.05, 0.05, 0.95)).norm() < 1e-12);
        assert!((g.pitch(0) + 0.75 * PI).abs() < 1e-12);
        let arm = Arm::lab_volt_5150();
        assert!(
            arm.reachability_block(&g, [5, 0, 0], [6, 1, 1], &|_| {})
                .is_err()
        );
        assert!(
            arm.reachability_block(&g, [usize::MAX, 0, 0], [2, 1, 1], &|_| {})
                .is_err()
        );
    }

    #[test]
    fn a_block_beyond_the_address_space_is_an_error_with_its_size() {
        let huge = 1usize << 60;
        match zeroed_fractions([huge, 1, 1]) {
            Err(ModelError::OutOfMemory { count, bytes, .. }) => {
                assert_eq!((count, bytes), (huge, 1u64 << 62));
            }
            other => panic!("{:?}", other.map(|v| v.len())),
        }
        match zeroed_fractions([usize::MAX, 2, 1]) {
            Err(ModelError::OutOfMemory { count, bytes, .. }) => {
                // The product overflows: both saturate.
                assert_eq!((count, bytes), (usize::MAX, u64::MAX));
            }
            other => panic!("{:?}", other.map(|v| v.len())),
        }
        assert_eq!(zeroed_fractions([2, 3, 4]).unwrap(), vec![0.0; 24]);
    }

    #[test]
    fn blocks_tile_the_map_and_progress_counts_every_voxel() {
        let arm = Arm::lab_volt_5150();
        let map = arm.reachability_map(0.08, 6, false, None).unwrap();
        let (lo, hi) = arm.reach_bounds();
        let grid = ReachGrid::new(lo, hi, 0.08, 6, false).unwrap();
        assert_eq!(grid.shape, map.shape);
        let [nx, ny, nz] = map.shape;
        let done = AtomicUsize::new(0);
        let count = |n: usize| {
            done.fetch_add(n, Ordering::Relaxed);
        };
        let (h, rest) = (nx / 2, nx - nx / 2);
        let a = arm
            .reachability_block(&grid, [0, 0, 0], [h, ny, nz], &count)
            .unwrap();
        let b = arm
            .reachability_block(&grid, [h, 0, 0], [rest, ny, nz], &count)
            .unwrap();
        assert_eq!([a, b].concat(), map.fractions);
        assert_eq!(done.load(Ordering::Relaxed), map.fractions.len());
        // Somewhere reachable at every angle, somewhere not at all (the box's corners).
        assert!(map.fractions.iter().any(|&f| f >= 0.5));
        assert_eq!(map.get([0, 0, 0]), Some(0.0));
        assert_eq!(map.get([nx, 0, 0]), None);
    }
}
