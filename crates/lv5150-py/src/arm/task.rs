//! `lv5150.Arm`: the task-space conversions (x, y, z, pitch, roll) and the nearest
//! reachable pose.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::Xyzpr;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::{finite_joints, joints_to_py, matrix_to_py, pose, vector3};
use crate::error::ik_error;

use super::{NearestResult, PyArm, current_or_home};

#[pymethods]
impl PyArm {
    /// IK of a task-space pose, the way Lab-Volt users command the arm.
    ///
    /// Args:
    ///     xyz: (3,) the flange point (m); pitch: the approach above the horizontal (rad); roll:
    ///     about the approach (rad); current: (5,) rad, default home.
    ///
    /// Returns:
    ///     float64 (5,) rad. Raises as `ik`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q = arm.ik_xyzpr([0.25, 0.0, 0.1], -np.pi / 2, 0.0)
    /// >>> xyz, pitch, roll = arm.fk_xyzpr(q)
    /// >>> np.round(xyz, 9).tolist(), round(pitch, 9)
    /// ([0.25, 0.0, 0.1], -1.570796327)
    #[pyo3(signature = (xyz, pitch, roll, current = None))]
    fn ik_xyzpr<'py>(
        &self,
        py: Python<'py>,
        xyz: &Bound<'py, PyAny>,
        pitch: f64,
        roll: f64,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let target = Xyzpr::new(vector3(xyz, "xyz")?, pitch, roll);
        let current = current_or_home(&self.arm, current)?;
        Self::solution_to_py(py, self.arm.ik_xyzpr(&target, &current))
    }

    /// The tool pose `base_from_tool`, (4, 4), of a task-space pose: the flange point xyz (3,)
    /// (m), the approach's pitch above the horizontal and the roll about it (rad), in the
    /// vertical plane through the base axis and xyz (that of `current`'s waist, default home,
    /// when xyz is on the axis). No IK: the pose need not be reachable.
    ///
    /// Raises:
    ///     ValueError: bad shapes, values that are not finite.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q = np.radians([30.0, 60.0, -80.0, 20.0, 10.0])
    /// >>> xyz, pitch, roll = arm.fk_xyzpr(q)
    /// >>> bool(np.allclose(arm.pose_from_xyzpr(xyz, pitch, roll), arm.fk(q)))
    /// True
    #[pyo3(signature = (xyz, pitch, roll, current = None))]
    fn pose_from_xyzpr<'py>(
        &self,
        py: Python<'py>,
        xyz: &Bound<'py, PyAny>,
        pitch: f64,
        roll: f64,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let target = Xyzpr::new(vector3(xyz, "xyz")?, pitch, roll);
        let current = current_or_home(&self.arm, current)?;
        let pose = self
            .arm
            .pose_from_xyzpr(&target, &current)
            .map_err(|e| ik_error(&e))?;
        matrix_to_py(py, &pose.to_homogeneous())
    }

    /// The task-space pose of q (5,) rad: (xyz (3,) m, pitch rad, roll rad), as `ik_xyzpr` takes it.
    ///
    /// Raises:
    ///     ValueError: bad shape, values that are not finite.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> xyz, pitch, roll = arm.fk_xyzpr(arm.home)
    /// >>> round(pitch, 6), round(roll, 6)
    /// (-1.570796, 0.0)
    fn fk_xyzpr<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, f64)> {
        let q = finite_joints(q, "q")?;
        let x = self.arm.fk_xyzpr(&q);
        Ok((
            PyArray1::from_slice(py, x.position.as_slice()),
            x.pitch,
            x.roll,
        ))
    }

    /// The closest pose this arm can reach exactly, (4, 4), and the angle (rad) its orientation was
    /// turned by: the smallest rotation that brings the approach into the arm's vertical plane (a
    /// 5-DOF arm cannot take any other); the position is kept.
    ///
    /// Raises:
    ///     ValueError: T is not a (4, 4) finite rigid transform.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> T = arm.fk(arm.home)
    /// >>> reachable, angle = arm.nearest_reachable(T)
    /// >>> bool(np.allclose(reachable, T)), angle
    /// (True, 0.0)
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn nearest_reachable<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, f64)> {
        let target = pose(T, "T")?;
        let (reachable, angle) = self
            .arm
            .nearest_reachable(&target)
            .map_err(|e| ik_error(&e))?;
        Ok((matrix_to_py(py, &reachable.to_homogeneous())?, angle))
    }

    /// `ik` of `nearest_reachable(T)`: for poses a 6-DOF program produced.
    ///
    /// Returns:
    ///     (q (5,) rad, the pose reached (4, 4), the angle the orientation was turned by (rad)).
    ///
    /// Raises:
    ///     as `ik`, except for an orientation a 5-DOF arm cannot take.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> T = arm.fk(arm.home)
    /// >>> tilt = np.array([[1, 0, 0], [0, np.cos(0.2), -np.sin(0.2)], [0, np.sin(0.2), np.cos(0.2)]])
    /// >>> T[:3, :3] = tilt @ T[:3, :3]
    /// >>> q, reached, angle = arm.ik_nearest(T)
    /// >>> bool(np.allclose(reached[:3, 3], T[:3, 3])), round(angle, 6)
    /// (True, 0.2)
    #[pyo3(signature = (T, current = None))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik_nearest<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<NearestResult<'py>> {
        let target = pose(T, "T")?;
        let current = current_or_home(&self.arm, current)?;
        let (solution, reached, angle) = self
            .arm
            .ik_nearest(&target, &current)
            .map_err(|e| ik_error(&e))?;
        Ok((
            joints_to_py(py, &solution.q),
            matrix_to_py(py, &reached.to_homogeneous())?,
            angle,
        ))
    }
}
