"""LeRobot calibration files, and the map between servo readings and an arm's URDF joints.

A LeRobot arm (SO-100, SO-101: Feetech STS3215 servos) keeps one JSON file per arm,
``~/.cache/huggingface/lerobot/calibration/robots/<type>/<id>.json``, with one entry per motor::

    {"shoulder_pan": {"id": 1, "drive_mode": 0, "homing_offset": -1470,
                      "range_min": 758, "range_max": 3292}, ...}

:class:`Calibration` reads it and maps, for the arm's five joints, between

* the servo's ``Present_Position`` (ticks, what LeRobot's bus reads with ``normalize=False``),
* LeRobot's normalised values (what ``robot.get_observation()`` gives and ``send_action``
  takes: degrees, or -100..100), and
* the URDF's joint values (rad, what :class:`lv5150.Arm` and :class:`lv5150.Tracker` take),

and gives the calibrated ranges as joint limits (:meth:`Calibration.limits`,
:meth:`Calibration.apply`). Unit conversion only; no kinematics.

The convention implemented is that of LeRobot's motor bus (``lerobot.motors.motors_bus``,
``MotorsBus._normalize`` / ``_unnormalize``, and the Feetech bus's homing), for a servo of
``resolution`` ticks a turn (4096 for the STS3215, so ``max_res = 4095``):

* homing, in the servo's firmware: ``Present_Position = Actual_Position - homing_offset``
  (LeRobot writes ``homing_offset`` to the servo so that the pose the user held at calibration
  reads half a turn, 2047);
* ``degrees`` mode (``use_degrees=True``): ``value = (present - mid) * 360 / max_res`` with
  ``mid = (range_min + range_max) / 2``, neither clamped to the range nor signed by
  ``drive_mode``;
* ``range_m100_100`` mode: ``value = (clamp(present) - range_min) / (range_max - range_min) *
  200 - 100``, negated when ``drive_mode`` is 1; ``range_0_100`` (the gripper):
  ``value = (clamp(present) - range_min) / (range_max - range_min) * 100``, ``100 - value``
  when ``drive_mode`` is 1. ``clamp`` bounds ``present`` to ``[range_min, range_max]``;
* back (``_unnormalize``) the inverse of each, LeRobot then truncating to an integer
  (``int()``); :meth:`Calibration.present_from_joints` returns the exact float (round it with
  ``np.rint`` to command a servo).

The URDF joint of a motor is ``q = sign * radians(angle) + offset``, ``angle`` the ``degrees``
mode value of its ``Present_Position`` (degrees from the middle of the calibrated range). The
defaults ``sign = +1``, ``offset = 0`` are what LeRobot assumes for its SO-101 URDF
(``so101_new_calib.urdf``: each joint's zero mid-range, LeRobot passing the bus's degrees to
its kinematics unchanged); another URDF gives its own per joint. The calibrated range of a
motor, ``[range_min, range_max]`` (the wrist roll's full turn ``[0, 4095]``), mapped the same
way, is the joint's limit: where it is wider than the file's, the limit widens; where it is
narrower, it narrows (the servo's firmware holds ``Min/Max_Position_Limit`` at the range).

>>> import lv5150.calibration as cal
>>> motor = cal.MotorCalibration(id=1, drive_mode=0, homing_offset=0, range_min=1000, range_max=3000)
>>> c = cal.Calibration({n: motor for n in "abcde"}, ["a", "b", "c", "d", "e"])
>>> round(float(np.degrees(c.joints_from_present([3000.0] * 5))[0]), 6)  # 1000 ticks past the middle
87.912088
>>> np.degrees(c.limits[0]).round(3).tolist()
[-87.912, 87.912]
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lv5150 import Arm

__all__ = [
    "MotorCalibration",
    "Calibration",
    "read_calibration",
    "write_calibration",
    "calibration_from_dict",
    "normalize",
    "unnormalize",
    "NORM_MODES",
]

#: LeRobot's ``MotorNormMode`` values.
NORM_MODES = ("degrees", "range_m100_100", "range_0_100")
#: Ticks a turn of a Feetech STS3215 (SO-100, SO-101).
STS3215_RESOLUTION = 4096

_FIELDS = ("id", "drive_mode", "homing_offset", "range_min", "range_max")


@dataclass(frozen=True)
class MotorCalibration:
    """One motor's entry of a LeRobot calibration file (LeRobot's ``MotorCalibration``).

    Attributes:
        id (int): the servo's bus id.
        drive_mode (int): 0, or 1 for a motor whose normalised value is negated (range modes).
        homing_offset (int): ticks; the servo reports ``Actual_Position - homing_offset``.
        range_min, range_max (int): the calibrated range of ``Present_Position`` (ticks).

    >>> m = MotorCalibration(1, 0, -1470, 758, 3292)
    >>> m.mid
    2025.0
    """

    id: int
    drive_mode: int
    homing_offset: int
    range_min: int
    range_max: int

    @property
    def mid(self) -> float:
        """The middle of the calibrated range (ticks): where the ``degrees`` value is zero.

        >>> MotorCalibration(1, 0, 0, 0, 4095).mid
        2047.5
        """
        return (self.range_min + self.range_max) / 2.0


def read_calibration(path: Union[str, "os.PathLike[str]"]) -> Dict[str, MotorCalibration]:
    """The motors of a LeRobot calibration JSON file, by name, in the file's order.

    Raises:
        ValueError: an entry that misses a field or has a value that is not an integer, or a
            range whose ends are equal (LeRobot refuses those too).
        OSError: the file cannot be read.

    >>> import tempfile, json, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "arm.json"
    >>> _ = p.write_text(json.dumps({"gripper": {"id": 6, "drive_mode": 0, "homing_offset": 7,
    ...                                          "range_min": 2000, "range_max": 3400}}))
    >>> read_calibration(p)["gripper"].range_max
    3400
    """
    with open(os.path.expanduser(os.fspath(path)), encoding="utf-8") as f:
        data = json.load(f)
    return calibration_from_dict(data)


def calibration_from_dict(data: object) -> Dict[str, MotorCalibration]:
    """The motors of a parsed calibration file (``{name: {field: int}}``); see
    :func:`read_calibration`.

    >>> calibration_from_dict({"m": dict(id=1, drive_mode=0, homing_offset=0, range_min=0, range_max=9)})["m"].id
    1
    """
    if not isinstance(data, dict):
        raise ValueError(f"a calibration file holds an object of motors, got {type(data).__name__}")
    motors: Dict[str, MotorCalibration] = {}
    for name, entry in data.items():
        if not isinstance(entry, dict):
            raise ValueError(f"motor {name!r}: expected an object with {list(_FIELDS)}, got {entry!r}")
        missing = [f for f in _FIELDS if f not in entry]
        if missing:
            raise ValueError(f"motor {name!r}: missing {missing}")
        values = {}
        for f in _FIELDS:
            v = entry[f]
            if isinstance(v, bool) or not isinstance(v, int):
                raise ValueError(f"motor {name!r}: {f} must be an integer, got {v!r}")
            values[f] = v
        m = MotorCalibration(**values)
        if m.range_min == m.range_max:
            raise ValueError(f"motor {name!r}: range_min and range_max are equal ({m.range_min})")
        motors[str(name)] = m
    return motors


def write_calibration(path: Union[str, "os.PathLike[str]"], motors: Mapping[str, MotorCalibration]) -> None:
    """Writes motors as LeRobot does (an indented JSON object of motors).

    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "arm.json"
    >>> m = {"wrist_roll": MotorCalibration(5, 0, 12, 0, 4095)}
    >>> write_calibration(p, m); read_calibration(p) == m
    True
    """
    with open(os.path.expanduser(os.fspath(path)), "w", encoding="utf-8") as f:
        json.dump({name: asdict(m) for name, m in motors.items()}, f, indent=4)


def normalize(
    motor: MotorCalibration, present: ArrayLike, mode: str = "degrees", resolution: int = STS3215_RESOLUTION
) -> NDArray[np.float64]:
    """LeRobot's normalised value (its ``MotorsBus._normalize``) of one motor's
    ``Present_Position`` (ticks), in ``mode`` (one of :data:`NORM_MODES`).

    >>> g = MotorCalibration(6, 0, 0, 2000, 3000)
    >>> normalize(g, [2000, 2500, 3500], "range_0_100").tolist()  # the gripper's mode
    [0.0, 50.0, 100.0]
    >>> normalize(MotorCalibration(1, 1, 0, 0, 4095), 3071.25).tolist()  # degrees: no drive_mode
    90.0
    """
    _check_mode(mode, NORM_MODES)
    m = motor
    return _normalize(_real_any(present, "present"), m.range_min, m.range_max, m.drive_mode, mode, resolution)


def unnormalize(
    motor: MotorCalibration, value: ArrayLike, mode: str = "degrees", resolution: int = STS3215_RESOLUTION
) -> NDArray[np.float64]:
    """One motor's ``Present_Position`` (ticks, float) of LeRobot's normalised value: its
    ``MotorsBus._unnormalize`` before the truncation to an integer.

    >>> g = MotorCalibration(6, 1, 0, 2000, 3000)
    >>> unnormalize(g, [0.0, 25.0, 100.0], "range_0_100").tolist()  # drive_mode 1: 100 - value
    [3000.0, 2750.0, 2000.0]
    """
    _check_mode(mode, NORM_MODES)
    m = motor
    return _unnormalize(_real_any(value, "value"), m.range_min, m.range_max, m.drive_mode, mode, resolution)


def _normalize(present: ArrayLike, lo: ArrayLike, hi: ArrayLike, drive: ArrayLike, mode: str, resolution: int) -> NDArray[np.float64]:
    """The formulas of LeRobot's ``_normalize``, broadcast over arrays of motors."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    negate = np.asarray(drive) != 0
    present = np.asarray(present, dtype=np.float64)
    if mode == "degrees":
        return (present - (lo + hi) / 2.0) * 360.0 / (resolution - 1)
    bounded = np.clip(present, np.minimum(lo, hi), np.maximum(lo, hi))
    if mode == "range_m100_100":
        norm = (bounded - lo) / (hi - lo) * 200.0 - 100.0
        return np.where(negate, -norm, norm)
    norm = (bounded - lo) / (hi - lo) * 100.0
    return np.where(negate, 100.0 - norm, norm)


def _unnormalize(value: ArrayLike, lo: ArrayLike, hi: ArrayLike, drive: ArrayLike, mode: str, resolution: int) -> NDArray[np.float64]:
    """The formulas of LeRobot's ``_unnormalize`` (without its ``int()``), broadcast."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    negate = np.asarray(drive) != 0
    value = np.asarray(value, dtype=np.float64)
    if mode == "degrees":
        return value * (resolution - 1) / 360.0 + (lo + hi) / 2.0
    if mode == "range_m100_100":
        v = np.clip(np.where(negate, -value, value), -100.0, 100.0)
        return (v + 100.0) / 200.0 * (hi - lo) + lo
    v = np.clip(np.where(negate, 100.0 - value, value), 0.0, 100.0)
    return v / 100.0 * (hi - lo) + lo


def _check_mode(mode: str, allowed: Sequence[str]) -> None:
    if mode not in allowed:
        raise ValueError(f"mode must be one of {list(allowed)}, got {mode!r}")


class Calibration:
    """The servo readings of an arm's five motors and its URDF joints, both ways.

    Args:
        motors: the calibration file's motors by name (:func:`read_calibration`), or the file.
        joint_names: the arm's five joints, base to roll (``arm.joint_names``), or the arm.
        motor_names: the motor of each joint, in the same order; default the joint names
            (LeRobot's SO-100/SO-101 motors bear the URDF's joint names).
        norm_mode: LeRobot's normalisation of the five motors (``"degrees"``, LeRobot's SO
            default ``use_degrees=True``, or ``"range_m100_100"``), for the ``normalized``
            methods.
        signs: (5,) of +1 or -1, the direction of each URDF joint against its servo; default
            ones.
        offsets: (5,) rad, each URDF joint's value mid-range; default zeros.
        resolution: ticks a turn (4096, the STS3215).

    Raises:
        ValueError: a motor missing from the file, a sign other than +-1, an unknown mode.

    Arrays: every method takes (..., 5) and returns float64 (..., 5) in the joints' order.

    >>> import lv5150.calibration as cal
    >>> m = cal.MotorCalibration(1, 0, 0, 1047, 3047)  # mid 2047
    >>> c = cal.Calibration({n: m for n in "abcde"}, list("abcde"), signs=[1, -1, 1, 1, 1])
    >>> q = c.joints_from_present([2047, 3047, 2047, 2047, 2047])
    >>> np.degrees(q).round(3).tolist()
    [0.0, -87.912, 0.0, 0.0, 0.0]
    >>> c.present_from_joints(q).round(9).tolist()
    [2047.0, 3047.0, 2047.0, 2047.0, 2047.0]
    """

    def __init__(
        self,
        motors: Union[Mapping[str, MotorCalibration], str, "os.PathLike[str]"],
        joint_names: Union[Sequence[str], Arm],
        motor_names: Optional[Sequence[str]] = None,
        *,
        norm_mode: str = "degrees",
        signs: Optional[ArrayLike] = None,
        offsets: Optional[ArrayLike] = None,
        resolution: int = STS3215_RESOLUTION,
    ) -> None:
        if not isinstance(motors, Mapping):
            motors = read_calibration(motors)
        names = list(joint_names.joint_names if isinstance(joint_names, Arm) else joint_names)
        if len(names) != 5:
            raise ValueError(f"joint_names must name the arm's five joints, got {names}")
        self.joint_names: List[str] = [str(n) for n in names]
        self.motor_names: List[str] = list(self.joint_names if motor_names is None else motor_names)
        if len(self.motor_names) != 5:
            raise ValueError(f"motor_names must name one motor per joint, got {self.motor_names}")
        missing = [n for n in self.motor_names if n not in motors]
        if missing:
            raise ValueError(f"the calibration has no motor {missing}; it has {list(motors)}")
        _check_mode(norm_mode, NORM_MODES[:2])
        if resolution < 2:
            raise ValueError(f"resolution must be at least 2 ticks a turn, got {resolution}")
        self.norm_mode = norm_mode
        self.resolution = int(resolution)
        self.motors: List[MotorCalibration] = [motors[n] for n in self.motor_names]
        self.signs = _five(signs, "signs", 1.0)
        if not np.all(np.abs(self.signs) == 1.0):
            raise ValueError(f"signs must be +1 or -1, got {self.signs.tolist()}")
        self.offsets = _five(offsets, "offsets", 0.0)
        self._mid = np.array([m.mid for m in self.motors])
        self._lo = np.array([float(m.range_min) for m in self.motors])
        self._hi = np.array([float(m.range_max) for m in self.motors])
        self._drive = np.array([m.drive_mode for m in self.motors])
        # Radians a tick.
        self._rad_per_tick = 2.0 * np.pi / (self.resolution - 1)

    def __repr__(self) -> str:
        return f"Calibration(joints={self.joint_names}, motors={self.motor_names}, norm_mode={self.norm_mode!r})"

    # -- ticks <-> joints ------------------------------------------------------------------

    def joints_from_present(self, present: ArrayLike) -> NDArray[np.float64]:
        """URDF joint values (rad) of the servos' ``Present_Position`` readings (ticks).

        >>> m = MotorCalibration(1, 0, 0, 0, 4095)
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"))
        >>> np.degrees(c.joints_from_present([0, 4095, 2047.5, 0, 0])).round(6).tolist()
        [-180.0, 180.0, 0.0, -180.0, -180.0]
        """
        ticks = _real(present, "present")
        return self.signs * (ticks - self._mid) * self._rad_per_tick + self.offsets

    def present_from_joints(self, q: ArrayLike) -> NDArray[np.float64]:
        """The ``Present_Position`` (ticks, float: round to command) of URDF joint values (rad).

        >>> m = MotorCalibration(1, 0, 0, 0, 4095)
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"))
        >>> c.present_from_joints(np.radians([0, 90, -90, 180, 0])).round(6).tolist()
        [2047.5, 3071.25, 1023.75, 4095.0, 2047.5]
        """
        q = _real(q, "q")
        return (q - self.offsets) * self.signs / self._rad_per_tick + self._mid

    def present_from_actual(self, actual: ArrayLike) -> NDArray[np.float64]:
        """``Present_Position`` of the servos' un-homed ``Actual_Position`` (ticks): what the
        firmware reports, ``actual - homing_offset``.

        >>> m = MotorCalibration(1, 0, -100, 0, 4095)
        >>> Calibration({n: m for n in "abcde"}, list("abcde")).present_from_actual([1900] * 5).tolist()
        [2000.0, 2000.0, 2000.0, 2000.0, 2000.0]
        """
        offsets = np.array([float(m.homing_offset) for m in self.motors])
        return _real(actual, "actual") - offsets

    # -- LeRobot's normalised values <-> joints -------------------------------------------

    def present_from_normalized(self, values: ArrayLike) -> NDArray[np.float64]:
        """``Present_Position`` (ticks, float) of LeRobot's normalised values (its
        ``_unnormalize`` before the truncation to an integer).

        >>> m = MotorCalibration(1, 1, 0, 1000, 3000)
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"), norm_mode="range_m100_100")
        >>> c.present_from_normalized([100, -100, 0, 50, 200]).tolist()  # drive_mode 1: negated
        [1000.0, 3000.0, 2000.0, 1500.0, 1000.0]
        """
        v = _real(values, "values")
        return _unnormalize(v, self._lo, self._hi, self._drive, self.norm_mode, self.resolution)

    def normalized_from_present(self, present: ArrayLike) -> NDArray[np.float64]:
        """LeRobot's normalised values (its ``_normalize``) of ``Present_Position`` readings.

        >>> m = MotorCalibration(1, 0, 0, 1000, 3000)
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"), norm_mode="range_m100_100")
        >>> c.normalized_from_present([1000, 3000, 2000, 1500, 4000]).tolist()  # clamped
        [-100.0, 100.0, 0.0, -50.0, 100.0]
        """
        ticks = _real(present, "present")
        return _normalize(ticks, self._lo, self._hi, self._drive, self.norm_mode, self.resolution)

    def joints_from_normalized(self, values: ArrayLike) -> NDArray[np.float64]:
        """URDF joint values (rad) of LeRobot's normalised values (an observation's ``.pos``).

        >>> m = MotorCalibration(1, 0, 0, 0, 4095)
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"))
        >>> np.degrees(c.joints_from_normalized([10.0, -20.0, 30.0, 0.0, 90.0])).round(9).tolist()
        [10.0, -20.0, 30.0, 0.0, 90.0]
        """
        return self.joints_from_present(self.present_from_normalized(values))

    def normalized_from_joints(self, q: ArrayLike) -> NDArray[np.float64]:
        """LeRobot's normalised values (an action's ``.pos``) of URDF joint values (rad).

        >>> m = MotorCalibration(1, 0, 0, 0, 4095)
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"), offsets=np.radians([5.0, 0, 0, 0, 0]))
        >>> c.normalized_from_joints(np.radians([5.0, 1.0, 2.0, 3.0, 4.0])).round(9).tolist()
        [0.0, 1.0, 2.0, 3.0, 4.0]
        """
        return self.normalized_from_present(self.present_from_joints(q))

    # -- limits ---------------------------------------------------------------------------

    @property
    def limits(self) -> NDArray[np.float64]:
        """The calibrated ranges as URDF joint limits (rad), float64 (5, 2) of (lower, upper).

        >>> m = MotorCalibration(1, 0, 0, 0, 4095)  # a full turn, as LeRobot sets the roll's
        >>> c = Calibration({n: m for n in "abcde"}, list("abcde"), signs=[-1, 1, 1, 1, 1])
        >>> np.degrees(c.limits[4]).round(6).tolist()
        [-180.0, 180.0]
        """
        ends = np.stack([self.joints_from_present(self._lo), self.joints_from_present(self._hi)], axis=1)
        return np.sort(ends, axis=1)

    def apply(self, arm: Arm) -> Arm:
        """The arm with the calibrated ranges as its joint limits (``arm.with_limits``): wider
        than the file's where the servo's range is wider, narrower where it is narrower.

        Raises:
            ValueError: ``arm``'s joints are not this calibration's; lv5150.ModelError: the
                arm's home leaves the calibrated ranges.

        >>> # SO101_URDF: so101_new_calib.urdf from github.com/TheRobotStudio/SO-ARM100
        >>> arm = lv5150.Arm.from_urdf(SO101_URDF)
        >>> m = MotorCalibration(1, 0, 0, 0, 4095)
        >>> c = Calibration({n: m for n in arm.joint_names}, arm)
        >>> np.degrees(c.apply(arm).limits[4]).round(6).tolist()  # the file says +-157 and 163
        [-180.0, 180.0]
        """
        if list(arm.joint_names) != self.joint_names:
            raise ValueError(f"the arm's joints {arm.joint_names} are not this calibration's {self.joint_names}")
        return arm.with_limits(self.limits)


def _five(values: Optional[ArrayLike], what: str, default: float) -> NDArray[np.float64]:
    if values is None:
        return np.full(5, default)
    out = _real(values, what)
    if out.shape != (5,) or not np.all(np.isfinite(out)):
        raise ValueError(f"{what} must be five finite numbers, got {out.tolist()}")
    return out


def _real_any(values: ArrayLike, what: str) -> NDArray[np.float64]:
    """A float64 array of real values."""
    array = np.asarray(values)
    if array.dtype.kind not in "fiu":
        raise TypeError(f"{what} must be real numbers, got an array of dtype {array.dtype}")
    return array.astype(np.float64, copy=False)


def _real(values: ArrayLike, what: str) -> NDArray[np.float64]:
    """A float64 array of real values whose last dimension is 5."""
    array = _real_any(values, what)
    if array.ndim == 0 or array.shape[-1] != 5:
        raise ValueError(f"{what} must have shape (..., 5), got {array.shape}")
    return array
