//! `lv5150.Arm`: the core `Arm`, with numpy arrays in and out.

use std::path::PathBuf;

use lv5150_kin::urdf::UrdfOptions;
use lv5150_kin::{
    Arm, ArmSpec, CartesianOptions, CollisionModel, CollisionSpec, DhParams, Direction, IkOptions,
    Joint, Joints, Obstacle, Profile, Shape, Target, Trajectory, Xyzpr,
};
use nalgebra::Isometry3;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyType};
use rayon::prelude::*;

use crate::candidate::PyCandidate;
use crate::convert::{
    check_finite, finite_joints, float_array, frame_to_py, joints, joints_row, joints_to_py,
    matrix_to_py, pose, pose_row, poses, rows, shape_error, shape_str, vector3, write_frame,
};
use crate::error::{ik_error, model_error, plan_error, state_error, value_error};
use crate::parallel::{CHUNK, SLICE, pool};

/// A 5-DOF arm of the Lab-Volt 5150 family (base yaw, three parallel pitch joints, wrist
/// roll), with exact closed-form FK and the paper's eight-candidate IK. Metres and radians.
#[pyclass(name = "Arm", module = "lv5150", frozen, eq)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyArm {
    pub(crate) arm: Arm,
}

/// `ik_batch`'s `(q, ok)`.
type BatchResult<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);
/// `ik_nearest`'s `(q, reached, angle)`.
type NearestResult<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>, f64);
/// `__reduce__`'s `(restore, (spec_json, limits, collision_json))`.
type Reduced<'py> = (Bound<'py, PyAny>, (String, Vec<(f64, f64)>, Option<String>));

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
    crate::dynamics::add_tau(py, &out, arm, trajectory)?;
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

/// The configurations of a batch call: one for every pose, or one per pose.
enum Currents<'a> {
    One(Joints),
    Rows(numpy::ndarray::ArrayView2<'a, f64>),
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
fn fill_rows<F>(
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
    /// The Lab-Volt 5150 of the paper (Table 1 on its 255.4 mm base), with the core's
    /// plausible joint limits and home (0, 90, -90, 0, 0) degrees.
    #[staticmethod]
    fn lab_volt_5150() -> Self {
        PyArm {
            arm: Arm::lab_volt_5150(),
        }
    }

    /// An arm of the family from its DH lengths (m) and, per joint, offsets (rad), signs
    /// (+1 or -1: `theta = sign * q + offset`), limits ((lower, upper) rad, unlimited by
    /// default) and displacement weights. Keyword-only: `home` (default: the Lab-Volt's home
    /// moved into the limits) and `name`.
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
            .map(|arm| PyArm { arm })
            .map_err(|e| model_error(&e))
    }

    /// The arm described by a URDF file: a chain of the family (base yaw, three parallel
    /// pitch joints, roll), whatever its link lengths, offsets, directions and limits.
    /// `tool_link` names the tool frame's link (default: the end of the chain).
    #[staticmethod]
    #[pyo3(signature = (path, tool_link = None, collision = false))]
    fn from_urdf(path: PathBuf, tool_link: Option<String>, collision: bool) -> PyResult<Self> {
        let options = UrdfOptions {
            tool_link,
            ..UrdfOptions::default()
        };
        let model = lv5150_kin::urdf::load_urdf(path, &options).map_err(|e| model_error(&e))?;
        if !collision {
            return Ok(PyArm { arm: model.arm });
        }
        let checker = CollisionModel::from_urdf(&model, true).map_err(|e| model_error(&e))?;
        Ok(PyArm {
            arm: model.arm.with_collision(checker),
        })
    }

    /// The arm's name.
    #[getter]
    fn name(&self) -> &str {
        self.arm.name()
    }

    /// The joint names, base to wrist roll.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.arm.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Joint limits (rad), shape (5, 2): one (lower, upper) row per joint.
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

    /// The home configuration (rad), shape (5,): the default `current`.
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        joints_to_py(py, &self.arm.home())
    }

    /// Forward kinematics `base_from_tool`: q (5,) gives a (4, 4) matrix; q (N, 5) gives
    /// (N, 4, 4), computed without the GIL on all cores (rows with NaN or infinities give NaN
    /// matrices).
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let array = float_array(q, "q")?;
        let view = array.as_array();
        match view.shape() {
            [5] => {
                let q = Joints::from_iterator(view.iter().copied());
                check_finite(q.as_slice(), "q")?;
                Ok(frame_to_py(py, &self.arm.fk_frame(&q))?.into_any())
            }
            [n, 5] => {
                let n = *n;
                let qs = rows(view, "q", 5)?;
                let mut out = vec![0.0; n * 16];
                let mut finite = vec![false; n];
                let arm = &self.arm;
                fill_rows(py, &mut out, &mut finite, 16, |i, row| {
                    let q = joints_row(&qs, i);
                    if q.iter().all(|v| v.is_finite()) {
                        write_frame(&arm.fk_frame(&q), row);
                        true
                    } else {
                        row.fill(f64::NAN);
                        false
                    }
                })?;
                Ok(PyArray1::from_vec(py, out).reshape([n, 4, 4])?.into_any())
            }
            shape => Err(shape_error("q", "(5,) or (N, 5)", shape)),
        }
    }

    /// The paper's eight candidates for the pose T (4, 4), each with its joints, branch
    /// labels, status and FK residuals, in the core's fixed order.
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

    /// Inverse kinematics of the pose T (4, 4): the solution within the limits nearest
    /// `current` (default: home), shape (5,). Raises `UnreachableError`, `JointLimitError` or
    /// `CollisionError` (all `IkError`) when there is none.
    /// With a collision model (`from_urdf(..., collision=True)`), colliding solutions are
    /// skipped unless `check_collisions` is False.
    #[pyo3(signature = (T, current = None, check_collisions = true))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
        check_collisions: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let target = pose(T, "T")?;
        let current = current_or_home(&self.arm, current)?;
        let options = IkOptions { check_collisions };
        Self::solution_to_py(py, self.arm.ik_with(&target, &current, options))
    }

    /// Whether a collision model is attached (the arm was loaded with `collision=True`).
    #[getter]
    fn has_collision(&self) -> bool {
        self.arm.collision().is_some()
    }

    /// The same arm with a box obstacle: `T` (4, 4) its pose in the base frame, `size` (3,)
    /// its edge lengths (m). Replaces an obstacle of the same name.
    #[pyo3(signature = (name, T, size))]
    #[allow(non_snake_case)] // `T` as everywhere in this API
    fn with_box(
        &self,
        name: String,
        T: &Bound<'_, PyAny>,
        size: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let frame = Target::to_frame(&pose(T, "T")?).map_err(|e| ik_error(&e))?;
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

    /// The same arm with a sphere obstacle at `center` (3,) of `radius` (m).
    fn with_sphere(&self, name: String, center: &Bound<'_, PyAny>, radius: f64) -> PyResult<Self> {
        let center = vector3(center, "center")?;
        self.with_obstacle(&Obstacle {
            name,
            root_from_shape: Isometry3::translation(center.x, center.y, center.z),
            shape: Shape::Sphere { radius },
        })
    }

    /// The same arm without the obstacle `name` (unchanged when there is none).
    fn without_obstacle(&self, name: &str) -> PyResult<Self> {
        let mut model = self.collision_model()?.clone();
        model.remove_obstacle(name);
        Ok(PyArm {
            arm: self.arm.with_collision(model),
        })
    }

    /// Collision check at q: `{"colliding": [(a, b, distance)], "min_distance": float,
    /// "closest": (a, b) or None}` (metres).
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

    /// A joint move from `start` to `goal` (5,) with a synchronised `profile`
    /// ("trapezoidal" or "quintic") within the arm's motion limits, sampled at `rate_hz`:
    /// `{"t": (N,), "q": (N, 5), "qd": (N, 5), "qdd": (N, 5)}` (s, rad, rad/s, rad/s²).
    #[pyo3(signature = (start, goal, profile = "trapezoidal", rate_hz = 100.0))]
    fn plan_joint<'py>(
        &self,
        py: Python<'py>,
        start: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        profile: &str,
        rate_hz: f64,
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
        let arm = &self.arm;
        let trajectory = py
            .detach(|| arm.plan_joint(&start, &goal, profile, rate_hz))
            .map_err(|e| plan_error(&e))?;
        trajectory_to_py(py, arm, &trajectory)
    }

    /// A straight line of the tool point from FK of `start` (5,) to the pose `T` (4, 4),
    /// solved sample by sample with branch continuity: the dict of `plan_joint` plus
    /// `"tool"` (N, 3), the target tool point of each sample (m). Speeds in m/s, m/s².
    #[pyo3(signature = (start, T, speed = 0.05, acceleration = 0.1, step = 0.001, tolerance = 0.0001))]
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
        let arm = &self.arm;
        let trajectory = py
            .detach(|| arm.plan_line(&start, &goal, &options))
            .map_err(|e| plan_error(&e))?;
        trajectory_to_py(py, arm, &trajectory)
    }

    /// IK of every pose of T (N, 4, 4), without the GIL on all cores: `(q, ok)` with q (N, 5)
    /// and ok (N,) bool; rows that are not solved (unreachable, or bad input such as NaN or a
    /// rotation that is not orthonormal) are NaN with ok False. `current` is (5,) or (N, 5).
    #[pyo3(signature = (T, current = None))]
    #[allow(non_snake_case)] // the Python keyword is the contract's `T`
    fn ik_batch<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        current: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<BatchResult<'py>> {
        let t_array = float_array(T, "T")?;
        let targets = poses(t_array.as_array(), "T")?;
        let n = targets.shape()[0];
        let current_array = match current {
            Some(c) => Some(float_array(c, "current")?),
            None => None,
        };
        let currents = match &current_array {
            None => Currents::One(self.arm.home()),
            Some(a) => {
                let view = a.as_array();
                match view.shape() {
                    [5] => Currents::One(Joints::from_iterator(view.iter().copied())),
                    [m, 5] if *m == n => Currents::Rows(rows(view, "current", 5)?),
                    shape => {
                        return Err(value_error(format!(
                            "current must have shape (5,) or ({n}, 5) to match T, got {}",
                            shape_str(shape)
                        )));
                    }
                }
            }
        };
        let mut q = vec![f64::NAN; n * 5];
        let mut ok = vec![false; n];
        let arm = &self.arm;
        fill_rows(py, &mut q, &mut ok, 5, |i, row| {
            match arm.ik(&pose_row(&targets, i), &currents.get(i)) {
                Ok(solution) => {
                    row.copy_from_slice(solution.q.as_slice());
                    true
                }
                Err(_) => false,
            }
        })?;
        Ok((
            PyArray1::from_vec(py, q).reshape([n, 5])?,
            PyArray1::from_vec(py, ok),
        ))
    }

    /// IK of a task-space pose: the tool point xyz (3,) (m), the pitch of the approach above
    /// the horizontal and the roll about it (rad). Returns q (5,); raises as `ik`.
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

    /// The task-space pose of q (5,): (xyz (3,), pitch, roll).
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

    /// The closest pose the arm can reach exactly, (4, 4), and the angle (rad) the
    /// orientation was turned by to bring the approach into the arm's plane.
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

    /// `ik` of `nearest_reachable(T)`: (q (5,), the pose reached (4, 4), the angle).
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

    /// The geometric Jacobian (6, 5) at q: rows 0-2 linear velocity of the tool point (m/s),
    /// rows 3-5 angular velocity (rad/s), in the base frame.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = finite_joints(q, "q")?;
        matrix_to_py(py, &self.arm.jacobian(&q))
    }

    /// Manipulability sqrt(det(J^T J)) at q: zero on the singular sets.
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
    /// (JSON has no infinities, and unlimited joints have infinite limits).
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
        Ok((restore, (json, limits, collision)))
    }

    /// The inverse of `__reduce__`.
    #[classmethod]
    #[pyo3(signature = (json, limits, collision = None))]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        json: &str,
        limits: Vec<(f64, f64)>,
        collision: Option<&str>,
    ) -> PyResult<Self> {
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
        let arm = Arm::new(spec).map_err(|e| model_error(&e))?;
        let Some(collision) = collision else {
            return Ok(PyArm { arm });
        };
        let spec: CollisionSpec = serde_json::from_str(collision).map_err(|e| state_error(&e))?;
        let model = CollisionModel::from_spec(&spec).map_err(|e| model_error(&e))?;
        Ok(PyArm {
            arm: arm.with_collision(model),
        })
    }
}
