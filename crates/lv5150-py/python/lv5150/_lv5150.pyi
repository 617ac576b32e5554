"""Type stubs of the compiled module ``lv5150._lv5150`` (checked by ``mypy.stubtest``)."""

import os
from typing import Any, ClassVar, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import TypeAlias

from .reach import ReachabilityMap

__all__ = [
    "Arm",
    "Candidate",
    "IkError",
    "UnreachableError",
    "JointLimitError",
    "CollisionError",
    "ModelError",
    "PlanError",
    "Tracker",
    "TrackStatus",
    "InertiaWarning",
    "__version__",
]

__version__: str

_Float64Array: TypeAlias = NDArray[np.float64]
_TrackState: TypeAlias = Literal["exact", "projected", "clamped", "at_limit", "held"]
_Status: TypeAlias = Literal[
    "solution", "not_a_solution", "out_of_reach", "outside_limits", "collision", "not_converged"
]

class IkError(ValueError):
    """No configuration reaches the target pose; the message says why, with figures."""

class UnreachableError(IkError):
    """The position is out of reach, or the orientation is one a 5-DOF arm cannot take."""

class JointLimitError(IkError):
    """Exact solutions exist, but each has a joint outside its limits."""

class CollisionError(IkError):
    """Every exact solution within the limits is blocked by a collision."""

class PlanError(ValueError):
    """A motion could not be planned; the message says where and why."""

class ModelError(ValueError):
    """An arm description (DH lengths, joints, limits, a URDF file) was refused."""

class InertiaWarning(UserWarning):
    """The dynamics rest on a link whose <inertial> is not a rigid body's, used as the file gives it (see Arm.warnings)."""

@final
class Candidate:
    """One of the eight IK candidates, in the core's fixed order."""

    @property
    def index(self) -> int: ...
    @property
    def q(self) -> Optional[_Float64Array]: ...
    @property
    def shoulder(self) -> Literal["front", "back"]: ...
    @property
    def wrist(self) -> Literal["negative", "positive"]: ...
    @property
    def elbow(self) -> Literal["up", "down"]: ...
    @property
    def elbow_sign(self) -> Literal["negative", "positive"]: ...
    @property
    def status(self) -> _Status: ...
    @property
    def is_solution(self) -> bool: ...
    @property
    def position_error(self) -> float: ...
    @property
    def rotation_error(self) -> float: ...
    @property
    def displacement(self) -> float: ...
    @property
    def reach_gap(self) -> Optional[float]: ...
    @property
    def joints_outside_limits(self) -> List[int]: ...
    @property
    def roll_flipped(self) -> bool: ...
    @property
    def clamped(self) -> List[int]: ...

@final
class Arm:
    """A 5-DOF arm of the Lab-Volt 5150 family. Metres and radians."""

    @staticmethod
    def lab_volt_5150() -> Arm: ...
    @staticmethod
    def from_urdf(
        path: Union[str, "os.PathLike[str]"],
        tool_link: Optional[str] = None,
        base_link: Optional[str] = None,
        collision: bool = False,
        tolerance: Optional[float] = None,
        package_paths: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
        args: Optional[Mapping[str, str]] = None,
        strict_inertia: bool = False,
    ) -> Arm: ...
    @staticmethod
    def from_mjcf(
        path: Union[str, "os.PathLike[str]"],
        tool_link: Optional[str] = None,
        base_link: Optional[str] = None,
        collision: bool = False,
        tolerance: Optional[float] = None,
        package_paths: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
        strict_inertia: bool = False,
    ) -> Arm: ...
    @staticmethod
    def from_urdf_string(
        xml: str,
        tool_link: Optional[str] = None,
        base_link: Optional[str] = None,
        collision: bool = False,
        tolerance: Optional[float] = None,
        package_paths: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
        base_dir: Union[str, "os.PathLike[str]", None] = None,
        strict_inertia: bool = False,
    ) -> Arm: ...
    @staticmethod
    def from_dh(
        d1: float,
        a2: float,
        a3: float,
        d5: float,
        a1: float = 0.0,
        a4: float = 0.0,
        offsets: Optional[ArrayLike] = None,
        signs: Optional[ArrayLike] = None,
        limits: Optional[ArrayLike] = None,
        weights: Optional[ArrayLike] = None,
        *,
        home: Optional[ArrayLike] = None,
        name: Optional[str] = None,
    ) -> Arm: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def base_link(self) -> Optional[str]: ...
    @property
    def tool_link(self) -> Optional[str]: ...
    @property
    def gripper_joints(self) -> List[str]: ...
    @property
    def tool_link_alternatives(self) -> List[str]: ...
    @property
    def fit_error(self) -> Optional[Tuple[float, float]]: ...
    @property
    def missing_meshes(self) -> List[Tuple[str, str, str]]: ...
    @property
    def warnings(self) -> List[Tuple[str, str, str]]: ...
    @property
    def limits(self) -> _Float64Array: ...
    @property
    def home(self) -> _Float64Array: ...
    def fk(self, q: ArrayLike) -> _Float64Array: ...
    def with_limits(self, limits: ArrayLike) -> Arm: ...
    def ik_candidates(self, T: ArrayLike, current: Optional[ArrayLike] = None) -> List[Candidate]: ...
    def ik(
        self, T: ArrayLike, current: Optional[ArrayLike] = None, check_collisions: bool = True
    ) -> _Float64Array: ...
    @property
    def has_collision(self) -> bool: ...
    def with_box(self, name: str, T: ArrayLike, size: ArrayLike) -> Arm: ...
    def with_sphere(self, name: str, center: ArrayLike, radius: float) -> Arm: ...
    def without_obstacle(self, name: str) -> Arm: ...
    def check_collision(self, q: ArrayLike) -> Dict[str, Any]: ...
    def plan_joint(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        profile: Literal["trapezoidal", "quintic"] = "trapezoidal",
        rate_hz: float = 100.0,
        check_effort: bool = True,
    ) -> Dict[str, _Float64Array]: ...
    def plan_line(
        self,
        start: ArrayLike,
        T: ArrayLike,
        speed: float = 0.05,
        acceleration: float = 0.1,
        step: float = 0.001,
        tolerance: float = 0.0001,
        check_effort: bool = True,
    ) -> Dict[str, _Float64Array]: ...
    def reachability_map(
        self,
        resolution: float = 0.01,
        pitches: int = 36,
        check_collisions: bool = False,
        bounds: Optional[Tuple[ArrayLike, ArrayLike]] = None,
    ) -> ReachabilityMap: ...
    def reachability_grid(
        self,
        resolution: float = 0.01,
        pitches: int = 36,
        check_collisions: bool = False,
        bounds: Optional[Tuple[ArrayLike, ArrayLike]] = None,
    ) -> Tuple[_Float64Array, Tuple[int, int, int]]: ...
    def reachability_block(
        self,
        origin: ArrayLike,
        resolution: float,
        shape: Tuple[int, int, int],
        pitches: int,
        check_collisions: bool,
        start: Tuple[int, int, int],
        size: Tuple[int, int, int],
    ) -> NDArray[np.float32]: ...
    def ik_batch(
        self, T: ArrayLike, current: Optional[ArrayLike] = None
    ) -> Tuple[_Float64Array, NDArray[np.bool_]]: ...
    def ik_candidates_batch(
        self, T: ArrayLike, current: Optional[ArrayLike] = None
    ) -> Tuple[_Float64Array, NDArray[np.int8]]: ...
    CANDIDATE_STATUSES: ClassVar[Tuple[str, ...]]
    def ik_xyzpr(
        self, xyz: ArrayLike, pitch: float, roll: float, current: Optional[ArrayLike] = None
    ) -> _Float64Array: ...
    def pose_from_xyzpr(
        self, xyz: ArrayLike, pitch: float, roll: float, current: Optional[ArrayLike] = None
    ) -> _Float64Array: ...
    def fk_xyzpr(self, q: ArrayLike) -> Tuple[_Float64Array, float, float]: ...
    def nearest_reachable(self, T: ArrayLike) -> Tuple[_Float64Array, float]: ...
    def ik_nearest(
        self, T: ArrayLike, current: Optional[ArrayLike] = None
    ) -> Tuple[_Float64Array, _Float64Array, float]: ...
    def jacobian(self, q: ArrayLike) -> _Float64Array: ...
    def manipulability(self, q: ArrayLike) -> float: ...
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> _Float64Array: ...
    def gravity_torques(self, q: ArrayLike) -> _Float64Array: ...
    def mass_matrix(self, q: ArrayLike) -> _Float64Array: ...
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> _Float64Array: ...
    def wrench_torques(self, q: ArrayLike, wrench: ArrayLike) -> _Float64Array: ...
    def effort_limits(self) -> _Float64Array: ...
    def with_payload(
        self, mass: float, com: Optional[ArrayLike] = None, inertia: Optional[ArrayLike] = None
    ) -> Arm: ...
    def with_gravity(self, gravity: ArrayLike) -> Arm: ...
    def __eq__(self, value: object, /) -> bool: ...
    __hash__: ClassVar[None]  # type: ignore[assignment]
    def __copy__(self) -> Arm: ...
    def __deepcopy__(self, memo: Any) -> Arm: ...
    def __reduce__(
        self,
    ) -> Tuple[
        Any,
        Tuple[
            str,
            List[Tuple[float, float]],
            Optional[str],
            Optional[Tuple[str, str, List[str], List[Tuple[str, str, str]]]],
            Optional[str],
        ],
    ]: ...

@final
class TrackStatus:
    """What one Tracker tick did."""

    @property
    def state(self) -> _TrackState: ...
    @property
    def exact(self) -> bool: ...
    @property
    def projected_rad(self) -> float: ...
    @property
    def clamped_m(self) -> float: ...
    @property
    def at_limits(self) -> List[int]: ...
    @property
    def rate_limited(self) -> bool: ...
    @property
    def branch_changed(self) -> bool: ...
    @property
    def branch_index(self) -> int: ...
    @property
    def branch(self) -> str: ...
    @property
    def position_error(self) -> float: ...
    @property
    def rotation_error(self) -> float: ...
    @property
    def held(self) -> Optional[str]: ...

@final
class Tracker:
    """A streaming solver for teleoperation: bounded steps towards any target."""

    def __new__(
        cls,
        arm: Arm,
        start: Optional[ArrayLike] = None,
        *,
        max_velocity: Union[float, ArrayLike, None] = None,
        max_acceleration: Union[float, ArrayLike, None] = None,
        max_dt: Optional[float] = None,
        branch_patience: Optional[int] = None,
        switch_distance: Optional[float] = None,
        switch_angle: Optional[float] = None,
        switch_margin: Optional[float] = None,
    ) -> Tracker: ...
    def step(self, target: ArrayLike, dt: float) -> _Float64Array: ...
    def step_position(self, position: ArrayLike, dt: float) -> _Float64Array: ...
    def track(self, targets: ArrayLike, dt: float) -> Tuple[_Float64Array, NDArray[np.int8]]: ...
    STATES: ClassVar[Tuple[str, ...]]
    def reset(self, q: ArrayLike) -> None: ...
    @property
    def command(self) -> _Float64Array: ...
    @property
    def goal(self) -> _Float64Array: ...
    @property
    def status(self) -> TrackStatus: ...
    @property
    def arm(self) -> Arm: ...
    @property
    def max_velocity(self) -> _Float64Array: ...
    @property
    def max_acceleration(self) -> Optional[_Float64Array]: ...
