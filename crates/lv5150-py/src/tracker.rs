//! `lv5150.Tracker`: the core's streaming solver, numpy in and out, each tick without the GIL;
//! `lv5150.TrackStatus`: what a tick did, read-only.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::{
    Elbow, JointSet, Shoulder, Sign, TrackState, TrackStatus, TrackStep, Tracker, TrackerOptions,
};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyTuple};

use crate::arm::PyArm;
use crate::convert::{float_array, joints, joints_in_place, joints_to_py, pose_in_place, pose_row};
use crate::convert::{poses, vector3};
use crate::error::model_error;

/// `track`'s `(q, state)`.
type Tracked<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i8>>);

/// The state names of `Tracker.track`'s codes, by code.
const STATE_NAMES: [&str; 5] = ["exact", "projected", "clamped", "at_limit", "held"];

/// A state's code in [`STATE_NAMES`] (-1 for a state this build does not name).
fn state_code(state: TrackState) -> i8 {
    STATE_NAMES
        .iter()
        .position(|n| *n == state.name())
        .and_then(|i| i8::try_from(i).ok())
        .unwrap_or(-1)
}

/// A streaming solver for teleoperation: one joint command a tick towards any target, each
/// joint moving at most `max_velocity * dt` a tick, never jumping between branches.
///
/// Give it the target every tick (`step`, or `step_position` for a position only); it returns
/// the next command (rad) and says in `status` what it did: the target reached exactly, its
/// orientation projected onto one a 5-DOF arm can take there, its position clamped onto the
/// reachable workspace, joints held at their limits, the step shortened by the speed limit, a
/// change of branch. Any finite target gives a command; a NaN or non-rigid target holds the
/// last one. The work of a tick is fixed (no search), a few microseconds, done without the
/// GIL.
///
/// Args:
///     arm: the `lv5150.Arm` to command.
///     start: (5,) rad, the configuration the arm is at (default `arm.home`).
///     max_velocity: keyword-only, joint speed limits (rad/s), one number or (5,); default the
///         arm's (a URDF's `<limit velocity>`).
///     max_acceleration: keyword-only, joint acceleration limits (rad/s^2), one number or (5,);
///         default none.
///     max_dt: keyword-only, a longer tick counts as this long (s, default 0.1): a stalled
///         loop never makes a large step when it resumes.
///     branch_patience: keyword-only, ticks in a row the branch must fail the target before
///         the tracker moves to another (default 3: a one-tick glitch never changes branch).
///     switch_distance, switch_angle: keyword-only, how far (m, rad) the branch's best command
///         must miss the target to count as failing it (default 0.05 m, 0.35 rad).
///     switch_margin: keyword-only, with both branches exact, how much more joint motion
///         (rad) staying must need before the tracker changes branch (default 1).
///
/// Raises:
///     lv5150.ModelError: a limit or threshold that is not finite and positive, a start that
///         is not finite (the message names it).
///     ValueError: wrong shapes.
///
/// >>> arm = lv5150.Arm.lab_volt_5150()
/// >>> tracker = lv5150.Tracker(arm, max_velocity=1.0)  # rad/s, every joint
/// >>> target = arm.fk(np.radians([10.0, 80.0, -85.0, -20.0, 5.0]))
/// >>> q = tracker.step(target, 1 / 60)
/// >>> float(np.abs(q - arm.home).max()) <= 1.0 / 60 + 1e-12, tracker.status.rate_limited
/// (True, True)
/// >>> for _ in range(120):
/// ...     q = tracker.step(target, 1 / 60)
/// >>> tracker.status.state, bool(np.abs(arm.fk(q) - target).max() < 1e-10)
/// ('exact', True)
#[pyclass(name = "Tracker", module = "lv5150")]
pub(crate) struct PyTracker {
    arm: Py<PyArm>,
    tracker: Tracker,
    last: TrackStep,
}

/// One number for every joint, or five.
fn per_joint(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 5]> {
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        return Ok([obj.extract::<f64>()?; 5]);
    }
    let array = float_array(obj, what)?;
    if array.shape().is_empty() {
        let v = array.as_array().iter().copied().next().unwrap_or(f64::NAN);
        return Ok([v; 5]);
    }
    Ok(joints(obj, what)?.into())
}

/// The status of a tracker that has not stepped yet: at rest at its start.
fn at_rest(tracker: &Tracker) -> TrackStep {
    let q = tracker.command();
    TrackStep {
        q,
        goal: q,
        status: TrackStatus {
            state: TrackState::Exact,
            projected: 0.0,
            clamped: 0.0,
            at_limits: JointSet::EMPTY,
            rate_limited: false,
            branch_changed: false,
            branch: tracker.branch(),
            position_error: 0.0,
            rotation_error: 0.0,
            held: None,
        },
    }
}

impl PyTracker {
    fn finish<'py>(&mut self, py: Python<'py>, step: TrackStep) -> Bound<'py, PyArray1<f64>> {
        let out = joints_to_py(py, &step.q);
        self.last = step;
        out
    }
}

#[pymethods]
impl PyTracker {
    #[new]
    #[pyo3(signature = (
        arm, start = None, *, max_velocity = None, max_acceleration = None, max_dt = None,
        branch_patience = None, switch_distance = None, switch_angle = None, switch_margin = None
    ))]
    #[allow(clippy::too_many_arguments)] // the Python signature
    fn new(
        arm: Py<PyArm>,
        start: Option<&Bound<'_, PyAny>>,
        max_velocity: Option<&Bound<'_, PyAny>>,
        max_acceleration: Option<&Bound<'_, PyAny>>,
        max_dt: Option<f64>,
        branch_patience: Option<u32>,
        switch_distance: Option<f64>,
        switch_angle: Option<f64>,
        switch_margin: Option<f64>,
    ) -> PyResult<Self> {
        let core = &arm.get().arm;
        let mut options = TrackerOptions::for_arm(core);
        if let Some(v) = max_velocity {
            options.max_velocity = per_joint(v, "max_velocity")?;
        }
        if let Some(a) = max_acceleration {
            options.max_acceleration = Some(per_joint(a, "max_acceleration")?);
        }
        options.max_dt = max_dt.unwrap_or(options.max_dt);
        options.branch_patience = branch_patience.unwrap_or(options.branch_patience);
        options.switch_distance = switch_distance.unwrap_or(options.switch_distance);
        options.switch_angle = switch_angle.unwrap_or(options.switch_angle);
        options.switch_margin = switch_margin.unwrap_or(options.switch_margin);
        let start = match start {
            Some(s) => joints(s, "start")?,
            None => core.home(),
        };
        let tracker = Tracker::new(core, &start, options).map_err(|e| model_error(&e))?;
        let last = at_rest(&tracker);
        Ok(PyTracker { arm, tracker, last })
    }

    /// One tick of dt seconds towards the pose target: the next joint command.
    ///
    /// Args:
    ///     target: (4, 4) `base_from_tool` (m), any pose: unreachable orientations are
    ///         projected, positions out of reach clamped. NaN values or a rotation that is not
    ///         one hold the last command (`status.state == "held"`, `status.held` says why).
    ///     dt: the tick (s); not finite and positive: the last command is held.
    ///
    /// Returns:
    ///     float64 (5,) rad, at most `max_velocity * dt` from the last command on each joint.
    ///
    /// Raises:
    ///     ValueError: a target that is not (4, 4) (the only error: values never raise).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> q0 = np.radians([10.0, 80.0, -85.0, -20.0, 5.0])
    /// >>> tracker = lv5150.Tracker(arm, q0)
    /// >>> T = arm.fk(q0)
    /// >>> c, s = np.cos(0.2), np.sin(0.2)
    /// >>> T[:3, :3] = [[1, 0, 0], [0, c, -s], [0, s, c]] @ T[:3, :3]  # tilted out of the arm's plane
    /// >>> q = tracker.step(T, 0.01)
    /// >>> tracker.status.state, round(float(np.degrees(tracker.status.projected_rad)), 2)
    /// ('projected', 10.3)
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let target = pose_in_place(target, "target")?;
        let arm = &self.arm.get().arm;
        let tracker = &mut self.tracker;
        let step = py.detach(|| tracker.step(arm, &target, dt));
        Ok(self.finish(py, step))
    }

    /// One tick of dt seconds towards a position only (m, base frame): the orientation is
    /// free (the tool keeps its roll and the pitch nearest its own that reaches the position).
    ///
    /// Args:
    ///     position: (3,) m; NaN holds the last command.
    ///     dt: the tick (s).
    ///
    /// Returns:
    ///     float64 (5,) rad, as `step`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> tracker = lv5150.Tracker(arm)
    /// >>> p = arm.fk(arm.home)[:3, 3] + [0.0, 0.0, 0.01]  # 1 cm up
    /// >>> for _ in range(50):
    /// ...     q = tracker.step_position(p, 0.02)
    /// >>> bool(np.abs(arm.fk(q)[:3, 3] - p).max() < 1e-10), tracker.status.state
    /// (True, 'exact')
    fn step_position<'py>(
        &mut self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let position = vector3(position, "position")?;
        let arm = &self.arm.get().arm;
        let tracker = &mut self.tracker;
        let step = py.detach(|| tracker.step_position(arm, &position, dt));
        Ok(self.finish(py, step))
    }

    /// Steps through a stream of targets, dt seconds apart, in one call without the GIL.
    ///
    /// Args:
    ///     targets: (N, 4, 4) poses (m); dt: the tick (s).
    ///
    /// Returns:
    ///     (q, state): q float64 (N, 5), the command of each tick (rad); state int8 (N,), an
    ///     index into `Tracker.STATES`. The tracker is left after the last tick (`status`
    ///     is the last tick's).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> tracker = lv5150.Tracker(arm)
    /// >>> q, state = tracker.track(np.repeat(arm.fk(arm.home)[None], 3, axis=0), 0.01)
    /// >>> q.shape, [lv5150.Tracker.STATES[s] for s in state]
    /// ((3, 5), ['exact', 'exact', 'exact'])
    fn track<'py>(
        &mut self,
        py: Python<'py>,
        targets: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Tracked<'py>> {
        let array = float_array(targets, "targets")?;
        let view = poses(array.as_array(), "targets")?;
        let n = view.shape()[0];
        let arm = &self.arm.get().arm;
        let tracker = &mut self.tracker;
        let (q, states, last) = py.detach(|| {
            let mut q = Vec::with_capacity(n * 5);
            let mut states = Vec::with_capacity(n);
            let mut last = None;
            for i in 0..n {
                let step = tracker.step(arm, &pose_row(&view, i), dt);
                q.extend(step.q.iter().copied());
                states.push(state_code(step.status.state));
                last = Some(step);
            }
            (q, states, last)
        });
        if let Some(last) = last {
            self.last = last;
        }
        let q = PyArray1::from_vec(py, q).reshape([n, 5])?;
        Ok((q, PyArray1::from_vec(py, states)))
    }

    /// The names of `track`'s state codes, by code.
    #[classattr]
    #[allow(non_snake_case)]
    fn STATES(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, STATE_NAMES)
    }

    /// Starts again from q (5,) rad, at rest, on q's branch (a new stream, or the arm moved
    /// by other means).
    ///
    /// Raises:
    ///     lv5150.ModelError: a value that is not finite. ValueError: a wrong shape.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> tracker = lv5150.Tracker(arm)
    /// >>> tracker.reset(np.radians([10.0, 80.0, -85.0, -20.0, 5.0]))
    /// >>> np.degrees(tracker.command).round(6).tolist()
    /// [10.0, 80.0, -85.0, -20.0, 5.0]
    fn reset(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = joints_in_place(q, "q")?;
        let arm = &self.arm.get().arm;
        self.tracker.reset(arm, &q).map_err(|e| model_error(&e))?;
        self.last = at_rest(&self.tracker);
        Ok(())
    }

    /// The last command (rad), a fresh float64 (5,) array: the start before the first tick.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> bool((lv5150.Tracker(arm).command == arm.home).all())
    /// True
    #[getter]
    fn command<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        joints_to_py(py, &self.tracker.command())
    }

    /// The configuration the last tick headed for (rad), float64 (5,): `command` once the
    /// speed limit no longer binds.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> tracker = lv5150.Tracker(arm, max_velocity=0.1)
    /// >>> goal = np.radians([10.0, 80.0, -85.0, -20.0, 5.0])
    /// >>> _ = tracker.step(arm.fk(goal), 0.01)
    /// >>> bool(np.allclose(tracker.goal, goal)), bool(np.allclose(tracker.command, goal))
    /// (True, False)
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        joints_to_py(py, &self.last.goal)
    }

    /// What the last tick did (`lv5150.TrackStatus`); before the first, at rest ("exact").
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> tracker = lv5150.Tracker(arm)
    /// >>> _ = tracker.step(np.full((4, 4), np.nan), 0.01)
    /// >>> tracker.status.state, tracker.status.held
    /// ('held', 'invalid target: ...')
    #[getter]
    fn status(&self) -> PyTrackStatus {
        PyTrackStatus {
            status: self.last.status.clone(),
        }
    }

    /// The arm this tracker commands (`lv5150.Arm`).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> lv5150.Tracker(arm).arm == arm
    /// True
    #[getter]
    fn arm(&self, py: Python<'_>) -> Py<PyArm> {
        self.arm.clone_ref(py)
    }

    /// The joint speed limits in force (rad/s), float64 (5,).
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150(), max_velocity=2.0).max_velocity.tolist()
    /// [2.0, 2.0, 2.0, 2.0, 2.0]
    #[getter]
    fn max_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.tracker.options().max_velocity)
    }

    /// The joint acceleration limits in force (rad/s^2), float64 (5,), or None.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).max_acceleration is None
    /// True
    #[getter]
    fn max_acceleration<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.tracker
            .options()
            .max_acceleration
            .map(|a| PyArray1::from_slice(py, &a))
    }

    fn __repr__(&self) -> String {
        let q: Vec<String> = self
            .tracker
            .command()
            .iter()
            .map(|v| format!("{v:.6}"))
            .collect();
        format!(
            "Tracker(command=[{}], state={})",
            q.join(", "),
            self.last.status.state.name()
        )
    }
}

/// What one `Tracker` tick did, read-only: the state in one word and each adjustment with
/// its size. `str()` gives a line for a log, e.g. "clamped, clamped by 12.3 mm, rate limited".
///
/// >>> arm = lv5150.Arm.lab_volt_5150()
/// >>> tracker = lv5150.Tracker(arm)
/// >>> far = arm.fk(arm.home)
/// >>> far[:3, 3] = [3.0, 0.0, 0.3]  # metres away
/// >>> _ = tracker.step(far, 0.01)
/// >>> s = tracker.status
/// >>> s.state, s.exact, s.clamped_m > 2.0, s.rate_limited
/// ('clamped', False, True, True)
#[pyclass(name = "TrackStatus", module = "lv5150", frozen)]
pub(crate) struct PyTrackStatus {
    status: TrackStatus,
}

fn sign_name(sign: Sign) -> &'static str {
    match sign {
        Sign::Negative => "negative",
        Sign::Positive => "positive",
    }
}

#[pymethods]
impl PyTrackStatus {
    /// The tick in one word: "exact", "projected", "clamped", "at_limit" or "held".
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.state
    /// 'exact'
    #[getter]
    fn state(&self) -> &'static str {
        self.status.state.name()
    }

    /// Whether the goal reaches the target exactly (state "exact").
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.exact
    /// True
    #[getter]
    fn exact(&self) -> bool {
        self.status.state == TrackState::Exact
    }

    /// The angle (rad) the target's orientation was turned by to one the arm can take.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.projected_rad
    /// 0.0
    #[getter]
    fn projected_rad(&self) -> f64 {
        self.status.projected
    }

    /// How far (m) the target's position was moved onto the reachable workspace.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.clamped_m
    /// 0.0
    #[getter]
    fn clamped_m(&self) -> f64 {
        self.status.clamped
    }

    /// The joints (0 to 4) held at a limit, a list of int.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.at_limits
    /// []
    #[getter]
    fn at_limits(&self) -> Vec<usize> {
        self.status.at_limits.iter().collect()
    }

    /// Whether the speed (or acceleration) limit shortened the step: the command is on its
    /// way to the goal, not at it.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.rate_limited
    /// False
    #[getter]
    fn rate_limited(&self) -> bool {
        self.status.rate_limited
    }

    /// Whether the tracker moved to another branch this tick (or unwound a joint by a turn).
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.branch_changed
    /// False
    #[getter]
    fn branch_changed(&self) -> bool {
        self.status.branch_changed
    }

    /// The branch the tracker is on, as `Candidate.index` numbers it (0 to 7).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> lv5150.Tracker(arm).status.branch_index  # home's, candidate 0
    /// 0
    #[getter]
    fn branch_index(&self) -> usize {
        self.status.branch.index()
    }

    /// The branch in words: shoulder, elbow and wrist, as `Candidate` names them.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.branch
    /// 'front shoulder, elbow up, wrist negative'
    #[getter]
    fn branch(&self) -> String {
        let b = self.status.branch;
        let shoulder = match b.shoulder {
            Shoulder::Front => "front",
            Shoulder::Back => "back",
        };
        let elbow = match b.elbow() {
            Elbow::Up => "up",
            Elbow::Down => "down",
        };
        format!(
            "{shoulder} shoulder, elbow {elbow}, wrist {}",
            sign_name(b.wrist)
        )
    }

    /// Distance (m) from the goal's tool point (by the arm's FK) to the target's.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.position_error
    /// 0.0
    #[getter]
    fn position_error(&self) -> f64 {
        self.status.position_error
    }

    /// Angle (rad) from the goal's tool orientation to the target's.
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.rotation_error
    /// 0.0
    #[getter]
    fn rotation_error(&self) -> f64 {
        self.status.rotation_error
    }

    /// Why the last command was held (str), None unless the state is "held".
    ///
    /// >>> lv5150.Tracker(lv5150.Arm.lab_volt_5150()).status.held is None
    /// True
    #[getter]
    fn held(&self) -> Option<String> {
        self.status.held.as_ref().map(ToString::to_string)
    }

    fn __str__(&self) -> String {
        self.status.to_string()
    }

    fn __repr__(&self) -> String {
        format!("<TrackStatus {}>", self.status)
    }
}

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTracker>()?;
    m.add_class::<PyTrackStatus>()?;
    Ok(())
}
