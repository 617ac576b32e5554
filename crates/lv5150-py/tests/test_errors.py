"""Every error path: the exception class, and a message that says what is wrong."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import lv5150


def pose_at(x: float, y: float, z: float) -> np.ndarray:
    T = np.diag([1.0, -1.0, -1.0, 1.0])  # gripper pointing down
    T[:3, 3] = [x, y, z]
    return T


def test_exception_hierarchy() -> None:
    assert issubclass(lv5150.IkError, ValueError)
    for cls in (lv5150.UnreachableError, lv5150.JointLimitError, lv5150.CollisionError):
        assert issubclass(cls, lv5150.IkError)
    assert issubclass(lv5150.ModelError, ValueError)
    assert not issubclass(lv5150.ModelError, lv5150.IkError)
    assert lv5150.IkError.__module__ == "lv5150"
    with pytest.raises(lv5150.IkError):
        raise lv5150.CollisionError("blocked")


def test_out_of_reach(arm: lv5150.Arm) -> None:
    with pytest.raises(lv5150.UnreachableError, match=r"out of reach by [0-9.e+-]+ mm"):
        arm.ik(pose_at(1.0, 0.0, 0.3))
    with pytest.raises(lv5150.UnreachableError, match="out of reach"):
        arm.ik_xyzpr([0.0, 1.0, 0.3], 0.0, 0.0)


def test_orientation_unreachable(arm: lv5150.Arm) -> None:
    # At +x the approach (z axis) must lie in the x-z plane; point it along +y.
    T = np.array([[1, 0, 0, 0.25], [0, 0, 1, 0.0], [0, -1, 0, 0.2], [0, 0, 0, 1.0]])
    with pytest.raises(lv5150.UnreachableError, match=r"\d+\.\d+ deg out of the arm's plane"):
        arm.ik(T)


def test_outside_limits(arm: lv5150.Arm) -> None:
    narrow = lv5150.Arm.from_dh(
        0.2554, 0.19025, 0.19025, 0.115, limits=[(-0.1, 0.1)] + [(-4.0, 4.0)] * 4
    )
    T = narrow.fk([1.0, 1.2, -1.0, 0.5, 0.0])  # waist at 1 rad, outside +-0.1 (and its flip)
    with pytest.raises(lv5150.JointLimitError, match=r"q1 = 57\.30° not in \[-5\.73°, 5\.73°\]"):
        narrow.ik(T)
    statuses = {c.status for c in narrow.ik_candidates(T)}
    assert "outside_limits" in statuses and "solution" not in statuses


def test_invalid_poses(arm: lv5150.Arm) -> None:
    good = arm.fk(arm.home)
    nan = good.copy()
    nan[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"rotation element \(1, 2\) is NaN"):
        arm.ik(nan)
    inf = good.copy()
    inf[0, 3] = np.inf
    with pytest.raises(ValueError, match=r"position\[0\] = inf"):
        arm.ik(inf)
    skew = good.copy()
    skew[0, 0] += 1e-3
    with pytest.raises(ValueError, match="not orthonormal"):
        arm.ik(skew)
    mirror = good.copy()
    mirror[:3, 0] *= -1
    with pytest.raises(ValueError, match="determinant"):
        arm.ik(mirror)
    row = good.copy()
    row[3, 3] = 2.0
    with pytest.raises(ValueError, match=r"element \(3, 3\)"):
        arm.ik(row)
    for bad in (nan, skew):
        with pytest.raises(ValueError):
            arm.ik_candidates(bad)
        with pytest.raises(ValueError):
            arm.nearest_reachable(bad)
        with pytest.raises(ValueError):
            arm.ik_nearest(bad)
    # Not an IkError: the input is wrong, not the pose unreachable.
    with pytest.raises(ValueError) as info:
        arm.ik(nan)
    assert not isinstance(info.value, lv5150.IkError)


def test_invalid_current(arm: lv5150.Arm) -> None:
    T = arm.fk(arm.home)
    with pytest.raises(ValueError, match="q4 is NaN"):
        arm.ik(T, current=[0, 1, -1, np.nan, 0])
    with pytest.raises(ValueError, match="q1 is inf"):
        arm.ik_candidates(T, current=[np.inf, 1, -1, 0, 0])
    with pytest.raises(ValueError, match=r"current must have shape \(5,\), got \(4,\)"):
        arm.ik(T, current=[0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"pitch = NaN"):
        arm.ik_xyzpr([0.2, 0, 0.2], np.nan, 0.0)
    with pytest.raises(ValueError, match=r"position\[2\] = NaN"):
        arm.ik_xyzpr([0.2, 0, np.nan], 0.0, 0.0)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda a: a.fk(np.zeros(4)), r"q must have shape \(\.\.\., 5\), got \(4,\)"),
        (lambda a: a.fk(np.zeros((2, 3, 4))), r"got \(2, 3, 4\)"),
        (lambda a: a.fk(np.zeros((2, 6))), r"got \(2, 6\)"),
        (lambda a: a.ik(np.eye(3)), r"T must have shape \(4, 4\), got \(3, 3\)"),
        (lambda a: a.ik(np.zeros((1, 4, 4))), r"T must have shape \(4, 4\), got \(1, 4, 4\)"),
        (lambda a: a.ik_batch(np.eye(3)), r"T must have shape \(\.\.\., 4, 4\), got \(3, 3\)"),
        (lambda a: a.ik_candidates_batch(np.zeros(16)), r"T must have shape \(\.\.\., 4, 4\), got \(16,\)"),
        (
            lambda a: a.ik_batch(np.tile(np.eye(4), (3, 1, 1)), current=np.zeros((2, 5))),
            r"current has the batch shape \(2,\), which does not broadcast against T's \(3,\)",
        ),
        (lambda a: a.ik_batch(np.eye(4), current=np.zeros((2, 4))), r"current must have shape \(\.\.\., 5\)"),
        (lambda a: a.ik_xyzpr([0.2, 0.0], 0.0, 0.0), r"xyz must have shape \(3,\), got \(2,\)"),
        (lambda a: a.fk_xyzpr(np.zeros((2, 5))), r"q must have shape \(5,\)"),
        (lambda a: a.jacobian([0, 0, 0]), r"q must have shape \(5,\)"),
        (lambda a: a.manipulability(np.zeros((5, 1))), r"got \(5, 1\)"),
        (lambda a: a.fk([0, 0, np.nan, 0, 0]), r"q\[2\] is NaN, must be finite"),
        (lambda a: a.jacobian([0, np.inf, 0, 0, 0]), r"q\[1\] is inf"),
        (lambda a: a.fk_xyzpr([0, 0, 0, 0, np.nan]), r"q\[4\] is NaN"),
        (lambda a: a.fk([[0, 1], [2]]), r"q: "),
    ],
)
def test_value_errors(arm: lv5150.Arm, call, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        call(arm)


@pytest.mark.parametrize(
    "bad",
    [None, "abc", b"abc", {"q": 1}, object(), np.array(["a"] * 5), np.zeros(5, complex),
     np.zeros(5, bool), np.array([None] * 5)],
)
def test_type_errors(arm: lv5150.Arm, bad) -> None:
    with pytest.raises(TypeError, match="must be an array of real numbers"):
        arm.fk(bad)


def test_type_errors_of_scalars(arm: lv5150.Arm) -> None:
    with pytest.raises(TypeError):
        arm.ik_xyzpr([0.2, 0.0, 0.2], "down", 0.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        lv5150.Arm.from_dh("0.25", 0.19, 0.19, 0.1)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        lv5150.Arm.from_dh(0.25, 0.19, 0.19, 0.1, name=3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        arm.ik(arm.fk(arm.home), current="home")


def test_batch_bad_rows_fail_alone(arm: lv5150.Arm) -> None:
    q = np.radians([[45.0, 24.0, -128.0, 104.0, 0.0]] * 6)
    Ts = arm.fk(q)
    Ts[1, 0, 0] = np.nan  # NaN
    Ts[2, 0, 0] += 1e-2  # not orthonormal
    Ts[3, :3, 3] = [2.0, 0.0, 0.0]  # out of reach
    Ts[4, 3, 3] = 5.0  # not homogeneous
    currents = q.copy()
    currents[5, 0] = np.nan  # a bad current fails its row only
    sol, ok = arm.ik_batch(Ts, current=currents)
    np.testing.assert_array_equal(ok, [True, False, False, False, False, False])
    assert np.isnan(sol[1:]).all()
    np.testing.assert_allclose(sol[0], q[0], atol=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"a2": 0.0}, r"dh\.a2 must be (a )?positive"),
        ({"a3": -0.1}, r"dh\.a3 must be (a )?positive"),
        ({"d1": float("nan")}, r"dh\.d1 must be a finite number"),
        ({"limits": [(1.0, -1.0)] + [(-3.0, 3.0)] * 4}, r"q1 \(waist\): limits must satisfy lower < upper"),
        ({"weights": [1, 1, -1, 1, 1]}, r"q3 \(elbow\): the displacement weight"),
        ({"offsets": [0, 0, 0, 0, 10.0]}, r"joints\[4\]\.offset must be a finite number"),
        ({"home": [0, 0, 0, 0, 5.0], "limits": [(-3.0, 3.0)] * 5}, r"home value 5 rad is outside"),
    ],
)
def test_model_errors(kwargs: dict, message: str) -> None:
    args = {"d1": 0.2554, "a2": 0.19025, "a3": 0.19025, "d5": 0.115}
    args.update(kwargs)
    with pytest.raises(lv5150.ModelError, match=message):
        lv5150.Arm.from_dh(**args)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"signs": [1, 1, 0.5, 1, 1]}, r"signs\[2\] must be 1 or -1, got 0.5"),
        ({"limits": [(-1.0, 1.0)] * 4}, r"limits must have shape \(5, 2\), got \(4, 2\)"),
        ({"offsets": [0.0] * 6}, r"offsets must have shape \(5,\), got \(6,\)"),
    ],
)
def test_from_dh_value_errors(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        lv5150.Arm.from_dh(0.2554, 0.19025, 0.19025, 0.115, **kwargs)


def test_bad_pickle_state() -> None:
    with pytest.raises(ValueError, match="not a pickled lv5150.Arm"):
        lv5150.Arm._from_state("{", [(0.0, 1.0)] * 5)  # type: ignore[attr-defined]
    arm = lv5150.Arm.lab_volt_5150()
    restore, (state, limits, collision, urdf, dynamics, warnings, alternatives) = arm.__reduce__()
    assert collision is None and urdf is None and dynamics is not None and warnings == []
    assert alternatives == []
    with pytest.raises(ValueError, match="not a pickled lv5150.Arm"):
        restore(state, limits, None, None, '{"chain": 1}')
    with pytest.raises(ValueError, match="5 limit pairs|expected 5"):
        restore(state, limits[:3])
    with pytest.raises(ValueError, match="not a pickled lv5150.Arm"):
        restore(state, limits, "{")
    with pytest.raises(lv5150.ModelError):
        restore(state.replace("0.19025", "-0.19025"), limits)
    assert pickle.loads(pickle.dumps(arm)) == arm
