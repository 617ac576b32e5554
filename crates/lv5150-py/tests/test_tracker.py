"""lv5150.Tracker: the streaming solver from Python, on the Lab-Volt preset and the SO-101 of
../shared/robots (a refined file): bounded steps, no exception for any finite input, exact
on reachable slow streams, a roll without wrap jumps, the same commands for the same stream."""

from __future__ import annotations

from pathlib import Path
from typing import List

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import lv5150

ROOT = Path(__file__).resolve().parents[3]
SO101 = ROOT.parent / "shared" / "robots" / "so101" / "so101.urdf"
needs_so101 = pytest.mark.skipif(not SO101.exists(), reason="../shared/robots/so101 not present")

LAB = lv5150.Arm.lab_volt_5150()
ARMS = {"lab-volt": LAB}
if SO101.exists():
    ARMS["so101"] = lv5150.Arm.from_urdf(SO101)


def arm_names() -> List[str]:
    return list(ARMS)


def smooth_path(arm: lv5150.Arm, n: int, seed: int, speed: float) -> np.ndarray:
    """(n, 5) joint values inside the limits, moving at most `speed` rad a tick per joint."""
    rng = np.random.default_rng(seed)
    lim = np.clip(arm.limits, -np.pi, np.pi)
    mid, half = lim.mean(axis=1), (lim[:, 1] - lim[:, 0]) / 2 * 0.7
    freq = rng.uniform(0.2, 1.0, size=5)
    phase = rng.uniform(0, 2 * np.pi, size=5)
    # Amplitude * angular rate <= speed a tick.
    omega = np.minimum(freq, speed / half)
    t = np.arange(n)[:, None]
    return mid + half * np.sin(omega * t + phase)


def max_steps(commands: np.ndarray, start: np.ndarray) -> np.ndarray:
    """The largest move of each joint between consecutive commands (from start)."""
    q = np.vstack([start, commands])
    return np.abs(np.diff(q, axis=0)).max(axis=0)


# -- properties -------------------------------------------------------------------------


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
special = st.sampled_from([np.nan, np.inf, -np.inf, 0.0, 1e300, -1e-300, 3.0])


def any_matrix() -> st.SearchStrategy[np.ndarray]:
    """Any 4x4: rigid poses near and far, arbitrary finite matrices, NaN and infinities."""
    rigid = st.tuples(
        st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi),
        st.floats(-5.0, 5.0), st.floats(-5.0, 5.0), st.floats(-5.0, 5.0),
    ).map(lambda v: pose(*v))
    arbitrary = hnp.arrays(np.float64, (4, 4), elements=finite)
    spiked = st.tuples(rigid, st.integers(0, 15), special).map(lambda v: spike(*v))
    return st.one_of(rigid, arbitrary, spiked)


def pose(a: float, b: float, c: float, x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rot_z(a) @ rot_y(b) @ rot_z(c)
    T[:3, 3] = [x, y, z]
    return T


def spike(T: np.ndarray, i: int, v: float) -> np.ndarray:
    T = T.copy()
    T.flat[i] = v
    return T


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@settings(max_examples=60)
@given(
    name=st.sampled_from(arm_names()),
    targets=st.lists(any_matrix(), min_size=1, max_size=30),
    dt=st.one_of(st.floats(1e-4, 0.5), special),
    velocity=st.floats(0.05, 20.0),
)
def test_no_exception_and_no_step_over_the_limit(name: str, targets: List[np.ndarray], dt: float, velocity: float) -> None:
    arm = ARMS[name]
    tracker = lv5150.Tracker(arm, max_velocity=velocity)
    bound = velocity * min(dt, 0.1) if np.isfinite(dt) and dt > 0 else 0.0
    previous = tracker.command
    for T in targets:
        q = tracker.step(T, dt)
        assert q.shape == (5,) and np.isfinite(q).all()
        assert np.abs(q - previous).max() <= bound * (1 + 1e-9) + 1e-12, tracker.status
        if not (np.isfinite(T).all() and np.isfinite(dt) and dt > 0):
            assert tracker.status.state == "held" and tracker.status.held
            np.testing.assert_array_equal(q, previous)
        previous = q
    # Position-only ticks too.
    for T in targets:
        q = tracker.step_position(T[:3, 3], dt)
        assert np.abs(q - previous).max() <= bound * (1 + 1e-9) + 1e-12
        previous = q


@settings(max_examples=40)
@given(
    name=st.sampled_from(arm_names()),
    seed=st.integers(0, 2**31 - 1),
    accel=st.floats(0.5, 50.0),
)
def test_acceleration_limit(name: str, seed: int, accel: float) -> None:
    arm = ARMS[name]
    rng = np.random.default_rng(seed)
    tracker = lv5150.Tracker(arm, max_velocity=2.0, max_acceleration=accel)
    lim = np.clip(arm.limits, -3, 3)
    dt = 0.02
    qs = [tracker.command]
    for _ in range(40):
        goal = rng.uniform(lim[:, 0], lim[:, 1])
        for _ in range(3):
            qs.append(tracker.step(arm.fk(goal), dt))
    v = np.diff(np.array(qs), axis=0) / dt
    assert np.abs(v).max() <= 2.0 * (1 + 1e-9)
    assert np.abs(np.diff(np.vstack([np.zeros(5), v]), axis=0)).max() <= accel * dt * (1 + 1e-6) + 1e-9


def clear_of_the_singular_sets(arm: lv5150.Arm, path: np.ndarray) -> bool:
    """The elbow well bent (|sin q3| > 0.25) and the flange point 5 cm or more off the base
    axis all along the path."""
    xyz = np.array([arm.fk_xyzpr(q)[0] for q in path[::4]])
    return bool((np.abs(np.sin(path[:, 2])) > 0.25).all() and (np.hypot(xyz[:, 0], xyz[:, 1]) > 0.05).all())


def exact_where_not_rate_limited(arm: lv5150.Arm, path: np.ndarray, dt: float) -> None:
    tracker = lv5150.Tracker(arm, path[0], max_velocity=1.0)
    free = 0
    for k, qp in enumerate(path):
        T = arm.fk(qp)
        q = tracker.step(T, dt)
        if not tracker.status.rate_limited:
            free += 1
            assert np.abs(arm.fk(q) - T).max() <= 1e-10, (k, tracker.status, q, qp)
            assert tracker.status.state == "exact", (k, tracker.status)
    assert free >= 0.9 * len(path), free


@settings(max_examples=40)
@given(name=st.sampled_from(arm_names()), seed=st.integers(0, 2**31 - 1))
def test_exact_on_reachable_slow_streams(name: str, seed: int) -> None:
    arm = ARMS[name]
    dt = 1 / 60
    path = smooth_path(arm, 240, seed, speed=0.3 * dt)  # 0.3 rad/s, the limit 1 rad/s
    assume(clear_of_the_singular_sets(arm, path))
    exact_where_not_rate_limited(arm, path, dt)


# Slow reachable paths that pass through a singular set, where the tracker keeps its branch
# rather than the path's (its rule: change branch only when the current one cannot serve):
# lab-volt 15006 crosses the stretched elbow, and the tracker stays on its own elbow, held at
# the shoulder limit with a miss under switch_distance before it changes. It is no jump (every
# step is within the speed limit), but it leaves the path's own joints, so "exact on every
# free tick" does not hold there. Strict: a change of that rule shows here.
KNOWN = [("lab-volt", 15006)]


@pytest.mark.parametrize(
    ("name", "seed"),
    [
        pytest.param(n, s, marks=[pytest.mark.xfail(strict=True, reason="the tracker keeps its branch through a singular set (by its rule)")]
                     + ([needs_so101] if n == "so101" else []), id=f"{n}-{s}")
        for n, s in KNOWN
    ],
)
def test_exact_on_slow_streams_near_singular_sets(name: str, seed: int) -> None:
    arm = ARMS[name]
    exact_where_not_rate_limited(arm, smooth_path(arm, 240, seed, speed=0.3 / 60), 1 / 60)


@pytest.mark.parametrize("name", arm_names())
def test_same_commands_for_the_same_stream(name: str) -> None:
    arm = ARMS[name]
    rng = np.random.default_rng(3)
    targets = np.array([pose(*rng.uniform(-3, 3, 3), *rng.uniform(-0.6, 0.6, 3)) for _ in range(300)])
    runs = []
    for _ in range(2):
        tracker = lv5150.Tracker(arm)
        runs.append(np.array([tracker.step(T, 1 / 60) for T in targets]))
    np.testing.assert_array_equal(runs[0], runs[1])
    # The batch call is the same loop.
    tracker = lv5150.Tracker(arm)
    q, states = tracker.track(targets, 1 / 60)
    np.testing.assert_array_equal(q, runs[0])
    assert states.dtype == np.int8 and set(states.tolist()) <= set(range(len(lv5150.Tracker.STATES)))
    np.testing.assert_array_equal(tracker.command, runs[0][-1])


@pytest.mark.parametrize("name", arm_names())
def test_roll_without_wrap_jumps(name: str) -> None:
    """The target's roll turns three times round: the roll command moves continuously (never a
    step of about a turn), within its limits, and for an unlimited roll unwinds past +-pi."""
    arm = ARMS[name]
    dt = 1 / 60
    q0 = np.clip(arm.home, arm.limits[:, 0] + 0.3, arm.limits[:, 1] - 0.3)
    q0[4] = 0.0 if arm.limits[4, 0] < 0 < arm.limits[4, 1] else arm.limits[4].mean()
    tracker = lv5150.Tracker(arm, q0, max_velocity=3.0)
    base = arm.fk(q0)
    rolls = []
    for k in range(1, 1081):  # 3 turns at 1 turn / 6 s
        a = 2 * np.pi * k / 360
        T = base.copy()
        T[:3, :3] = base[:3, :3] @ rot_z(a)  # about the approach (the tool's z)
        q = tracker.step(T, dt)
        rolls.append(q[4])
    rolls = np.array(rolls)
    steps = np.abs(np.diff(rolls))
    assert steps.max() <= 3.0 * dt * (1 + 1e-9)
    lo, hi = arm.limits[4]
    assert (rolls >= lo - 1e-9).all() and (rolls <= hi + 1e-9).all()
    if hi - lo > 4 * np.pi:
        assert rolls.max() - rolls.min() > 4 * np.pi  # unwound, not wrapped


@pytest.mark.parametrize("name", arm_names())
def test_a_one_tick_glitch_moves_one_bounded_step(name: str) -> None:
    arm = ARMS[name]
    dt = 1 / 60
    q0 = smooth_path(arm, 1, 5, 0.01)[0]
    tracker = lv5150.Tracker(arm, q0, max_velocity=2.0)
    T = arm.fk(q0)
    for _ in range(5):
        tracker.step(T, dt)
    before = tracker.command
    glitch = T.copy()
    glitch[:3, 3] += [0.15, -0.05, 0.1]
    after = tracker.step(glitch, dt)
    assert np.abs(after - before).max() <= 2.0 * dt * (1 + 1e-9)
    for _ in range(30):
        q = tracker.step(T, dt)
    np.testing.assert_allclose(arm.fk(q), T, atol=1e-10)
    assert tracker.status.state == "exact" and not tracker.status.branch_changed


def test_status_of_each_kind() -> None:
    arm = LAB
    tracker = lv5150.Tracker(arm)
    s = tracker.status
    assert (s.state, s.exact, s.rate_limited, s.held, s.at_limits) == ("exact", True, False, None, [])
    far = arm.fk(arm.home)
    far[:3, 3] = [2.0, 1.0, 0.5]
    tracker.step(far, 0.01)
    s = tracker.status
    assert s.state == "clamped" and s.clamped_m > 1.5 and s.position_error > 1.5
    assert "clamped by" in str(s) and "TrackStatus" in repr(s)
    bad = arm.fk(arm.home) * 2.0  # not rigid
    q = tracker.command
    np.testing.assert_array_equal(tracker.step(bad, 0.01), q)
    assert tracker.status.state == "held" and "invalid target" in tracker.status.held
    np.testing.assert_array_equal(tracker.step(arm.fk(arm.home), float("nan")), q)
    assert "time step" in tracker.status.held
    assert isinstance(tracker.status.branch, str) and 0 <= tracker.status.branch_index < 8
    assert "Tracker(command=" in repr(tracker)


def test_options_and_errors() -> None:
    arm = LAB
    t = lv5150.Tracker(arm, max_velocity=[1, 2, 3, 4, 5], max_acceleration=7)
    assert t.max_velocity.tolist() == [1, 2, 3, 4, 5]
    assert t.max_acceleration.tolist() == [7.0] * 5
    assert t.arm == arm
    with pytest.raises(lv5150.ModelError, match=r"max_velocity\[3\]"):
        lv5150.Tracker(arm, max_velocity=[1, 1, 1, 0, 1])
    with pytest.raises(lv5150.ModelError, match="max_dt"):
        lv5150.Tracker(arm, max_dt=-1.0)
    with pytest.raises(ValueError):
        lv5150.Tracker(arm, start=[0.0, np.nan, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"\(5,\)"):
        lv5150.Tracker(arm, start=[0.0, 1.0])
    with pytest.raises(ValueError, match=r"\(4, 4\)"):
        t.step(np.eye(3), 0.01)
    with pytest.raises(ValueError, match=r"\(3,\)"):
        t.step_position([0.0, 1.0], 0.01)
    with pytest.raises(TypeError):
        t.step(np.eye(4, dtype=complex), 0.01)
    with pytest.raises(ValueError, match=r"\(N, 4, 4\)"):
        t.track(np.eye(4), 0.01)
    with pytest.raises(ValueError):
        t.reset([np.inf] * 5)
    # Lists, float32 and strided views are read too.
    T = arm.fk(arm.home)
    a = lv5150.Tracker(arm).step(T.tolist(), 0.01)
    b = lv5150.Tracker(arm).step(np.asfortranarray(T), 0.01)
    np.testing.assert_array_equal(a, b)


def test_reset_and_goal() -> None:
    arm = LAB
    tracker = lv5150.Tracker(arm, max_velocity=0.5)
    goal = np.radians([20.0, 70.0, -80.0, -30.0, 10.0])
    tracker.step(arm.fk(goal), 0.02)
    np.testing.assert_allclose(tracker.goal, goal, atol=1e-9)
    assert tracker.status.rate_limited
    tracker.reset(goal)
    np.testing.assert_array_equal(tracker.command, goal)
    assert not tracker.status.rate_limited
    q = tracker.step(arm.fk(goal), 0.02)
    np.testing.assert_allclose(q, goal, atol=1e-12)


@needs_so101
def test_with_limits_widens_and_narrows() -> None:
    arm = ARMS["so101"]
    lim = arm.limits.copy()
    lim[4] = [-np.pi, np.pi]
    lim[1] = [lim[1, 0] + 0.2, lim[1, 1] - 0.2]
    other = arm.with_limits(lim)
    np.testing.assert_array_equal(other.limits, lim)
    assert other.joint_names == arm.joint_names and other.tool_link == arm.tool_link
    q = np.array([0.1, 0.2, 0.3, 0.4, 3.0])  # roll beyond the file's 2.84 rad
    np.testing.assert_array_equal(other.fk(q), arm.fk(q))
    np.testing.assert_allclose(other.fk(other.ik(arm.fk(q), current=q)), arm.fk(q), atol=1e-10)
    with pytest.raises(lv5150.ModelError):
        arm.with_limits(np.array([[1.0, -1.0]] * 5))
    with pytest.raises(ValueError, match=r"\(5, 2\)"):
        arm.with_limits(np.zeros((5, 3)))


def test_ticks_run_without_the_gil() -> None:
    """A Python thread keeps running while `track` steps through a long stream: the ticks are
    done with the GIL released (held, the thread could not run inside the call's span, past
    one switch interval at its ends)."""
    import threading
    import time

    arm = LAB
    rng = np.random.default_rng(9)
    targets = np.array([pose(*rng.uniform(-3, 3, 3), *rng.uniform(-0.6, 0.6, 3)) for _ in range(2000)])
    targets = np.tile(targets, (100, 1, 1))  # 200,000 ticks
    stamps: List[float] = []
    done = threading.Event()

    def spin() -> None:
        while not done.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0)

    tracker = lv5150.Tracker(arm)
    thread = threading.Thread(target=spin)
    thread.start()
    try:
        t0 = time.perf_counter()
        tracker.track(targets, 1 / 60)
        t1 = time.perf_counter()
    finally:
        done.set()
        thread.join()
    margin = 0.05
    assert t1 - t0 > 4 * margin, t1 - t0
    inside = [t for t in stamps if t0 + margin < t < t1 - margin]
    assert len(inside) > 10, (len(inside), t1 - t0)
