"""Arm.from_urdf of xacro files (expanded in the core, without ROS): arguments, errors, and
the same arm as ROS's own xacro (PyPI's `xacro`, skipped when not installed) expands."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lv5150
from conftest import random_configs

ROOT = Path(__file__).resolve().parents[3]
XACRO_DIR = ROOT / "crates" / "lv5150-kin" / "tests" / "xacro"
WX250_XACRO = XACRO_DIR / "arms" / "wx250.urdf.xacro"
WX250_URDF = ROOT.parent / "shared" / "robots" / "wx250" / "wx250.urdf"


def test_xacro_arguments_name_the_links() -> None:
    arm = lv5150.Arm.from_urdf(WX250_XACRO)
    assert arm.tool_link == "wx250/ee_gripper_link"
    renamed = lv5150.Arm.from_urdf(WX250_XACRO, args={"robot_name": "left"})
    assert renamed.base_link == "left/base_link"
    q = random_configs(arm, 50, seed=3)
    np.testing.assert_array_equal(renamed.fk(q), arm.fk(q))


@pytest.mark.skipif(not WX250_URDF.exists(), reason="../shared/robots/wx250 not present")
def test_our_wx250_xacro_has_the_fk_of_its_urdf() -> None:
    file = lv5150.Arm.from_urdf(WX250_URDF)
    ours = lv5150.Arm.from_urdf(WX250_XACRO)
    q = random_configs(file, 500, seed=4)
    np.testing.assert_allclose(ours.fk(q), file.fk(q), atol=1e-12, rtol=0)
    assert ours.tool_link == file.tool_link


def test_unsupported_constructs_name_file_and_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.urdf.xacro"
    bad.write_text(
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '<link name="$(env HOME)"/>\n</robot>\n'
    )
    with pytest.raises(lv5150.ModelError, match=r"bad\.urdf\.xacro:2: \$\(env HOME\).*environment"):
        lv5150.Arm.from_urdf(bad)
    with pytest.raises(TypeError):
        lv5150.Arm.from_urdf(WX250_XACRO, args={"robot_name": 3})  # type: ignore[dict-item]


def ros_xacro(path: Path, *args: str) -> str:
    """ROS's xacro output (PyPI `xacro`, which runs without ROS for files without $(find))."""
    code = "import sys, xacro; sys.exit(xacro.main())"
    out = subprocess.run(
        [sys.executable, "-c", code, str(path), *args], capture_output=True, text=True, check=True
    )
    return out.stdout


@pytest.mark.parametrize("args", [{}, {"robot_name": "wx"}, {"meshes": "false"}])
def test_ros_xacro_expands_the_same_arm(args: dict) -> None:
    pytest.importorskip("xacro")
    text = ros_xacro(WX250_XACRO, *(f"{k}:={v}" for k, v in args.items()))
    ros = lv5150.Arm.from_urdf_string(text)
    ours = lv5150.Arm.from_urdf(WX250_XACRO, args=args)
    assert (ours.base_link, ours.tool_link, ours.gripper_joints) == (
        ros.base_link,
        ros.tool_link,
        ros.gripper_joints,
    )
    assert ours.joint_names == ros.joint_names
    np.testing.assert_array_equal(ours.limits, ros.limits)
    q = random_configs(ours, 300, seed=5)
    np.testing.assert_array_equal(ours.fk(q), ros.fk(q))
