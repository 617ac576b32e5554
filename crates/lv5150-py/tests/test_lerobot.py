"""lv5150.lerobot.RobotKinematics: LeRobot's interface on the exact IK, on the repository's
Lab-Volt URDF and the SO-101 of ../shared/robots (LeRobot's own arm)."""

from __future__ import annotations

import logging
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lv5150
from lv5150.lerobot import RobotKinematics
from urdf_chain import UrdfChain

ROOT = Path(__file__).resolve().parents[3]
LAB_VOLT = ROOT / "assets" / "lv5150" / "lv5150.urdf"
SO101 = ROOT.parent / "shared" / "robots" / "so101" / "so101.urdf"
SO101_JOINTS = ["shoulder_pan", "shoulder_lift", "elbow_flex", "wrist_flex", "wrist_roll"]

needs_so101 = pytest.mark.skipif(not SO101.exists(), reason="../shared/robots/so101 not present")


@pytest.fixture(scope="module")
def lab() -> RobotKinematics:
    return RobotKinematics(LAB_VOLT, target_frame_name="tool")


@pytest.fixture(scope="module")
def so101() -> RobotKinematics:
    if not SO101.exists():
        pytest.skip("../shared/robots/so101 not present")
    return RobotKinematics(SO101, target_frame_name="gripper_frame_link", joint_names=SO101_JOINTS)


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
    return request.getfixturevalue(request.param)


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


def test_round_trip_is_exact_and_nearest(kin: RobotKinematics) -> None:
    for q in configs_deg(kin, 300, seed=3):
        T = kin.forward_kinematics(q)
        # From the configuration itself: that configuration (the nearest solution).
        np.testing.assert_allclose(kin.inverse_kinematics(q, T), q, atol=1e-6)
        # From home: some exact solution.
        home = np.degrees(kin.arm.home)
        got = kin.inverse_kinematics(home, T)
        np.testing.assert_allclose(kin.forward_kinematics(got), T, atol=1e-9)


def test_gripper_passthrough_and_length(kin: RobotKinematics) -> None:
    q = configs_deg(kin, 1, seed=4)[0]
    T = kin.forward_kinematics(q)
    current = np.concatenate([q + 3.0, [42.5, -7.0]])
    # Values past the arm's joints change nothing in FK and come back unchanged from IK.
    np.testing.assert_array_equal(kin.forward_kinematics(current[:5]), kin.forward_kinematics(current))
    got = kin.inverse_kinematics(current, T)
    assert got.shape == current.shape and got.dtype == np.float64
    assert got[5:].tolist() == [42.5, -7.0]
    np.testing.assert_allclose(got[:5], q, atol=1e-6)
    # A list works too, and exactly five values give five back.
    assert kin.inverse_kinematics(list(q), T.tolist()).shape == (5,)


def test_teleoperation_loop_reaches_every_tick(kin: RobotKinematics) -> None:
    # A smooth path through the joint space (so every pose is reachable), followed tick by
    # tick from the previous answer, as a teleoperation loop does.
    a, b = configs_deg(kin, 2, seed=5)
    q = np.concatenate([a, [10.0]])
    for s in np.linspace(0.0, 1.0, 200):
        T = kin.forward_kinematics(a + s * (b - a))
        q = kin.inverse_kinematics(q, T)
        np.testing.assert_allclose(kin.forward_kinematics(q), T, atol=1e-9)
        assert q[5] == 10.0
    np.testing.assert_allclose(q[:5], b, atol=1e-6)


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
            got = kin.inverse_kinematics(q, wanted)
        reached = kin.forward_kinematics(got)
        np.testing.assert_allclose(reached[:3, 3], wanted[:3, 3], atol=1e-8)
        # The orientation reached is at least as near the target's as the current one.
        def angle_to(R: np.ndarray) -> float:
            return float(np.arccos(np.clip((np.trace(R.T @ wanted[:3, :3]) - 1) / 2, -1, 1)))
        assert angle_to(reached[:3, :3]) <= angle_to(T[:3, :3]) + 1e-9


def test_position_only(kin: RobotKinematics) -> None:
    rng = np.random.default_rng(7)
    for q in configs_deg(kin, 40, seed=8):
        p = kin.forward_kinematics(configs_deg(kin, 1, seed=int(rng.integers(1 << 30)))[0])[:3, 3]
        wanted = np.eye(4)
        wanted[:3, 3] = p
        got = kin.inverse_kinematics(q, wanted, orientation_weight=0.0)
        np.testing.assert_allclose(kin.forward_kinematics(got)[:3, 3], p, atol=1e-8)
    # A position the current pitch and roll reach: they are kept.
    q = configs_deg(kin, 1, seed=9)[0]
    T = kin.forward_kinematics(q)
    wanted = np.eye(4) * 3.0  # the rotation is ignored
    wanted[:3, 3] = T[:3, 3]
    np.testing.assert_allclose(kin.inverse_kinematics(q, wanted, orientation_weight=0), q, atol=1e-6)


def test_out_of_reach_returns_the_closest_and_warns_once(kin: RobotKinematics, caplog) -> None:
    kin = RobotKinematics(kin.urdf_path, kin.target_frame_name, kin.joint_names)  # fresh: not warned yet
    q = configs_deg(kin, 1, seed=10)[0]
    T = kin.forward_kinematics(q)
    far = T.copy()
    start = T[:3, 3]
    far[:3, 3] = start + [3.0, 2.0, 1.0]  # metres away: out of reach
    with caplog.at_level(logging.INFO, logger="lv5150.lerobot"):
        with pytest.warns(RuntimeWarning, match="out of reach"):
            got = kin.inverse_kinematics(np.append(q, 5.0), far)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # once per instance
            again = kin.inverse_kinematics(np.append(q, 5.0), far)
    assert any("out of reach" in r.getMessage() for r in caplog.records)
    np.testing.assert_array_equal(got, again)
    assert got[5] == 5.0
    reached = kin.forward_kinematics(got)[:3, 3]
    # Closer than where it started, on the line towards the target, within the limits.
    assert np.linalg.norm(reached - far[:3, 3]) < np.linalg.norm(start - far[:3, 3]) - 0.01
    direction = (far[:3, 3] - start) / np.linalg.norm(far[:3, 3] - start)
    offset = reached - start
    np.testing.assert_allclose(offset - direction * (offset @ direction), 0.0, atol=1e-6)
    lim = np.degrees(kin.arm.limits)
    assert ((got[:5][kin._columns] >= lim[:, 0] - 1e-9) & (got[:5][kin._columns] <= lim[:, 1] + 1e-9)).all()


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
    shuffled = RobotKinematics(LAB_VOLT, "tool", joint_names=names)
    q = np.array([10.0, 20.0, 30.0, -40.0, 50.0])  # in lab.joint_names order
    q_shuffled = q[[4, 0, 2, 1, 3]]
    np.testing.assert_allclose(shuffled.forward_kinematics(q_shuffled), lab.forward_kinematics(q), atol=1e-15)
    T = lab.forward_kinematics(q)
    np.testing.assert_allclose(shuffled.inverse_kinematics(q_shuffled, T), q_shuffled, atol=1e-6)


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
    with pytest.raises(ValueError, match="no joint"):
        lab.compute_frame_jacobian([0.0] * 5, joint_names=["nope"])
    assert "RobotKinematics(" in repr(lab)


@needs_so101
def test_so101_gripper_column_and_default_names(so101: RobotKinematics) -> None:
    default = RobotKinematics(SO101)
    assert default.joint_names == SO101_JOINTS
    assert default.arm.gripper_joints == ["gripper"]
    with_gripper = RobotKinematics(SO101, joint_names=SO101_JOINTS + ["gripper"])
    q = np.array([5.0, 10.0, 20.0, 30.0, 40.0, 25.0])
    J = with_gripper.compute_frame_jacobian(q)
    assert J.shape == (6, 6) and not J[:, 5].any()
    np.testing.assert_allclose(J[:, :5], so101.compute_frame_jacobian(q[:5]))
    T = so101.forward_kinematics(q)
    np.testing.assert_allclose(with_gripper.forward_kinematics(q), T)
    assert with_gripper.inverse_kinematics(q, T)[5] == 25.0


@settings(max_examples=60)
@given(data=st.data())
def test_property_any_reachable_target_is_reached_exactly(data) -> None:
    kin = RobotKinematics(SO101 if SO101.exists() else LAB_VOLT, "gripper_frame_link" if SO101.exists() else "tool")
    seeds = st.integers(0, 2**31 - 1)
    target_q = configs_deg(kin, 1, seed=data.draw(seeds))[0]
    current = configs_deg(kin, 1, seed=data.draw(seeds))[0]
    T = kin.forward_kinematics(target_q)
    got = kin.inverse_kinematics(np.append(current, 33.0), T)
    np.testing.assert_allclose(kin.forward_kinematics(got), T, atol=1e-9)
    assert got[5] == 33.0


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
