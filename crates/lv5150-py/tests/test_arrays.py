"""Any float dtype, integer arrays, lists, and non-contiguous arrays are accepted."""

from __future__ import annotations

import numpy as np
import pytest

import lv5150
from conftest import random_configs


@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.float64, np.longdouble, np.int64, np.int32, np.uint8])
def test_dtypes(arm: lv5150.Arm, dtype) -> None:
    q = np.array([0, 1, 2, 1, 0], dtype=dtype)
    expected = arm.fk(q.astype(np.float64))
    np.testing.assert_array_equal(arm.fk(q), expected)
    np.testing.assert_array_equal(arm.fk(q[None]), expected[None])


def test_float32_pose(arm: lv5150.Arm) -> None:
    q = np.radians([45.0, 24.0, -128.0, 104.0, 0.0])
    T32 = arm.fk(q).astype(np.float32)  # orthonormal to ~1e-7: within the core's 1e-6
    q2 = arm.ik(T32, current=q)
    np.testing.assert_allclose(q2, q, atol=1e-5)
    sol, ok = arm.ik_batch(T32[None], current=q)
    assert ok[0]


def test_sequences(arm: lv5150.Arm) -> None:
    q = [0.0, 1.0, -1.0, 1.0, 0.0]
    T = arm.fk(q)
    np.testing.assert_array_equal(arm.fk(tuple(q)), T)
    np.testing.assert_allclose(arm.ik(T.tolist(), current=q), q, atol=1e-9)
    np.testing.assert_allclose(arm.ik_batch([T.tolist()], current=[q])[0][0], q, atol=1e-9)


def test_non_contiguous(arm: lv5150.Arm) -> None:
    qs = random_configs(arm, 700, seed=11)
    Ts = arm.fk(qs)
    # Every other pose, through a strided view.
    big = np.zeros((1400, 4, 4))
    big[::2] = Ts
    view = big[::2]
    assert not view.flags.c_contiguous
    np.testing.assert_array_equal(arm.ik_batch(view, current=qs)[0], arm.ik_batch(Ts, current=qs)[0])
    # Transposed storage (Fortran order) and reversed rows.
    fortran = np.asfortranarray(Ts)
    np.testing.assert_array_equal(arm.ik_batch(fortran, current=qs)[0], arm.ik_batch(Ts, current=qs)[0])
    rev = Ts[::-1]
    np.testing.assert_array_equal(arm.ik_batch(rev, current=qs[::-1])[0], arm.ik_batch(Ts, current=qs)[0][::-1])
    # Columns of a wider array.
    wide = np.zeros((700, 8))
    wide[:, 1:6] = qs
    np.testing.assert_array_equal(arm.fk(wide[:, 1:6]), Ts)
    np.testing.assert_array_equal(arm.fk(wide[3, 1:6]), Ts[3])
    # A single pose, transposed twice.
    T = np.ascontiguousarray(Ts[0].T).T
    assert not T.flags.c_contiguous
    np.testing.assert_array_equal(arm.ik(T, current=qs[0]), arm.ik(Ts[0], current=qs[0]))


def test_inputs_are_not_modified(arm: lv5150.Arm) -> None:
    qs = random_configs(arm, 10)
    Ts = arm.fk(qs)
    copy = Ts.copy()
    arm.ik_batch(Ts)
    np.testing.assert_array_equal(Ts, copy)
    assert Ts.flags.writeable


def test_outputs_are_fresh_float64(arm: lv5150.Arm) -> None:
    a = arm.home
    a[0] = 99.0
    assert arm.home[0] == 0.0
    T = arm.fk(arm.home)
    assert T.dtype == np.float64 and T.flags.c_contiguous and T.flags.writeable


def test_keyboard_interrupt_stops_a_long_batch_promptly() -> None:
    """A SIGINT during a long ik_batch raises KeyboardInterrupt well before the batch ends.

    On a loaded machine the thread that sends the signal may not run before the batch is over;
    such an attempt proves nothing and is made again (three at most)."""
    import os
    import signal
    import threading
    import time

    arm = lv5150.Arm.lab_volt_5150()
    q = np.radians([10.0, 60.0, -70.0, 40.0, 20.0])
    poses = np.ascontiguousarray(np.broadcast_to(arm.fk(q), (1_500_000, 4, 4)))
    for _ in range(3):
        sent: list = []
        timer = threading.Timer(0.05, lambda: (sent.append(time.perf_counter()), os.kill(os.getpid(), signal.SIGINT)))
        started = time.perf_counter()
        timer.start()
        try:
            arm.ik_batch(poses)
            finished = time.perf_counter()
            try:
                timer.join()
                time.sleep(0.01)  # a signal sent after the batch is handled here
            except KeyboardInterrupt:
                pass
            # The batch ran to its end: valid only if the signal came after it.
            assert not sent or sent[0] >= finished - 1e-3, "a signal during the batch did not stop it"
            continue
        except KeyboardInterrupt:
            stopped = time.perf_counter()
        timer.join()
        # The whole batch takes a second or more; the interrupt lands within a slice of it.
        assert stopped - sent[0] < 0.5, (stopped - sent[0], stopped - started)
        return
    pytest.skip("the signal thread never ran during the batch (machine too loaded)")
