"""Dynamics: the arm's torques against Pinocchio on the shared robots, the identities between
inverse dynamics, the mass matrix and forward dynamics, batches, payloads and planned moves."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, Tuple

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import lv5150

ROBOTS = Path(__file__).resolve().parents[3] / ".." / "shared" / "robots"
FILES = ["wx250/wx250.urdf", "so101/so101.urdf", "youbot_arm/youbot_arm.urdf"]
G = 9.80665  # the core's default gravity magnitude (m/s^2)


def shared(rel: str) -> Path:
    path = ROBOTS / rel
    if not path.is_file():
        pytest.skip(f"no ../shared/robots/{rel} beside the checkout")
    return path


_PIN: Dict[str, Tuple[object, object, list]] = {}


def pinocchio_model(rel: str):
    """Pinocchio's model of the file with every joint but the arm's five locked at zero, its
    data, and the q index of each arm joint."""
    pin = pytest.importorskip("pinocchio")
    if rel not in _PIN:
        arm = lv5150.Arm.from_urdf(shared(rel))
        full = pin.buildModelFromUrdf(str(shared(rel)))
        names = list(arm.joint_names)
        lock = [i for i in range(1, full.njoints) if full.names[i] not in names]
        model = pin.buildReducedModel(full, lock, pin.neutral(full))
        model.gravity.linear = np.array([0.0, 0.0, -G])
        index = [model.joints[model.getJointId(n)].idx_q for n in names]
        assert all(model.joints[model.getJointId(n)].nq == 1 for n in names)
        assert model.nq == 5
        _PIN[rel] = (model, model.createData(), index)
    return _PIN[rel]


def to_pin(index: list, x: np.ndarray) -> np.ndarray:
    out = np.zeros(5)
    out[index] = x
    return out


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


@pytest.mark.parametrize("rel", FILES)
def test_torques_gravity_and_mass_matrix_match_pinocchio(rel: str) -> None:
    pin = pytest.importorskip("pinocchio")
    arm = lv5150.Arm.from_urdf(shared(rel))
    model, data, index = pinocchio_model(rel)
    rng = np.random.default_rng(18)
    for _ in range(200):
        q, qd, qdd = rng.uniform(-2.5, 2.5, size=(3, 5))
        pq, pqd, pqdd = (to_pin(index, x) for x in (q, qd, qdd))
        tau = pin.rnea(model, data, pq, pqd, pqdd)[index]
        assert rel_err(arm.inverse_dynamics(q, qd, qdd), tau) < 1e-9
        g = pin.computeGeneralizedGravity(model, data, pq)[index]
        assert rel_err(arm.gravity_torques(q), g) < 1e-9
        m = pin.crba(model, data, pq)
        m = np.triu(m) + np.triu(m, 1).T
        m = m[np.ix_(index, index)]
        assert rel_err(arm.mass_matrix(q), m) < 1e-9
        acc = pin.aba(model, data, pq, pqd, to_pin(index, tau))[index]
        assert rel_err(arm.forward_dynamics(q, qd, tau), acc) < 1e-7


@pytest.mark.parametrize("rel", FILES)
def test_a_payload_matches_pinocchio_with_the_same_body_at_the_tool(rel: str) -> None:
    pin = pytest.importorskip("pinocchio")
    arm = lv5150.Arm.from_urdf(shared(rel))
    model, _, index = pinocchio_model(rel)
    model = model.copy()
    # The payload in the last joint's frame: its pose from lv5150's chain at q = 0 is
    # Pinocchio's placement of the tool, found by matching FK at q = 0.
    q0 = np.zeros(5)
    tool = arm.fk(q0)
    data = model.createData()
    last = model.getJointId(arm.joint_names[4])
    pin.forwardKinematics(model, data, to_pin(index, q0))
    joint_from_tool = data.oMi[last].inverse() * pin.SE3(tool[:3, :3], tool[:3, 3])
    com = np.array([0.01, -0.02, 0.03])
    inertia = np.diag([1e-3, 2e-3, 2.5e-3])
    mass = 0.3
    payload = pin.Inertia(mass, com, inertia)
    model.appendBodyToJoint(last, payload, joint_from_tool)
    data = model.createData()
    heavy = arm.with_payload(mass, com, inertia)
    rng = np.random.default_rng(5)
    for _ in range(50):
        q, qd, qdd = rng.uniform(-2.0, 2.0, size=(3, 5))
        tau = pin.rnea(model, data, *(to_pin(index, x) for x in (q, qd, qdd)))[index]
        assert rel_err(heavy.inverse_dynamics(q, qd, qdd), tau) < 1e-9


def test_batches_are_rows_of_single_calls(arm: lv5150.Arm) -> None:
    rng = np.random.default_rng(1)
    q, qd, qdd = rng.uniform(-2, 2, size=(3, 40, 5))
    tau = arm.inverse_dynamics(q, qd, qdd)
    assert tau.shape == (40, 5)
    m = arm.mass_matrix(q)
    assert m.shape == (40, 5, 5)
    for i in range(0, 40, 7):
        np.testing.assert_array_equal(tau[i], arm.inverse_dynamics(q[i], qd[i], qdd[i]))
        np.testing.assert_array_equal(m[i], arm.mass_matrix(q[i]))
        np.testing.assert_array_equal(arm.gravity_torques(q)[i], arm.gravity_torques(q[i]))
    # A (5,) argument is used for every row.
    still = arm.inverse_dynamics(q, np.zeros(5), np.zeros(5))
    np.testing.assert_allclose(still, arm.gravity_torques(q), rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="rows"):
        arm.inverse_dynamics(q, qd[:3], qdd)
    with pytest.raises(ValueError, match="shape"):
        arm.gravity_torques(np.zeros(4))
    with pytest.raises(ValueError, match="finite"):
        arm.gravity_torques([0, 0, np.nan, 0, 0])


finite = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=100)
@given(arrays(np.float64, (3, 5), elements=finite))
def test_the_identities_hold(x: np.ndarray) -> None:
    arm = lv5150.Arm.lab_volt_5150()
    q, qd, qdd = x
    m = arm.mass_matrix(q)
    assert np.array_equal(m, m.T)
    assert np.linalg.eigvalsh(m).min() > 0
    tau = arm.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(arm.inverse_dynamics(q, np.zeros(5), np.zeros(5)), arm.gravity_torques(q), atol=1e-12)
    bias = arm.inverse_dynamics(q, qd, np.zeros(5))
    np.testing.assert_allclose(m @ qdd + bias, tau, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(arm.forward_dynamics(q, qd, tau), qdd, rtol=1e-7, atol=1e-7)


def test_a_point_payload_adds_its_weight_through_the_jacobian(arm: lv5150.Arm) -> None:
    q = np.radians([20.0, 60.0, -50.0, 30.0, 10.0])
    heavy = arm.with_payload(0.5)
    extra = heavy.gravity_torques(q) - arm.gravity_torques(q)
    # The joints hold m g up: the torques of pushing up on the world with m g.
    expected = -arm.wrench_torques(q, np.array([0.0, 0.0, -0.5 * G, 0.0, 0.0, 0.0]))
    np.testing.assert_allclose(extra, expected, rtol=1e-12, atol=1e-12)
    with pytest.raises(lv5150.ModelError, match="payload"):
        arm.with_payload(-1.0)
    with pytest.raises(ValueError, match="shape"):
        arm.with_payload(1.0, inertia=np.eye(2))


def test_planned_moves_carry_their_torques(arm: lv5150.Arm) -> None:
    goal = np.radians([45.0, 24.0, -128.0, 104.0, 0.0])
    move = arm.plan_joint(arm.home, goal, "quintic", 50.0)
    assert move["tau"].shape == move["q"].shape
    i = len(move["t"]) // 3
    np.testing.assert_array_equal(
        move["tau"][i], arm.inverse_dynamics(move["q"][i], move["qd"][i], move["qdd"][i])
    )


def test_an_arm_without_masses_says_how_to_get_them() -> None:
    dh = lv5150.Arm.from_dh(0.2554, 0.19025, 0.19025, 0.115)
    with pytest.raises(ValueError, match="no dynamics model"):
        dh.gravity_torques(np.zeros(5))
    # A payload alone is a model.
    g = dh.with_payload(1.0).gravity_torques(np.radians([0.0, 0.0, 0.0, 0.0, 0.0]))
    assert abs(g[1]) > 1.0


@pytest.mark.parametrize("rel", FILES)
def test_effort_limits_are_the_files(rel: str) -> None:
    arm = lv5150.Arm.from_urdf(shared(rel))
    limits = arm.effort_limits()
    assert limits.shape == (5,) and np.all(limits > 0) and np.all(np.isfinite(limits))


def test_gravity_can_point_anywhere(arm: lv5150.Arm) -> None:
    q = np.radians([20.0, 50.0, -40.0, 30.0, 0.0])
    ceiling = arm.with_gravity([0.0, 0.0, G])
    np.testing.assert_allclose(ceiling.gravity_torques(q), -arm.gravity_torques(q), atol=1e-12)
    wall = arm.with_gravity([-G, 0.0, 0.0])
    assert abs(wall.gravity_torques(q)[0]) > 0.1 and abs(arm.gravity_torques(q)[0]) < 1e-12
    with pytest.raises(lv5150.ModelError, match="gravity"):
        arm.with_gravity([np.inf, 0.0, 0.0])


def test_a_move_over_an_effort_limit_is_refused_or_warned() -> None:
    import warnings

    arm = lv5150.Arm.lab_volt_5150().with_payload(1.0)
    # The preset's estimate has no effort limits: a limit comes from a URDF. The wx250's
    # servos cannot hold a heavy payload at arm's length.
    import pathlib

    path = pathlib.Path(__file__).resolve().parents[3] / "../shared/robots/wx250/wx250.urdf"
    if not path.exists():
        pytest.skip("no ../shared/robots beside the checkout")
    wx = lv5150.Arm.from_urdf(str(path)).with_payload(20.0)
    start = wx.home
    goal = wx.home + np.array([0.0, 0.6, -0.6, 0.0, 0.0])
    with pytest.raises(lv5150.PlanError, match="effort limit"):
        wx.plan_joint(start, goal)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plan = wx.plan_joint(start, goal, check_effort=False)
    assert any("effort limit" in str(w.message) for w in caught)
    assert plan["tau"].shape == plan["q"].shape
    assert arm.plan_joint(arm.home, arm.home + 0.1)["tau"].shape[1] == 5


def test_a_batch_too_large_to_hold_is_a_memory_error(arm: lv5150.Arm) -> None:
    # Issue 25, item 8: 10^9 rows (a broadcast view, no memory of its own) aborted the
    # process on a failed allocation.
    rows = np.broadcast_to(np.zeros(5), (10**9, 5))
    with pytest.raises(MemoryError):
        arm.gravity_torques(rows)
    with pytest.raises(MemoryError):
        arm.mass_matrix(rows)


def test_velocities_that_overflow_the_torques_are_a_model_error() -> None:
    arm = lv5150.Arm.lab_volt_5150()
    q, z = np.zeros(5), np.zeros(5)
    fast = np.array([0.0, 1e200, 0.0, 0.0, 0.0])
    with pytest.raises(lv5150.ModelError, match="q̇2 = 1e200 rad/s"):
        arm.inverse_dynamics(q, fast, z)
    # In a batch, the row that overflows fails the call (no NaN row among finite ones).
    rows = np.zeros((3, 5))
    rows[1, 1] = -3e160
    with pytest.raises(lv5150.ModelError, match="not finite"):
        arm.inverse_dynamics(q, rows, z)
    # Forward dynamics says the same, not that the mass matrix is singular.
    with pytest.raises(lv5150.ModelError, match="q̇2 = 1e200 rad/s"):
        arm.forward_dynamics(q, fast, z)
    # Large but representable velocities still give finite torques.
    assert np.isfinite(arm.inverse_dynamics(q, fast * 1e-190, z)).all()
