"""Collision-aware IK and motion planning, arrays out, with the core's semantics."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

import lv5150

ASSET = Path(__file__).resolve().parents[3] / "assets" / "lv5150" / "lv5150.urdf"


def down(arm: lv5150.Arm, x: float, y: float, z: float) -> np.ndarray:
    """The tool pose at (x, y, z) metres, gripper pointing down."""
    q = arm.ik_xyzpr([x, y, z], -np.pi / 2, 0.0)
    return arm.fk(q)


@pytest.fixture(scope="module")
def guarded() -> lv5150.Arm:
    return lv5150.Arm.from_urdf(ASSET, collision=True)


def test_collision_model_is_attached_and_checks(guarded: lv5150.Arm) -> None:
    assert guarded.has_collision
    assert not lv5150.Arm.lab_volt_5150().has_collision
    free = guarded.check_collision(guarded.home)
    assert free["colliding"] == [] and free["min_distance"] > 0.0 and free["closest"] is not None
    # Upper arm level, forearm down, gripper down: the gripper goes through the table.
    into_table = np.radians([0.0, 0.0, -90.0, 90.0, 0.0])
    report = guarded.check_collision(into_table)
    assert any(b == "table" for _, b, _ in report["colliding"])
    with pytest.raises(ValueError, match="no collision model"):
        lv5150.Arm.lab_volt_5150().check_collision(into_table)


def test_an_obstacle_blocks_the_solution_and_the_error_names_it(guarded: lv5150.Arm) -> None:
    box = np.eye(4)
    box[:3, 3] = [0.25, 0.0, 0.05]
    blocked = guarded.with_box("crate", box, [0.06, 0.06, 0.1])
    target = down(guarded, 0.25, 0.0, 0.06)
    with pytest.raises(lv5150.CollisionError, match="crate"):
        blocked.ik(target)
    # The check can be turned off per call, and removing the obstacle frees the pose.
    q = blocked.ik(target, check_collisions=False)
    assert np.allclose(blocked.fk(q), target, atol=1e-9)
    assert np.allclose(blocked.without_obstacle("crate").ik(target), q)
    with pytest.raises(ValueError):
        guarded.with_sphere("ball", [np.nan, 0.0, 0.0], 0.1)


def test_a_guarded_arm_pickles_with_its_obstacles(guarded: lv5150.Arm) -> None:
    ball = guarded.with_sphere("ball", [0.2, 0.1, 0.2], 0.05)
    back = pickle.loads(pickle.dumps(ball))
    assert back == ball and back.has_collision
    q = np.radians([10.0, 60.0, -70.0, 40.0, 0.0])
    assert back.check_collision(q) == ball.check_collision(q)


def test_joint_move_arrays() -> None:
    arm = lv5150.Arm.lab_volt_5150()
    goal = np.radians([45.0, 24.0, -128.0, 104.0, 0.0])
    move = arm.plan_joint(arm.home, goal, profile="quintic", rate_hz=50.0)
    n = move["t"].shape[0]
    assert move["q"].shape == (n, 5) and move["qd"].shape == (n, 5) and move["qdd"].shape == (n, 5)
    assert np.array_equal(move["q"][-1], goal)
    assert np.allclose(np.diff(move["t"])[:-1], 0.02)
    assert np.all(np.abs(move["qd"]) <= 0.5 + 1e-9)  # the preset's 0.5 rad/s
    with pytest.raises(ValueError, match="profile"):
        arm.plan_joint(arm.home, goal, profile="cubic")
    with pytest.raises(lv5150.PlanError, match="outside"):
        arm.plan_joint(arm.home, [0.0, 3.0, 0.0, 0.0, 0.0])


def test_line_arrays_follow_the_line() -> None:
    arm = lv5150.Arm.lab_volt_5150()
    start = arm.ik_xyzpr([0.2, -0.1, 0.08], -np.pi / 2, 0.0)
    goal = down(arm, 0.2, 0.1, 0.08)
    line = arm.plan_line(start, goal, step=0.002)
    tool = line["tool"]
    assert tool.shape == (line["t"].shape[0], 3)
    assert np.allclose(tool[:, 0], 0.2) and np.allclose(tool[:, 2], 0.08)
    fk = arm.fk(line["q"])[:, :3, 3]
    assert np.max(np.linalg.norm(fk - tool, axis=1)) < 1e-9
    far = down(arm, 0.2, 0.1, 0.08)
    far[0, 3] = 0.6
    with pytest.raises(lv5150.PlanError, match="sample"):
        arm.plan_line(start, far)


def test_an_obstacle_pose_error_names_the_obstacle_not_a_target(guarded: lv5150.Arm) -> None:
    arm = guarded
    T = np.eye(4)
    T[:3, :3] *= 2.0  # not a rotation
    with pytest.raises(ValueError, match=r'obstacle "crate": T is not a usable pose') as info:
        arm.with_box("crate", T, [0.1, 0.1, 0.1])
    assert not isinstance(info.value, lv5150.IkError)
    assert "target" not in str(info.value)
