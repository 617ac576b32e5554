"""Table 2 of the paper: FK of the four configurations, and IK finding them again."""

from __future__ import annotations

import numpy as np
import pytest

import lv5150

# lv5150_kin::paper::TABLE_2: joints (deg) and the "virtual end-effector position" (mm) in the
# table-top frame. Case 4's Py is printed as 190.02 in the paper, a misprint for 90.02.
TABLE_2 = [
    (1, [45.0, 24.0, -128.0, 104.0, 0.0], [90.12, 90.12, 33.19]),
    (2, [64.65, 25.09, -103.5, 78.4, 0.0], [90.02, 190.04, 34.72]),
    (3, [45.0, 19.12, -81.12, 62.01, 0.0], [190.15, 190.15, 34.72]),
    (4, [25.35, 25.1, -103.5, 78.41, 0.0], [190.04, 90.02, 34.72]),
]


@pytest.mark.parametrize(("case", "joints_deg", "virtual_mm"), TABLE_2)
def test_fk_matches_table_2(arm: lv5150.Arm, case: int, joints_deg: list, virtual_mm: list) -> None:
    T = arm.fk(np.radians(joints_deg))
    assert T.shape == (4, 4) and T.dtype == np.float64
    np.testing.assert_allclose(T[:3, 3] * 1e3, virtual_mm, atol=0.3, err_msg=f"case {case}")
    np.testing.assert_allclose(T[3], [0, 0, 0, 1])


@pytest.mark.parametrize(("case", "joints_deg", "virtual_mm"), TABLE_2)
def test_ik_finds_table_2(arm: lv5150.Arm, case: int, joints_deg: list, virtual_mm: list) -> None:
    q = np.radians(joints_deg)
    T = arm.fk(q)
    solutions = [c.q for c in arm.ik_candidates(T) if c.status == "solution"]
    assert any(np.allclose(s, q, atol=1e-9) for s in solutions), f"case {case}"
    # From the paper's configuration itself, the nearest solution is that configuration.
    np.testing.assert_allclose(arm.ik(T, current=q), q, atol=1e-9)
    np.testing.assert_allclose(arm.fk(arm.ik(T)), T, atol=1e-12)


def test_paper_pose_in_three_lines() -> None:
    arm = lv5150.Arm.lab_volt_5150()
    q = arm.ik(arm.fk(np.radians([45.0, 19.12, -81.12, 62.01, 0.0])))
    np.testing.assert_allclose(np.degrees(q), [45.0, 19.12, -81.12, 62.01, 0.0], atol=1e-9)


def test_table_2_as_a_batch(arm: lv5150.Arm) -> None:
    qs = np.radians([row[1] for row in TABLE_2])
    Ts = arm.fk(qs)
    assert Ts.shape == (4, 4, 4)
    np.testing.assert_allclose(Ts[:, :3, 3] * 1e3, [row[2] for row in TABLE_2], atol=0.3)
    q, ok = arm.ik_batch(Ts, current=qs)
    assert ok.all()
    np.testing.assert_allclose(q, qs, atol=1e-9)
