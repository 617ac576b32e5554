//! `lv5150.Arm`: the core `Arm`, with numpy arrays in and out.
//!
//! Why this file is long: pyo3 takes one `#[pymethods]` block per class (several need its
//! `multiple-pymethods` feature and the `inventory` crate), and most of its lines are the
//! methods' docstrings with their doctests. The work is elsewhere: conversion in
//! `convert.rs`, batches in `batch.rs` and `parallel.rs`, dynamics in `dynamics.rs`, moves in
//! `motion.rs`, maps in `reach.rs`, URDF loading in `urdf.rs`, errors in `error.rs`.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use std::path::PathBuf;

use lv5150_kin::{
    Arm, ArmSpec, CartesianOptions, CollisionModel, CollisionSpec, DhParams, Direction, IkOptions,
    Joint, Joints, Obstacle, Profile, Shape, Target, Trajectory, Xyzpr,
};
use nalgebra::Isometry3;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple, PyType};

use crate::batch;
use crate::candidate::PyCandidate;
use crate::convert::{
    check_finite, finite_joints, float_array, frame_to_py, joints, joints_to_py, matrix_to_py,
    pose, shape_error, vector3,
};
use crate::error::{ik_error, model_error, plan_error, state_error, value_error};
use crate::interrupt::detach_interruptible;
use crate::reach;
use crate::urdf::{self, LoadArgs, MissingMesh, Source, UrdfInfo, UrdfState};

/// A 5-DOF arm of the Lab-Volt 5150 family: base yaw, three parallel pitch joints, wrist roll.
///
/// Exact closed-form forward kinematics and the paper's eight-candidate inverse kinematics,
/// choosing the feasible solution nearest the current configuration. Metres and radians
/// throughout; poses are (4, 4) homogeneous `base_from_tool` matrices; joint vectors are (5,),
/// base to roll. Array arguments take any real dtype (float32 too), any strides, and lists;
/// the batch methods (`fk` of (..., 5), `ik_batch`, `ik_candidates_batch`) broadcast leading
/// dimensions and run without the GIL on all cores. An `Arm` is immutable, compares by model,
/// pickles and deep-copies.
///
/// Make one with `Arm.lab_volt_5150()`, `Arm.from_dh(...)`, `Arm.from_urdf(path)` or
/// `Arm.from_urdf_string(xml)`. The examples below run as the package's doctests, where
/// `np` is numpy, `LAB_VOLT_URDF` the repository's assets/lv5150/lv5150.urdf and `SO101_URDF`
/// the SO-101's URDF (LeRobot's arm).
///
/// >>> arm = lv5150.Arm.lab_volt_5150()
/// >>> q = np.radians([45.0, 19.12, -81.12, 62.01, 0.0])  # the paper's Table 2, case 3
/// >>> np.round(arm.fk(q)[:3, 3] * 1e3, 1).tolist()  # mm
/// [190.3, 190.3, 34.7]
/// >>> np.round(np.degrees(arm.ik(arm.fk(q))), 6).tolist()
/// [45.0, 19.12, -81.12, 62.01, 0.0]
#[pyclass(name = "Arm", module = "lv5150", frozen, eq)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyArm {
    pub(crate) arm: Arm,
    /// What a URDF arm knows beyond its kinematics; None for the preset and `from_dh` arms.
    urdf: Option<UrdfInfo>,
}

/// `ik_nearest`'s `(q, reached, angle)`.
type NearestResult<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>, f64);
/// `__reduce__`'s `(restore, (spec_json, limits, collision_json, urdf, dynamics_json))`.
type Reduced<'py> = (
    Bound<'py, PyAny>,
    (
        String,
        Vec<(f64, f64)>,
        Option<String>,
        Option<UrdfState>,
        Option<String>,
    ),
);

/// A trajectory as a dict of arrays: t (N,), q, qd, qdd (N, 5), and for Cartesian moves tool
/// (N, 3).
fn trajectory_to_py<'py>(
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
    crate::motion::add_tau(py, &out, arm, trajectory)?;
    Ok(out)
}

/// The current configuration of a call: given, or the arm's home.
fn current_or_home(arm: &Arm, current: Option<&Bound<'_, PyAny>>) -> PyResult<Joints> {
    match current {
        Some(c) => joints(c, "current"),
        None => Ok(arm.home()),
    }
}

/// Five values, shape (5,), or the default when the argument is None.
fn five(obj: Option<&Bound<'_, PyAny>>, what: &str, default: [f64; 5]) -> PyResult<[f64; 5]> {
    match obj {
        Some(o) => Ok(joints(o, what)?.into()),
        None => Ok(default),
    }
}

/// Five `(lower, upper)` pairs, shape (5, 2); unlimited when None.
fn limit_pairs(obj: Option<&Bound<'_, PyAny>>) -> PyResult<[(f64, f64); 5]> {
    let Some(obj) = obj else {
        return Ok([(f64::NEG_INFINITY, f64::INFINITY); 5]);
    };
    let array = float_array(obj, "limits")?;
    let view = array.as_array();
    if view.shape() != [5, 2] {
        return Err(shape_error("limits", "(5, 2)", view.shape()));
    }
    Ok(std::array::from_fn(|i| (view[[i, 0]], view[[i, 1]])))
}

impl PyArm {
    /// The attached collision model, or a `ValueError` saying how to get one.
    fn collision_model(&self) -> PyResult<&CollisionModel> {
        self.arm.collision().ok_or_else(|| {
            value_error(
                "this arm has no collision model: load it with Arm.from_urdf(path, collision=True)",
            )
        })
    }

    fn with_obstacle(&self, obstacle: &Obstacle) -> PyResult<Self> {
        let mut model = self.collision_model()?.clone();
        model.add_obstacle(obstacle).map_err(|e| model_error(&e))?;
        Ok(PyArm {
            arm: self.arm.with_collision(model),
            urdf: self.urdf.clone(),
        })
    }

    fn solution_to_py(
        py: Python<'_>,
        result: Result<lv5150_kin::Solution, lv5150_kin::IkError>,
    ) -> PyResult<Bound<'_, PyArray1<f64>>> {
        match result {
            Ok(solution) => Ok(joints_to_py(py, &solution.q)),
            Err(e) => Err(ik_error(&e)),
        }
    }
}

#[pymethods]
impl PyArm {
    /// The Lab-Volt 5150 of the paper: Table 1 on its 255.4 mm base, the core's plausible joint
    /// limits, home (0, 90, -90, 0, 0) degrees.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> arm.name, np.degrees(arm.home).tolist()
    /// ('Lab-Volt 5150', [0.0, 90.0, -90.0, 0.0, 0.0])
    #[staticmethod]
    fn lab_volt_5150() -> Self {
        PyArm {
            arm: Arm::lab_volt_5150(),
            urdf: None,
        }
    }

    /// An arm of the family from its DH lengths and per-joint conventions.
    ///
    /// Args:
    ///     d1, a2, a3, d5, a1, a4: DH lengths (m): base height, upper arm, forearm, wrist to tool
    ///         point, shoulder and wrist offsets.
    ///     offsets: (5,) rad, default zeros; signs: (5,) of +1 or -1, default ones
    ///         (`theta = sign * q + offset`).
    ///     limits: (5, 2) of (lower, upper) rad, default unlimited.
    ///     weights: (5,) displacement weights of the nearest-solution choice, default ones.
    ///     home: keyword-only (5,) rad, default the Lab-Volt's home moved into the limits.
    ///     name: keyword-only, default "DH arm".
    ///
    /// Raises:
    ///     lv5150.ModelError: a length, limit or weight the core refuses (the message names it).
    ///     ValueError: a sign that is not +1 or -1, or an array of the wrong shape.
    ///
    /// >>> arm = lv5150.Arm.from_dh(0.25, 0.2, 0.2, 0.1, limits=[(-3, 3)] * 5, name="mine")
    /// >>> arm.name, arm.limits.shape
    /// ('mine', (5, 2))
    #[staticmethod]
    #[pyo3(signature = (
        d1, a2, a3, d5, a1 = 0.0, a4 = 0.0, offsets = None, signs = None, limits = None,
        weights = None, *, home = None, name = None
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature of the contract
    fn from_dh(
        d1: f64,
        a2: f64,
        a3: f64,
        d5: f64,
        a1: f64,
        a4: f64,
        offsets: Option<&Bound<'_, PyAny>>,
        signs: Option<&Bound<'_, PyAny>>,
        limits: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
        home: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let preset = Arm::lab_volt_5150();
        let offsets = five(offsets, "offsets", [0.0; 5])?;
        let signs = five(signs, "signs", [1.0; 5])?;
        let weights = five(weights, "weights", [1.0; 5])?;
        let limits = limit_pairs(limits)?;
        let mut directions = [Direction::Positive; 5];
        for (i, (&s, d)) in signs.iter().zip(directions.iter_mut()).enumerate() {
            *d = Direction::from_sign(s)
                .ok_or_else(|| value_error(format!("signs[{i}] must be 1 or -1, got {s}")))?;
        }
        let preset_home: [f64; 5] = preset.home().into();
        let home = match home {
            Some(h) => joints(h, "home")?.into(),
            // Not a clamp of NaN limits: the core refuses those with their own message.
            None => std::array::from_fn(|i| {
                let (lo, hi) = limits[i];
                if preset_home[i] < lo {
                    lo
                } else if preset_home[i] > hi {
                    hi
                } else {
                    preset_home[i]
                }
            }),
        };
        let joints: [Joint; 5] = std::array::from_fn(|i| Joint {
            name: preset.joints()[i].name.clone(),
            offset: offsets[i],
            direction: directions[i],
            lower: limits[i].0,
            upper: limits[i].1,
            weight: weights[i],
        });
        // Start from the preset so that fields the core adds later keep its defaults.
        let mut spec = preset.spec().clone();
        spec.name = name.unwrap_or_else(|| "DH arm".to_string());
        spec.dh = DhParams {
            d1,
            a1,
            a2,
            a3,
            a4,
            d5,
        };
        spec.joints = joints;
        spec.mount = Isometry3::identity();
        spec.tool = Isometry3::identity();
        spec.symmetric_tool = false;
        spec.home = home;
        Arm::new(spec)
            .map(|arm| PyArm { arm, urdf: None })
            .map_err(|e| model_error(&e))
    }

    /// The arm described by a URDF file: a chain of the family (base yaw, three parallel
    /// pitch joints, roll), whatever its link lengths, offsets, directions and limits.
    ///
    /// `tool_link` names the tool frame's link and `base_link` the link the chain starts
    /// from (defaults: the loader's rule, the first five revolute joints from the root; see
    /// `Arm.tool_link`). `collision=True` attaches the URDF's collision shapes and the table.
    /// `tolerance` (default 1e-3: rad for axis angles, m for offsets) is how far the file
    /// may be from the family's structure; within it the file's own chain is what `fk`
    /// computes and every IK solution is refined on (`Arm.fit_error` says by how much the
    /// family model differed). `package_paths`: folders for `package://` meshes. A mesh
    /// that cannot be found is no error (see `Arm.missing_meshes`) unless `collision=True`
    /// needs it.
    ///
    /// Raises `lv5150.ModelError` (the file cannot be read, is not a valid URDF, is not an
    /// arm of the family within `tolerance`, names a link that is not there) and
    /// `ValueError` for a negative or NaN `tolerance`.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(SO101_URDF)
    /// >>> arm.base_link, arm.tool_link, arm.gripper_joints
    /// ('base_link', 'gripper_frame_link', ['gripper'])
    #[staticmethod]
    #[pyo3(signature = (
        path, tool_link = None, base_link = None, collision = false, tolerance = None,
        package_paths = None
    ))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        tool_link: Option<String>,
        base_link: Option<String>,
        collision: bool,
        tolerance: Option<f64>,
        package_paths: Option<Vec<PathBuf>>,
    ) -> PyResult<Self> {
        let args = LoadArgs {
            tool_link,
            base_link,
            collision,
            tolerance,
            package_paths,
            base_dir: None,
        };
        let (arm, info) = urdf::load(py, Source::File(path), &args)?;
        Ok(PyArm {
            arm,
            urdf: Some(info),
        })
    }

    /// `from_urdf` of URDF text: relative mesh paths resolve against `base_dir` (default:
    /// the current folder).
    ///
    /// >>> arm = lv5150.Arm.from_urdf_string(open(SO101_URDF).read())
    /// >>> arm.joint_names[0], len(arm.missing_meshes) > 0  # its meshes are relative paths
    /// ('shoulder_pan', True)
    #[staticmethod]
    #[pyo3(signature = (
        xml, tool_link = None, base_link = None, collision = false, tolerance = None,
        package_paths = None, base_dir = None
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature of the contract
    fn from_urdf_string(
        py: Python<'_>,
        xml: String,
        tool_link: Option<String>,
        base_link: Option<String>,
        collision: bool,
        tolerance: Option<f64>,
        package_paths: Option<Vec<PathBuf>>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let args = LoadArgs {
            tool_link,
            base_link,
            collision,
            tolerance,
            package_paths,
            base_dir,
        };
        let (arm, info) = urdf::load(py, Source::Text(xml), &args)?;
        Ok(PyArm {
            arm,
            urdf: Some(info),
        })
    }

    /// The link the arm's chain starts from, whose frame is the arm's root frame (what `fk` maps
    /// into): str, or None for an arm not loaded from URDF.
    ///
    /// >>> lv5150.Arm.from_urdf(LAB_VOLT_URDF).base_link, lv5150.Arm.lab_volt_5150().base_link
    /// ('base', None)
    #[getter]
    fn base_link(&self) -> Option<&str> {
        self.urdf.as_ref().map(|u| u.base_link.as_str())
    }

    /// The link whose frame is the tool frame (what `fk` maps from): str, or None for an arm not
    /// loaded from URDF.
    ///
    /// >>> lv5150.Arm.from_urdf(LAB_VOLT_URDF).tool_link
    /// 'tool'
    #[getter]
    fn tool_link(&self) -> Option<&str> {
        self.urdf.as_ref().map(|u| u.tool_link.as_str())
    }

    /// Names of the URDF's driven joints left out of the five-joint chain (the jaw, the fingers):
    /// list of str, empty for an arm not loaded from URDF. Joints that mimic another are not listed.
    /// Their values never change FK of the tool.
    ///
    /// >>> lv5150.Arm.from_urdf(LAB_VOLT_URDF).gripper_joints
    /// ['finger_left_joint']
    #[getter]
    fn gripper_joints(&self) -> Vec<String> {
        self.urdf
            .as_ref()
            .map_or_else(Vec::new, |u| u.gripper_joints.clone())
    }

    /// For a URDF arm, `(position_m, rotation_rad)`: the largest FK difference between the family
    /// model fitted to the file and the file's own chain over the joint limits (zero for a file that
    /// is exactly of the family); None for a built-in or DH arm. `fk` and IK are exact to the file
    /// either way (IK solutions are refined on the file's chain when the fit is not exact).
    ///
    /// >>> position_m, rotation_rad = lv5150.Arm.from_urdf(LAB_VOLT_URDF).fit_error
    /// >>> position_m < 1e-12, lv5150.Arm.lab_volt_5150().fit_error
    /// (True, None)
    #[getter]
    fn fit_error(&self) -> Option<(f64, f64)> {
        self.arm
            .urdf_fit()
            .map(|fit| (fit.position_m, fit.rotation_rad))
    }

    /// Meshes the URDF names that could not be found, as a list of `(link, reference, reason)`:
    /// they are left out of the geometry (kinematics needs none; `collision=True` does). Empty when
    /// every mesh was found, and for an arm not loaded from URDF.
    ///
    /// >>> lv5150.Arm.from_urdf(LAB_VOLT_URDF).missing_meshes
    /// []
    #[getter]
    fn missing_meshes(&self) -> Vec<MissingMesh> {
        self.urdf
            .as_ref()
            .map_or_else(Vec::new, |u| u.missing_meshes.clone())
    }

    /// The arm's name (str).
    ///
    /// >>> lv5150.Arm.lab_volt_5150().name
    /// 'Lab-Volt 5150'
    #[getter]
    fn name(&self) -> &str {
        self.arm.name()
    }

    /// The five joint names, base to wrist roll (list of str); for a URDF arm, the file's names.
    ///
    /// >>> lv5150.Arm.lab_volt_5150().joint_names
    /// ['waist', 'shoulder', 'elbow', 'wrist_pitch', 'wrist_roll']
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.arm.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Joint limits (rad), a fresh float64 array of shape (5, 2): one (lower, upper) row per
    /// joint; unlimited joints have infinite limits.
    ///
    /// >>> np.degrees(lv5150.Arm.lab_volt_5150().limits[1]).round(1).tolist()
    /// [-30.0, 150.0]
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = self
            .arm
            .joints()
            .iter()
            .flat_map(|j| [j.lower, j.upper])
            .collect();
        PyArray1::from_vec(py, flat).reshape([5, 2])
    }

    /// The home configuration (rad), a fresh float64 array of shape (5,): the default `current`
    /// of the IK methods.
    ///
    /// >>> np.degrees(lv5150.Arm.lab_volt_5150().home).tolist()
    /// [0.0, 90.0, -90.0, 0.0, 0.0]
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        joints_to_py(py, &self.arm.home())
    }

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

    /// Whether a collision model is attached (bool): the arm was loaded with `collision=True`.
    ///
    /// >>> lv5150.Arm.lab_volt_5150().has_collision
    /// False
    #[getter]
    fn has_collision(&self) -> bool {
        self.arm.collision().is_some()
    }

    /// The same arm with a box obstacle named `name` (replacing one of that name).
    ///
    /// Args:
    ///     name: str; T: (4, 4) the box's pose in the base frame (m); size: (3,) edge lengths (m).
    ///
    /// Returns:
    ///     a new `Arm`.
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model, or bad shapes or values.
    ///     lv5150.ModelError: a size the collision model refuses.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> T = np.eye(4); T[:3, 3] = [0.3, 0.0, 0.05]
    /// >>> arm.with_box("crate", T, [0.1, 0.1, 0.1]).has_collision
    /// True
    #[pyo3(signature = (name, T, size))]
    #[allow(non_snake_case)] // `T` as everywhere in this API
    fn with_box(
        &self,
        name: String,
        T: &Bound<'_, PyAny>,
        size: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        // Not a target of IK: the pose's fault is said as the obstacle's, as a ValueError.
        let frame = Target::to_frame(&pose(T, "T")?).map_err(|e| match e {
            lv5150_kin::IkError::InvalidPose { reason } => value_error(format!(
                "obstacle {name:?}: T is not a usable pose: {reason}"
            )),
            other => ik_error(&other),
        })?;
        let size = vector3(size, "size")?;
        self.with_obstacle(&Obstacle {
            name,
            root_from_shape: Isometry3::from_parts(
                frame.translation,
                nalgebra::UnitQuaternion::from_rotation_matrix(&frame.rotation),
            ),
            shape: Shape::Cuboid {
                half_extents: size * 0.5,
            },
        })
    }

    /// The same arm with a sphere obstacle `name` at `center` (3,) (m, base frame) of `radius` (m).
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model, or bad values.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> arm.with_sphere("ball", [0.3, 0.0, 0.1], 0.05) == arm
    /// False
    fn with_sphere(&self, name: String, center: &Bound<'_, PyAny>, radius: f64) -> PyResult<Self> {
        let center = vector3(center, "center")?;
        self.with_obstacle(&Obstacle {
            name,
            root_from_shape: Isometry3::translation(center.x, center.y, center.z),
            shape: Shape::Sphere { radius },
        })
    }

    /// The same arm without the obstacle `name` (unchanged when there is none).
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> arm.with_sphere("ball", [0.3, 0.0, 0.1], 0.05).without_obstacle("ball") == arm
    /// True
    fn without_obstacle(&self, name: &str) -> PyResult<Self> {
        let mut model = self.collision_model()?.clone();
        model.remove_obstacle(name);
        Ok(PyArm {
            arm: self.arm.with_collision(model),
            urdf: self.urdf.clone(),
        })
    }

    /// The collision check at q (5,) rad.
    ///
    /// Returns:
    ///     dict: "colliding" list of (a, b, distance) pairs in contact, "min_distance" (m) the
    ///     smallest clearance, "closest" (a, b) its pair or None.
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model, or bad q.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> report = arm.check_collision(arm.home)
    /// >>> report["colliding"], report["min_distance"] > 0
    /// ([], True)
    fn check_collision<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = finite_joints(q, "q")?;
        let report = self.collision_model()?.check(&self.arm, &q);
        let out = PyDict::new(py);
        let colliding: Vec<(String, String, f64)> = report
            .colliding
            .into_iter()
            .map(|p| (p.a, p.b, p.distance))
            .collect();
        out.set_item("colliding", colliding)?;
        out.set_item("min_distance", report.min_distance)?;
        out.set_item("closest", report.closest)?;
        Ok(out)
    }

    /// A synchronised joint move from `start` to `goal` (5,) rad within the arm's motion limits.
    ///
    /// Args:
    ///     profile: "trapezoidal" (default) or "quintic"; rate_hz: sampling rate (Hz).
    ///     check_effort: refuse a move whose torque exceeds a joint's effort limit (default);
    ///         False plans it and says where in a RuntimeWarning.
    ///
    /// Returns:
    ///     dict of arrays: "t" (N,) s, "q" (N, 5) rad, "qd" (N, 5) rad/s, "qdd" (N, 5) rad/s^2.
    ///
    /// Raises:
    ///     lv5150.PlanError: a goal outside the limits, a bad rate, a torque over an effort
    ///         limit (joint, time and both values; the message says why).
    ///     ValueError: an unknown profile, bad shapes.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> plan = arm.plan_joint(arm.home, arm.home + 0.2)
    /// >>> np.allclose(plan["q"][-1], arm.home + 0.2), plan["q"].shape[1]
    /// (True, 5)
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
        crate::motion::warn_effort(py, arm, &trajectory, check_effort)?;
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
        crate::motion::warn_effort(py, arm, &trajectory, check_effort)?;
        trajectory_to_py(py, arm, &trajectory)
    }

    /// Where the gripper gets to, and at how many approach angles: a voxel grid over `bounds`
    /// (default: the box around the arm's reach sphere about the shoulder) with, for each
    /// voxel, the fraction of `pitches` approach angles p_k = -pi + (k + 1/2)*2*pi/pitches
    /// (roll 0) at which `ik_xyzpr` of the voxel centre (origin + (i + 1/2)*resolution)
    /// succeeds from home, within the limits, and without collision when asked. Runs without
    /// the GIL on all cores; see docs/reachability.md.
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

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let dh = self.arm.dh();
        let name = PyString::new(py, self.arm.name()).repr()?;
        Ok(format!(
            "Arm({name}, d1={:?}, a1={:?}, a2={:?}, a3={:?}, a4={:?}, d5={:?})",
            dh.d1, dh.a1, dh.a2, dh.a3, dh.a4, dh.d5
        ))
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Pickle support: the core's `ArmSpec` as JSON, with the joint limits beside it
    /// (JSON has no infinities, and unlimited joints have infinite limits), the collision
    /// model's and the dynamics model's data (with any payload) as JSON.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let py = slf.py();
        let mut spec = slf.get().arm.spec().clone();
        let limits: Vec<(f64, f64)> = spec.joints.iter().map(|j| (j.lower, j.upper)).collect();
        for j in &mut spec.joints {
            j.lower = 0.0;
            j.upper = 0.0;
        }
        let json = serde_json::to_string(&spec).map_err(|e| state_error(&e))?;
        let collision = match slf.get().arm.collision() {
            Some(model) => Some(serde_json::to_string(model.spec()).map_err(|e| state_error(&e))?),
            None => None,
        };
        let restore = slf.get_type().getattr(intern!(py, "_from_state"))?;
        let urdf = slf.get().urdf.as_ref().map(UrdfInfo::state);
        let dynamics = match slf.get().arm.dynamics() {
            Some(d) => Some(serde_json::to_string(d).map_err(|e| state_error(&e))?),
            None => None,
        };
        Ok((restore, (json, limits, collision, urdf, dynamics)))
    }

    /// The inverse of `__reduce__`.
    #[classmethod]
    #[pyo3(signature = (json, limits, collision = None, urdf = None, dynamics = None))]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        json: &str,
        limits: Vec<(f64, f64)>,
        collision: Option<&str>,
        urdf: Option<UrdfState>,
        dynamics: Option<&str>,
    ) -> PyResult<Self> {
        let urdf = urdf.map(UrdfInfo::from_state);
        let mut spec: ArmSpec = serde_json::from_str(json).map_err(|e| state_error(&e))?;
        if limits.len() != 5 {
            return Err(value_error(format!(
                "not a pickled lv5150.Arm: {} limit pairs, expected 5",
                limits.len()
            )));
        }
        for (j, (lower, upper)) in spec.joints.iter_mut().zip(limits) {
            j.lower = lower;
            j.upper = upper;
        }
        let mut arm = Arm::new(spec).map_err(|e| model_error(&e))?;
        // The stored model replaces the one a preset gets on construction; none, none.
        arm = match dynamics {
            Some(d) => arm.with_dynamics(serde_json::from_str(d).map_err(|e| state_error(&e))?),
            None => arm.without_dynamics(),
        };
        let Some(collision) = collision else {
            return Ok(PyArm { arm, urdf });
        };
        let spec: CollisionSpec = serde_json::from_str(collision).map_err(|e| state_error(&e))?;
        let model = CollisionModel::from_spec(&spec).map_err(|e| model_error(&e))?;
        Ok(PyArm {
            arm: arm.with_collision(model),
            urdf,
        })
    }
}
