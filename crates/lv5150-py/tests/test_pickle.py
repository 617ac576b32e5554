"""Arm pickles, deep-copies and compares; it works in process pools."""

from __future__ import annotations

import copy
import json
import multiprocessing
import operator
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import lv5150


def custom_arm() -> lv5150.Arm:
    # Unlimited joints (infinite limits), signs and offsets: everything the state must carry.
    return lv5150.Arm.from_dh(
        0.3, 0.21, 0.18, 0.1, a1=0.01, a4=0.005, offsets=[0.1, 0.2, 0.0, 0.0, 0.3],
        signs=[1, -1, 1, -1, 1], weights=[1, 2, 3, 4, 0.5], name="custom arm",
    )


@pytest.mark.parametrize("make", [lv5150.Arm.lab_volt_5150, custom_arm])
def test_pickle_round_trip(make) -> None:
    arm = make()
    for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(arm, protocol=protocol))
        assert back == arm
        assert back is not arm
        assert back.name == arm.name and repr(back) == repr(arm)
        np.testing.assert_array_equal(back.limits, arm.limits)
        np.testing.assert_array_equal(back.home, arm.home)
    q = np.array([0.3, 0.4, -0.5, 0.6, 0.7])
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(arm)).fk(q), arm.fk(q))


def test_pickle_keeps_the_dynamics_and_the_payload() -> None:
    arm = lv5150.Arm.lab_volt_5150()
    loaded = arm.with_payload(0.3, com=[0.0, 0.0, 0.02])
    assert loaded != arm, "a payload changes the arm"
    q = np.array([0.3, 0.4, -0.5, 0.6, 0.7])
    for a in (arm, loaded, arm.with_gravity([0.0, -9.81, 0.0])):
        back = pickle.loads(pickle.dumps(a))
        assert back == a
        np.testing.assert_array_equal(back.gravity_torques(q), a.gravity_torques(q))
    assert not np.allclose(loaded.gravity_torques(q), arm.gravity_torques(q))
    # An arm given by its DH table alone has no dynamics, before and after.
    bare = pickle.loads(pickle.dumps(custom_arm()))
    with pytest.raises(ValueError, match="no dynamics model"):
        bare.gravity_torques(q)


def test_copy_and_deepcopy() -> None:
    arm = custom_arm()
    for dup in (copy.copy(arm), copy.deepcopy(arm), copy.deepcopy([arm, arm])[0]):
        assert dup == arm and dup is not arm
    assert arm != lv5150.Arm.lab_volt_5150()
    with pytest.raises(TypeError):
        hash(arm)


def test_repr() -> None:
    assert repr(lv5150.Arm.lab_volt_5150()) == (
        "Arm('Lab-Volt 5150', d1=0.2554, a1=0.0, a2=0.19025, a3=0.19025, a4=0.0, d5=0.115)"
    )
    assert repr(custom_arm()).startswith("Arm('custom arm', d1=0.3")


def test_process_pool_spawn() -> None:
    arm = custom_arm()
    qs = np.random.default_rng(0).uniform(-1, 1, (4, 100, 5))
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        poses = list(pool.map(operator.methodcaller("fk", qs[0]), [arm]))
        arms = list(pool.map(copy.copy, [arm, arm]))
        solved = list(pool.map(lv5150.Arm.ik_batch, [arm] * 4, [arm.fk(q) for q in qs], qs))
    np.testing.assert_array_equal(poses[0], arm.fk(qs[0]))
    assert arms == [arm, arm]
    for (q, ok), q0 in zip(solved, qs):
        assert ok.all()
        np.testing.assert_allclose(q, q0, atol=1e-8)


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(), reason="no fork")
@pytest.mark.filterwarnings("ignore:This process .* is multi-threaded:DeprecationWarning")
def test_process_pool_fork_after_parallel_batch() -> None:
    # The parent's worker threads do not survive fork: a child must build its own pool.
    arm = lv5150.Arm.lab_volt_5150()
    Ts = np.tile(arm.fk(arm.home), (5000, 1, 1))
    assert arm.ik_batch(Ts)[1].all()  # starts the parent's pool
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
        ok = pool.submit(operator.methodcaller("ik_batch", Ts), arm).result(timeout=60)[1]
    assert ok.all()


class _Tampered:
    """Pickles as an Arm's own state with its dynamics model's JSON changed by `change`."""

    def __init__(self, arm: lv5150.Arm, change) -> None:
        restore, args = arm.__reduce__()
        args = list(args)
        state = json.loads(args[4])
        change(state)
        args[4] = json.dumps(state)
        self.reduced = (restore, tuple(args))

    def __reduce__(self):
        return self.reduced


def _set(path, value):
    def change(state):
        *head, last = path
        for key in head:
            state = state[key]
        state[last] = value
    return change


@pytest.mark.parametrize(
    "path, value, says",
    [
        (("chain", "frames", 2, "rotation"), [0.0, 0.0, 0.0, 1e200], "rotation quaternion"),
        (("chain", "frames", 1, "rotation"), [0.0, 0.0, 0.0, 0.0], "rotation quaternion"),
        (("chain", "frames", 3, "translation"), [1e300, 0.0, 0.0], "translation"),
        (("chain", "axes", 2), [0.0, 0.0, 0.0], "not a unit vector"),
        (("links", 1, "mass"), -1.0, "body 1"),
        (("gravity",), [0.0, 0.0, 1e9], "gravity"),
    ],
)
def test_a_tampered_dynamics_model_is_refused_on_unpickling(path, value, says) -> None:
    # Issue 25, item 9: a pickle whose dynamics chain was changed loaded, and its torques
    # were NaN; the restored model now goes through the checks of a loaded one.
    arm = lv5150.Arm.lab_volt_5150()
    data = pickle.dumps(_Tampered(arm, _set(path, value)))
    with pytest.raises(ValueError, match="not a pickled lv5150.Arm") as caught:
        pickle.loads(data)
    assert says in str(caught.value)
    # The untouched state still loads, with finite torques.
    back = pickle.loads(pickle.dumps(_Tampered(arm, lambda state: None)))
    assert back == arm and np.isfinite(back.gravity_torques(np.zeros(5))).all()
