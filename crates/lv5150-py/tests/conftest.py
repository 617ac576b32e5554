"""Shared fixtures and helpers of the lv5150 Python tests."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

import lv5150

settings.register_profile(
    "lv5150", deadline=None, max_examples=300, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("lv5150")


@pytest.fixture(scope="session")
def arm() -> lv5150.Arm:
    return lv5150.Arm.lab_volt_5150()


def wrap(angles: np.ndarray) -> np.ndarray:
    """Angles reduced to (-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(angles)))


def random_configs(arm: lv5150.Arm, n: int, seed: int = 0, margin: float = 1e-3) -> np.ndarray:
    """Uniform configurations strictly within the arm's limits."""
    rng = np.random.default_rng(seed)
    lim = arm.limits
    return rng.uniform(lim[:, 0] + margin, lim[:, 1] - margin, size=(n, 5))
