"""A drop-in for LeRobot's ``lerobot.model.kinematics.RobotKinematics``, on lv5150's tracker.

Change one import line::

    # from lerobot.model.kinematics import RobotKinematics
    from lv5150.lerobot import RobotKinematics

The constructor and the methods keep LeRobot's names, argument order and conventions: joint
values in **degrees**, poses as 4x4 homogeneous matrices in **metres** in the URDF's root frame
(``world_from_tool``), values past the arm's joints (the gripper) passed through.

What differs is what ``inverse_kinematics`` is: one tick of a :class:`lv5150.Tracker`, the
core's streaming solver, one per instance. A teleoperation loop calls it once a tick with the
controller's target; each call returns the next joint command:

* a target the arm can take, moving slowly: the exact solution (the tool on the target to
  1e-10 by the file's FK), on the branch the arm is on;
* an orientation a 5-DOF arm cannot take: projected onto the nearest one it can take at that
  position (closed form); a position out of reach: the nearest reachable point; joint limits
  held. Never an exception for a finite target; a NaN target holds the last command;
* every joint moves at most ``max_velocity * dt`` a call (the URDF's ``<limit velocity>``
  unless given), so a one-tick glitch of the target moves the arm by one bounded step, and a
  change of branch happens at joint speed, never as a jump;
* fixed work a call (no search): a few microseconds in the core, 10-20 in all from Python.

``current_joint_pos`` seeds the tracker on the first call, and again whenever it jumps from the
previous call's by more than ``resync_deg`` on a joint (the arm was moved, or the class is used
for one-off solves); otherwise the tracker continues from its own last command, so a servo that
lags behind its commands (LeRobot's ``InverseKinematicsEEToJoints`` passes the measured joints
by default) neither slows the command down nor makes it jump. For a one-off exact solve use
``kin.arm.ik``.

The time step of a call is ``dt`` (or ``1 / fps``) when given to the constructor; else the time
measured since the previous call, clamped to [1 ms, 100 ms] (the first call: 1/30 s).

Logging: the ``lv5150.lerobot`` logger says when the state changes (INFO: "out of reach:
clamped by 12.3 mm", "at a joint limit: elbow_flex", "in reach again", a change of branch;
WARNING: a target refused, the last command held), not once a tick. ``kin.status`` is the last
call's :class:`lv5150.TrackStatus`.

``position_weight`` is accepted for compatibility and has no effect; ``orientation_weight=0``
means position only (the orientation free), any other value the full pose.

No dependency on lerobot or placo: only lv5150 and numpy. Every kinematic computation is the
core's (``Tracker.step``, ``Tracker.step_position``, ``Arm.fk``, ``Arm.jacobian``); this module
converts units.
"""

from __future__ import annotations

import logging
import math
import os
import time
from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lv5150 import Arm, Tracker, TrackStatus

if TYPE_CHECKING:
    from .calibration import Calibration

__all__ = ["RobotKinematics"]

_LOG = logging.getLogger("lv5150.lerobot")

# The clamp of a measured time step (s), and the first call's step.
_MIN_DT = 1e-3
_MAX_DT = 0.1
_FIRST_DT = 1.0 / 30.0


class RobotKinematics:
    """Forward kinematics and a streaming inverse of a 5-DOF arm from its URDF, with LeRobot's
    interface.

    Args:
        urdf_path: the URDF file (``str`` or path-like); relative mesh paths resolve against
            its folder (a missing mesh is no error: kinematics needs none).
        target_frame_name: the link whose frame is the end effector (LeRobot's default,
            ``"gripper_frame_link"``, is the SO-100/SO-101 tool frame).
        joint_names: the joints the joint vectors hold, in their order. Default: the arm's
            five joints base to roll (``arm.joint_names``). A list must name each of the
            five and may name other driven joints of the file (``arm.gripper_joints``), whose
            values are passed through.
        dt: keyword-only, the time step of every ``inverse_kinematics`` call (s); or
        fps: keyword-only, the loop's rate (``dt = 1 / fps``). Neither: measured, see above.
        max_velocity: keyword-only, joint speed limits (rad/s), one number or five; default
            the URDF's ``<limit velocity>``.
        max_acceleration: keyword-only, joint acceleration limits (rad/s^2), one number or
            five; default none.
        resync_deg: keyword-only, the jump of ``current_joint_pos`` between two calls (degrees,
            on any joint) that reseeds the tracker from it (default 30).
        calibration: keyword-only, a :class:`lv5150.calibration.Calibration` of the arm: its
            calibrated ranges become the joint limits, and joint vectors are LeRobot's
            normalised bus values (``robot.get_observation()``'s) converted by it, instead of
            the URDF's degrees.

    Raises:
        lv5150.ModelError: the file cannot be read or is not an arm of the family, or
            ``target_frame_name`` is not one of its links, or a limit is refused.
        ValueError: ``joint_names`` misses one of the arm's joints, repeats one, or names a
            joint the arm does not drive; both ``dt`` and ``fps``, or a value that is not > 0.

    Attributes:
        arm (lv5150.Arm): the arm loaded from the file (radians, metres), for everything this
            class does not wrap (``arm.ik`` for one-off exact solves).
        tracker (lv5150.Tracker): the streaming solver of ``inverse_kinematics``.
        urdf_path (str), target_frame_name (str), joint_names (list of str), dt (float or None).

    Example:

        >>> from lv5150.lerobot import RobotKinematics
        >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool", fps=30)
        >>> kin.joint_names
        ['waist', 'shoulder', 'elbow', 'wrist_pitch', 'wrist_roll']
        >>> q = [30.0, 60.0, -80.0, 20.0, 10.0, 55.0]  # + the gripper
        >>> T = kin.forward_kinematics(q)
        >>> T[:3, 3] += [0.0, 0.0, 0.005]  # 5 mm up
        >>> q = kin.inverse_kinematics(q, T)
        >>> bool(np.allclose(kin.forward_kinematics(q), T, atol=1e-9)), float(q[5]), kin.status.state
        (True, 55.0, 'exact')
    """

    def __init__(
        self,
        urdf_path: Union[str, "os.PathLike[str]"],
        target_frame_name: str = "gripper_frame_link",
        joint_names: Optional[List[str]] = None,
        *,
        dt: Optional[float] = None,
        fps: Optional[float] = None,
        max_velocity: Optional[ArrayLike] = None,
        max_acceleration: Optional[ArrayLike] = None,
        resync_deg: float = 30.0,
        calibration: Optional["Calibration"] = None,
    ) -> None:
        self.urdf_path = os.fspath(urdf_path)
        self.target_frame_name = target_frame_name
        arm = Arm.from_urdf(self.urdf_path, tool_link=target_frame_name)
        self.calibration = calibration
        if calibration is not None:
            arm = calibration.apply(arm)
        self.arm = arm
        chain = self.arm.joint_names
        names = list(chain) if joint_names is None else [str(n) for n in joint_names]
        _check_names(names, chain, list(getattr(self.arm, "gripper_joints", [])))
        self.joint_names: List[str] = names
        # Where each of the arm's five joints sits in a joint vector.
        columns = [names.index(n) for n in chain]
        # A slice where the arm's joints come first in order (the common case: a view, no copy).
        self._columns: Union[slice, NDArray[np.intp]] = (
            slice(0, 5) if columns == list(range(5)) else np.array(columns, dtype=np.intp)
        )
        self._frames: Dict[str, Arm] = {target_frame_name: self.arm}
        self.dt: Optional[float] = _fixed_dt(dt, fps)
        if not (math.isfinite(resync_deg) and resync_deg > 0.0):
            raise ValueError(f"resync_deg must be a finite number > 0, got {resync_deg}")
        self._resync = math.radians(resync_deg)
        self.tracker = Tracker(self.arm, max_velocity=max_velocity, max_acceleration=max_acceleration)
        self._previous: Optional[NDArray[np.float64]] = None  # the last call's current (rad)
        self._last_call: Optional[float] = None  # perf_counter of the last call
        self._state: Optional[str] = None
        self._status: Optional[TrackStatus] = None

    def __repr__(self) -> str:
        return (
            f"RobotKinematics({self.urdf_path!r}, target_frame_name={self.target_frame_name!r}, "
            f"joint_names={self.joint_names!r})"
        )

    # -- conversions ----------------------------------------------------------------------

    def _values(self, joint_pos: ArrayLike, what: str) -> NDArray[np.float64]:
        """A joint vector as float64, refusing complex values and short vectors."""
        values = np.asarray(joint_pos)
        if values.dtype.kind not in "fiu":
            raise TypeError(f"{what} must be real numbers, got an array of dtype {values.dtype}")
        values = values.astype(np.float64, copy=False)
        n = len(self.joint_names)
        if values.ndim != 1 or values.shape[0] < n:
            raise ValueError(
                f"{what} must have shape ({n},) or longer (the values of {self.joint_names}, "
                f"in degrees, then any others), got {values.shape}"
            )
        return values

    def _to_rad(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """The arm's five joint values (rad) of a joint vector."""
        arm_values = values[self._columns]
        if self.calibration is None:
            return np.radians(arm_values)
        return self.calibration.joints_from_normalized(arm_values)

    def _from_rad(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.degrees(q) if self.calibration is None else self.calibration.normalized_from_joints(q)

    def _arm_q(self, joint_pos: ArrayLike, what: str) -> NDArray[np.float64]:
        return self._to_rad(self._values(joint_pos, what))

    # -- the LeRobot interface ------------------------------------------------------------

    def forward_kinematics(self, joint_pos_deg: ArrayLike) -> NDArray[np.float64]:
        """The end-effector pose ``world_from_tool``, (4, 4), metres, for joint values in degrees.

        Args:
            joint_pos_deg: (n,) or longer, degrees, in the order of ``joint_names``; values
                after the first ``n`` (the gripper) are ignored.

        Returns:
            A fresh (4, 4) float64 homogeneous matrix in the URDF's root frame.

        Raises:
            ValueError: fewer than ``len(joint_names)`` values, or a value that is not finite.
            TypeError: complex values.

        Example:

            >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool")
            >>> np.round(kin.forward_kinematics([0, 90, -90, 0, 0])[:3, 3], 5).tolist()
            [0.19025, 0.0, 0.33065]
        """
        return self.arm.fk(self._arm_q(joint_pos_deg, "joint_pos_deg"))

    def inverse_kinematics(
        self,
        current_joint_pos: ArrayLike,
        desired_ee_pose: ArrayLike,
        position_weight: float = 1.0,
        orientation_weight: float = 0.01,
    ) -> NDArray[np.float64]:
        """The next joint command (degrees) towards ``desired_ee_pose``: one tracker tick.

        The exact solution nearest the arm's branch when the target is reachable and the step
        within the speed limits; otherwise the bounded step towards the nearest configuration
        the arm can take (the orientation projected, the position clamped to the workspace,
        the joints held at their limits). See the module's documentation.

        Args:
            current_joint_pos: (n,) or longer, degrees, as ``forward_kinematics`` reads it: the
                arm's joints (seed the tracker on the first call or after a jump of more than
                ``resync_deg``), then values passed through (the gripper).
            desired_ee_pose: (4, 4) homogeneous ``world_from_tool`` target, metres. A target
                with NaN or a rotation that is not one holds the last command (``kin.status``
                says why).
            position_weight: accepted for compatibility; no effect.
            orientation_weight: 0 for position only (orientation free); any other value
                tracks the full pose.

        Returns:
            float64 array of the same length as ``current_joint_pos``, degrees: the arm's
            joints commanded, every other value (the gripper) copied from ``current_joint_pos``.

        Raises:
            ValueError: wrong shapes, or a ``current_joint_pos`` that is not finite where the
                tracker is seeded from it. TypeError: complex values.

        Example:

            >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool", dt=0.02)
            >>> q = np.array([10.0, 70.0, -60.0, -30.0, 5.0, 12.0])
            >>> far = kin.forward_kinematics(q)
            >>> far[:3, 3] += [2.0, 0.0, 0.0]  # 2 m away: out of reach
            >>> q = kin.inverse_kinematics(q, far)
            >>> kin.status.state, kin.status.clamped_m > 1.0, float(q[5])
            ('clamped', True, 12.0)
        """
        del position_weight  # exact where it can be: nothing to weigh
        current = self._values(current_joint_pos, "current_joint_pos")
        target = np.asarray(desired_ee_pose)
        if target.dtype.kind not in "fiu":
            raise TypeError(f"desired_ee_pose must be real numbers, got an array of dtype {target.dtype}")
        if target.shape != (4, 4):
            raise ValueError(f"desired_ee_pose must have shape (4, 4), got {target.shape}")
        q0 = self._to_rad(current)
        self._sync(q0)
        dt = self._tick()
        if float(orientation_weight) == 0.0:
            q = self.tracker.step_position(target[:3, 3], dt)
        else:
            q = self.tracker.step(target, dt)
        self._report(self.tracker.status)
        out = current.copy()
        out[self._columns] = self._from_rad(q)
        return out

    @property
    def status(self) -> Optional[TrackStatus]:
        """What the last ``inverse_kinematics`` call did (``lv5150.TrackStatus``), None before
        the first.

        Example:

            >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool", fps=50)
            >>> q = [0.0, 90.0, -90.0, 0.0, 0.0]
            >>> T = kin.forward_kinematics(q)
            >>> T[:3, 3] = np.nan  # a dropped controller frame
            >>> kin.inverse_kinematics(q, T).tolist(), kin.status.state
            ([0.0, 90.0, -90.0, 0.0, 0.0], 'held')
        """
        return self._status

    def reset(self, joint_pos_deg: ArrayLike) -> None:
        """Seeds the tracker at ``joint_pos_deg`` (as ``forward_kinematics`` reads it): the
        next command starts from there, and the next time step is the first call's.

        Example:

            >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool", fps=50)
            >>> kin.reset([0.0, 90.0, -90.0, 0.0, 0.0])
            >>> np.degrees(kin.tracker.command).round(6).tolist()
            [0.0, 90.0, -90.0, 0.0, 0.0]
        """
        q = self._arm_q(joint_pos_deg, "joint_pos_deg")
        self.tracker.reset(q)
        self._previous = q
        self._last_call = None
        self._state = None

    def _sync(self, q0: NDArray[np.float64]) -> None:
        """Reseeds the tracker from the caller's joints on the first call and after a jump."""
        previous = self._previous
        if previous is not None:
            jump = float(np.abs(q0 - previous).max())  # NaN or inf for a dropped reading
            if not math.isfinite(jump):
                return  # no jump; the last good reading stays the reference
            self._previous = q0
            if jump <= self._resync:
                return
            _LOG.info("current_joint_pos jumped by %.1f deg since the last call: tracking from it", math.degrees(jump))
        self.tracker.reset(q0)  # ValueError for values that are not finite (the first call)
        self._previous = q0
        self._last_call = None

    def _tick(self) -> float:
        """This call's time step (s): the fixed one, or the time since the last call."""
        if self.dt is not None:
            return self.dt
        now = time.perf_counter()
        last, self._last_call = self._last_call, now
        if last is None:
            return _FIRST_DT
        return min(max(now - last, _MIN_DT), _MAX_DT)

    def _report(self, status: TrackStatus) -> None:
        """One log record when the state changes (and on a change of branch), none a tick."""
        self._status = status
        state, previous = status.state, self._state
        self._state = state
        if status.branch_changed:
            _LOG.info("branch changed (now %s)", status.branch)
        if state == previous:
            return
        if state == "held":
            _LOG.warning("holding the last command: %s", status.held)
        elif state == "clamped":
            _LOG.info("out of reach: clamped by %.1f mm", status.clamped_m * 1e3)
        elif state == "at_limit":
            names = ", ".join(self.arm.joint_names[i] for i in status.at_limits)
            _LOG.info("at a joint limit: %s", names)
        elif previous in ("clamped", "at_limit", "held"):
            _LOG.info("in reach again (%s)", status)
        else:  # exact <-> projected: the orientation reachable or not, no news for a console
            _LOG.debug("%s", status)

    def compute_frame_jacobian(
        self,
        joint_pos_deg: ArrayLike,
        frame_name: Optional[str] = None,
        joint_names: Optional[List[str]] = None,
    ) -> NDArray[np.float64]:
        """The frame Jacobian, (6, n): linear velocity rows first, then angular velocity.

        In the world-aligned frame at the frame's origin (LeRobot's ``local_world_aligned``):
        column ``k`` maps the rate of joint ``joint_names[k]`` (rad/s) to the frame origin's
        linear velocity (m/s, rows 0-2) and the frame's angular velocity (rad/s, rows 3-5),
        both in world axes. Note the rates are in rad/s although the positions are degrees,
        as in LeRobot.

        Args:
            joint_pos_deg: as ``forward_kinematics`` reads it.
            frame_name: a link rigidly attached after the arm's fifth joint (default: the
                target frame).
            joint_names: the joints whose columns to return (default ``self.joint_names``);
                a joint that does not move the frame (the gripper) has a zero column.

        Raises:
            ValueError: a joint name the arm does not have, bad joint values.
            lv5150.ModelError: ``frame_name`` is not a link after the fifth joint.

        Example:

            >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool")
            >>> J = kin.compute_frame_jacobian([0, 90, -90, 0, 0])
            >>> J.shape, float(J[5, 0])  # the waist turns about world z
            ((6, 5), 1.0)
        """
        q = self._arm_q(joint_pos_deg, "joint_pos_deg")
        arm = self._frame_arm(self.target_frame_name if frame_name is None else frame_name)
        full = arm.jacobian(q)
        chain = arm.joint_names
        names = self.joint_names if joint_names is None else list(joint_names)
        allowed = set(chain) | set(self.joint_names) | set(getattr(arm, "gripper_joints", []))
        out = np.zeros((6, len(names)))
        for k, name in enumerate(names):
            if name not in allowed:
                raise ValueError(f"no joint {name!r}: the arm's joints are {chain}")
            if name in chain:
                out[:, k] = full[:, chain.index(name)]
        return out

    def _frame_arm(self, frame_name: str) -> Arm:
        arm = self._frames.get(frame_name)
        if arm is None:
            arm = Arm.from_urdf(self.urdf_path, tool_link=frame_name)
            self._frames[frame_name] = arm
        return arm


def _fixed_dt(dt: Optional[float], fps: Optional[float]) -> Optional[float]:
    """The fixed time step of ``dt`` or ``fps``, None for a measured one."""
    if dt is not None and fps is not None:
        raise ValueError("give dt or fps, not both")
    if fps is not None:
        if not (math.isfinite(fps) and fps > 0.0):
            raise ValueError(f"fps must be a finite number > 0, got {fps}")
        return 1.0 / float(fps)
    if dt is not None and not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be a finite number > 0, got {dt}")
    return None if dt is None else float(dt)


def _check_names(names: Sequence[str], chain: Sequence[str], others: Sequence[str]) -> None:
    """Refuses a joint list that misses or repeats one of the arm's joints or names another."""
    missing = [n for n in chain if n not in names]
    if missing:
        raise ValueError(f"joint_names must name each of the arm's joints {list(chain)}; missing {missing}")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"joint_names repeats {repeated}")
    unknown = [n for n in names if n not in chain and n not in others]
    if unknown:
        raise ValueError(
            f"joint_names names {unknown}, which the arm does not drive "
            f"(its joints: {list(chain)}, gripper joints: {list(others)})"
        )
