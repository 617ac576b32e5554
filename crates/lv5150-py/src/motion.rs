//! What a planned move carries besides its samples: the joint torques, and a warning when a
//! torque exceeds an effort limit that was not enforced.

use lv5150_kin::{Arm, Trajectory};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// With the effort check off, a `RuntimeWarning` naming the first sample over a joint's
/// effort limit (the move was planned all the same).
pub(crate) fn warn_effort(
    py: Python<'_>,
    arm: &Arm,
    trajectory: &Trajectory,
    checked: bool,
) -> PyResult<()> {
    let Some(d) = arm.dynamics().filter(|_| !checked) else {
        return Ok(());
    };
    let torques = d.trajectory_torques(trajectory);
    if let Some(v) = d.effort_violation(trajectory, &torques) {
        // The core's message, after the joint's name in the file.
        let message = format!("{}: {v}", arm.joints()[v.joint].name);
        let category = py.get_type::<pyo3::exceptions::PyRuntimeWarning>();
        PyErr::warn(
            py,
            &category,
            &std::ffi::CString::new(message).unwrap_or_default(),
            1,
        )?;
    }
    Ok(())
}

/// Adds `"tau"` (N, 5), the joint torques at every sample (N·m), to a planned move's dict
/// when the arm has a dynamics model (with an `lv5150.InertiaWarning` when it rests on
/// doubtful inertias).
pub(crate) fn add_tau(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    arm: &Arm,
    trajectory: &Trajectory,
) -> PyResult<()> {
    let Some(d) = arm.dynamics() else {
        return Ok(());
    };
    crate::dynamics::warn_if_doubtful(py, arm)?;
    let tau: Vec<f64> = d
        .trajectory_torques(trajectory)
        .iter()
        .flat_map(|t| t.iter().copied().collect::<Vec<_>>())
        .collect();
    let n = tau.len() / 5;
    out.set_item("tau", PyArray1::from_vec(py, tau).reshape([n, 5])?)
}
