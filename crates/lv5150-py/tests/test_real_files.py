"""Issue 25, real files that must load and solve: doubtful inertias load with warnings (and
the dynamics warn), limits written +-3.14158 take q = +-pi, the file's zero pose reads roll 0.
The files are the core's generated corpus (tests/urdf_corpus, by its generate.py)."""

from __future__ import annotations

import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest

import lv5150

CORPUS = Path(__file__).resolve().parents[3] / "tests" / "urdf_corpus"


def corpus(name: str) -> lv5150.Arm:
    return lv5150.Arm.from_urdf(CORPUS / f"{name}.urdf")


def test_an_inertia_breaking_the_triangle_inequality_loads_with_a_warning() -> None:
    arm = corpus("inertia_triangle")
    [(kind, link, message)] = arm.warnings
    assert (kind, link) == ("inertia", "l3")
    assert "triangle inequality" in message and "doubtful" in message
    # The kinematics are the file's.
    q = np.radians([20.0, 40.0, -70.0, 20.0, 10.0])
    assert np.allclose(arm.ik(arm.fk(q), q), q, atol=1e-9)
    # Every dynamics call that rests on it says so.
    with pytest.warns(lv5150.InertiaWarning, match="l3"):
        tau = arm.gravity_torques(q)
    assert np.all(np.isfinite(tau))
    with pytest.warns(lv5150.InertiaWarning):
        arm.mass_matrix(q)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(lv5150.InertiaWarning):
            arm.inverse_dynamics(q, np.zeros(5), np.zeros(5))
    # Strictly, refused by name.
    with pytest.raises(lv5150.ModelError, match=r'"l3".*triangle'):
        lv5150.Arm.from_urdf(CORPUS / "inertia_triangle.urdf", strict_inertia=True)
    # The warnings survive pickling.
    assert pickle.loads(pickle.dumps(arm)).warnings == arm.warnings


def test_a_non_positive_definite_inertia_fixed_to_the_base_is_left_out_quietly() -> None:
    arm = corpus("inertia_not_pd_fixed")
    [(kind, link, message)] = arm.warnings
    assert (kind, link) == ("inertia", "base_plate")
    assert "fixed to the base" in message
    # No joint carries it: the dynamics do not warn (filterwarnings = error).
    arm.gravity_torques(np.zeros(5))
    assert lv5150.Arm.from_urdf(CORPUS / "valid_minimal.urdf").warnings == []


def test_limits_of_3_14158_take_a_target_needing_pi() -> None:
    arm = corpus("limits_pi")
    assert arm.limits[4, 1] == 3.14158
    q = np.array([0.3, 0.4, -0.8, 0.3, np.pi])
    T = arm.fk(q)
    s = arm.ik(T, arm.home)
    assert abs(s[4]) == 3.14158
    assert np.allclose(s[:4], q[:4], atol=1e-9)
    chosen = min(
        (c for c in arm.ik_candidates(T, arm.home) if c.status == "solution"),
        key=lambda c: c.displacement,
    )
    assert chosen.clamped == [4]
    assert abs(chosen.rotation_error - (np.pi - 3.14158)) < 1e-9
    # ik_batch agrees.
    qs, ok = arm.ik_batch(np.stack([T, T]), arm.home)
    assert ok.all() and np.array_equal(qs[0], s)


def test_the_files_zero_pose_reads_roll_zero() -> None:
    arm = corpus("zero_on_limits")
    xyz, pitch, roll = arm.fk_xyzpr(np.zeros(5))
    assert abs(roll) < 1e-12 and abs(pitch + np.pi / 2) < 1e-12
    q = np.array([0.2, 0.3, 0.5, 0.1, 0.0])
    xyz, pitch, roll = arm.fk_xyzpr(q)
    assert abs(roll) < 1e-12
    s = arm.ik_xyzpr(xyz, pitch, 0.0, np.zeros(5))
    assert abs(s[4]) < 1e-9
