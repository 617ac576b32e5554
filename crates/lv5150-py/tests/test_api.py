"""The API: models, properties, round trips, batches against single calls, task space."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import lv5150
from conftest import random_configs, wrap


def test_properties(arm: lv5150.Arm) -> None:
    assert arm.name == "Lab-Volt 5150"
    assert arm.joint_names == ["waist", "shoulder", "elbow", "wrist_pitch", "wrist_roll"]
    assert arm.limits.shape == (5, 2) and arm.limits.dtype == np.float64
    assert (arm.limits[:, 0] < arm.limits[:, 1]).all()
    np.testing.assert_allclose(np.degrees(arm.home), [0, 90, -90, 0, 0])
    assert arm.home.shape == (5,)
    assert "Lab-Volt 5150" in repr(arm) and "a2=0.19025" in repr(arm)
    assert lv5150.__version__


def test_home_pose(arm: lv5150.Arm) -> None:
    T = arm.fk(arm.home)
    np.testing.assert_allclose(T[:3, 3], [0.19025, 0.0, 0.2554 + 0.19025 - 0.115], atol=1e-12)


def test_from_dh_reproduces_the_preset(arm: lv5150.Arm) -> None:
    dh = lv5150.Arm.from_dh(0.2554, 0.19025, 0.19025, 0.115, limits=arm.limits)
    q = random_configs(arm, 50)
    np.testing.assert_allclose(dh.fk(q), arm.fk(q), atol=1e-15)
    np.testing.assert_allclose(dh.limits, arm.limits)
    np.testing.assert_allclose(dh.home, arm.home)
    assert dh.name == "DH arm"


def test_from_dh_family_member() -> None:
    arm = lv5150.Arm.from_dh(
        0.3, 0.25, 0.2, 0.1, a1=0.05, a4=0.02,
        offsets=[0.1, 0.0, 0.2, 0.0, 0.0], signs=[1, -1, 1, 1, -1],
        limits=[(-3, 3)] * 5, weights=[2, 1, 1, 0.5, 0.1], name="custom",
        home=np.zeros(5),
    )
    assert arm.name == "custom"
    np.testing.assert_allclose(arm.home, np.zeros(5))
    for q in random_configs(arm, 100, seed=3):
        T = arm.fk(q)
        sols = [c.q for c in arm.ik_candidates(T, current=q) if c.status == "solution"]
        assert any(np.allclose(wrap(s - q), 0, atol=1e-8) for s in sols)


def test_from_dh_default_home_moves_into_limits() -> None:
    arm = lv5150.Arm.from_dh(0.25, 0.19, 0.19, 0.1, limits=[(-1, 1)] * 5)
    np.testing.assert_allclose(arm.home, [0, 1, -1, 0, 0])


def test_round_trip_single(arm: lv5150.Arm) -> None:
    for q in random_configs(arm, 200, seed=1):
        T = arm.fk(q)
        q2 = arm.ik(T, current=q)
        np.testing.assert_allclose(arm.fk(q2), T, atol=1e-12)
        np.testing.assert_allclose(q2, q, atol=1e-9)


def test_fk_batch_equals_single(arm: lv5150.Arm) -> None:
    q = random_configs(arm, 1500, seed=2)  # more than one parallel chunk
    Ts = arm.fk(q)
    assert Ts.shape == (1500, 4, 4)
    for i in range(0, 1500, 97):
        np.testing.assert_array_equal(Ts[i], arm.fk(q[i]))
    assert arm.fk(np.empty((0, 5))).shape == (0, 4, 4)


def test_fk_batch_non_finite_rows_are_nan(arm: lv5150.Arm) -> None:
    q = random_configs(arm, 3)
    q[1, 2] = np.nan
    Ts = arm.fk(q)
    assert np.isnan(Ts[1]).all()
    assert np.isfinite(Ts[[0, 2]]).all()


def test_ik_batch_equals_single(arm: lv5150.Arm) -> None:
    q = random_configs(arm, 2000, seed=4)
    Ts = arm.fk(q)
    qb, ok = arm.ik_batch(Ts)
    assert qb.shape == (2000, 5) and ok.shape == (2000,) and ok.dtype == np.bool_
    for i in range(0, 2000, 37):
        try:
            single = arm.ik(Ts[i])
        except lv5150.IkError:
            assert not ok[i] and np.isnan(qb[i]).all()
        else:
            assert ok[i]
            np.testing.assert_array_equal(qb[i], single)
    # With each pose's own configuration as current, every pose is solved back to it.
    qb, ok = arm.ik_batch(Ts, current=q)
    assert ok.all()
    np.testing.assert_allclose(qb, q, atol=1e-9)
    # One current for all.
    qb1, ok1 = arm.ik_batch(Ts, current=arm.home)
    qb0, ok0 = arm.ik_batch(Ts)
    np.testing.assert_array_equal(ok1, ok0)
    np.testing.assert_array_equal(qb1[ok1], qb0[ok0])


def test_ik_batch_empty(arm: lv5150.Arm) -> None:
    q, ok = arm.ik_batch(np.empty((0, 4, 4)))
    assert q.shape == (0, 5) and ok.shape == (0,)


def test_ik_batch_from_threads(arm: lv5150.Arm) -> None:
    q = random_configs(arm, 3000, seed=5)
    Ts = arm.fk(q)
    expected, _ = arm.ik_batch(Ts, current=q)
    results: list = [None] * 4

    def work(k: int) -> None:
        results[k] = arm.ik_batch(Ts, current=q)[0]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


def test_candidates(arm: lv5150.Arm) -> None:
    q = np.radians([64.65, 25.09, -103.5, 78.4, 0.0])
    cands = arm.ik_candidates(arm.fk(q))
    assert len(cands) == 8
    assert [c.index for c in cands] == list(range(8))
    assert [c.shoulder for c in cands] == ["front"] * 4 + ["back"] * 4
    assert [c.wrist for c in cands] == ["negative", "negative", "positive", "positive"] * 2
    assert {c.elbow for c in cands} == {"up", "down"}
    statuses = {"solution", "not_a_solution", "out_of_reach", "outside_limits", "collision"}
    for c in cands:
        assert c.status in statuses
        assert c.is_solution == (c.status == "solution")
        if c.q is None:
            assert c.status == "out_of_reach" and np.isnan(c.displacement)
        else:
            assert c.q.shape == (5,)
            np.testing.assert_allclose(c.displacement, np.abs(c.q - arm.home).sum(), rtol=1e-12)
        if c.status == "solution":
            assert c.position_error <= 1e-9 and c.rotation_error <= 1e-9
        if c.status == "outside_limits":
            assert c.joints_outside_limits
        else:
            assert c.joints_outside_limits == []
        assert "Candidate(" in repr(c)


def test_candidates_out_of_reach(arm: lv5150.Arm) -> None:
    T = np.eye(4)
    T[:3, 3] = [1.0, 0.0, 0.3]
    cands = arm.ik_candidates(T)
    assert all(c.status == "out_of_reach" and c.q is None for c in cands)
    assert all(c.reach_gap is not None and c.reach_gap > 0.3 for c in cands)


def test_xyzpr_round_trip(arm: lv5150.Arm) -> None:
    q = arm.ik_xyzpr([0.25, 0.0, 0.1], -np.pi / 2, 0.3)
    xyz, pitch, roll = arm.fk_xyzpr(q)
    np.testing.assert_allclose(xyz, [0.25, 0.0, 0.1], atol=1e-12)
    assert pitch == pytest.approx(-np.pi / 2, abs=1e-12)
    assert roll == pytest.approx(0.3, abs=1e-12)
    for q in random_configs(arm, 100, seed=6):
        xyz, pitch, roll = arm.fk_xyzpr(q)
        q2 = arm.ik_xyzpr(xyz, pitch, roll, current=q)
        np.testing.assert_allclose(arm.fk(q2), arm.fk(q), atol=1e-12)


def test_nearest_reachable(arm: lv5150.Arm) -> None:
    q = np.radians([30.0, 40.0, -80.0, 60.0, 10.0])
    T = arm.fk(q)
    same, angle = arm.nearest_reachable(T)
    assert angle == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(same, T, atol=1e-12)
    # Tilt the approach sideways by 0.2 rad about the tool's x axis.
    c, s = np.cos(0.2), np.sin(0.2)
    tilt = np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    wanted = T @ tilt
    with pytest.raises(lv5150.UnreachableError, match="out of the arm's plane"):
        arm.ik(wanted)
    reachable, angle = arm.nearest_reachable(wanted)
    assert 0 < angle <= 0.2 + 1e-12
    np.testing.assert_allclose(reachable[:3, 3], wanted[:3, 3], atol=1e-12)
    q2 = arm.ik(reachable, current=q)
    np.testing.assert_allclose(arm.fk(q2), reachable, atol=1e-9)
    q3, reached, angle3 = arm.ik_nearest(wanted, current=q)
    np.testing.assert_allclose(q3, q2, atol=1e-12)
    np.testing.assert_allclose(reached, reachable, atol=1e-12)
    assert angle3 == pytest.approx(angle)


def test_jacobian_against_finite_differences(arm: lv5150.Arm) -> None:
    for q in random_configs(arm, 20, seed=7):
        J = arm.jacobian(q)
        assert J.shape == (6, 5)
        h = 1e-6
        for j in range(5):
            dq = np.zeros(5)
            dq[j] = h
            dp = (arm.fk(q + dq)[:3, 3] - arm.fk(q - dq)[:3, 3]) / (2 * h)
            np.testing.assert_allclose(J[:3, j], dp, atol=1e-8)
        m = arm.manipulability(q)
        assert m == pytest.approx(np.sqrt(max(np.linalg.det(J.T @ J), 0.0)), rel=1e-9, abs=1e-15)
    # At home the waist turns about the vertical axis.
    assert arm.jacobian(arm.home)[5, 0] == pytest.approx(1.0)
    # Stretched elbow: singular.
    assert arm.manipulability([0.0, 1.0, 0.0, 0.3, 0.0]) < 1e-6 * arm.manipulability(arm.home)
