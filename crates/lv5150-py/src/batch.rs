//! The batch functions: leading dimensions broadcast by numpy's rules, rows computed by the
//! core without the GIL, in parallel when the batch is large enough to gain from it.

use lv5150_kin::batch::{JOINTS_LEN, POSE_LEN};
use lv5150_kin::{Arm, IkOptions, Joints};
use numpy::ndarray::{ArrayView2, ArrayView3};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rayon::prelude::*;

use crate::convert::{check_finite, float_array, joints_row, pose_row, poses, rows, shape_str};
use crate::error::value_error;
use crate::parallel::{CHUNK, SLICE, pool};

/// The names of the candidate status codes of `ik_candidates_batch`, by code: the core's.
pub(crate) const STATUS_NAMES: [&str; 6] = lv5150_kin::CandidateStatus::NAMES;

/// `ik_batch`'s `(q, ok)`.
pub(crate) type IkBatch<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>);
/// `ik_candidates_batch`'s `(q, status)`.
pub(crate) type CandidatesBatch<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>);

/// An array argument of a batch call with the shape `(..., inner)`: the array and its
/// leading (batch) shape.
struct Batched<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    lead: Vec<usize>,
}

impl<'py> Batched<'py> {
    fn new(obj: &Bound<'py, PyAny>, what: &str, inner: &[usize]) -> PyResult<Self> {
        let array = float_array(obj, what)?;
        let shape = array.shape().to_vec();
        let k = shape.len().saturating_sub(inner.len());
        if shape.len() < inner.len() || shape[k..] != *inner {
            let inner: Vec<String> = inner.iter().map(ToString::to_string).collect();
            return Err(value_error(format!(
                "{what} must have shape (..., {}), got {}",
                inner.join(", "),
                shape_str(&shape)
            )));
        }
        Ok(Batched {
            array,
            lead: shape[..k].to_vec(),
        })
    }

    /// The array broadcast to `lead` and flattened to `(N, inner...)` (a copy only where
    /// broadcasting or the strides need one).
    fn flat(&self, lead: &[usize], inner: &[usize]) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
        let py = self.array.py();
        let n: usize = lead.iter().product();
        let full: Vec<usize> = lead.iter().chain(inner).copied().collect();
        let flat: Vec<usize> = std::iter::once(n).chain(inner.iter().copied()).collect();
        let mut a: Bound<'py, PyAny> = self.array.as_any().clone();
        if self.lead != lead {
            let np = py.import(intern!(py, "numpy"))?;
            a = np.call_method1(intern!(py, "broadcast_to"), (a, PyTuple::new(py, &full)?))?;
        }
        let a = a.call_method1(intern!(py, "reshape"), (PyTuple::new(py, &flat)?,))?;
        Ok(a.cast_into::<PyArrayDyn<f64>>()?.readonly())
    }
}

/// A buffer of `rows × width` copies of `fill`, or `MemoryError` when the batch is too large
/// to hold (never an abort on a failed allocation).
pub(crate) fn buffer<T: Clone>(rows: usize, width: usize, fill: T) -> PyResult<Vec<T>> {
    let too_large = || {
        pyo3::exceptions::PyMemoryError::new_err(format!(
            "a batch of {rows} rows of {width} values does not fit in memory"
        ))
    };
    let len = rows.checked_mul(width).ok_or_else(too_large)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| too_large())?;
    v.resize(len, fill);
    Ok(v)
}

/// numpy's broadcast of two leading shapes, or an error naming both.
fn broadcast(a: &[usize], b: &[usize], what_a: &str, what_b: &str) -> PyResult<Vec<usize>> {
    let n = a.len().max(b.len());
    let at = |s: &[usize], i: usize| {
        if i + s.len() < n {
            1
        } else {
            s[i + s.len() - n]
        }
    };
    (0..n)
        .map(|i| match (at(a, i), at(b, i)) {
            (x, y) if x == y || y == 1 => Ok(x),
            (1, y) => Ok(y),
            _ => Err(value_error(format!(
                "{what_b} has the batch shape {}, which does not broadcast against {what_a}'s {}",
                shape_str(b),
                shape_str(a)
            ))),
        })
        .collect()
}

/// The configurations of a batch call: one for every pose, or one per pose.
enum Currents<'a> {
    One(Joints),
    Rows(ArrayView2<'a, f64>),
}

impl Currents<'_> {
    #[inline]
    fn get(&self, i: usize) -> Joints {
        match self {
            Currents::One(q) => *q,
            Currents::Rows(view) => joints_row(view, i),
        }
    }
}

/// Runs `fill(i, row_of_out)` for every row `i` of `out` (`width` values a row), without the
/// GIL, in parallel when the batch is large enough to gain from it.
pub(crate) fn fill_rows<F>(
    py: Python<'_>,
    out: &mut [f64],
    ok: &mut [bool],
    width: usize,
    fill: F,
) -> PyResult<()>
where
    F: Fn(usize, &mut [f64]) -> bool + Sync,
{
    let n = ok.len();
    let pool = if n > CHUNK { Some(pool()?) } else { None };
    // Slices of SLICE rows without the GIL, with a look at Python's signals between them, so
    // that Ctrl-C (KeyboardInterrupt) stops a long batch within one slice (tens of ms).
    for (s, (out_s, ok_s)) in out
        .chunks_mut(SLICE * width)
        .zip(ok.chunks_mut(SLICE))
        .enumerate()
    {
        let base = s * SLICE;
        py.detach(|| {
            let run_chunk = |(c, (out_c, ok_c)): (usize, (&mut [f64], &mut [bool]))| {
                for (k, (row, flag)) in out_c
                    .chunks_exact_mut(width)
                    .zip(ok_c.iter_mut())
                    .enumerate()
                {
                    *flag = fill(base + c * CHUNK + k, row);
                }
            };
            match &pool {
                Some(pool) => pool.install(|| {
                    out_s
                        .par_chunks_mut(CHUNK * width)
                        .zip(ok_s.par_chunks_mut(CHUNK))
                        .enumerate()
                        .for_each(run_chunk);
                }),
                None => out_s
                    .chunks_mut(CHUNK * width)
                    .zip(ok_s.chunks_mut(CHUNK))
                    .enumerate()
                    .for_each(run_chunk),
            }
        });
        py.check_signals()?;
    }
    Ok(())
}

/// A flat vector as an array of shape `lead + inner`.
fn shaped<'py, T: numpy::Element>(
    py: Python<'py>,
    values: Vec<T>,
    lead: &[usize],
    inner: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let shape: Vec<usize> = lead.iter().chain(inner).copied().collect();
    Ok(PyArray1::from_vec(py, values).reshape(shape)?.into_any())
}

/// FK of q (..., 5): (..., 4, 4); rows with NaN or infinities give NaN matrices. The core's
/// [`Arm::fk_batch`] over the array's memory (copied only when it is not float64 C order).
pub(crate) fn fk_batch<'py>(
    py: Python<'py>,
    arm: &Arm,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let q = Batched::new(q, "q", &[5])?;
    let lead = q.lead.clone();
    let n: usize = lead.iter().product();
    // The result first: a batch too large to hold is a MemoryError saying so, before any copy.
    let mut out = buffer(n, POSE_LEN, 0.0)?;
    let flat = contiguous(q.flat(&lead, &[5])?)?;
    let qs = slice_of(&flat, "q")?;
    let mut unit = vec![(); n];
    sliced(py, n, &mut out, &mut unit, POSE_LEN, |first, out, _| {
        let rows = out.len() / POSE_LEN;
        arm.fk_batch(&qs[first * JOINTS_LEN..(first + rows) * JOINTS_LEN], out)
            .map(|()| 0)
    })?;
    shaped(py, out, &lead, &[4, 4])
}

/// An array in C order: itself when it is, a copy otherwise.
fn contiguous(array: PyReadonlyArrayDyn<'_, f64>) -> PyResult<PyReadonlyArrayDyn<'_, f64>> {
    if array.is_c_contiguous() {
        return Ok(array);
    }
    let py = array.py();
    let np = py.import(intern!(py, "numpy"))?;
    Ok(np
        .call_method1(intern!(py, "ascontiguousarray"), (array.as_any(),))?
        .cast_into::<PyArrayDyn<f64>>()?
        .readonly())
}

/// The values of a C-order array.
fn slice_of<'a>(array: &'a PyReadonlyArrayDyn<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
    array
        .as_slice()
        .map_err(|e| value_error(format!("{what}: {e}")))
}

/// Runs `run(first_row, out_rows, flags)` over slices of [`SLICE`] rows of `out` (`width`
/// values a row) and `flags` without the GIL, on the pool of [`pool`] when the batch has
/// more than one chunk, with a look at Python's signals between slices, so that Ctrl-C
/// (`KeyboardInterrupt`) stops a long batch within one slice (tens of ms).
fn sliced<T, F>(
    py: Python<'_>,
    n: usize,
    out: &mut [f64],
    flags: &mut [T],
    width: usize,
    run: F,
) -> PyResult<()>
where
    T: Send,
    F: Fn(usize, &mut [f64], &mut [T]) -> Result<usize, lv5150_kin::ModelError> + Sync,
{
    let pool = if n > CHUNK { Some(pool()?) } else { None };
    for (s, (out_s, flags_s)) in out
        .chunks_mut(SLICE * width)
        .zip(flags.chunks_mut(SLICE))
        .enumerate()
    {
        py.detach(|| match &pool {
            Some(pool) => pool.install(|| run(s * SLICE, out_s, flags_s)),
            None => run(s * SLICE, out_s, flags_s),
        })
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        py.check_signals()?;
    }
    Ok(())
}

/// The poses and configurations of a batch IK call, broadcast against each other.
struct IkInputs<'py> {
    lead: Vec<usize>,
    targets: PyReadonlyArrayDyn<'py, f64>,
    currents: Option<PyReadonlyArrayDyn<'py, f64>>,
    one: Joints,
}

impl<'py> IkInputs<'py> {
    fn new(
        arm: &Arm,
        t: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Self> {
        let t = Batched::new(t, "T", &[4, 4])?;
        let current = current
            .map(|c| Batched::new(c, "current", &[5]))
            .transpose()?;
        let lead = match &current {
            Some(c) => broadcast(&t.lead, &c.lead, "T", "current")?,
            None => t.lead.clone(),
        };
        let targets = t.flat(&lead, &[4, 4])?;
        let (currents, one) = match current {
            Some(c) if c.lead.is_empty() => (
                None,
                Joints::from_iterator(c.array.as_array().iter().copied()),
            ),
            Some(c) => (Some(c.flat(&lead, &[5])?), arm.home()),
            None => (None, arm.home()),
        };
        Ok(IkInputs {
            lead,
            targets,
            currents,
            one,
        })
    }

    fn views(&self) -> PyResult<(ArrayView3<'_, f64>, Currents<'_>)> {
        let targets = poses(self.targets.as_array(), "T")?;
        let currents = match &self.currents {
            Some(c) => Currents::Rows(rows(c.as_array(), "current", 5)?),
            None => Currents::One(self.one),
        };
        Ok((targets, currents))
    }
}

/// IK of T (..., 4, 4) from current (5,) or (..., 5): q (..., 5) (NaN rows where not solved)
/// and ok (...). The core's [`Arm::ik_batch`] over the arrays' memory.
pub(crate) fn ik_batch<'py>(
    py: Python<'py>,
    arm: &Arm,
    t: &Bound<'py, PyAny>,
    current: Option<&Bound<'py, PyAny>>,
) -> PyResult<IkBatch<'py>> {
    let inputs = IkInputs::new(arm, t, current)?;
    let n: usize = inputs.lead.iter().product();
    // The results first: a batch too large to hold is a MemoryError saying so, before any copy.
    let mut q = buffer(n, JOINTS_LEN, f64::NAN)?;
    let mut ok = buffer(n, 1, false)?;
    let targets = contiguous(inputs.targets.clone())?;
    let targets = slice_of(&targets, "T")?;
    let currents = inputs.currents.clone().map(contiguous).transpose()?;
    let currents = match &currents {
        Some(c) => slice_of(c, "current")?,
        None => inputs.one.as_slice(),
    };
    let shared = currents.len() == JOINTS_LEN;
    sliced(py, n, &mut q, &mut ok, JOINTS_LEN, |first, q, ok| {
        let rows = ok.len();
        let current = if shared {
            currents
        } else {
            &currents[first * JOINTS_LEN..(first + rows) * JOINTS_LEN]
        };
        arm.ik_batch(
            &targets[first * POSE_LEN..(first + rows) * POSE_LEN],
            current,
            IkOptions::default(),
            q,
            ok,
        )
    })?;
    Ok((
        shaped(py, q, &inputs.lead, &[5])?,
        shaped(py, ok, &inputs.lead, &[])?,
    ))
}

/// The eight candidates of every pose: q (..., 8, 5) (NaN where a branch has none) and
/// status codes (..., 8) (indices in [`STATUS_NAMES`], -1 for a pose that is not valid).
pub(crate) fn ik_candidates_batch<'py>(
    py: Python<'py>,
    arm: &Arm,
    t: &Bound<'py, PyAny>,
    current: Option<&Bound<'py, PyAny>>,
) -> PyResult<CandidatesBatch<'py>> {
    const WIDTH: usize = 8 * 5 + 8;
    let inputs = IkInputs::new(arm, t, current)?;
    let (targets, currents) = inputs.views()?;
    let n = targets.shape()[0];
    let mut out = buffer(n, WIDTH, f64::NAN)?;
    let mut ok = buffer(n, 1, false)?;
    fill_rows(py, &mut out, &mut ok, WIDTH, |i, row| {
        let Ok(all) = arm.ik_candidates(&pose_row(&targets, i), &currents.get(i)) else {
            row[40..].fill(-1.0);
            return false;
        };
        for (k, c) in all.candidates.iter().enumerate() {
            if let Some(q) = &c.q {
                row[5 * k..5 * k + 5].copy_from_slice(q.as_slice());
            }
            let code = c.status.code();
            row[40 + k] = f64::from(u8::try_from(code).unwrap_or(u8::MAX));
        }
        true
    })?;
    let mut q = buffer(n, 40, 0.0)?;
    let mut status = buffer(n, 8, 0i8)?;
    q.clear();
    status.clear();
    for row in out.chunks_exact(WIDTH) {
        q.extend_from_slice(&row[..40]);
        #[allow(clippy::cast_possible_truncation)] // small integers written above
        status.extend(row[40..].iter().map(|&s| s as i8));
    }
    Ok((
        shaped(py, q, &inputs.lead, &[8, 5])?,
        shaped(py, status, &inputs.lead, &[8])?,
    ))
}

// The rows of the dynamics methods (`arm/dynamics.rs`): joint vectors `(5,)` or `(N, 5)`, a
// `(5,)` argument used for every row.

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

/// The joint arguments of a dynamics call as rows of equal count; a `(5,)` argument is used
/// for every row.
pub(crate) fn joint_batch(
    args: &[(&Bound<'_, PyAny>, &str)],
) -> PyResult<(Option<usize>, Vec<Vec<Joints>>)> {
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
pub(crate) fn fill<F>(py: Python<'_>, out: &mut [f64], width: usize, f: F) -> PyResult<()>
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
pub(crate) fn per_row<'py>(
    py: Python<'py>,
    args: &[(&Bound<'py, PyAny>, &str)],
    f: impl Fn(&[Joints]) -> PyResult<Joints> + Send + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, cols) = joint_batch(args)?;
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
