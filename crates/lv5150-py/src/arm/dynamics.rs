//! `lv5150.Arm`: the dynamics: torques, the mass matrix, forward dynamics, static torques of
//! a wrench, the effort limits, and the same arm with a payload or another gravity. Batched
//! over a leading axis by the row machinery of `batch.rs`.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::{Arm, Dynamics, Joints, Payload};
use nalgebra::{Matrix3, Vector3, Vector6};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;

use crate::batch::{buffer, fill, joint_batch, per_row};
use crate::convert::{check_finite, float_array, shape_str, vector3};
use crate::effort::warn_if_doubtful;
use crate::error::{model_error, value_error};

use super::PyArm;

/// The arm's dynamics model, or a `ValueError` saying how to get one. A model that rests on
/// doubtful inertias says so with an `lv5150.InertiaWarning` (an error under
/// `warnings.simplefilter("error")`).
fn model<'a>(py: Python<'_>, arm: &'a Arm) -> PyResult<&'a Dynamics> {
    let d = model_of(arm)?;
    warn_if_doubtful(py, arm)?;
    Ok(d)
}

/// The arm's dynamics model, or a `ValueError` saying how to get one (no warning: for what
/// does not compute with the inertias).
fn model_of(arm: &Arm) -> PyResult<&Dynamics> {
    arm.dynamics().ok_or_else(|| {
        value_error(format!(
            "arm {:?} has no dynamics model (an arm given by its DH table alone): load it from a URDF with <inertial> elements, or give it a payload with with_payload",
            arm.name()
        ))
    })
}

#[pymethods]
impl PyArm {
    /// Joint torques (N m) for accelerations qdd (rad/s^2) at q (rad), qd (rad/s):
    /// M(q) qdd + C(q, qd) qd + g(q). Each argument (5,) or (N, 5) (a (5,) one is used for
    /// every row); the result has the batch shape.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q = np.radians([0.0, 30.0, -60.0, 0.0, 0.0])
    /// >>> tau = arm.inverse_dynamics(q, np.zeros(5), np.zeros(5))
    /// >>> bool(np.allclose(tau, arm.gravity_torques(q)))
    /// True
    /// >>> arm.inverse_dynamics(np.zeros((3, 5)), np.zeros(5), np.ones(5)).shape
    /// (3, 5)
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let d = model(py, &self.arm)?;
        per_row(py, &[(q, "q"), (qd, "qd"), (qdd, "qdd")], |r| {
            d.try_inverse_dynamics(&r[0], &r[1], &r[2])
                .map_err(|e| model_error(&e))
        })
    }

    /// The torques (N m) that hold the arm still at q (5,) or (N, 5) against gravity.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()  # masses: a documented estimate
    /// >>> np.round(arm.gravity_torques(np.radians([0.0, 30.0, -60.0, 0.0, 0.0])), 2).tolist()
    /// [0.0, 3.79, 1.27, -0.09, 0.0]
    fn gravity_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let d = model(py, &self.arm)?;
        per_row(py, &[(q, "q")], |r| Ok(d.gravity_torques(&r[0])))
    }

    /// The joint-space mass matrix (5, 5) at q (5,), or (N, 5, 5) for q (N, 5) (kg m^2):
    /// symmetric positive definite, 0.5 qd^T M qd the kinetic energy.
    ///
    /// >>> m = lv5150.Arm.lab_volt_5150().mass_matrix(np.radians([0.0, 30.0, -60.0, 0.0, 0.0]))
    /// >>> bool(np.array_equal(m, m.T)) and bool(np.linalg.eigvalsh(m).min() > 0)
    /// True
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let d = model(py, &self.arm)?;
        let (n, cols) = joint_batch(&[(q, "q")])?;
        let mut out = buffer(cols[0].len(), 25, 0.0)?;
        // nalgebra is column-major and M symmetric: the column order is the row order.
        fill(py, &mut out, 25, |i, o| {
            o.copy_from_slice(d.mass_matrix(&cols[0][i]).as_slice());
            Ok(())
        })?;
        let array = PyArray1::from_vec(py, out);
        Ok(match n {
            None => array.reshape([5, 5])?.into_any(),
            Some(n) => array.reshape([n, 5, 5])?.into_any(),
        })
    }

    /// Joint accelerations (rad/s^2) that torques tau (N m) give at q, qd:
    /// M^-1 (tau - C qd - g); batched as inverse_dynamics. ValueError where M is singular.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q, qd, qdd = np.radians([0.0, 30.0, -60.0, 0.0, 0.0]), np.ones(5), np.ones(5)
    /// >>> bool(np.allclose(arm.forward_dynamics(q, qd, arm.inverse_dynamics(q, qd, qdd)), qdd))
    /// True
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let d = model(py, &self.arm)?;
        per_row(py, &[(q, "q"), (qd, "qd"), (tau, "tau")], |r| {
            d.forward_dynamics(&r[0], &r[1], &r[2]).ok_or_else(|| {
                // Velocities that overflow the bias torques, else a singular mass matrix.
                if let Err(e) = d.try_inverse_dynamics(&r[0], &r[1], &Joints::zeros()) {
                    return model_error(&e);
                }
                value_error(format!(
                    "the mass matrix at q = {:?} is singular (a joint moves no mass)",
                    r[0].as_slice()
                ))
            })
        })
    }

    /// Static torques J^T w (N m) with which the tool exerts the wrench (6,) (force N, then
    /// moment N m about the tool point, base frame) on its surroundings.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> push = np.array([0.0, 0.0, -10.0, 0.0, 0.0, 0.0])  # 10 N down on a table
    /// >>> np.round(arm.wrench_torques(np.radians([0.0, 30.0, -60.0, 0.0, 0.0]), push), 2).tolist()
    /// [0.0, -2.72, -1.07, 0.57, 0.0]
    fn wrench_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let w = float_array(wrench, "wrench")?;
        let values: Vec<f64> = w.as_array().iter().copied().collect();
        if values.len() != 6 || w.as_array().ndim() != 1 {
            return Err(value_error(format!(
                "wrench must have shape (6,), got {}",
                shape_str(w.as_array().shape())
            )));
        }
        check_finite(&values, "wrench")?;
        let w = Vector6::from_column_slice(&values);
        let chain = self.arm.chain();
        per_row(py, &[(q, "q")], |r| {
            Ok(chain.jacobian(&r[0]).transpose() * w)
        })
    }

    /// The joints' effort limits (5,) (N m, from the URDF's <limit effort>; inf where the
    /// model gives none, as for the Lab-Volt preset).
    ///
    /// >>> lv5150.Arm.lab_volt_5150().effort_limits().tolist()
    /// [inf, inf, inf, inf, inf]
    fn effort_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(
            py,
            &model_of(&self.arm)?.effort_limits(),
        ))
    }

    /// The same arm carrying a payload at the tool: mass (kg), centre of mass (3,) in the
    /// tool frame (m, default the tool point), inertia (3, 3) about it (kg m^2, default 0).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150().with_payload(0.2)
    /// >>> np.round(arm.gravity_torques(np.radians([0.0, 30.0, -60.0, 0.0, 0.0])), 2).tolist()
    /// [0.0, 4.32, 1.48, -0.2, 0.0]
    #[pyo3(signature = (mass, com = None, inertia = None))]
    fn with_payload(
        &self,
        mass: f64,
        com: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyArm> {
        let com = match com {
            Some(c) => vector3(c, "com")?,
            None => Vector3::zeros(),
        };
        let inertia = match inertia {
            None => Matrix3::zeros(),
            Some(i) => {
                let a = float_array(i, "inertia")?;
                let view = a.as_array();
                if view.shape() != [3, 3] {
                    return Err(value_error(format!(
                        "inertia must have shape (3, 3), got {}",
                        shape_str(view.shape())
                    )));
                }
                Matrix3::from_row_iterator(view.iter().copied())
            }
        };
        let payload = Payload { mass, com, inertia };
        let out = self
            .arm
            .with_payload(payload)
            .map_err(|e| model_error(&e))?;
        // The URDF information stays; only the core arm changes.
        let mut new = self.clone();
        new.arm = out;
        Ok(new)
    }

    /// The same arm under another gravity (3,) (m/s^2, base frame): [0, 0, -9.81] on a
    /// table (the default, 9.80665), [0, 0, 9.81] hanging from a ceiling, along x or y on a wall.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q = np.radians([20.0, 50.0, -40.0, 30.0, 0.0])
    /// >>> (arm.with_gravity([0.0, 0.0, 9.80665]).gravity_torques(q).round(2) + 0.0).tolist()
    /// [0.0, -3.53, -1.66, -0.12, 0.0]
    fn with_gravity(&self, gravity: &Bound<'_, PyAny>) -> PyResult<PyArm> {
        let g = vector3(gravity, "gravity")?;
        let d = model_of(&self.arm)?
            .with_gravity(g)
            .map_err(|e| model_error(&e))?;
        let mut new = self.clone();
        new.arm = new.arm.with_dynamics(d);
        Ok(new)
    }
}
