//! `lv5150.Arm`: making one (the preset, DH parameters, a URDF) and remaking one (repr,
//! copies, pickling).

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use std::collections::BTreeMap;
use std::path::PathBuf;

use lv5150_kin::{Arm, ArmSpec, CollisionModel, CollisionSpec, DhParams, Direction, Joint};
use nalgebra::Isometry3;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyType};

use crate::convert::joints;
use crate::error::{model_error, state_error, value_error};
use crate::urdf::{self, LoadArgs, Source, UrdfInfo, UrdfState, Warning};

use super::{PyArm, Reduced, five, limit_pairs};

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

    /// The same arm with other joint limits (rad): limits (5, 2) of (lower, upper) rows, one
    /// per joint (infinite for unlimited). The URDF information and the collision model stay.
    ///
    /// Raises:
    ///     lv5150.ModelError: a row with lower >= upper or NaN, or limits that leave the arm's
    ///         home outside (the message names the joint). ValueError: a wrong shape.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> wider = arm.with_limits(arm.limits + [[-0.1, 0.1]] * 5)
    /// >>> bool(np.allclose(wider.limits[1], arm.limits[1] + [-0.1, 0.1])), wider == arm
    /// (True, False)
    fn with_limits(&self, limits: &Bound<'_, PyAny>) -> PyResult<Self> {
        let pairs = limit_pairs(Some(limits))?;
        let mut arm = self.arm.clone();
        for (i, (lower, upper)) in pairs.into_iter().enumerate() {
            arm = arm
                .with_limits(i, lower, upper)
                .map_err(|e| model_error(&e))?;
        }
        if let Some(model) = self.arm.collision() {
            arm = arm.with_collision(model.clone());
        }
        Ok(PyArm {
            arm,
            urdf: self.urdf.clone(),
        })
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
    /// needs it. Nor is an `<inertial>` that is not a rigid body's (see `Arm.warnings`: the
    /// dynamics then use it as given and warn with `lv5150.InertiaWarning`), unless
    /// `strict_inertia=True` refuses it.
    ///
    /// A xacro file (a name ending in `.xacro`, such as `robot.urdf.xacro`) is expanded
    /// first, without ROS: `args` gives its arguments (`{"name": "value"}`, as
    /// `name:=value` on xacro's command line), the others take their `<xacro:arg>` defaults;
    /// `$(find pkg)` looks where `package://` meshes are looked for.
    ///
    /// Raises `lv5150.ModelError` (the file cannot be read, is not a valid URDF, is not an
    /// arm of the family within `tolerance`, names a link that is not there; a xacro
    /// construct that is not supported, with its file and line) and `ValueError` for a
    /// negative or NaN `tolerance`.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(SO101_URDF)  # the file names: see `help(lv5150.Arm)`
    /// >>> arm.base_link, arm.tool_link, arm.gripper_joints
    /// ('base_link', 'gripper_frame_link', ['gripper'])
    /// >>> lv5150.Arm.from_urdf(WX250_XACRO, args={"robot_name": "wx"}).tool_link
    /// 'wx/ee_gripper_link'
    #[staticmethod]
    #[pyo3(signature = (
        path, tool_link = None, base_link = None, collision = false, tolerance = None,
        package_paths = None, args = None, strict_inertia = false
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature of the contract
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        tool_link: Option<String>,
        base_link: Option<String>,
        collision: bool,
        tolerance: Option<f64>,
        package_paths: Option<Vec<PathBuf>>,
        args: Option<BTreeMap<String, String>>,
        strict_inertia: bool,
    ) -> PyResult<Self> {
        let args = LoadArgs {
            tool_link,
            base_link,
            collision,
            tolerance,
            package_paths,
            base_dir: None,
            strict_inertia,
            xacro_args: args.unwrap_or_default(),
        };
        let (arm, info) = urdf::load(py, Source::File(path), &args)?;
        Ok(PyArm {
            arm,
            urdf: Some(info),
        })
    }

    /// The arm of a MuJoCo model (MJCF file), read into the same model a URDF gives: `world`
    /// is the base link (poses are MuJoCo's world coordinates), each body a link, each named
    /// `<site>` a link fixed to its body that `tool_link` may name (default: the URDF rule,
    /// a site named like a tool point, else the deepest link on the fifth joint). The other
    /// arguments as `from_urdf`; `fk` agrees with MuJoCo's `site_xpos`/`site_xmat`.
    ///
    /// Raises `lv5150.ModelError` (an element that is not read, with its file and line, or
    /// not an arm of the family).
    ///
    /// >>> arm = lv5150.Arm.from_mjcf(WX250_MJCF)
    /// >>> arm.base_link, arm.tool_link, arm.gripper_joints
    /// ('world', 'ee_gripper', ['left_finger', 'right_finger'])
    #[staticmethod]
    #[pyo3(signature = (
        path, tool_link = None, base_link = None, collision = false, tolerance = None,
        package_paths = None, strict_inertia = false
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature of the contract
    fn from_mjcf(
        py: Python<'_>,
        path: PathBuf,
        tool_link: Option<String>,
        base_link: Option<String>,
        collision: bool,
        tolerance: Option<f64>,
        package_paths: Option<Vec<PathBuf>>,
        strict_inertia: bool,
    ) -> PyResult<Self> {
        let args = LoadArgs {
            tool_link,
            base_link,
            collision,
            tolerance,
            package_paths,
            base_dir: None,
            strict_inertia,
            xacro_args: BTreeMap::new(),
        };
        let (arm, info) = urdf::load(py, Source::Mjcf(path), &args)?;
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
        package_paths = None, base_dir = None, strict_inertia = false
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
        strict_inertia: bool,
    ) -> PyResult<Self> {
        let args = LoadArgs {
            tool_link,
            base_link,
            collision,
            tolerance,
            package_paths,
            base_dir,
            strict_inertia,
            xacro_args: BTreeMap::new(),
        };
        let (arm, info) = urdf::load(py, Source::Text(xml), &args)?;
        Ok(PyArm {
            arm,
            urdf: Some(info),
        })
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
        let warnings = slf
            .get()
            .urdf
            .as_ref()
            .map_or_else(Vec::new, |u| u.warnings.clone());
        let alternatives = slf
            .get()
            .urdf
            .as_ref()
            .map_or_else(Vec::new, |u| u.tool_link_alternatives.clone());
        Ok((
            restore,
            (
                json,
                limits,
                collision,
                urdf,
                dynamics,
                warnings,
                alternatives,
            ),
        ))
    }

    /// The inverse of `__reduce__` (`warnings` and `alternatives` absent from older pickles).
    #[classmethod]
    #[pyo3(signature = (json, limits, collision = None, urdf = None, dynamics = None, warnings = None, alternatives = None))]
    #[allow(clippy::too_many_arguments, reason = "one argument a pickled field")]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        json: &str,
        limits: Vec<(f64, f64)>,
        collision: Option<&str>,
        urdf: Option<UrdfState>,
        dynamics: Option<&str>,
        warnings: Option<Vec<Warning>>,
        alternatives: Option<Vec<String>>,
    ) -> PyResult<Self> {
        let urdf = urdf.map(|u| {
            UrdfInfo::from_state(
                u,
                warnings.unwrap_or_default(),
                alternatives.unwrap_or_default(),
            )
        });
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
