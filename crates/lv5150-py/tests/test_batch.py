"""Batches: ik_candidates_batch against ik_candidates, and broadcasting of (..., 4, 4) and
(..., 5) inputs against single calls."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import lv5150
from conftest import random_configs


def test_candidates_batch_matches_single_calls(arm: lv5150.Arm) -> None:
    qs = random_configs(arm, 300, seed=31)
    Ts = arm.fk(qs)
    currents = random_configs(arm, 300, seed=32)
    q, status = arm.ik_candidates_batch(Ts, currents)
    assert q.shape == (300, 8, 5) and q.dtype == np.float64
    assert status.shape == (300, 8) and status.dtype == np.int8
    names = lv5150.Arm.CANDIDATE_STATUSES
    for i in range(0, 300, 7):
        for k, c in enumerate(arm.ik_candidates(Ts[i], current=currents[i])):
            assert names[status[i, k]] == c.status
            if c.q is None:
                assert np.isnan(q[i, k]).all()
            else:
                np.testing.assert_array_equal(q[i, k], c.q)
    # Every pose came from FK: one of its candidates is it (the nearest, when from itself).
    q_self, status_self = arm.ik_candidates_batch(Ts, qs)
    solved = status_self == names.index("solution")
    assert solved.any(axis=1).all()


def test_candidates_batch_bad_rows_and_shapes(arm: lv5150.Arm) -> None:
    Ts = np.tile(arm.fk(arm.home), (3, 1, 1))
    Ts[1, 0, 0] = np.nan
    q, status = arm.ik_candidates_batch(Ts)
    assert (status[1] == -1).all() and np.isnan(q[1]).all()
    assert (status[[0, 2]] >= 0).all()
    # One pose, no batch dimension: (8, 5) and (8,).
    q1, s1 = arm.ik_candidates_batch(Ts[0])
    assert q1.shape == (8, 5) and s1.shape == (8,)
    np.testing.assert_array_equal(q1, q[0])


def test_broadcasting_fk_and_ik(arm: lv5150.Arm) -> None:
    qs = random_configs(arm, 24, seed=33).reshape(2, 3, 4, 5)
    Ts = arm.fk(qs)
    assert Ts.shape == (2, 3, 4, 4, 4)
    np.testing.assert_array_equal(Ts.reshape(-1, 4, 4), arm.fk(qs.reshape(-1, 5)))
    q, ok = arm.ik_batch(Ts, current=qs)
    assert q.shape == (2, 3, 4, 5) and ok.shape == (2, 3, 4) and ok.all()
    np.testing.assert_allclose(q, qs, atol=1e-8)
    # One current for all, one current per row of the last batch axis, one pose for many.
    one, _ = arm.ik_batch(Ts, current=arm.home)
    np.testing.assert_array_equal(one.reshape(-1, 5), arm.ik_batch(Ts.reshape(-1, 4, 4))[0])
    per_col, ok = arm.ik_batch(Ts, current=qs[0, 0])  # (4, 5) against (2, 3, 4)
    assert per_col.shape == (2, 3, 4, 5) and ok.all()
    many, ok = arm.ik_batch(Ts[0, 0, 0], current=qs.reshape(-1, 5))  # (4, 4) against (24, 5)
    assert many.shape == (24, 5) and ok.all()
    single, ok = arm.ik_batch(Ts[0, 0, 0])
    assert single.shape == (5,) and ok.shape == () and bool(ok)
    np.testing.assert_array_equal(single, arm.ik(Ts[0, 0, 0]))
    q8, s8 = arm.ik_candidates_batch(Ts, current=qs)
    assert q8.shape == (2, 3, 4, 8, 5) and s8.shape == (2, 3, 4, 8)


def test_batch_inputs_float32_lists_and_views(arm: lv5150.Arm) -> None:
    qs = random_configs(arm, 10, seed=34)
    Ts = arm.fk(qs)
    expected = arm.ik_candidates_batch(Ts, qs)
    strided = np.zeros((20, 4, 4))
    strided[::2] = Ts
    for T in (Ts.tolist(), np.asfortranarray(Ts), strided[::2]):
        got = arm.ik_candidates_batch(T, qs)
        np.testing.assert_array_equal(got[0], expected[0])
        np.testing.assert_array_equal(got[1], expected[1])
    q32, s32 = arm.ik_candidates_batch(Ts.astype(np.float32), qs.astype(np.float32))
    np.testing.assert_array_equal(s32 >= 0, True)
    np.testing.assert_array_equal(arm.fk(qs.astype(np.float32)), arm.fk(qs.astype(np.float32).astype(float)))


@given(
    lead_t=st.lists(st.integers(1, 3), max_size=3),
    lead_c=st.lists(st.integers(1, 3), max_size=3),
)
def test_broadcast_shapes_follow_numpy(lead_t, lead_c) -> None:
    arm = lv5150.Arm.lab_volt_5150()
    T = np.broadcast_to(arm.fk(arm.home), (*lead_t, 4, 4))
    c = np.broadcast_to(arm.home, (*lead_c, 5))
    try:
        shape = np.broadcast_shapes(tuple(lead_t), tuple(lead_c))
    except ValueError:
        with pytest.raises(ValueError, match="does not broadcast"):
            arm.ik_batch(T, current=c)
        return
    q, ok = arm.ik_batch(T, current=c)
    assert q.shape == (*shape, 5) and ok.shape == shape and ok.all()


def test_ik_batch_and_fk_batch_equal_the_single_calls_to_the_bit(arm: lv5150.Arm) -> None:
    # 2,051 rows: several parallel chunks of 512, SIMD groups of four and a remainder; poses
    # from FK, moved out of reach, turned off the plane, and from far currents.
    n = 2051
    qs = random_configs(arm, n, seed=41)
    currents = random_configs(arm, n, seed=42)
    Ts = arm.fk(qs)
    Ts[::5, :3, 3] *= 3.0  # out of reach
    turn = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(0.1), -np.sin(0.1)], [0.0, np.sin(0.1), np.cos(0.1)]])
    Ts[1::7, :3, :3] = Ts[1::7, :3, :3] @ turn  # off the arm's plane
    q, ok = arm.ik_batch(Ts, current=currents)
    assert 0 < ok.sum() < n
    for i in range(n):
        try:
            expected = arm.ik(Ts[i], current=currents[i])
        except lv5150.IkError:
            assert not ok[i] and np.isnan(q[i]).all(), i
            continue
        assert ok[i], i
        assert q[i].tobytes() == expected.tobytes(), (i, q[i], expected)
    many = arm.fk(qs)
    for i in range(0, n, 13):
        assert many[i].tobytes() == arm.fk(qs[i]).tobytes(), i
