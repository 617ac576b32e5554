//! Reachability maps: the core's voxel blocks, computed without the GIL on the batch pool in
//! slabs of x layers (Python's signals are checked between slabs), returned as numpy arrays
//! and wrapped in `lv5150.reach.ReachabilityMap` (whose writers, `.npz` and PLY, are Python).

use lv5150_kin::{Arm, ReachGrid};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;

use crate::batch::buffer;
use crate::convert::vector3;
use crate::error::{model_error, value_error};
use crate::parallel::pool;

/// `reachability_grid`'s `(origin, shape)`.
pub(crate) type GridParts<'py> = (Bound<'py, PyArray1<f64>>, (usize, usize, usize));

/// IK solves (voxels × pitches) between two checks for Python signals (whole x layers, at
/// least one): the interval is one of work, whatever the number of pitches.
const SLAB_SOLVES: usize = 1 << 19;

/// The grid of `reachability_map`: `bounds` `((3,), (3,))` or the arm's reach box.
pub(crate) fn grid(
    arm: &Arm,
    resolution: f64,
    pitches: usize,
    check_collisions: bool,
    bounds: Option<&Bound<'_, PyAny>>,
) -> PyResult<ReachGrid> {
    needs_collision(arm, check_collisions)?;
    let (lower, upper) = match bounds {
        None => arm.reach_bounds(),
        Some(b) => {
            let (lo, hi): (Bound<'_, PyAny>, Bound<'_, PyAny>) = b.extract().map_err(|_| {
                value_error("bounds must be a pair (lower, upper) of (3,) positions (m)")
            })?;
            (vector3(&lo, "bounds[0]")?, vector3(&hi, "bounds[1]")?)
        }
    };
    ReachGrid::new(lower, upper, resolution, pitches, check_collisions).map_err(|e| model_error(&e))
}

/// A `ValueError` when collisions are to be checked on an arm without a collision model.
fn needs_collision(arm: &Arm, check_collisions: bool) -> PyResult<()> {
    if check_collisions && arm.collision().is_none() {
        return Err(value_error(
            "check_collisions=True needs a collision model: load the arm with \
             Arm.from_urdf(path, collision=True)",
        ));
    }
    Ok(())
}

/// The fractions of a block as a float32 array of shape `size`.
pub(crate) fn block<'py>(
    py: Python<'py>,
    arm: &Arm,
    grid: &ReachGrid,
    start: [usize; 3],
    size: [usize; 3],
) -> PyResult<Bound<'py, PyAny>> {
    // Checked before anything is allocated: the block within the grid (so its size is at
    // most the grid's, whose product fits), then a fallible buffer (MemoryError, not abort).
    if (0..3).any(|a| {
        start[a]
            .checked_add(size[a])
            .is_none_or(|e| e > grid.shape[a])
    }) {
        return Err(model_error(&lv5150_kin::ModelError::InvalidGrid {
            reason: format!(
                "block {start:?} + {size:?} is not within the grid {:?}",
                grid.shape
            ),
        }));
    }
    let layer = size[1] * size[2];
    let per_slab = (SLAB_SOLVES / layer.saturating_mul(grid.pitches).max(1)).max(1);
    let pool = pool()?;
    let mut out: Vec<f32> = buffer(size[0] * layer, 1, 0.0)?;
    out.clear();
    let mut i = 0;
    while i < size[0] {
        let n = per_slab.min(size[0] - i);
        let slab = py
            .detach(|| {
                pool.install(|| {
                    arm.reachability_block(
                        grid,
                        [start[0] + i, start[1], start[2]],
                        [n, size[1], size[2]],
                        &|_| {},
                    )
                })
            })
            .map_err(|e| model_error(&e))?;
        out.extend_from_slice(&slab);
        py.check_signals()?;
        i += n;
    }
    if size[0] == 0 {
        // An empty block still checks that it lies within the grid.
        arm.reachability_block(grid, start, size, &|_| {})
            .map_err(|e| model_error(&e))?;
    }
    Ok(PyArray1::from_vec(py, out)
        .reshape(size.to_vec())?
        .into_any())
}

/// `Arm.reachability_map`: the whole grid, wrapped in `lv5150.reach.ReachabilityMap`.
pub(crate) fn map<'py>(
    py: Python<'py>,
    arm: &Arm,
    resolution: f64,
    pitches: usize,
    check_collisions: bool,
    bounds: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let grid = grid(arm, resolution, pitches, check_collisions, bounds)?;
    let fractions = block(py, arm, &grid, [0; 3], grid.shape)?;
    wrap(py, fractions, &grid, arm.name())
}

/// `lv5150.reach.ReachabilityMap(fractions, origin, resolution, pitches, robot)`, `robot`
/// the arm's name (stored by `save_npz`, so that another arm's map is refused).
pub(crate) fn wrap<'py>(
    py: Python<'py>,
    fractions: Bound<'py, PyAny>,
    grid: &ReachGrid,
    robot: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let origin = PyArray1::from_slice(py, grid.origin.as_slice());
    py.import(intern!(py, "lv5150.reach"))?
        .getattr(intern!(py, "ReachabilityMap"))?
        .call1((fractions, origin, grid.resolution, grid.pitches, robot))
}

/// A grid given by its parts (the Dask path's), checked by the core.
pub(crate) fn grid_of(
    arm: &Arm,
    origin: &Bound<'_, PyAny>,
    resolution: f64,
    shape: [usize; 3],
    pitches: usize,
    check_collisions: bool,
) -> PyResult<ReachGrid> {
    let origin = vector3(origin, "origin")?;
    let upper = origin + Vector3::from_fn(|a, _| shape[a] as f64 * resolution);
    needs_collision(arm, check_collisions)?;
    let grid = ReachGrid::new(origin, upper, resolution, pitches, check_collisions)
        .map_err(|e| model_error(&e))?;
    if grid.shape != shape {
        return Err(value_error(format!(
            "shape {shape:?} is not a grid at resolution {resolution} m (rounding gives {:?})",
            grid.shape
        )));
    }
    Ok(grid)
}
