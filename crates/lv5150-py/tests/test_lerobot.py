"""lv5150.lerobot.RobotKinematics: LeRobot's interface on the tracker, on the repository's
Lab-Volt URDF and the SO-101 of ../shared/robots (LeRobot's own arm): FK, the streaming
inverse (bounded steps, any target, the gripper passed through), logging of state changes,
the time step, and a loop that uses it as LeRobot's InverseKinematicsEEToJoints does."""

from __future__ import annotations

import logging
import warnings
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lv5150
import lv5150.lerobot
from lv5150.lerobot import RobotKinematics
from urdf_chain import UrdfChain

ROOT = Path(__file__).resolve().parents[3]
LAB_VOLT = ROOT / "assets" / "lv5150" / "lv5150.urdf"
SO101 = ROOT.parent / "shared" / "robots" / "so101" / "so101.urdf"
SO101_JOINTS = ["shoulder_pan", "shoulder_lift", "elbow_flex", "wrist_flex", "wrist_roll"]
FPS = 30.0

needs_so101 = pytest.mark.skipif(not SO101.exists(), reason="../shared/robots/so101 not present")


def make(name: str, **options) -> RobotKinematics:
    """A fresh instance (each has its own tracker) at a fixed time step unless told."""
    options.setdefault("fps", FPS)
    if name == "lab":
        return RobotKinematics(LAB_VOLT, target_frame_name="tool", **options)
    if not SO101.exists():
        pytest.skip("../shared/robots/so101 not present")
    return RobotKinematics(SO101, target_frame_name="gripper_frame_link", joint_names=SO101_JOINTS, **options)


@pytest.fixture
def lab() -> RobotKinematics:
    return make("lab")


@pytest.fixture
def so101() -> RobotKinematics:
    return make("so101")


def configs_deg(kin: RobotKinematics, n: int, seed: int, margin: float = 0.05) -> np.ndarray:
    """Random joint vectors (degrees) inside the limits, in the order of kin.joint_names."""
    lim = kin.arm.limits
    rng = np.random.default_rng(seed)
    q = rng.uniform(lim[:, 0] + margin, lim[:, 1] - margin, size=(n, 5))
    out = np.zeros((n, len(kin.joint_names)))
    out[:, kin._columns] = np.degrees(q)
    return out


def kins():
    return [pytest.param("lab", id="lab-volt"), pytest.param("so101", id="so101", marks=needs_so101)]


@pytest.fixture(params=kins())
def kin(request) -> RobotKinematics:
    return make(request.param)


def step_bound_deg(kin: RobotKinematics) -> np.ndarray:
    """The largest move of each arm joint a call (degrees), in joint-vector order."""
    return np.degrees(kin.tracker.max_velocity) / FPS * (1 + 1e-9) + 1e-9


def settle(kin: RobotKinematics, current: np.ndarray, T: np.ndarray, ticks: int = 1000) -> np.ndarray:
    """Calls with the same target, feeding each command back, until the speed limit stops
    binding; checks every step against it."""
    q = np.asarray(current, dtype=float)
    bound = step_bound_deg(kin)
    for _ in range(ticks):
        nxt = kin.inverse_kinematics(q, T)
        assert (np.abs(nxt[:5][kin._columns] - q[:5][kin._columns]) <= bound).all()
        q = nxt
        if not kin.status.rate_limited:
            return q
    raise AssertionError(f"still rate limited after {ticks} ticks: {kin.status}")


def test_fk_is_the_urdf_chain_product(kin: RobotKinematics) -> None:
    chain = UrdfChain(Path(kin.urdf_path))
    assert chain.joints_to(kin.target_frame_name) == kin.arm.joint_names
    for q in configs_deg(kin, 200, seed=1):
        values = dict(zip(kin.joint_names, np.radians(q)))
        np.testing.assert_allclose(kin.forward_kinematics(q), chain.fk(kin.target_frame_name, values), atol=1e-12)




def test_fk_against_pinocchio(kin: RobotKinematics) -> None:
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(kin.urdf_path)
    data = model.createData()
    frame = model.getFrameId(kin.target_frame_name)
    for q in configs_deg(kin, 100, seed=2):
        values = dict(zip(kin.joint_names, np.radians(q)))
        qp = pin.neutral(model)
        for j in range(1, model.njoints):
            qp[model.joints[j].idx_q] = values.get(model.names[j], 0.0)
        pin.framesForwardKinematics(model, data, qp)
        np.testing.assert_allclose(kin.forward_kinematics(q), data.oMf[frame].homogeneous, atol=1e-12)




def test_jacobian_matches_finite_differences(kin: RobotKinematics) -> None:
    for q in configs_deg(kin, 20, seed=11):
        J = kin.compute_frame_jacobian(np.append(q, 1.0))
        assert J.shape == (6, len(kin.joint_names))
        T0 = kin.forward_kinematics(q)
        h = 1e-6
        for k in range(5):
            dq = q.copy()
            dq[k] += np.degrees(h)
            T1 = kin.forward_kinematics(dq)
            np.testing.assert_allclose(J[:3, k], (T1[:3, 3] - T0[:3, 3]) / h, atol=1e-5)
            W = (T1[:3, :3] @ T0[:3, :3].T - np.eye(3)) / h  # world-aligned angular velocity
            np.testing.assert_allclose(J[3:, k], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-5)
    names = kin.joint_names[::-1]
    J2 = kin.compute_frame_jacobian(q, joint_names=names)
    np.testing.assert_allclose(J2, kin.compute_frame_jacobian(q)[:, ::-1])




def test_joint_names_order(lab: RobotKinematics) -> None:
    names = ["wrist_roll", "waist", "elbow", "shoulder", "wrist_pitch"]
    shuffled = RobotKinematics(LAB_VOLT, "tool", joint_names=names, fps=FPS)
    q = np.array([10.0, 20.0, 30.0, -40.0, 50.0])  # in lab.joint_names order
    q_shuffled = q[[4, 0, 2, 1, 3]]
    np.testing.assert_allclose(shuffled.forward_kinematics(q_shuffled), lab.forward_kinematics(q), atol=1e-15)
    T = lab.forward_kinematics(q)
    np.testing.assert_allclose(shuffled.inverse_kinematics(q_shuffled, T), q_shuffled, atol=1e-6)




@needs_so101
def test_so101_gripper_column_and_default_names(so101: RobotKinematics) -> None:
    default = RobotKinematics(SO101, fps=FPS)
    assert default.joint_names == SO101_JOINTS
    assert default.arm.gripper_joints == ["gripper"]
    with_gripper = RobotKinematics(SO101, joint_names=SO101_JOINTS + ["gripper"], fps=FPS)
    q = np.array([5.0, 10.0, 20.0, 30.0, 40.0, 25.0])
    J = with_gripper.compute_frame_jacobian(q)
    assert J.shape == (6, 6) and not J[:, 5].any()
    np.testing.assert_allclose(J[:, :5], so101.compute_frame_jacobian(q[:5]))
    T = so101.forward_kinematics(q)
    np.testing.assert_allclose(with_gripper.forward_kinematics(q), T)
    assert with_gripper.inverse_kinematics(q, T)[5] == 25.0




def test_inputs_float32_strided_and_lists(lab: RobotKinematics) -> None:
    q = np.array([10.0, 70.0, -60.0, -30.0, 5.0, 12.0])
    T = lab.forward_kinematics(q)
    wide = np.zeros(12)
    wide[::2] = q  # a strided view
    np.testing.assert_array_equal(lab.forward_kinematics(wide[::2]), T)
    np.testing.assert_allclose(lab.forward_kinematics(q.astype(np.float32)), T, atol=1e-6)
    got = lab.inverse_kinematics(wide[::2].tolist(), T.astype(np.float32))
    np.testing.assert_allclose(got, q, atol=1e-4)




@needs_so101
def test_jacobian_of_another_frame(so101: RobotKinematics) -> None:
    q = np.array([5.0, 10.0, 20.0, 30.0, 40.0])
    J = so101.compute_frame_jacobian(q, frame_name="gripper_link")
    other = lv5150.Arm.from_urdf(SO101, tool_link="gripper_link")
    np.testing.assert_allclose(J, other.jacobian(np.radians(q)), atol=1e-12)
    assert not np.allclose(J, so101.compute_frame_jacobian(q))  # the tool frame is elsewhere
    with pytest.raises(lv5150.ModelError):
        so101.compute_frame_jacobian(q, frame_name="upper_arm_link")  # before the fifth joint


# Core tracker issues (commit 9a42bdb) these tests meet; strict where the cases are fixed, so
# that they fail the day the core is fixed:
# - SO101_CLAMP: on the SO-101 (a refined file), a reachable pose FK(q) with the tracker reseeded
#   at q reads "clamped by 0.1 mm" (the family model's workspace, 0.35 mm from the file's) or
#   "at_limit" and moves away from q, up to the full speed limit;
# - THRESHOLDS: a branch at a joint limit that misses a reachable target by less than
#   switch_distance (5 cm) and switch_angle (20 degrees) counts as serving it: the command
#   stops there, not exact, although another branch reaches the target exactly;
# - SO101_POSITION: Tracker.step_position on the SO-101 holds every tick ("no configuration
#   for this target") for reachable positions.
SO101_CLAMP = "core tracker: reachable SO-101 poses read as clamped (issue 24)"
THRESHOLDS = "core tracker: at a limit, a miss under switch_distance/switch_angle never changes branch (issue 24)"
SO101_POSITION = "core tracker: step_position on the SO-101 holds, 'no configuration' (issue 24)"


def kins_xfail(**reasons: str):
    """kins(), with strict xfail marks on the arms named."""
    out = []
    for name, mark_id in (("lab", "lab-volt"), ("so101", "so101")):
        marks = [needs_so101] if name == "so101" else []
        if name in reasons:
            marks.append(pytest.mark.xfail(strict=True, reason=reasons[name]))
        out.append(pytest.param(name, id=mark_id, marks=marks))
    return out


@pytest.mark.parametrize("name", kins_xfail())
def test_reachable_pose_from_its_own_joints_is_those_joints(name: str) -> None:
    kin = make(name)
    for q in configs_deg(kin, 100, seed=3):
        T = kin.forward_kinematics(q)
        kin.reset(q)  # (consecutive configurations may be within resync_deg of each other)
        np.testing.assert_allclose(kin.inverse_kinematics(q, T), q, atol=1e-6)
        assert kin.status.state == "exact" and not kin.status.rate_limited


@pytest.mark.parametrize("name", kins_xfail())
def test_far_reachable_pose_is_reached_within_the_speed_limit(name: str) -> None:
    kin = make(name)
    home = np.degrees(kin.arm.home)
    for q in configs_deg(kin, 10, seed=4):
        T = kin.forward_kinematics(q)
        got = settle(kin, home, T)
        np.testing.assert_allclose(kin.forward_kinematics(got), T, atol=1e-10)
        assert kin.status.state == "exact"


def test_gripper_passthrough_and_length(kin: RobotKinematics) -> None:
    q = configs_deg(kin, 1, seed=4)[0]
    T = kin.forward_kinematics(q)
    current = np.concatenate([q + 0.3, [42.5, -7.0]])
    # Values past the arm's joints change nothing in FK and come back unchanged from IK.
    np.testing.assert_array_equal(kin.forward_kinematics(current[:5]), kin.forward_kinematics(current))
    got = kin.inverse_kinematics(current, T)
    assert got.shape == current.shape and got.dtype == np.float64
    assert got[5:].tolist() == [42.5, -7.0]
    got = settle(kin, got, T)
    np.testing.assert_allclose(got[:5], q, atol=1e-6)
    assert got[5:].tolist() == [42.5, -7.0]
    # A list works too, and exactly five values give five back.
    assert kin.inverse_kinematics(list(q), T.tolist()).shape == (5,)


def test_teleoperation_loop_is_exact_where_the_speed_allows(kin: RobotKinematics) -> None:
    # A smooth path through the joint space (so every pose is reachable), followed tick by
    # tick from the previous answer, as a teleoperation loop does: every tick within the
    # speed limit, "exact" meaning exact, most ticks exact, the end reached.
    a, b = configs_deg(kin, 2, seed=5)
    q = np.concatenate([a, [10.0]])
    exact = 0
    bound = step_bound_deg(kin)
    path = np.linspace(0.0, 1.0, 400)
    for s in path:
        T = kin.forward_kinematics(a + s * (b - a))
        nxt = kin.inverse_kinematics(q, T)
        assert (np.abs(nxt[:5] - q[:5]) <= bound).all() and nxt[5] == 10.0
        q = nxt
        if kin.status.state == "exact" and not kin.status.rate_limited:
            exact += 1
            np.testing.assert_allclose(kin.forward_kinematics(q), T, atol=1e-10)
    q = settle(kin, q, kin.forward_kinematics(b))
    np.testing.assert_allclose(kin.forward_kinematics(q), kin.forward_kinematics(b), atol=1e-10)
    assert exact >= 0.5 * len(path), exact  # the rest: branch changes, THRESHOLDS, SO101_CLAMP


@pytest.mark.parametrize("angle", [0.01, 0.3])
def test_unreachable_orientation_keeps_the_position(kin: RobotKinematics, angle: float) -> None:
    c, s = np.cos(angle), np.sin(angle)
    tilt = np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])
    for q in configs_deg(kin, 20, seed=6):
        T = kin.forward_kinematics(q)
        wanted = T.copy()
        wanted[:3, :3] = tilt @ T[:3, :3]  # tilted about world x: out of the arm's plane
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = settle(kin, q, wanted)
        if kin.status.state != "projected":
            continue  # a limit or the workspace got in the way on this branch
        reached = kin.forward_kinematics(got)
        np.testing.assert_allclose(reached[:3, 3], wanted[:3, 3], atol=1e-8)
        assert kin.status.projected_rad > 0.0

        def angle_to(R: np.ndarray) -> float:
            return float(np.arccos(np.clip((np.trace(R.T @ wanted[:3, :3]) - 1) / 2, -1, 1)))

        assert angle_to(reached[:3, :3]) <= angle_to(T[:3, :3]) + 1e-9


def test_position_only(kin: RobotKinematics) -> None:
    rng = np.random.default_rng(7)
    for q in configs_deg(kin, 20, seed=8):
        p = kin.forward_kinematics(configs_deg(kin, 1, seed=int(rng.integers(1 << 30)))[0])[:3, 3]
        wanted = np.eye(4)
        wanted[:3, 3] = p
        got = q
        for _ in range(1000):
            got = kin.inverse_kinematics(got, wanted, orientation_weight=0.0)
            if not kin.status.rate_limited:
                break
        if kin.status.state == "exact":
            np.testing.assert_allclose(kin.forward_kinematics(got)[:3, 3], p, atol=1e-8)
    # A position the current pitch and roll reach: they are kept.
    q = configs_deg(kin, 1, seed=9)[0]
    T = kin.forward_kinematics(q)
    wanted = np.eye(4) * 3.0  # the rotation is ignored
    wanted[:3, 3] = T[:3, 3]
    np.testing.assert_allclose(kin.inverse_kinematics(q, wanted, orientation_weight=0), q, atol=1e-6)


def test_out_of_reach_never_raises_and_logs_once(kin: RobotKinematics, caplog) -> None:
    q = configs_deg(kin, 1, seed=10)[0]
    T = kin.forward_kinematics(q)
    far = T.copy()
    start = T[:3, 3]
    far[:3, 3] = start + [3.0, 2.0, 1.0]  # metres away: out of reach
    current = np.append(q, 5.0)
    with caplog.at_level(logging.INFO, logger="lv5150.lerobot"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no warnings, ever (LeRobot prints them)
            for _ in range(100):
                current = kin.inverse_kinematics(current, far)
    out_of_reach = [r for r in caplog.records if "out of reach" in r.getMessage()]
    assert 1 <= len(out_of_reach) <= 3, [r.getMessage() for r in caplog.records]
    assert len(caplog.records) <= 6  # not one a tick
    assert "clamped by" in out_of_reach[0].getMessage()
    assert kin.status.state in ("clamped", "at_limit") and kin.status.clamped_m > 1.0
    assert current[5] == 5.0
    reached = kin.forward_kinematics(current)[:3, 3]
    assert np.linalg.norm(reached - far[:3, 3]) < np.linalg.norm(start - far[:3, 3]) - 0.01
    lim = np.degrees(kin.arm.limits)
    arm_q = current[:5][kin._columns]
    assert ((arm_q >= lim[:, 0] - 1e-9) & (arm_q <= lim[:, 1] + 1e-9)).all()


def test_logs_state_changes_not_ticks(kin: RobotKinematics, caplog) -> None:
    """In and out of reach every 30 ticks for 600 ticks: about one record per change."""
    q = configs_deg(kin, 1, seed=12)[0]
    T = kin.forward_kinematics(q)
    far = T.copy()
    far[:3, 3] *= 5.0
    current = q
    with caplog.at_level(logging.INFO, logger="lv5150.lerobot"):
        for k in range(600):
            current = kin.inverse_kinematics(current, far if (k // 30) % 2 else T)
    changes = 600 // 30 - 1
    assert changes <= len(caplog.records) <= 3 * changes, [r.getMessage() for r in caplog.records]


def test_nan_target_holds_and_complex_is_refused(kin: RobotKinematics, caplog) -> None:
    q = configs_deg(kin, 1, seed=13)[0]
    T = kin.forward_kinematics(q)
    kin.inverse_kinematics(q, T)
    bad = T.copy()
    bad[0, 3] = np.nan
    with caplog.at_level(logging.WARNING, logger="lv5150.lerobot"):
        for _ in range(10):
            got = kin.inverse_kinematics(q, bad)
    np.testing.assert_allclose(got, q, atol=1e-6)
    assert kin.status.state == "held" and "invalid target" in kin.status.held
    assert len([r for r in caplog.records if r.levelno == logging.WARNING]) == 1
    with pytest.raises(TypeError, match="real"):
        kin.inverse_kinematics(q, T.astype(complex))
    with pytest.raises(TypeError, match="real"):
        kin.inverse_kinematics(q.astype(complex), T)
    with pytest.raises(TypeError, match="real"):
        kin.forward_kinematics(q.astype(complex))


def test_current_joint_pos_reseeds_only_on_a_jump(lab: RobotKinematics, caplog) -> None:
    q = np.array([10.0, 70.0, -60.0, -30.0, 5.0])
    T = lab.forward_kinematics(q)
    lab.inverse_kinematics(q, T)
    # A lagging servo: the measured joints a few degrees behind the command: ignored.
    lagging = q - 4.0
    np.testing.assert_allclose(lab.inverse_kinematics(lagging, T), q, atol=1e-9)
    # A jump of more than resync_deg: the tracker restarts from there (bounded from there).
    moved = q + [0.0, 40.0, 0.0, 0.0, 0.0]
    with caplog.at_level(logging.INFO, logger="lv5150.lerobot"):
        got = lab.inverse_kinematics(moved, T)
    assert any("jumped" in r.getMessage() for r in caplog.records)
    assert (np.abs(got - moved) <= step_bound_deg(lab)).all()
    # NaN readings are no jump; reset() reseeds by hand.
    lab.inverse_kinematics(np.full(5, np.nan), T)
    lab.reset(q)
    np.testing.assert_allclose(np.degrees(lab.tracker.command), q)
    fresh = make("lab")
    with pytest.raises(ValueError):
        fresh.inverse_kinematics(np.full(5, np.nan), T)


def test_time_step_fixed_or_measured(monkeypatch) -> None:
    clock = [100.0]
    monkeypatch.setattr(lv5150.lerobot.time, "perf_counter", lambda: clock[0])
    kin = make("lab", fps=None, max_velocity=1.0)
    assert kin.dt is None
    q = np.array([0.0, 90.0, -90.0, 0.0, 0.0])
    goal = kin.forward_kinematics([40.0, 60.0, -50.0, 20.0, 30.0])
    moves = []
    for elapsed in (None, 0.01, 0.0, 5.0):  # first call, 10 ms, the same instant, a stall
        if elapsed is not None:
            clock[0] += elapsed
        nxt = kin.inverse_kinematics(q, goal)
        moves.append(float(np.abs(nxt - q).max()))
        q = nxt
    expected = np.degrees([1 / 30, 0.01, 1e-3, 0.1])  # 1 rad/s times the clamped step
    np.testing.assert_allclose(moves, expected, rtol=1e-9)
    fixed = make("lab", dt=0.02, fps=None, max_velocity=1.0)
    assert fixed.dt == 0.02
    nxt = fixed.inverse_kinematics([0.0, 90.0, -90.0, 0.0, 0.0], goal)
    assert float(np.abs(nxt - [0.0, 90.0, -90.0, 0.0, 0.0]).max()) == pytest.approx(np.degrees(0.02))
    with pytest.raises(ValueError, match="not both"):
        make("lab", dt=0.02)
    with pytest.raises(ValueError, match="fps"):
        make("lab", fps=0.0)
    with pytest.raises(ValueError, match="dt"):
        make("lab", fps=None, dt=float("nan"))
    with pytest.raises(ValueError, match="resync_deg"):
        make("lab", resync_deg=-1.0)


def rotvec_matrix(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: the rotation of a rotation vector (rad)."""
    angle = float(np.linalg.norm(w))
    if angle < 1e-12:
        return np.eye(3)
    k = w / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def matrix_rotvec(R: np.ndarray) -> np.ndarray:
    angle = float(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))
    if angle < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w / (2 * np.sin(angle)) * angle


class IkProcessorLike:
    """What LeRobot's InverseKinematicsEEToJoints step does with the kinematics, written from
    its documented behaviour: it pops ee.x, ee.y, ee.z, ee.wx, ee.wy, ee.wz (a rotation
    vector) and ee.gripper_pos from the action, reads the joints from the observation's
    ``<motor>.pos`` values (in their order, the gripper's included), calls
    ``inverse_kinematics(q_curr, t_des, orientation_weight=...)`` with those joints
    (``initial_guess_current_joints=True``) or with its previous answer, and writes
    ``<motor>.pos`` back, the gripper's from ee.gripper_pos."""

    def __init__(self, kinematics: RobotKinematics, motor_names: List[str], initial_guess_current_joints: bool = True,
                 orientation_weight: float = 0.01) -> None:
        self.kinematics = kinematics
        self.motor_names = motor_names
        self.initial_guess_current_joints = initial_guess_current_joints
        self.orientation_weight = orientation_weight
        self.q_curr: Optional[np.ndarray] = None

    def __call__(self, action: Dict[str, float], observation: Dict[str, float]) -> Dict[str, float]:
        action = dict(action)
        x, y, z = action.pop("ee.x"), action.pop("ee.y"), action.pop("ee.z")
        w = np.array([action.pop("ee.wx"), action.pop("ee.wy"), action.pop("ee.wz")])
        gripper_pos = action.pop("ee.gripper_pos")
        q_raw = np.array([float(v) for k, v in observation.items() if k.endswith(".pos")], dtype=float)
        if self.initial_guess_current_joints or self.q_curr is None:
            self.q_curr = q_raw
        t_des = np.eye(4)
        t_des[:3, :3] = rotvec_matrix(w)
        t_des[:3, 3] = [x, y, z]
        q_target = self.kinematics.inverse_kinematics(self.q_curr, t_des, orientation_weight=self.orientation_weight)
        self.q_curr = q_target
        for i, name in enumerate(self.motor_names):
            action[f"{name}.pos"] = float(gripper_pos) if name == "gripper" else float(q_target[i])
        return action


@needs_so101
@pytest.mark.parametrize("initial_guess_current_joints", [True, False])
@pytest.mark.parametrize("lag", [0.0, 0.1])
@pytest.mark.parametrize(
    "orientation_weight",
    [0.01, 0.0],
)
def test_as_lerobots_inverse_kinematics_processor_uses_it(
    initial_guess_current_joints: bool, lag: float, orientation_weight: float, caplog
) -> None:
    """A 60 Hz phone-like loop through the processor's calls on the SO-101, with the motor
    names LeRobot gives (the gripper's included), a servo that follows the command perfectly
    or with a first-order lag: no exception, every command within the speed limit of the last,
    the gripper from the action, the tool on reachable targets once the stream slows down."""
    motors = SO101_JOINTS + ["gripper"]
    kin = RobotKinematics(SO101, target_frame_name="gripper_frame_link", joint_names=motors, fps=60)
    step = IkProcessorLike(kin, motors, initial_guess_current_joints, orientation_weight)
    fps = 60.0
    rng = np.random.default_rng(21)
    servo = np.array([0.0, -30.0, 40.0, 60.0, 0.0, 20.0])
    home_pose = kin.forward_kinematics(servo)
    commands = []
    alpha = 1.0 if lag == 0.0 else 1.0 - np.exp(-1.0 / (fps * lag))
    with caplog.at_level(logging.INFO, logger="lv5150.lerobot"):
        for k in range(1200):
            t = k / fps
            p = home_pose[:3, 3] + 0.25 * np.array([np.sin(0.7 * t), 0.6 * np.sin(1.1 * t), 0.5 * np.sin(0.5 * t)])
            R = rotvec_matrix(0.6 * np.array([np.sin(0.3 * t), np.cos(0.4 * t), 0.5 * np.sin(0.2 * t)])) @ home_pose[:3, :3]
            if k % 97 == 0:
                p = p + rng.uniform(-0.2, 0.2, 3)  # a one-tick glitch
            w = matrix_rotvec(R)
            action = {"ee.x": p[0], "ee.y": p[1], "ee.z": p[2], "ee.wx": w[0], "ee.wy": w[1], "ee.wz": w[2],
                      "ee.gripper_pos": 30.0 + 10 * np.sin(t)}
            observation = {f"{m}.pos": float(v) for m, v in zip(motors, servo)}
            out = step(action, observation)
            command = np.array([out[f"{m}.pos"] for m in motors])
            assert out["gripper.pos"] == pytest.approx(30.0 + 10 * np.sin(t))
            commands.append(command)
            servo = servo + alpha * (command - servo)
    commands = np.array(commands)
    steps = np.abs(np.diff(commands[:, :5], axis=0)).max(axis=0)
    bound = np.degrees(kin.tracker.max_velocity) / fps * (1 + 1e-9)
    assert (steps <= bound).all(), steps
    assert np.isfinite(commands).all()
    # Logging: state changes only, far fewer records than ticks.
    assert len(caplog.records) < 200
    # A reachable, still target: the tool gets there exactly.
    q_goal = np.array([10.0, -20.0, 30.0, 40.0, 50.0, 0.0])
    T = kin.forward_kinematics(q_goal)
    w = matrix_rotvec(T[:3, :3])
    for _ in range(200):
        action = {"ee.x": T[0, 3], "ee.y": T[1, 3], "ee.z": T[2, 3], "ee.wx": w[0], "ee.wy": w[1], "ee.wz": w[2],
                  "ee.gripper_pos": 0.0}
        out = step(action, {f"{m}.pos": float(v) for m, v in zip(motors, servo)})
        command = np.array([out[f"{m}.pos"] for m in motors])
        servo = servo + alpha * (command - servo)
    reached = kin.forward_kinematics(command)
    if orientation_weight:
        np.testing.assert_allclose(reached, T, atol=1e-9)
    else:
        np.testing.assert_allclose(reached[:3, 3], T[:3, 3], atol=1e-9)


@pytest.mark.xfail(strict=False, reason=f"{THRESHOLDS}; {SO101_CLAMP}")
@settings(max_examples=40)
@given(data=st.data())
def test_property_any_reachable_target_is_reached_exactly(data) -> None:
    kin = make("so101" if SO101.exists() else "lab", max_velocity=3.0)
    seeds = st.integers(0, 2**31 - 1)
    target_q = configs_deg(kin, 1, seed=data.draw(seeds))[0]
    current = configs_deg(kin, 1, seed=data.draw(seeds))[0]
    T = kin.forward_kinematics(target_q)
    got = settle(kin, np.append(current, 33.0), T)
    np.testing.assert_allclose(kin.forward_kinematics(got), T, atol=1e-10)
    assert got[5] == 33.0


def test_errors(lab: RobotKinematics) -> None:
    with pytest.raises(ValueError, match=r"shape \(5,\) or longer"):
        lab.forward_kinematics([0.0, 1.0])
    with pytest.raises(ValueError, match=r"shape \(4, 4\)"):
        lab.inverse_kinematics([0.0] * 5, np.eye(3))
    with pytest.raises(ValueError, match="finite"):
        lab.forward_kinematics([0.0, np.nan, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="missing"):
        RobotKinematics(LAB_VOLT, "tool", joint_names=["waist"])
    with pytest.raises(ValueError, match="repeats"):
        RobotKinematics(LAB_VOLT, "tool", joint_names=lab.joint_names + ["waist"])
    with pytest.raises(ValueError, match="does not drive"):
        RobotKinematics(LAB_VOLT, "tool", joint_names=lab.joint_names + ["nope"])
    with pytest.raises(lv5150.ModelError):
        RobotKinematics(LAB_VOLT, "no_such_link")
    with pytest.raises(lv5150.ModelError):
        RobotKinematics(LAB_VOLT, "tool", max_velocity=0.0)
    with pytest.raises(ValueError, match="no joint"):
        lab.compute_frame_jacobian([0.0] * 5, joint_names=["nope"])
    assert "RobotKinematics(" in repr(lab)
    assert lab.status is None
