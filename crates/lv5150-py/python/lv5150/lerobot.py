"""A drop-in for LeRobot's ``lerobot.model.kinematics.RobotKinematics``, on lv5150's exact IK.

Change one import line::

    # from lerobot.model.kinematics import RobotKinematics
    from lv5150.lerobot import RobotKinematics

The constructor and the methods keep LeRobot's names, argument order and conventions: joint
values in **degrees**, poses as 4x4 homogeneous matrices in **metres** in the URDF's root frame
(``world_from_tool``), values past the arm's joints (the gripper) passed through. What differs
is what a call does: one ``inverse_kinematics`` call is the exact solution nearest the current
configuration (a closed form, a few microseconds), not one step of an iterative solver, so a
teleoperation loop reaches the target on every tick.

Semantics of :meth:`RobotKinematics.inverse_kinematics`:

* a pose the arm can take: the exact solution nearest ``current_joint_pos``;
* an orientation a 5-DOF arm cannot take: replaced by the nearest one it can (the approach
  turned into the arm's vertical plane, ``Arm.ik_nearest``); the position is kept. Where the
  core's nearest reachable pose needs a branch outside the joint limits, the orientations
  of the core's other candidates and of the current configuration are searched from, and the
  result nearest the target's orientation is chosen;
* ``orientation_weight=0``: position only; the tool keeps the current orientation where the
  arm can, else the current pitch and roll (``Arm.fk_xyzpr``, in the arm's plane), else the
  pitch nearest the current one that reaches the position (bisected to about 1e-6 rad) with
  the roll nearest the current one on a 90-degree grid;
* a position out of reach (or reachable only outside the joint limits) never raises: the tool
  goes as far as it can along the straight line from where it is towards the target (to
  1/4096 of its length, on a 20-degree pitch grid), and the class says so once, through
  :mod:`warnings` (``RuntimeWarning``) and, on every such call, the ``lv5150.lerobot``
  logger (INFO).

``position_weight`` is accepted for compatibility and has no effect (the solution is exact);
``orientation_weight`` only matters as zero (position only) or not.

No dependency on lerobot or placo: only lv5150 and numpy. Every kinematic computation is the
core's (``Arm.ik``, ``Arm.ik_nearest``, ``Arm.ik_candidates(_batch)``, ``Arm.fk``,
``Arm.fk_xyzpr``, ``Arm.pose_from_xyzpr``, ``Arm.jacobian``); this module converts units and
chooses among the core's results. The searches of the fallbacks cost milliseconds where the
exact solve costs microseconds.
"""

from __future__ import annotations

import logging
import math
import os
import warnings
from typing import Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lv5150 import Arm, IkError, UnreachableError

_OUT_OF_REACH = Arm.CANDIDATE_STATUSES.index("out_of_reach")

__all__ = ["RobotKinematics"]

_LOG = logging.getLogger("lv5150.lerobot")

# Below this FK position error (m) a configuration reaches the target position.
_POSITION_TOLERANCE = 1e-9
# Refinements of the orientation for a tool frame off the roll axis (each shrinks the error
# by the ratio of the offset to the reach, a few per cent).
_REFINEMENTS = 12
# The pitch search of position-only IK: grid step and extent (rad), then bisection steps.
_PITCH_STEP = math.radians(10.0)
_PITCH_SPAN = math.pi
# Out of reach by more than this (m, well above a URDF fit error): no search there.
_REACH_MARGIN = 2e-3
# Grid points a batch call of the core tests at once.
_CHUNK = 16
_ROLL_STEP = math.pi / 2
_BISECTIONS = 24
# Bisection steps along the line to an unreachable target (1/4096 of its length).
_SEGMENT_BISECTIONS = 12
# The coarser pitch grid of those steps (with the current roll and its half turn only).
_COARSE_PITCH_STEP = math.radians(20.0)

_Solver = Callable[[NDArray[np.float64], NDArray[np.float64]], Optional[NDArray[np.float64]]]


def _load(path: str, tool_link: str) -> Arm:
    """The arm of a URDF or xacro file, or of a MuJoCo model (an ``.xml``/``.mjcf`` file)."""
    if path.lower().endswith((".xml", ".mjcf")):
        return Arm.from_mjcf(path, tool_link=tool_link)
    return Arm.from_urdf(path, tool_link=tool_link)


class RobotKinematics:
    """Forward and inverse kinematics of a 5-DOF arm from its URDF, with LeRobot's interface.

    Args:
        urdf_path: the URDF file (``str`` or path-like); relative mesh paths resolve against
            its folder (a missing mesh is no error: kinematics needs none).
        target_frame_name: the link whose frame is the end effector (LeRobot's default,
            ``"gripper_frame_link"``, is the SO-100/SO-101 tool frame).
        joint_names: the joints the joint vectors hold, in their order. Default: the arm's
            five joints base to roll (``arm.joint_names``). A list must name each of the
            five and may name other driven joints of the file (``arm.gripper_joints``), whose
            values are passed through.

    Raises:
        lv5150.ModelError: the file cannot be read or is not an arm of the family, or
            ``target_frame_name`` is not one of its links.
        ValueError: ``joint_names`` misses one of the arm's joints, repeats one, or names a
            joint the arm does not drive.

    Attributes:
        arm (lv5150.Arm): the arm loaded from the file (radians, metres), for everything this
            class does not wrap.
        urdf_path (str), target_frame_name (str), joint_names (list of str).

    Example:

        >>> from lv5150.lerobot import RobotKinematics
        >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool")
        >>> kin.joint_names
        ['waist', 'shoulder', 'elbow', 'wrist_pitch', 'wrist_roll']
        >>> T = kin.forward_kinematics([30.0, 60.0, -80.0, 20.0, 10.0, 55.0])  # + gripper
        >>> q = kin.inverse_kinematics([0.0, 90.0, -90.0, 0.0, 0.0, 55.0], T)
        >>> np.round(q, 6).tolist()
        [30.0, 60.0, -80.0, 20.0, 10.0, 55.0]
    """

    def __init__(
        self,
        urdf_path: Union[str, "os.PathLike[str]"],
        target_frame_name: str = "gripper_frame_link",
        joint_names: Optional[List[str]] = None,
    ) -> None:
        self.urdf_path = os.fspath(urdf_path)
        self.target_frame_name = target_frame_name
        self.arm = _load(self.urdf_path, target_frame_name)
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
        self._warned = False

    def __repr__(self) -> str:
        return (
            f"RobotKinematics({self.urdf_path!r}, target_frame_name={self.target_frame_name!r}, "
            f"joint_names={self.joint_names!r})"
        )

    # -- conversions ----------------------------------------------------------------------

    def _arm_q(self, joint_pos_deg: ArrayLike, what: str) -> NDArray[np.float64]:
        """The arm's five joint values (rad) from a joint vector in degrees."""
        values = np.asarray(joint_pos_deg, dtype=np.float64)
        n = len(self.joint_names)
        if values.ndim != 1 or values.shape[0] < n:
            raise ValueError(
                f"{what} must have shape ({n},) or longer (the values of {self.joint_names}, "
                f"in degrees, then any others), got {values.shape}"
            )
        return np.radians(values[self._columns])  # the core refuses values that are not finite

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
        """Joint values (degrees) that put the end effector at ``desired_ee_pose``.

        The exact solution nearest ``current_joint_pos`` within the joint limits, not one
        solver step. An orientation the arm cannot take is replaced by the nearest one it can
        (position kept). ``orientation_weight=0`` means position only: the pitch and roll
        nearest the current ones that reach the position. A position out of reach does not
        raise: the result is the configuration that gets closest along the straight line from
        the current tool position, and a ``RuntimeWarning`` (once per instance) and a log
        record say so.

        Args:
            current_joint_pos: (n,) or longer, degrees, as ``forward_kinematics`` reads it.
            desired_ee_pose: (4, 4) homogeneous ``world_from_tool`` target, metres; its
                rotation must be orthonormal (within 1e-6).
            position_weight: accepted for compatibility; no effect.
            orientation_weight: 0 for position only; any other value keeps the orientation.

        Returns:
            float64 array of the same length as ``current_joint_pos``, degrees: the arm's
            joints solved, every other value (the gripper) copied from ``current_joint_pos``.

        Raises:
            ValueError: wrong shapes, values that are not finite, a rotation that is not one.

        Example:

            >>> kin = RobotKinematics(LAB_VOLT_URDF, target_frame_name="tool")
            >>> T = kin.forward_kinematics([10.0, 70.0, -60.0, -30.0, 5.0])
            >>> T[:3, 3] += [0.0, 0.0, 0.02]  # 2 cm up, same orientation
            >>> q = kin.inverse_kinematics([10.0, 70.0, -60.0, -30.0, 5.0, 12.0], T)
            >>> bool(np.allclose(kin.forward_kinematics(q), T, atol=1e-9)), float(q[5])
            (True, 12.0)
        """
        del position_weight  # exact solutions: nothing to weigh
        current = np.asarray(current_joint_pos, dtype=np.float64)
        q0 = self._arm_q(current, "current_joint_pos")
        target = np.asarray(desired_ee_pose, dtype=np.float64)
        if target.shape != (4, 4):
            raise ValueError(f"desired_ee_pose must have shape (4, 4), got {target.shape}")
        position_only = float(orientation_weight) == 0.0
        solve = self._position_only if position_only else self._pose
        q = solve(target, q0)
        if q is None:
            q = self._closest(target, q0, solve)
        out = current.copy()
        out[self._columns] = np.degrees(q)
        return out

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

    # -- choosing among the core's results ------------------------------------------------

    def _frame_arm(self, frame_name: str) -> Arm:
        arm = self._frames.get(frame_name)
        if arm is None:
            arm = _load(self.urdf_path, frame_name)
            self._frames[frame_name] = arm
        return arm

    def _pose(self, target: NDArray[np.float64], q0: NDArray[np.float64]) -> Optional[NDArray[np.float64]]:
        """The exact solution of the pose nearest q0, else of the nearest reachable pose."""
        try:
            return self.arm.ik(target, current=q0)
        except IkError:
            pass
        try:
            q = self._reach_once(target[:3, :3], target[:3, 3], q0)
        except IkError:  # turning the orientation can move the wrist out of reach or limits
            q = None
        if q is not None:
            return q
        # The core's nearest reachable orientation needs a branch outside the limits: the
        # orientation nearest the target's that one within them takes, from the core's
        # candidates (nearest the target first) as references of a position-only search.
        # The current configuration's orientation is a reference too; the result reached
        # nearest the target's orientation is chosen.
        # When no orientation from the current one reaches the position, none does (the
        # search covers every pitch): the position is out of reach.
        from_current = self._position_only(target, q0)
        if from_current is None:
            return None
        found = [from_current]
        for c in self.arm.ik_candidates(target, current=q0):
            if c.q is not None:
                q = self._position_only(target, q0, reference=c.q)
                if q is not None:
                    found.append(q)
        return min(found, key=lambda q: _angle_between(self.arm.fk(q)[:3, :3], target[:3, :3]))

    def _reach(
        self, rotation: NDArray[np.float64], position: NDArray[np.float64], q0: NDArray[np.float64]
    ) -> Optional[NDArray[np.float64]]:
        """A solution at ``position`` with the reachable orientation nearest ``rotation``
        (``Arm.ik_nearest``). When the core's nearest reachable pose is one only a branch
        outside the limits takes, the orientations of the core's other candidates are tried,
        nearest the target's first; None when none reaches the position."""
        try:
            return self._reach_once(rotation, position, q0)
        except UnreachableError:
            return None  # the position is out of reach: no orientation helps
        except IkError:
            pass
        target = np.eye(4)
        target[:3, :3] = rotation
        target[:3, 3] = position
        skip = ("outside_limits", "out_of_reach")
        seeds = [c for c in self.arm.ik_candidates(target, current=q0) if c.status not in skip]
        for c in sorted(seeds, key=lambda c: (c.rotation_error, c.displacement)):
            if c.q is None:
                continue
            try:
                q = self._reach_once(self.arm.fk(c.q)[:3, :3], position, q0)
            except IkError:
                continue
            if q is not None:
                return q
        return None

    def _hopeful(
        self,
        grid: List[Tuple[int, float, float]],
        pitch0: float,
        pitch_step: float,
        position: NDArray[np.float64],
        q0: NDArray[np.float64],
    ) -> Iterator[Tuple[Tuple[int, float, float], NDArray[np.float64]]]:
        """The grid's (pitch step, sign, roll) with their poses at ``position``, in order, less
        those whose every candidate the core finds out of reach (``ik_candidates_batch`` on
        chunks of _CHUNK, so that a search that stops early pays for little)."""
        for start in range(0, len(grid), _CHUNK):
            chunk = grid[start : start + _CHUNK]
            poses = np.array(
                [self.arm.pose_from_xyzpr(position, pitch0 + sign * k * pitch_step, roll, current=q0) for k, sign, roll in chunk]
            )
            poses[:, :3, 3] = position
            _, status = self.arm.ik_candidates_batch(poses, current=q0)
            for point, pose, hopeless in zip(chunk, poses, (status == _OUT_OF_REACH).all(axis=1)):
                if not hopeless:
                    yield point, pose

    def _clearly_out_of_reach(
        self, rotation: NDArray[np.float64], position: NDArray[np.float64], q0: NDArray[np.float64]
    ) -> bool:
        """Whether every one of the core's candidates for the pose is out of reach by more than
        _REACH_MARGIN: a test costing a few microseconds where ``Arm.ik_nearest`` spends a
        hundred on an arm refined on its file (the orientation is one in the arm's plane)."""
        target = np.eye(4)
        target[:3, :3] = rotation
        target[:3, 3] = position
        return all(
            c.status == "out_of_reach" and (c.reach_gap or 0.0) > _REACH_MARGIN
            for c in self.arm.ik_candidates(target, current=q0)
        )

    def _reach_once(
        self, rotation: NDArray[np.float64], position: NDArray[np.float64], q0: NDArray[np.float64]
    ) -> Optional[NDArray[np.float64]]:
        """``Arm.ik_nearest`` of (rotation, position), repeated from the orientation reached
        while a tool frame off the roll axis moves the tool point; None when that does not
        settle. Raises the core's ``IkError`` when it finds no solution."""
        current = q0
        for _ in range(_REFINEMENTS):
            target = np.eye(4)
            target[:3, :3] = rotation
            target[:3, 3] = position
            q = self.arm.ik_nearest(target, current=current)[0]
            reached = self.arm.fk(q)
            if np.linalg.norm(reached[:3, 3] - position) <= _POSITION_TOLERANCE:
                return q
            rotation, current = reached[:3, :3], q
        return None

    def _position_only(
        self,
        target: NDArray[np.float64],
        q0: NDArray[np.float64],
        reference: Optional[NDArray[np.float64]] = None,
        coarse: bool = False,
    ) -> Optional[NDArray[np.float64]]:
        """Position only: the current orientation if the arm can keep it at the position (the
        approach turned into the arm's plane there), else the current pitch and roll
        (``Arm.fk_xyzpr``, measured in the arm's plane, so the same whichever way the base
        turns) if they reach the position, else the
        pitch nearest the current one that does (to the bisection's precision), with the roll
        nearest the current one on a grid of _ROLL_STEP; orientations from
        ``Arm.pose_from_xyzpr``, solutions from ``Arm.ik_nearest``. ``reference``: the
        configuration whose orientation is kept as far as possible (default q0)."""
        position = np.asarray(target, dtype=np.float64)[:3, 3]
        ref = q0 if reference is None else reference
        # First the current orientation itself (the exact answer for a position it reaches).
        same = self._reach(self.arm.fk(ref)[:3, :3], position, q0)
        if same is not None:
            return same
        _, pitch0, roll0 = self.arm.fk_xyzpr(ref)
        rolls = [roll0, roll0 + math.pi] if coarse else [roll0, roll0 + _ROLL_STEP, roll0 - _ROLL_STEP, roll0 + math.pi]
        pitch_step = _COARSE_PITCH_STEP if coarse else _PITCH_STEP

        def at(pitch: float, roll: float) -> Optional[NDArray[np.float64]]:
            rotation = self.arm.pose_from_xyzpr(position, pitch, roll, current=q0)[:3, :3]
            if self._clearly_out_of_reach(rotation, position, q0):
                return None
            return self._reach(rotation, position, q0)

        # The grid, nearest the current pitch first, in chunks: one batch call of the core's
        # candidates a chunk leaves out the orientations for which every branch is out of reach.
        steps = int(_PITCH_SPAN / pitch_step)
        grid = [(k, sign, roll) for k in range(steps + 1) for sign in ((1.0, -1.0) if k else (1.0,)) for roll in rolls]
        for (k, sign, roll), pose in self._hopeful(grid, pitch0, pitch_step, position, q0):
            good = pitch0 + sign * k * pitch_step
            found = self._reach(pose[:3, :3], position, q0)
            if found is None:
                continue
            if k == 0:
                return found
            # Bisection between the last pitch that fails and the first that works.
            bad = pitch0 + sign * (k - 1) * pitch_step
            for _ in range(_BISECTIONS):
                mid = 0.5 * (bad + good)
                q_mid = at(mid, roll)
                if q_mid is None:
                    bad = mid
                else:
                    good, found = mid, q_mid
            return found
        return None

    def _closest(self, target: NDArray[np.float64], q0: NDArray[np.float64], solve: _Solver) -> NDArray[np.float64]:
        """The configuration that gets closest to an unreachable target along the straight
        line from the current tool position: the furthest point of it that position-only IK
        reaches (with the target's orientation there when the arm can take it)."""
        start = self.arm.fk(q0)[:3, 3]
        goal = target[:3, 3]

        def at(s: float) -> NDArray[np.float64]:
            t = target.copy()
            t[:3, 3] = start + s * (goal - start)
            return t

        best: Optional[NDArray[np.float64]] = None
        lo, hi = 0.0, 1.0
        for _ in range(_SEGMENT_BISECTIONS):
            mid = 0.5 * (lo + hi)
            q = self._position_only(at(mid), q0, coarse=True)
            if q is None:
                hi = mid
            else:
                lo, best = mid, q
        if best is not None:
            q = solve(at(lo), q0) if solve is not self._position_only else None
            if q is not None and np.linalg.norm(self.arm.fk(q)[:3, 3] - at(lo)[:3, 3]) <= 1e-9:
                best = q
        result = q0.copy() if best is None else best
        gap = float(np.linalg.norm(self.arm.fk(result)[:3, 3] - goal))
        message = (
            f"lv5150.lerobot: target position out of reach by {gap * 1e3:.1f} mm (or reachable "
            "only outside the joint limits); returning the configuration that gets closest "
            "along the line from the current tool position"
        )
        _LOG.info(message)
        if not self._warned:
            self._warned = True
            warnings.warn(message + " (said once per RobotKinematics)", RuntimeWarning, stacklevel=3)
        return result


def _angle_between(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """The angle (rad) of the rotation between two rotation matrices: the criterion for
    choosing among the core's solutions."""
    return float(np.arccos(np.clip((np.trace(a.T @ b) - 1.0) / 2.0, -1.0, 1.0)))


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
