//! `lv5150.Arm`: planned moves and reachability maps.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::{CartesianOptions, Profile};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{finite_joints, pose};
use crate::error::{plan_error, value_error};
use crate::interrupt::detach_interruptible;
use crate::reach;

use super::PyArm;
use crate::effort::{trajectory_to_py, warn_effort};

#[pymethods]
impl PyArm {
    /// A synchronised joint move from `start` to `goal` (5,) rad within the arm's motion limits.
    ///
    /// Args:
    ///     profile: "trapezoidal" (default) or "quintic"; rate_hz: sampling rate (Hz).
    ///     check_effort: refuse a move whose torque exceeds a joint's effort limit (default);
    ///         False plans it and says where in a RuntimeWarning.
    ///
    /// Returns:
    ///     dict of arrays: "t" (N,) s, "q" (N, 5) rad, "qd" (N, 5) rad/s, "qdd" (N, 5) rad/s^2,
    ///     and "tau" (N, 5) N·m, the joint torques at every sample by inverse dynamics, when
    ///     the arm has masses (the built-in arm, a URDF with `<inertial>` elements).
    ///
    /// Raises:
    ///     lv5150.PlanError: a goal outside the limits, a bad rate, a torque over an effort
    ///         limit (joint, time and both values; the message says why).
    ///     ValueError: an unknown profile, bad shapes.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> plan = arm.plan_joint(arm.home, arm.home + 0.2)
    /// >>> np.allclose(plan["q"][-1], arm.home + 0.2), plan["q"].shape[1], plan["tau"].shape[1]
    /// (True, 5, 5)
    #[pyo3(signature = (start, goal, profile = "trapezoidal", rate_hz = 100.0, check_effort = true))]
    fn plan_joint<'py>(
        &self,
        py: Python<'py>,
        start: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        profile: &str,
        rate_hz: f64,
        check_effort: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let start = finite_joints(start, "start")?;
        let goal = finite_joints(goal, "goal")?;
        let profile = match profile {
            "trapezoidal" => Profile::Trapezoidal,
            "quintic" => Profile::Quintic,
            other => {
                return Err(value_error(format!(
                    "profile must be \"trapezoidal\" or \"quintic\", got {other:?}"
                )));
            }
        };
        let arm = &self.arm.with_effort_check(check_effort);
        let trajectory = detach_interruptible(
            py,
            || arm.plan_joint(&start, &goal, profile, rate_hz),
            plan_error,
        )?;
        warn_effort(py, arm, &trajectory, check_effort)?;
        trajectory_to_py(py, arm, &trajectory)
    }

    /// A straight line of the tool point from FK of `start` (5,) rad to the pose T (4, 4), solved
    /// sample by sample with branch continuity.
    ///
    /// Args:
    ///     speed (m/s), acceleration (m/s^2), step (m, path sampling), tolerance (m);
    ///     check_effort as for `plan_joint`.
    ///
    /// Returns:
    ///     the dict of `plan_joint` plus "tool" (N, 3): the target tool point of each sample (m).
    ///
    /// Raises:
    ///     lv5150.PlanError: where (sample, time, position) and why the line cannot be followed.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> T = arm.fk(arm.home); T[2, 3] -= 0.05
    /// >>> plan = arm.plan_line(arm.home, T)
    /// >>> bool(np.allclose(plan["tool"][-1], T[:3, 3]))
    /// True
    #[pyo3(signature = (start, T, speed = 0.05, acceleration = 0.1, step = 0.001, tolerance = 0.0001, check_effort = true))]
    #[allow(non_snake_case)] // `T` as everywhere in this API
    #[allow(clippy::too_many_arguments)] // the keyword arguments are the Python API
    fn plan_line<'py>(
        &self,
        py: Python<'py>,
        start: &Bound<'py, PyAny>,
        T: &Bound<'py, PyAny>,
        speed: f64,
        acceleration: f64,
        step: f64,
        tolerance: f64,
        check_effort: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let start = finite_joints(start, "start")?;
        let goal = pose(T, "T")?;
        let options = CartesianOptions {
            speed,
            acceleration,
            step,
            tolerance,
            ..CartesianOptions::default()
        };
        let arm = &self.arm.with_effort_check(check_effort);
        let trajectory =
            detach_interruptible(py, || arm.plan_line(&start, &goal, &options), plan_error)?;
        warn_effort(py, arm, &trajectory, check_effort)?;
        trajectory_to_py(py, arm, &trajectory)
    }

    /// Where the gripper gets to, and at how many approach angles: a voxel grid over `bounds`
    /// (default: the box around the arm's reach sphere about the shoulder) with, for each
    /// voxel, the fraction of `pitches` approach angles p_k = -pi + (k + 1/2)*2*pi/pitches
    /// (roll 0) at which `ik_xyzpr` of the voxel centre (origin + (i + 1/2)*resolution)
    /// succeeds from home, within the limits, and without collision when asked. Runs without
    /// the GIL on all cores. Ctrl-C stops it (`KeyboardInterrupt`); `lv5150 view --reach
    /// MAP.npz` shows a map saved with `save_npz`.
    ///
    /// Args:
    ///     resolution: voxel edge (m); pitches: approach angles a voxel; check_collisions:
    ///     count only collision-free solutions (needs a collision model); bounds: optional
    ///     ((3,), (3,)) lower and upper corners (m, root frame).
    ///
    /// Returns:
    ///     lv5150.reach.ReachabilityMap: fractions float32 (nx, ny, nz), origin (3,),
    ///     resolution, pitches; `save_npz`, `save_ply`.
    ///
    /// Raises:
    ///     ModelError: a resolution or bounds that make no grid, or too many voxels.
    ///     ValueError: check_collisions without a collision model, bounds of the wrong shape.
    ///
    /// >>> m = lv5150.Arm.lab_volt_5150().reachability_map(resolution=0.1, pitches=4)
    /// >>> m.fractions.shape, m.fractions.dtype.name, bool(m.fractions.max() > 0)
    /// ((10, 10, 10), 'float32', True)
    #[pyo3(signature = (resolution = 0.01, pitches = 36, check_collisions = false, bounds = None))]
    fn reachability_map<'py>(
        &self,
        py: Python<'py>,
        resolution: f64,
        pitches: usize,
        check_collisions: bool,
        bounds: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        reach::map(py, &self.arm, resolution, pitches, check_collisions, bounds)
    }

    /// The grid `reachability_map` would compute: `(origin (3,), shape (nx, ny, nz))`.
    ///
    /// >>> origin, shape = lv5150.Arm.lab_volt_5150().reachability_grid(resolution=0.1)
    /// >>> np.round(origin, 4).tolist(), shape
    /// ([-0.4955, -0.4955, -0.2401], (10, 10, 10))
    #[pyo3(signature = (resolution = 0.01, pitches = 36, check_collisions = false, bounds = None))]
    fn reachability_grid<'py>(
        &self,
        py: Python<'py>,
        resolution: f64,
        pitches: usize,
        check_collisions: bool,
        bounds: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<reach::GridParts<'py>> {
        let g = reach::grid(&self.arm, resolution, pitches, check_collisions, bounds)?;
        let [nx, ny, nz] = g.shape;
        Ok((PyArray1::from_slice(py, g.origin.as_slice()), (nx, ny, nz)))
    }

    /// The fractions of the voxel block `start` + `size` of the grid (origin, resolution,
    /// shape) as float32 `size`: equal to the same voxels of the whole map (for splitting a
    /// map over processes, see `lv5150.dask`).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> m = arm.reachability_map(resolution=0.1, pitches=4)
    /// >>> b = arm.reachability_block(m.origin, 0.1, m.shape, 4, False, (5, 0, 0), (5, 10, 10))
    /// >>> bool(np.array_equal(b, m.fractions[5:]))
    /// True
    #[pyo3(signature = (origin, resolution, shape, pitches, check_collisions, start, size))]
    #[allow(clippy::too_many_arguments)] // the grid's parts, as Python passes them
    fn reachability_block<'py>(
        &self,
        py: Python<'py>,
        origin: &Bound<'py, PyAny>,
        resolution: f64,
        shape: [usize; 3],
        pitches: usize,
        check_collisions: bool,
        start: [usize; 3],
        size: [usize; 3],
    ) -> PyResult<Bound<'py, PyAny>> {
        let g = reach::grid_of(
            &self.arm,
            origin,
            resolution,
            shape,
            pitches,
            check_collisions,
        )?;
        reach::block(py, &self.arm, &g, start, size)
    }
}
