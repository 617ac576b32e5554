//! A planned move for Python: its samples as arrays, the joint torques it carries, and the
//! warnings of the dynamics it rests on (a torque over an effort limit that was not
//! enforced, doubtful inertias).

use lv5150_kin::{Arm, Joints, Trajectory};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::InertiaWarning;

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
    warn_if_doubtful(py, arm)?;
    let tau: Vec<f64> = d
        .trajectory_torques(trajectory)
        .iter()
        .flat_map(|t| t.iter().copied().collect::<Vec<_>>())
        .collect();
    let n = tau.len() / 5;
    out.set_item("tau", PyArray1::from_vec(py, tau).reshape([n, 5])?)
}

/// An `lv5150.InertiaWarning` when the arm's dynamics rest on doubtful inertias.
pub(crate) fn warn_if_doubtful(py: Python<'_>, arm: &Arm) -> PyResult<()> {
    let Some(d) = arm.dynamics() else {
        return Ok(());
    };
    if !d.doubtful_links().is_empty() {
        let message = std::ffi::CString::new(format!(
            "the dynamics of {:?} rest on links whose inertias are not rigid bodies', used as the file gives them: {:?} (see Arm.warnings)",
            arm.name(),
            d.doubtful_links()
        ))
        .unwrap_or_default();
        PyErr::warn(py, &py.get_type::<InertiaWarning>(), &message, 1)?;
    }
    Ok(())
}

/// A trajectory as a dict of arrays: t (N,), q, qd, qdd (N, 5), and for Cartesian moves tool
/// (N, 3).
pub(crate) fn trajectory_to_py<'py>(
    py: Python<'py>,
    arm: &Arm,
    trajectory: &Trajectory,
) -> PyResult<Bound<'py, PyDict>> {
    let n = trajectory.samples().len();
    let rows = |f: &dyn Fn(&lv5150_kin::Sample) -> Joints| -> Vec<f64> {
        trajectory
            .iter()
            .flat_map(|s| f(s).iter().copied().collect::<Vec<_>>())
            .collect()
    };
    let out = PyDict::new(py);
    let t: Vec<f64> = trajectory.iter().map(|s| s.t).collect();
    out.set_item("t", PyArray1::from_vec(py, t))?;
    for (key, values) in [
        ("q", rows(&|s| s.q)),
        ("qd", rows(&|s| s.qd)),
        ("qdd", rows(&|s| s.qdd)),
    ] {
        let array = PyArray1::from_vec(py, values).reshape([n, 5])?;
        out.set_item(key, array)?;
    }
    if !trajectory.path_points().is_empty() {
        let points: Vec<f64> = trajectory
            .path_points()
            .iter()
            .flat_map(|p| [p.x, p.y, p.z])
            .collect();
        out.set_item("tool", PyArray1::from_vec(py, points).reshape([n, 3])?)?;
    }
    add_tau(py, &out, arm, trajectory)?;
    Ok(out)
}
