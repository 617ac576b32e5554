//! Python values to nalgebra and back: arrays of any real dtype and any strides in, float64
//! arrays out. Shapes are checked here, with messages that say what was expected.

use lv5150_kin::Joints;
use nalgebra::{IsometryMatrix3, Matrix4, Vector3};
use numpy::ndarray::{ArrayView2, ArrayView3, ArrayViewD, Ix2, Ix3};
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyString};
use pyo3::{Py, intern};

use crate::error::{type_error, value_error};

/// `numpy.asarray`, looked up once.
fn asarray(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    ASARRAY
        .get_or_try_init(py, || {
            Ok::<_, PyErr>(numpy::get_array_module(py)?.getattr("asarray")?.unbind())
        })
        .map(|f| f.bind(py))
}

/// A shape as Python prints it: `(3, 4)`, `(5,)`, `()`.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    if let [n] = shape {
        format!("({n},)")
    } else {
        let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
        format!("({})", parts.join(", "))
    }
}

/// Reads an array-like argument as a float64 array, without copying one that already is.
///
/// Accepts numpy arrays of any float or integer dtype and any strides, and whatever
/// `numpy.asarray` turns into one (lists, tuples, objects with `__array__`). Anything else
/// (None, strings, objects, complex or boolean arrays) is a `TypeError`.
pub(crate) fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>() {
        return array
            .try_readonly()
            .map_err(|e| value_error(format!("{what}: {e}")));
    }
    let py = obj.py();
    let untyped: Bound<'py, PyUntypedArray> = if let Ok(array) = obj.cast::<PyUntypedArray>() {
        array.clone()
    } else {
        if obj.is_none() || obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
            return Err(type_error(format!(
                "{what} must be an array of real numbers, got {}",
                type_name(obj)
            )));
        }
        match asarray(py)?.call1((obj,)) {
            Ok(converted) => converted.cast_into::<PyUntypedArray>().map_err(|_| {
                type_error(format!(
                    "{what} must be an array of real numbers, got {}",
                    type_name(obj)
                ))
            })?,
            // A ragged nesting of sequences: a shape problem.
            Err(e) if e.is_instance_of::<PyValueError>(py) => {
                return Err(value_error(format!("{what}: {e}")));
            }
            Err(e) if e.is_instance_of::<pyo3::exceptions::PyTypeError>(py) => {
                return Err(type_error(format!(
                    "{what} must be an array of real numbers, got {}",
                    type_name(obj)
                )));
            }
            // KeyboardInterrupt, MemoryError, an error of the object's own __array__: not a
            // conversion problem of ours, so it goes through as it is.
            Err(e) => return Err(e),
        }
    };
    let dtype = untyped.dtype();
    if !matches!(dtype.kind(), b'f' | b'i' | b'u') {
        return Err(type_error(format!(
            "{what} must be an array of real numbers, got an array of dtype {}",
            dtype.str().map_or_else(|_| "?".into(), |s| s.to_string())
        )));
    }
    let converted = untyped.call_method1(intern!(py, "astype"), (numpy::dtype::<f64>(py),))?;
    converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| type_error(format!("{what}: {e}")))?
        .try_readonly()
        .map_err(|e| value_error(format!("{what}: {e}")))
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "an object".into(), |n| n.to_string())
}

/// The error for an array of the wrong shape.
pub(crate) fn shape_error(what: &str, expected: &str, shape: &[usize]) -> PyErr {
    value_error(format!(
        "{what} must have shape {expected}, got {}",
        shape_str(shape)
    ))
}

/// A view with exactly the shape `expected` (a fixed shape such as `[4, 4]`).
fn check_shape(view: &ArrayViewD<'_, f64>, what: &str, expected: &[usize]) -> PyResult<()> {
    if view.shape() == expected {
        Ok(())
    } else {
        Err(shape_error(what, &shape_str(expected), view.shape()))
    }
}

/// Five joint values, shape `(5,)`, as given (the core validates them where it must).
pub(crate) fn joints(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Joints> {
    let array = float_array(obj, what)?;
    let view = array.as_array();
    check_shape(&view, what, &[5])?;
    Ok(Joints::from_iterator(view.iter().copied()))
}

/// Five joint values that must be finite (for FK, the Jacobian, and arm parameters).
pub(crate) fn finite_joints(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Joints> {
    let q = joints(obj, what)?;
    check_finite(q.as_slice(), what)?;
    Ok(q)
}

/// Refuses NaN and infinities, naming the first offending element.
pub(crate) fn check_finite(values: &[f64], what: &str) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(value_error(format!(
            "{what}[{i}] is {}, must be finite",
            values[i]
        ))),
        None => Ok(()),
    }
}

/// A homogeneous pose, shape `(4, 4)`. The core checks its values.
pub(crate) fn pose(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Matrix4<f64>> {
    let array = float_array(obj, what)?;
    let view = array.as_array();
    check_shape(&view, what, &[4, 4])?;
    Ok(Matrix4::from_fn(|r, c| view[[r, c]]))
}

/// A `(4, 4)` pose read in place, element by element, when `obj` is a float64 array of that
/// shape (any strides): no conversion, no copy of the array, no borrow bookkeeping, no
/// allocation. Anything else goes through [`pose`].
pub(crate) fn pose_in_place(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Matrix4<f64>> {
    if let Ok(array) = obj.cast::<PyArray2<f64>>()
        && array.shape() == [4, 4]
    {
        let mut m = Matrix4::zeros();
        for r in 0..4 {
            for c in 0..4 {
                m[(r, c)] = array.get_owned([r, c]).unwrap_or(f64::NAN);
            }
        }
        return Ok(m);
    }
    pose(obj, what)
}

/// Five joint values read in place as [`pose_in_place`] when `obj` is a float64 array of
/// shape `(5,)`; anything else goes through [`joints`].
pub(crate) fn joints_in_place(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Joints> {
    if let Ok(array) = obj.cast::<PyArray1<f64>>()
        && array.shape() == [5]
    {
        return Ok(Joints::from_fn(|i, _| {
            array.get_owned([i]).unwrap_or(f64::NAN)
        }));
    }
    joints(obj, what)
}

/// A position, shape `(3,)`. The core checks its values.
pub(crate) fn vector3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vector3<f64>> {
    let array = float_array(obj, what)?;
    let view = array.as_array();
    check_shape(&view, what, &[3])?;
    Ok(Vector3::from_iterator(view.iter().copied()))
}

/// A 2-D view of a float array with `cols` columns: `(N, cols)`.
pub(crate) fn rows<'a>(
    view: ArrayViewD<'a, f64>,
    what: &str,
    cols: usize,
) -> PyResult<ArrayView2<'a, f64>> {
    let shape = view.shape().to_vec();
    match shape.as_slice() {
        [_, c] if *c == cols => view
            .into_dimensionality::<Ix2>()
            .map_err(|e| value_error(format!("{what}: {e}"))),
        _ => Err(shape_error(what, &format!("(N, {cols})"), &shape)),
    }
}

/// A 3-D view of a float array of 4×4 poses: `(N, 4, 4)`.
pub(crate) fn poses<'a>(view: ArrayViewD<'a, f64>, what: &str) -> PyResult<ArrayView3<'a, f64>> {
    let shape = view.shape().to_vec();
    match shape.as_slice() {
        [_, 4, 4] => view
            .into_dimensionality::<Ix3>()
            .map_err(|e| value_error(format!("{what}: {e}"))),
        _ => Err(shape_error(what, "(N, 4, 4)", &shape)),
    }
}

/// Pose `i` of a `(N, 4, 4)` view.
#[inline]
pub(crate) fn pose_row(view: &ArrayView3<'_, f64>, i: usize) -> Matrix4<f64> {
    Matrix4::from_fn(|r, c| view[[i, r, c]])
}

/// Row `i` of a `(N, 5)` view.
#[inline]
pub(crate) fn joints_row(view: &ArrayView2<'_, f64>, i: usize) -> Joints {
    Joints::from_fn(|j, _| view[[i, j]])
}

/// Writes a rigid transform as a row-major homogeneous 4×4 matrix.
#[inline]
pub(crate) fn write_frame(frame: &IsometryMatrix3<f64>, out: &mut [f64]) {
    let r = frame.rotation.matrix();
    let t = &frame.translation.vector;
    for row in 0..3 {
        out[4 * row] = r[(row, 0)];
        out[4 * row + 1] = r[(row, 1)];
        out[4 * row + 2] = r[(row, 2)];
        out[4 * row + 3] = t[row];
    }
    out[12..16].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
}

/// A rigid transform as a `(4, 4)` float64 array.
pub(crate) fn frame_to_py<'py>(
    py: Python<'py>,
    frame: &IsometryMatrix3<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut flat = [0.0; 16];
    write_frame(frame, &mut flat);
    let view = ArrayView2::from_shape((4, 4), &flat).map_err(|e| value_error(e.to_string()))?;
    Ok(PyArray2::from_array(py, &view))
}

/// A nalgebra matrix (column-major storage) as a float64 array of the same shape.
pub(crate) fn matrix_to_py<'py, R, C, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyArray2<f64>>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
{
    let (nrows, ncols) = m.shape();
    let flat: Vec<f64> = (0..nrows)
        .flat_map(|r| (0..ncols).map(move |c| (r, c)))
        .map(|(r, c)| m[(r, c)])
        .collect();
    let view =
        ArrayView2::from_shape((nrows, ncols), &flat).map_err(|e| value_error(e.to_string()))?;
    Ok(PyArray2::from_array(py, &view))
}

/// Five joint values as a `(5,)` float64 array.
pub(crate) fn joints_to_py<'py>(py: Python<'py>, q: &Joints) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, q.as_slice())
}
