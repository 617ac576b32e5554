//! `lv5150.Arm`: the core `Arm`, with numpy arrays in and out.
//!
//! The class and what it reads of the model are here; its methods are in the files beside:
//! making and pickling one (`construct.rs`), kinematics (`kinematics.rs`), the task-space
//! conversions (`task.rs`), collision (`collision.rs`), moves and maps (`motion.rs`),
//! dynamics (`dynamics.rs`), each a `#[pymethods]` block of its own (pyo3's
//! `multiple-pymethods`). The work is elsewhere: conversion in `convert.rs`, batches (and the
//! dynamics' rows) in `batch.rs` and `parallel.rs`, a move's arrays, torques and warnings in
//! `effort.rs`, maps in `reach.rs`, URDF loading in `urdf.rs`, errors in `error.rs`.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

mod collision;
mod construct;
mod dynamics;
mod kinematics;
mod motion;
mod task;

use lv5150_kin::{Arm, CollisionModel, Joints, Obstacle};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::convert::{float_array, joints, joints_to_py, shape_error};
use crate::error::{ik_error, model_error, value_error};
use crate::urdf::{MissingMesh, UrdfInfo, UrdfState, Warning};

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
/// `Arm.from_urdf_string(xml)`. In the examples below, `np` is numpy and the file names are
/// robots' URDFs a user downloads from their makers: `SO101_URDF` is the SO-101's
/// `Simulation/SO101/so101_new_calib.urdf` from TheRobotStudio's SO-ARM100 repository
/// (<https://github.com/TheRobotStudio/SO-ARM100>), `WX250_XACRO` the WidowX-250's
/// `interbotix_xsarm_descriptions/urdf/wx250.urdf.xacro` from Interbotix's
/// interbotix_ros_manipulators (<https://github.com/Interbotix/interbotix_ros_manipulators>),
/// and `LAB_VOLT_URDF` the Lab-Volt 5150's own URDF, `assets/lv5150/lv5150.urdf` in the
/// lv5150 sources (`Arm.lab_volt_5150()` is the same arm, built in). The examples run as
/// the package's doctests.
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
/// `__reduce__`'s `(restore, (spec_json, limits, collision_json, urdf, dynamics_json,
/// warnings, tool_link_alternatives))`.
type Reduced<'py> = (
    Bound<'py, PyAny>,
    (
        String,
        Vec<(f64, f64)>,
        Option<String>,
        Option<UrdfState>,
        Option<String>,
        Vec<Warning>,
        Vec<String>,
    ),
);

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

    /// Other links the default tool-link rule could have picked as well as `tool_link`: list of
    /// str, empty when the choice was clear, the tool link was named, or the arm is not from a
    /// URDF. Name one with `tool_link=` to choose it (a viewer offers them).
    ///
    /// >>> lv5150.Arm.from_urdf(LAB_VOLT_URDF).tool_link_alternatives
    /// []
    #[getter]
    fn tool_link_alternatives(&self) -> Vec<String> {
        self.urdf
            .as_ref()
            .map_or_else(Vec::new, |u| u.tool_link_alternatives.clone())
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

    /// What the URDF says that loads but is doubtful, as a list of `(kind, element, message)`:
    /// `("inertia", link, sentence)` for a link whose `<inertial>` is not a rigid body's (a
    /// tensor that is not positive definite, moments breaking the triangle inequality). The
    /// kinematics are the file's; the dynamics use such a link as given and warn
    /// (`lv5150.InertiaWarning`) on every call that rests on it. Empty for a sound file and
    /// for an arm not loaded from URDF.
    ///
    /// >>> lv5150.Arm.from_urdf(LAB_VOLT_URDF).warnings
    /// []
    #[getter]
    fn warnings(&self) -> Vec<Warning> {
        self.urdf
            .as_ref()
            .map_or_else(Vec::new, |u| u.warnings.clone())
    }
}
