"""Arm.from_urdf: the repository's URDF files of the family."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

import lv5150
from conftest import random_configs, wrap

ASSETS = Path(__file__).resolve().parents[3] / "assets"
LV5150_URDF = ASSETS / "lv5150" / "lv5150.urdf"
YOUBOT_URDF = ASSETS / "youbot" / "youbot_arm.urdf"

pytestmark = pytest.mark.skipif(not LV5150_URDF.exists(), reason="repository assets not present")


def test_lab_volt_urdf_matches_the_preset(arm: lv5150.Arm) -> None:
    urdf = lv5150.Arm.from_urdf(LV5150_URDF)
    assert urdf.joint_names == arm.joint_names
    q = random_configs(arm, 200, seed=21)
    np.testing.assert_allclose(urdf.fk(q), arm.fk(q), atol=1e-12)
    assert lv5150.Arm.from_urdf(str(LV5150_URDF)) == urdf


@pytest.mark.skipif(not YOUBOT_URDF.exists(), reason="no youbot URDF")
def test_youbot_round_trip() -> None:
    youbot = lv5150.Arm.from_urdf(YOUBOT_URDF)
    assert pickle.loads(pickle.dumps(youbot)) == youbot
    for q in random_configs(youbot, 100, seed=22):
        T = youbot.fk(q)
        sols = [c.q for c in youbot.ik_candidates(T, current=q) if c.status == "solution"]
        assert any(np.abs(wrap(s - q)).max() < 1e-7 for s in sols)
        np.testing.assert_allclose(youbot.fk(youbot.ik(T, current=q)), T, atol=1e-9)


def test_tool_link(arm: lv5150.Arm) -> None:
    with pytest.raises(lv5150.ModelError, match='no link "nope"'):
        lv5150.Arm.from_urdf(LV5150_URDF, tool_link="nope")


def test_urdf_errors(tmp_path: Path) -> None:
    with pytest.raises(lv5150.ModelError, match="cannot read the URDF"):
        lv5150.Arm.from_urdf(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(lv5150.ModelError):
        lv5150.Arm.from_urdf(bad)
    with pytest.raises(TypeError):
        lv5150.Arm.from_urdf(3)  # type: ignore[arg-type]
