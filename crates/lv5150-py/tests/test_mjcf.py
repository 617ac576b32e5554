"""Arm.from_mjcf: our MuJoCo model of the WidowX-250 has MuJoCo's own FK (the `mujoco`
package, skipped when not installed) and the shared URDF's."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import lv5150
from conftest import random_configs

ROOT = Path(__file__).resolve().parents[3]
WX250_MJCF = ROOT / "crates" / "lv5150-kin" / "tests" / "mjcf" / "wx250.xml"
WX250_URDF = ROOT.parent / "shared" / "robots" / "wx250" / "wx250.urdf"


def test_mjcf_links_and_joints() -> None:
    arm = lv5150.Arm.from_mjcf(WX250_MJCF)
    assert arm.joint_names == ["waist", "shoulder", "elbow", "wrist_angle", "wrist_rotate"]
    assert (arm.base_link, arm.tool_link) == ("world", "ee_gripper")
    other = lv5150.Arm.from_mjcf(WX250_MJCF, tool_link="gripper_link")
    assert other.tool_link == "gripper_link"


def test_mjcf_fk_equals_mujoco_s() -> None:
    mujoco = pytest.importorskip("mujoco")
    arm = lv5150.Arm.from_mjcf(WX250_MJCF)
    m = mujoco.MjModel.from_xml_path(str(WX250_MJCF))
    d = mujoco.MjData(m)
    site = m.site("ee_gripper").id
    adr = [m.jnt_qposadr[m.joint(n).id] for n in arm.joint_names]
    worst = 0.0
    for q in random_configs(arm, 500, seed=11):
        d.qpos[:] = 0.0
        d.qpos[adr] = q
        mujoco.mj_kinematics(m, d)
        T = arm.fk(q)
        worst = max(
            worst,
            np.abs(T[:3, 3] - d.site_xpos[site]).max(),
            np.abs(T[:3, :3] - d.site_xmat[site].reshape(3, 3)).max(),
        )
    assert worst < 1e-12, worst


@pytest.mark.skipif(not WX250_URDF.exists(), reason="../shared/robots/wx250 not present")
def test_mjcf_fk_equals_the_urdf_s() -> None:
    file = lv5150.Arm.from_urdf(WX250_URDF)
    ours = lv5150.Arm.from_mjcf(WX250_MJCF)
    q = random_configs(file, 500, seed=12)
    np.testing.assert_allclose(ours.fk(q), file.fk(q), atol=1e-12, rtol=0)


def test_mjcf_refusals_name_file_and_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco>\n<worldbody>\n<body><freejoint/></body>\n</worldbody>\n</mujoco>\n")
    with pytest.raises(lv5150.ModelError, match=r"bad\.xml:3: <freejoint>: free joints"):
        lv5150.Arm.from_mjcf(bad)


def test_lerobot_drop_in_takes_a_mujoco_model() -> None:
    from lv5150.lerobot import RobotKinematics

    names = ["waist", "shoulder", "elbow", "wrist_angle", "wrist_rotate"]
    kin = RobotKinematics(WX250_MJCF, target_frame_name="ee_gripper", joint_names=names)
    assert kin.arm.base_link == "world"
    q_deg = [10.0, -20.0, 30.0, 40.0, 50.0]
    T = kin.forward_kinematics(q_deg)
    np.testing.assert_allclose(T, kin.arm.fk(np.radians(q_deg)), atol=1e-12)
