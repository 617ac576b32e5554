//! The arm's dynamics for Python: `Arm.inverse_dynamics`, `gravity_torques`, `mass_matrix`,
//! `forward_dynamics`, `wrench_torques`, `effort_limits`, `with_payload`, `with_gravity`,
//! batched over a leading axis, and the `tau` of planned moves.
//!
//! The compiled functions take the arm as their first argument (`_dyn_*`, not in the
//! module's namespace); [`register`] binds them as methods of `Arm` with a few lines of
//! Python, so that this file is the only one that knows about them.

use lv5150_kin::{Arm, Dynamics, Joints, Payload};
use nalgebra::{Matrix3, Vector3, Vector6};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::arm::PyArm;
use crate::batch::buffer;
use crate::convert::{check_finite, float_array, shape_str, vector3};
use crate::error::{InertiaWarning, model_error, value_error};
use crate::parallel::pool;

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

/// Joint vectors from `(5,)` (then `None`) or `(N, 5)` (then `Some(N)`), finite.
fn joint_rows(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Option<usize>, Vec<Joints>)> {
    let array = float_array(obj, what)?;
    let view = array.as_array();
    // Fallible: 10⁹ rows are a MemoryError, not an abort.
    let mut values = buffer(view.len(), 1, 0.0)?;
    values.clear();
    values.extend(view.iter().copied());
    check_finite(&values, what)?;
    let n = match view.shape() {
        [5] => None,
        [n, 5] => Some(*n),
        shape => {
            return Err(value_error(format!(
                "{what} must have shape (5,) or (N, 5), got {}",
                shape_str(shape)
            )));
        }
    };
    let mut rows = buffer(values.len() / 5, 1, Joints::zeros())?;
    for (row, v) in rows.iter_mut().zip(values.chunks_exact(5)) {
        *row = Joints::from_column_slice(v);
    }
    Ok((n, rows))
}

/// The arguments as rows of equal count; a `(5,)` argument is used for every row.
fn batch(args: &[(&Bound<'_, PyAny>, &str)]) -> PyResult<(Option<usize>, Vec<Vec<Joints>>)> {
    let mut n: Option<usize> = None;
    let mut all = Vec::with_capacity(args.len());
    for (obj, what) in args {
        let (rows, values) = joint_rows(obj, what)?;
        if let (Some(a), Some(b)) = (n, rows)
            && a != b
        {
            return Err(value_error(format!(
                "{what} has {b} rows, the arguments before it {a}"
            )));
        }
        n = n.or(rows);
        all.push(values);
    }
    Ok((n, all))
}

/// Below this many rows a batch runs on the calling thread: the pool costs microseconds.
const PARALLEL_ROWS: usize = 1024;

/// Rows computed between two checks for Python signals (Ctrl-C): a few milliseconds of work.
const ROWS_PER_CHECK: usize = 1 << 15;

/// Fills `out` by rows of `width` with `f(row index, row)`, without the GIL, on all cores
/// for large batches, checking Python's signals every [`ROWS_PER_CHECK`] rows.
fn fill<F>(py: Python<'_>, out: &mut [f64], width: usize, f: F) -> PyResult<()>
where
    F: Fn(usize, &mut [f64]) -> PyResult<()> + Send + Sync,
{
    if out.len() < PARALLEL_ROWS * width {
        return py.detach(|| {
            out.chunks_mut(width)
                .enumerate()
                .try_for_each(|(i, o)| f(i, o))
        });
    }
    let pool = pool()?;
    for (c, chunk) in out.chunks_mut(ROWS_PER_CHECK * width).enumerate() {
        let first = c * ROWS_PER_CHECK;
        py.detach(|| {
            pool.install(|| {
                chunk
                    .par_chunks_mut(width)
                    .with_min_len(256)
                    .enumerate()
                    .try_for_each(|(i, o)| f(first + i, o))
            })
        })?;
        py.check_signals()?;
    }
    Ok(())
}

/// Evaluates `f` on every row and returns `(5,)` or `(N, 5)`.
fn per_row<'py>(
    py: Python<'py>,
    args: &[(&Bound<'py, PyAny>, &str)],
    f: impl Fn(&[Joints]) -> PyResult<Joints> + Send + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, cols) = batch(args)?;
    let mut out = buffer(n.unwrap_or(1), 5, 0.0)?;
    fill(py, &mut out, 5, |i, o| {
        let mut row = [Joints::zeros(); 3];
        for (r, c) in row.iter_mut().zip(&cols) {
            *r = if c.len() == 1 { c[0] } else { c[i] };
        }
        o.copy_from_slice(f(&row[..cols.len()])?.as_slice());
        Ok(())
    })?;
    let array = PyArray1::from_vec(py, out);
    Ok(match n {
        None => array.into_any(),
        Some(n) => array.reshape([n, 5])?.into_any(),
    })
}

#[pyfunction]
fn _dyn_inverse_dynamics<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = model(py, &arm.get().arm)?;
    per_row(py, &[(q, "q"), (qd, "qd"), (qdd, "qdd")], |r| {
        d.try_inverse_dynamics(&r[0], &r[1], &r[2])
            .map_err(|e| model_error(&e))
    })
}

#[pyfunction]
fn _dyn_gravity_torques<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = model(py, &arm.get().arm)?;
    per_row(py, &[(q, "q")], |r| Ok(d.gravity_torques(&r[0])))
}

#[pyfunction]
fn _dyn_forward_dynamics<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = model(py, &arm.get().arm)?;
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

#[pyfunction]
fn _dyn_mass_matrix<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = model(py, &arm.get().arm)?;
    let (n, cols) = batch(&[(q, "q")])?;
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

#[pyfunction]
fn _dyn_wrench_torques<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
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
    let chain = arm.get().arm.chain();
    per_row(py, &[(q, "q")], |r| {
        Ok(chain.jacobian(&r[0]).transpose() * w)
    })
}

#[pyfunction]
fn _dyn_effort_limits<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(PyArray1::from_slice(
        py,
        &model_of(&arm.get().arm)?.effort_limits(),
    ))
}

#[pyfunction]
#[pyo3(signature = (arm, mass, com = None, inertia = None))]
fn _dyn_with_payload(
    arm: &Bound<'_, PyArm>,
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
    let out = arm
        .get()
        .arm
        .with_payload(payload)
        .map_err(|e| model_error(&e))?;
    // The URDF information stays; only the core arm changes.
    let mut new = arm.get().clone();
    new.arm = out;
    Ok(new)
}

#[pyfunction]
fn _dyn_with_gravity(arm: &Bound<'_, PyArm>, gravity: &Bound<'_, PyAny>) -> PyResult<PyArm> {
    let g = vector3(gravity, "gravity")?;
    let d = model_of(&arm.get().arm)?
        .with_gravity(g)
        .map_err(|e| model_error(&e))?;
    let mut new = arm.get().clone();
    new.arm = new.arm.with_dynamics(d);
    Ok(new)
}

/// The Python methods of `Arm`, each calling its compiled function.
const METHODS: &std::ffi::CStr = cr#"
def inverse_dynamics(self, q, qd, qdd):
    """Joint torques (N m) for accelerations qdd (rad/s^2) at q (rad), qd (rad/s):
    M(q) qdd + C(q, qd) qd + g(q). Each argument (5,) or (N, 5) (a (5,) one is used for
    every row); the result has the batch shape.

    >>> arm = lv5150.Arm.lab_volt_5150()
    >>> q = np.radians([0.0, 30.0, -60.0, 0.0, 0.0])
    >>> tau = arm.inverse_dynamics(q, np.zeros(5), np.zeros(5))
    >>> bool(np.allclose(tau, arm.gravity_torques(q)))
    True
    >>> arm.inverse_dynamics(np.zeros((3, 5)), np.zeros(5), np.ones(5)).shape
    (3, 5)
    """
    return _dyn_inverse_dynamics(self, q, qd, qdd)

def gravity_torques(self, q):
    """The torques (N m) that hold the arm still at q (5,) or (N, 5) against gravity.

    >>> arm = lv5150.Arm.lab_volt_5150()  # masses: a documented estimate
    >>> np.round(arm.gravity_torques(np.radians([0.0, 30.0, -60.0, 0.0, 0.0])), 2).tolist()
    [0.0, 3.79, 1.27, -0.09, 0.0]
    """
    return _dyn_gravity_torques(self, q)

def mass_matrix(self, q):
    """The joint-space mass matrix (5, 5) at q (5,), or (N, 5, 5) for q (N, 5) (kg m^2):
    symmetric positive definite, 0.5 qd^T M qd the kinetic energy.

    >>> m = lv5150.Arm.lab_volt_5150().mass_matrix(np.radians([0.0, 30.0, -60.0, 0.0, 0.0]))
    >>> bool(np.array_equal(m, m.T)) and bool(np.linalg.eigvalsh(m).min() > 0)
    True
    """
    return _dyn_mass_matrix(self, q)

def forward_dynamics(self, q, qd, tau):
    """Joint accelerations (rad/s^2) that torques tau (N m) give at q, qd:
    M^-1 (tau - C qd - g); batched as inverse_dynamics. ValueError where M is singular.

    >>> arm = lv5150.Arm.lab_volt_5150()
    >>> q, qd, qdd = np.radians([0.0, 30.0, -60.0, 0.0, 0.0]), np.ones(5), np.ones(5)
    >>> bool(np.allclose(arm.forward_dynamics(q, qd, arm.inverse_dynamics(q, qd, qdd)), qdd))
    True
    """
    return _dyn_forward_dynamics(self, q, qd, tau)

def wrench_torques(self, q, wrench):
    """Static torques J^T w (N m) with which the tool exerts the wrench (6,) (force N, then
    moment N m about the tool point, base frame) on its surroundings.

    >>> arm = lv5150.Arm.lab_volt_5150()
    >>> push = np.array([0.0, 0.0, -10.0, 0.0, 0.0, 0.0])  # 10 N down on a table
    >>> np.round(arm.wrench_torques(np.radians([0.0, 30.0, -60.0, 0.0, 0.0]), push), 2).tolist()
    [0.0, -2.72, -1.07, 0.57, 0.0]
    """
    return _dyn_wrench_torques(self, q, wrench)

def effort_limits(self):
    """The joints' effort limits (5,) (N m, from the URDF's <limit effort>; inf where the
    model gives none, as for the Lab-Volt preset).

    >>> lv5150.Arm.lab_volt_5150().effort_limits().tolist()
    [inf, inf, inf, inf, inf]
    """
    return _dyn_effort_limits(self)

def with_payload(self, mass, com=None, inertia=None):
    """The same arm carrying a payload at the tool: mass (kg), centre of mass (3,) in the
    tool frame (m, default the tool point), inertia (3, 3) about it (kg m^2, default 0).

    >>> arm = lv5150.Arm.lab_volt_5150().with_payload(0.2)
    >>> np.round(arm.gravity_torques(np.radians([0.0, 30.0, -60.0, 0.0, 0.0])), 2).tolist()
    [0.0, 4.32, 1.48, -0.2, 0.0]
    """
    return _dyn_with_payload(self, mass, com, inertia)

def with_gravity(self, gravity):
    """The same arm under another gravity (3,) (m/s^2, base frame): [0, 0, -9.81] on a
    table (the default, 9.80665), [0, 0, 9.81] hanging from a ceiling, along x or y on a wall.

    >>> arm = lv5150.Arm.lab_volt_5150()
    >>> q = np.radians([20.0, 50.0, -40.0, 30.0, 0.0])
    >>> (arm.with_gravity([0.0, 0.0, 9.80665]).gravity_torques(q).round(2) + 0.0).tolist()
    [0.0, -3.53, -1.66, -0.12, 0.0]
    """
    return _dyn_with_gravity(self, gravity)

for _f in (inverse_dynamics, gravity_torques, mass_matrix, forward_dynamics,
           wrench_torques, effort_limits, with_payload, with_gravity):
    _f.__qualname__ = "Arm." + _f.__name__
    _f.__module__ = "lv5150"
    setattr(Arm, _f.__name__, _f)
"#;

/// Adds the compiled functions to the module and binds them as methods of `Arm` (call after
/// `Arm` is added).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let globals = PyDict::new(py);
    globals.set_item("Arm", m.getattr("Arm")?)?;
    // Kept out of the module's namespace: only the methods are the API.
    for f in [
        wrap_pyfunction!(_dyn_inverse_dynamics, m)?,
        wrap_pyfunction!(_dyn_gravity_torques, m)?,
        wrap_pyfunction!(_dyn_mass_matrix, m)?,
        wrap_pyfunction!(_dyn_forward_dynamics, m)?,
        wrap_pyfunction!(_dyn_wrench_torques, m)?,
        wrap_pyfunction!(_dyn_effort_limits, m)?,
        wrap_pyfunction!(_dyn_with_payload, m)?,
        wrap_pyfunction!(_dyn_with_gravity, m)?,
    ] {
        globals.set_item(f.getattr("__name__")?, f)?;
    }
    py.run(METHODS, Some(&globals), None)
}
