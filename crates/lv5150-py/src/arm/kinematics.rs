//! `lv5150.Arm`: forward and inverse kinematics, one pose or a batch, and the Jacobian.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::{IkOptions, Joints};
use numpy::{PyArray1, PyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::batch;
use crate::candidate::PyCandidate;
use crate::convert::{check_finite, finite_joints, float_array, frame_to_py, matrix_to_py, pose};
use crate::error::ik_error;

use super::{PyArm, current_or_home};

#[pymethods]
impl PyArm {
    /// Forward kinematics `base_from_tool` (m) of joint values q (rad).
    ///
    /// Args:
    ///     q: (5,), or (..., 5) for a batch computed without the GIL on all cores.
    ///
    /// Returns:
    ///     float64 (4, 4) for q (5,); (..., 4, 4) for a batch, where rows with NaN or infinities
    ///     give NaN matrices.
    ///
    /// Raises:
    ///     ValueError: a shape that does not end in 5 (the message gives the shape expected), or a
    ///     single q with a value that is not finite.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> np.round(arm.fk(arm.home)[:3, 3], 5).tolist()
    /// [0.19025, 0.0, 0.33065]
    /// >>> arm.fk(np.zeros((2, 3, 5))).shape
    /// (2, 3, 4, 4)
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(one) = q.cast::<PyArray1<f64>>()
            && one.shape() == [5]
        {
            let q = crate::convert::joints_in_place(q, "q")?;
            check_finite(q.as_slice(), "q")?;
            return Ok(frame_to_py(py, &self.arm.fk_frame(&q))?.into_any());
        }
        let array = float_array(q, "q")?;
        if array.shape() == [5] {
            let q = Joints::from_iterator(array.as_array().iter().copied());
            check_finite(q.as_slice(), "q")?;
            return Ok(frame_to_py(py, &self.arm.fk_frame(&q))?.into_any());
        }
        batch::fk_batch(py, &self.arm, array.as_any())
    }

    /// The paper's eight IK candidates of the pose T, in the core's fixed order
    /// (`index = 4*shoulder + 2*wrist + elbow`), each with its joints, branch labels, status and FK
    /// residuals (see `lv5150.Candidate`). An unreachable pose is no error here: the statuses say why.
    ///
    /// Args:
    ///     T: (4, 4) `base_from_tool` (m); its rotation must be orthonormal within 1e-6.
    ///     current: (5,) rad, default `home`: the configuration displacements are measured from.
    ///
    /// Returns:
    ///     list of 8 `Candidate`.
    ///
    /// Raises:
    ///     ValueError: wrong shapes, values that are not finite, a matrix that is not a rigid
    ///     transform.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> cands = arm.ik_candidates(arm.fk(arm.home))
    /// >>> len(cands), sum(c.is_solution for c in cands) >= 1
    /// (8, True)
    #[pyo3(signature = (T, current = None))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik_candidates(
        &self,
        T: &Bound<'_, PyAny>,
        current: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<PyCandidate>> {
        let target = pose(T, "T")?;
        let current = current_or_home(&self.arm, current)?;
        let all = self
            .arm
            .ik_candidates(&target, &current)
            .map_err(|e| ik_error(&e))?;
        Ok(all.candidates.into_iter().map(PyCandidate::from).collect())
    }

    /// Inverse kinematics of the pose T: the exact solution within the limits nearest `current`.
    ///
    /// Args:
    ///     T: (4, 4) `base_from_tool` (m); its rotation must be orthonormal within 1e-6.
    ///     current: (5,) rad, default `home`.
    ///     check_collisions: with a collision model (`from_urdf(..., collision=True)`), skip
    ///         colliding solutions (default True).
    ///
    /// Returns:
    ///     float64 (5,) joint values (rad).
    ///
    /// Raises:
    ///     lv5150.UnreachableError: the position is out of reach, or the orientation is one a
    ///         5-DOF arm cannot take (see `ik_nearest`).
    ///     lv5150.JointLimitError: solutions exist, each outside the limits.
    ///     lv5150.CollisionError: every solution within the limits collides.
    ///     ValueError: bad input (shape, NaN, not a rigid transform); the three above are
    ///         `lv5150.IkError`, itself a `ValueError`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q = np.radians([10.0, 60.0, -70.0, 40.0, 20.0])
    /// >>> np.allclose(arm.ik(arm.fk(q), current=q), q)
    /// True
    #[pyo3(signature = (T, current = None, check_collisions = true))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
        check_collisions: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let target = crate::convert::pose_in_place(T, "T")?;
        let current = match current {
            Some(c) => crate::convert::joints_in_place(c, "current")?,
            None => self.arm.home(),
        };
        let options = IkOptions { check_collisions };
        Self::solution_to_py(py, self.arm.ik_with(&target, &current, options))
    }

    /// IK of every pose of T, without the GIL on all cores.
    ///
    /// Args:
    ///     T: (..., 4, 4) poses (m); float32, lists and strided views accepted.
    ///     current: (5,) or (..., 5) rad, broadcast against T's leading dimensions; default home.
    ///
    /// Returns:
    ///     (q, ok): q float64 (..., 5) rad, NaN rows where a pose is not solved (unreachable, or bad
    ///     input such as NaN or a rotation that is not orthonormal); ok bool (...).
    ///
    /// Raises:
    ///     ValueError: shapes that do not end in (4, 4) / (5,), or leading shapes that do not
    ///     broadcast (the message names both).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> qs = np.radians([[10.0, 60.0, -70.0, 40.0, 20.0], [0.0, 80.0, -60.0, 10.0, 0.0]])
    /// >>> q, ok = arm.ik_batch(arm.fk(qs), current=qs)
    /// >>> q.shape, ok.tolist(), bool(np.allclose(q, qs))
    /// ((2, 5), [True, True], True)
    #[pyo3(signature = (T, current = None))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik_batch<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<batch::IkBatch<'py>> {
        batch::ik_batch(py, &self.arm, T, current)
    }

    /// The eight candidates of every pose of T, in the core's order, as arrays.
    ///
    /// Args:
    ///     T: (..., 4, 4) poses (m); current: (5,) or (..., 5) rad, broadcast as in `ik_batch`.
    ///
    /// Returns:
    ///     (q, status): q float64 (..., 8, 5) rad, NaN where a branch has no joints; status int8
    ///     (..., 8): an index into `Arm.CANDIDATE_STATUSES` ("solution", "not_a_solution",
    ///     "out_of_reach", "outside_limits", "collision", "not_converged"), -1 for a pose that is not valid.
    ///
    /// Raises:
    ///     ValueError: as `ik_batch`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q, status = arm.ik_candidates_batch(arm.fk(np.zeros((3, 5)) + arm.home))
    /// >>> q.shape, status.shape, status.dtype.name
    /// ((3, 8, 5), (3, 8), 'int8')
    /// >>> lv5150.Arm.CANDIDATE_STATUSES[0]
    /// 'solution'
    #[pyo3(signature = (T, current = None))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik_candidates_batch<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<batch::CandidatesBatch<'py>> {
        batch::ik_candidates_batch(py, &self.arm, T, current)
    }

    /// The names of `ik_candidates_batch`'s status codes, by code.
    #[classattr]
    #[allow(non_snake_case)]
    fn CANDIDATE_STATUSES(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, batch::STATUS_NAMES)
    }

    /// The geometric Jacobian, float64 (6, 5), at q (5,) rad: rows 0-2 map joint rates (rad/s) to
    /// the tool point's linear velocity (m/s), rows 3-5 to the tool's angular velocity (rad/s), both
    /// in the base frame's axes.
    ///
    /// Raises:
    ///     ValueError: bad shape, values that are not finite.
    ///
    /// >>> J = lv5150.Arm.lab_volt_5150().jacobian(np.radians([0.0, 90.0, -90.0, 0.0, 0.0]))
    /// >>> J.shape, float(J[5, 0])  # the waist turns about the vertical
    /// ((6, 5), 1.0)
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = finite_joints(q, "q")?;
        matrix_to_py(py, &self.arm.jacobian(&q))
    }

    /// Manipulability sqrt(det(J^T J)) at q (5,) rad (float): zero on the singular sets (stretched
    /// or folded elbow, tool point and approach on the base axis), small near them.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> round(arm.manipulability(np.radians([0.0, 90.0, 0.0, 0.0, 0.0])), 6)  # stretched
    /// 0.0
    /// >>> arm.manipulability(arm.home) > 0.0
    /// True
    fn manipulability(&self, q: &Bound<'_, PyAny>) -> PyResult<f64> {
        let q = finite_joints(q, "q")?;
        Ok(self.arm.manipulability(&q))
    }
}
