"""Exact closed-form kinematics of the Lab-Volt 5150 family of 5-DOF arms.

Forward kinematics, the paper's eight-candidate inverse kinematics with the choice of the
feasible solution nearest the current configuration, and numpy batch versions that run on all
cores. Metres and radians throughout; poses are 4x4 homogeneous ``base_from_tool`` matrices.
``help(lv5150.Arm)`` is the reference; ``lv5150.Tracker`` is the streaming solver of a
teleoperation loop (bounded steps, any target); ``lv5150.lerobot.RobotKinematics`` is a drop-in
for LeRobot's kinematics class on it (degrees, the gripper passed through), and
``lv5150.calibration`` reads LeRobot's calibration files.

>>> import lv5150, numpy as np
>>> arm = lv5150.Arm.lab_volt_5150()
>>> q = arm.ik(arm.fk(np.radians([45.0, 24.0, -128.0, 104.0, 0.0])))
>>> np.round(np.degrees(q), 6).tolist()
[45.0, 24.0, -128.0, 104.0, 0.0]
"""

from ._lv5150 import (
    Arm,
    Candidate,
    CollisionError,
    IkError,
    InertiaWarning,
    JointLimitError,
    ModelError,
    PlanError,
    Tracker,
    TrackStatus,
    UnreachableError,
    __version__,
)

__all__ = [
    "Arm",
    "Candidate",
    "CollisionError",
    "IkError",
    "InertiaWarning",
    "JointLimitError",
    "ModelError",
    "PlanError",
    "Tracker",
    "TrackStatus",
    "UnreachableError",
    "__version__",
]
