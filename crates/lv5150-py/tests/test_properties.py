"""Hypothesis property tests: the original configuration is among the solutions, and `ik`
returns the solution nearest the current configuration."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

import lv5150
from conftest import wrap

ARM = lv5150.Arm.lab_volt_5150()
LIMITS = ARM.limits
MARGIN = 1e-6


def configuration() -> st.SearchStrategy[np.ndarray]:
    """A configuration within the Lab-Volt's limits (a hair inside, so rounding cannot move
    it out)."""
    return st.tuples(
        *[
            st.floats(float(lo) + MARGIN, float(hi) - MARGIN, allow_nan=False)
            for lo, hi in LIMITS
        ]
    ).map(np.array)


def not_singular(q: np.ndarray) -> bool:
    # Away from the stretched or folded elbow and the base axis, where the solution is a
    # continuum and "the" original configuration is one of many.
    T = ARM.fk(q)
    return abs(np.sin(q[2])) > 1e-4 and np.hypot(T[0, 3], T[1, 3]) > 1e-4


@given(configuration())
def test_original_is_among_the_solutions(q: np.ndarray) -> None:
    assume(not_singular(q))
    T = ARM.fk(q)
    solutions = [c.q for c in ARM.ik_candidates(T, current=q) if c.status == "solution"]
    assert solutions
    assert any(np.abs(wrap(s - q)).max() < 1e-7 for s in solutions)
    for s in solutions:
        np.testing.assert_allclose(ARM.fk(s), T, atol=1e-9)


@given(configuration(), configuration())
def test_ik_is_the_nearest_solution(q: np.ndarray, current: np.ndarray) -> None:
    assume(not_singular(q))
    T = ARM.fk(q)
    chosen = ARM.ik(T, current=current)
    np.testing.assert_allclose(ARM.fk(chosen), T, atol=1e-9)
    cost = np.abs(chosen - current).sum()
    candidates = ARM.ik_candidates(T, current=current)
    solutions = [c for c in candidates if c.status == "solution"]
    assert min(c.displacement for c in solutions) == cost
    assert all(cost <= np.abs(c.q - current).sum() + 1e-12 for c in solutions)
    # The batch makes the same choice.
    qb, ok = ARM.ik_batch(T[None], current=current[None])
    assert ok[0]
    np.testing.assert_array_equal(qb[0], chosen)


@given(configuration())
def test_xyzpr_round_trip(q: np.ndarray) -> None:
    assume(not_singular(q))
    xyz, pitch, roll = ARM.fk_xyzpr(q)
    q2 = ARM.ik_xyzpr(xyz, pitch, roll, current=q)
    np.testing.assert_allclose(ARM.fk(q2), ARM.fk(q), atol=1e-9)


@given(
    st.lists(
        st.one_of(st.floats(-10, 10), st.sampled_from([0.0, 1.0, -1.0, np.nan, np.inf])),
        min_size=16,
        max_size=16,
    )
)
def test_arbitrary_matrices_never_crash(values: list) -> None:
    T = np.array(values).reshape(4, 4)
    try:
        q = ARM.ik(T)
    except ValueError:
        pass
    else:
        np.testing.assert_allclose(ARM.fk(q)[:3, 3], T[:3, 3], atol=1e-6)
    q_batch, ok = ARM.ik_batch(T[None])
    assert ok.shape == (1,)
    assert ok[0] or np.isnan(q_batch[0]).all()
