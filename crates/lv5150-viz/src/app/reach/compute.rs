//! Computing a reachability map without freezing the viewer: [`Incremental`] computes a
//! run of voxel rows a step (the page does a step a frame), and on the desktop [`job::Job`]
//! runs the steps on a thread of its own.

use lv5150_kin::{Arm, ModelError, ReachGrid, ReachabilityMap};

/// A map being computed block by block: the same fractions as
/// [`Arm::reachability_map`] on the same grid, a run of rows (`1 × rows × nz` voxels,
/// contiguous in C order) a step.
#[derive(Clone, Debug)]
pub struct Incremental {
    grid: ReachGrid,
    fractions: Vec<f32>,
    /// The next row (`i·ny + j`) to compute.
    next_row: usize,
}

impl Incremental {
    /// A computation of `grid`, nothing done yet.
    #[must_use]
    pub fn new(grid: ReachGrid) -> Self {
        Self {
            fractions: Vec::with_capacity(grid.len()),
            grid,
            next_row: 0,
        }
    }

    /// Computes at least one row and at most `max_voxels` (whole rows, within one x layer);
    /// `true` once every voxel is done.
    ///
    /// # Errors
    /// As [`Arm::reachability_block`] (never for a grid made by [`ReachGrid::new`]).
    pub fn step(&mut self, arm: &Arm, max_voxels: usize) -> Result<bool, ModelError> {
        let [nx, ny, nz] = self.grid.shape;
        if self.next_row >= nx * ny {
            return Ok(true);
        }
        let (i, j) = (self.next_row / ny, self.next_row % ny);
        let rows = (max_voxels / nz).clamp(1, ny - j);
        let block = arm.reachability_block(&self.grid, [i, j, 0], [1, rows, nz], &|_| {})?;
        self.fractions.extend_from_slice(&block);
        self.next_row += rows;
        Ok(self.next_row >= nx * ny)
    }

    /// The grid computed.
    #[must_use]
    pub fn grid(&self) -> &ReachGrid {
        &self.grid
    }

    /// The voxels done and the grid's total.
    #[must_use]
    pub fn progress(&self) -> (usize, usize) {
        (self.fractions.len(), self.grid.len())
    }

    /// The map, once [`Incremental::step`] said it is done (else the voxels not done are 0).
    #[must_use]
    pub fn finish(mut self) -> ReachabilityMap {
        self.fractions.resize(self.grid.len(), 0.0);
        self.grid.with_fractions(self.fractions)
    }
}

#[cfg(not(target_arch = "wasm32"))]
pub mod job {
    //! The desktop's computation: an [`Incremental`] on its own thread, an x layer a step,
    //! stopped between layers when the viewer drops the job (another arm, a new map).
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::{Arc, Mutex};

    use lv5150_kin::{Arm, ReachGrid, ReachabilityMap};

    use super::Incremental;

    #[derive(Debug, Default)]
    struct Shared {
        done: AtomicUsize,
        cancel: AtomicBool,
        result: Mutex<Option<Result<ReachabilityMap, String>>>,
    }

    /// A map computed on a thread; dropping the job stops it.
    #[derive(Debug)]
    pub struct Job {
        shared: Arc<Shared>,
        total: usize,
    }

    impl Drop for Job {
        fn drop(&mut self) {
            self.shared.cancel.store(true, Ordering::Relaxed);
        }
    }

    impl Job {
        /// Starts computing `grid` for `arm`.
        #[must_use]
        pub fn start(arm: Arm, grid: ReachGrid) -> Self {
            let shared = Arc::new(Shared::default());
            let worker = Arc::clone(&shared);
            let total = grid.len();
            let layer = grid.shape[1] * grid.shape[2];
            std::thread::spawn(move || {
                let mut run = Incremental::new(grid);
                let outcome = loop {
                    if worker.cancel.load(Ordering::Relaxed) {
                        return;
                    }
                    match run.step(&arm, layer) {
                        Ok(false) => worker.done.store(run.progress().0, Ordering::Relaxed),
                        Ok(true) => break Ok(run.finish()),
                        Err(e) => break Err(e.to_string()),
                    }
                };
                if let Ok(mut slot) = worker.result.lock() {
                    *slot = Some(outcome);
                }
            });
            Self { shared, total }
        }

        /// The voxels done and the total.
        #[must_use]
        pub fn progress(&self) -> (usize, usize) {
            (self.shared.done.load(Ordering::Relaxed), self.total)
        }

        /// The map (or why not) once the thread is done.
        #[must_use]
        pub fn take(&self) -> Option<Result<ReachabilityMap, String>> {
            self.shared.result.lock().ok()?.take()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_by_block_is_the_whole_map() {
        let arm = Arm::lab_volt_5150();
        let whole = arm.reachability_map(0.06, 6, false, None).unwrap();
        let (lower, upper) = arm.reach_bounds();
        let grid = ReachGrid::new(lower, upper, 0.06, 6, false).unwrap();
        let mut run = Incremental::new(grid);
        let mut steps = 0;
        // 50 voxels a step: rows of nz voxels, never across an x layer.
        while !run.step(&arm, 50).unwrap() {
            steps += 1;
            assert!(steps < 100_000);
        }
        let [nx, ny, nz] = grid.shape;
        assert!(steps + 1 >= nx * ny.div_ceil((50 / nz).max(1)));
        assert_eq!(run.progress(), (grid.len(), grid.len()));
        let map = run.finish();
        assert_eq!(map, whole);
        assert!(map.fractions.iter().any(|&f| f > 0.0) && map.fractions.contains(&0.0));
    }
}
