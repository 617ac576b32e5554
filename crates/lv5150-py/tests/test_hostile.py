"""Inputs made to break the bindings: batches too large to hold, and exceptions raised while
an argument is converted. Each ends in the exception Python users expect, never an abort."""

import numpy as np
import pytest

import lv5150


@pytest.fixture(scope="module")
def arm() -> lv5150.Arm:
    return lv5150.Arm.lab_volt_5150()


def test_a_batch_too_large_to_hold_raises_memory_error(arm: lv5150.Arm) -> None:
    # A zero-stride view costs nothing; its result (10^9 poses) cannot be held.
    q = np.broadcast_to(arm.home, (10**9, 5))
    with pytest.raises(MemoryError, match="does not fit"):
        arm.fk(q)
    T = np.broadcast_to(arm.fk(arm.home), (10**9, 4, 4))
    with pytest.raises(MemoryError):
        arm.ik_batch(T)
    with pytest.raises(MemoryError):
        arm.ik_candidates_batch(T)
    # And the arm still works afterwards.
    assert arm.fk(arm.home).shape == (4, 4)


class _Raises:
    def __init__(self, exc: BaseException) -> None:
        self.exc = exc

    def __array__(self, *args: object, **kwargs: object) -> np.ndarray:
        raise self.exc


@pytest.mark.parametrize("exc", [KeyboardInterrupt(), MemoryError()])
def test_exceptions_during_conversion_pass_through(arm: lv5150.Arm, exc: BaseException) -> None:
    with pytest.raises(type(exc)):
        arm.fk(_Raises(exc))
    with pytest.raises(type(exc)):
        arm.ik(_Raises(exc))


def test_a_conversion_problem_is_still_a_type_error(arm: lv5150.Arm) -> None:
    with pytest.raises(TypeError, match="array of real numbers"):
        arm.fk(object())
