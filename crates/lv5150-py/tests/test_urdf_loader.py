"""Arm.from_urdf / Arm.from_urdf_string on the real URDFs of ../shared/robots: the loader's
options, the properties a URDF arm has (base and tool links, gripper joints, fit error,
missing meshes), exactness to the file, and pickling."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import numpy as np
import pytest

import lv5150
from conftest import random_configs
from urdf_chain import UrdfChain

ROBOTS = Path(__file__).resolve().parents[3].parent / "shared" / "robots"
SO101 = ROBOTS / "so101" / "so101.urdf"
WX250 = ROBOTS / "wx250" / "wx250.urdf"
YOUBOT = ROBOTS / "youbot_arm" / "youbot_arm.urdf"
LAB_VOLT = Path(__file__).resolve().parents[3] / "assets" / "lv5150" / "lv5150.urdf"

pytestmark = pytest.mark.skipif(not SO101.exists(), reason="../shared/robots not present")

CASES = [
    (SO101, "base_link", "gripper_frame_link", ["gripper"]),
    (WX250, "wx250/base_link", "wx250/ee_gripper_link", None),
    (YOUBOT, "arm_link_0", "gripper_palm_link", None),
]


@pytest.mark.parametrize(("path", "base", "tool", "grippers"), CASES, ids=["so101", "wx250", "youbot"])
def test_properties_and_exact_fk(path: Path, base: str, tool: str, grippers) -> None:
    arm = lv5150.Arm.from_urdf(path, tool_link=tool, base_link=base)
    assert arm.base_link == base and arm.tool_link == tool
    if grippers is not None:
        assert arm.gripper_joints == grippers
    assert all(isinstance(g, str) for g in arm.gripper_joints)
    fit = arm.fit_error
    assert isinstance(fit, tuple) and len(fit) == 2 and all(v >= 0.0 for v in fit)
    assert fit[0] < 1e-3 and fit[1] < 1e-2
    assert arm.missing_meshes == []
    chain = UrdfChain(path)
    assert chain.joints_to(tool)[-5:] == arm.joint_names
    root_from_base = chain.fk(base, {})
    for q in random_configs(arm, 100, seed=41):
        world = chain.fk(tool, dict(zip(arm.joint_names, q)))
        np.testing.assert_allclose(root_from_base @ arm.fk(q), world, atol=1e-12)
        # IK is exact to the file's chain, whatever the fit error.
        T = arm.fk(q)
        np.testing.assert_allclose(arm.fk(arm.ik(T, current=q)), T, atol=1e-10)


def test_defaults_are_the_loader_rule() -> None:
    so101 = lv5150.Arm.from_urdf(SO101)
    assert (so101.base_link, so101.tool_link) == ("base_link", "gripper_frame_link")
    youbot = lv5150.Arm.from_urdf(YOUBOT)
    assert youbot.base_link == "base_link"  # the root, above arm_link_0
    assert youbot.joint_names == lv5150.Arm.from_urdf(YOUBOT, base_link="arm_link_0").joint_names


def test_from_urdf_string_and_base_dir() -> None:
    xml = SO101.read_text()
    from_file = lv5150.Arm.from_urdf(SO101)
    bare = lv5150.Arm.from_urdf_string(xml, base_dir="/nonexistent")
    assert bare.missing_meshes, "relative meshes cannot resolve against a missing folder"
    for entry in bare.missing_meshes:
        assert isinstance(entry, tuple) and len(entry) == 3 and all(isinstance(v, str) for v in entry)
    assert {link for link, _, _ in bare.missing_meshes} <= {"base_link", "shoulder_link", "upper_arm_link",
                                                            "lower_arm_link", "wrist_link", "gripper_link",
                                                            "moving_jaw_so101_v1_link"}
    found = lv5150.Arm.from_urdf_string(xml, base_dir=SO101.parent)
    assert found.missing_meshes == []
    q = random_configs(from_file, 20, seed=42)
    np.testing.assert_array_equal(found.fk(q), from_file.fk(q))
    np.testing.assert_array_equal(bare.fk(q), from_file.fk(q))
    assert found.joint_names == from_file.joint_names and found.fit_error == from_file.fit_error


def test_tolerance() -> None:
    # The SO-101's CAD-rounded axes are parallel only to ~4e-6 rad: not of the family strictly.
    with pytest.raises(lv5150.ModelError):
        lv5150.Arm.from_urdf(SO101, tolerance=1e-9)
    assert lv5150.Arm.from_urdf(SO101, tolerance=1e-2).tool_link == "gripper_frame_link"
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="tolerance"):
            lv5150.Arm.from_urdf(SO101, tolerance=bad)


def test_links_that_are_not_there() -> None:
    with pytest.raises(lv5150.ModelError, match="nope"):
        lv5150.Arm.from_urdf(SO101, base_link="nope")
    with pytest.raises(lv5150.ModelError, match="nope"):
        lv5150.Arm.from_urdf(SO101, tool_link="nope")


def test_package_paths() -> None:
    arm = lv5150.Arm.from_urdf(WX250, package_paths=[WX250.parent])
    assert arm.missing_meshes == []
    xml = WX250.read_text()
    lost = lv5150.Arm.from_urdf_string(xml, base_dir="/nonexistent")
    found = lv5150.Arm.from_urdf_string(xml, base_dir="/nonexistent", package_paths=[str(WX250.parent)])
    assert lost.missing_meshes and not found.missing_meshes
    assert all(ref.startswith("package://") for _, ref, _ in lost.missing_meshes)


def test_builtin_and_dh_arms_have_no_urdf_properties() -> None:
    for arm in (lv5150.Arm.lab_volt_5150(), lv5150.Arm.from_dh(0.25, 0.19, 0.19, 0.1)):
        assert arm.base_link is None and arm.tool_link is None
        assert arm.gripper_joints == [] and arm.fit_error is None and arm.missing_meshes == []
    lab = lv5150.Arm.from_urdf(LAB_VOLT)
    assert lab.fit_error is not None and max(lab.fit_error) < 1e-12
    assert lab.gripper_joints == ["finger_left_joint"]  # the right finger mimics it


def test_pickle_keeps_the_urdf_properties() -> None:
    arm = lv5150.Arm.from_urdf(SO101)
    bare = lv5150.Arm.from_urdf_string(SO101.read_text(), base_dir="/nonexistent")
    # With a collision model (the Lab-Volt's: the SO-101's meshes take the core long to hull).
    lab = lv5150.Arm.from_urdf(LAB_VOLT, collision=True).with_sphere("ball", [0.3, 0.0, 0.1], 0.05)
    for a in (arm, bare, lab):
        for back in (pickle.loads(pickle.dumps(a)), copy.deepcopy(a)):
            assert back == a
            for prop in ("base_link", "tool_link", "joint_names", "gripper_joints", "fit_error", "missing_meshes"):
                assert getattr(back, prop) == getattr(a, prop), prop
            q = random_configs(a, 20, seed=43)
            np.testing.assert_array_equal(back.fk(q), a.fk(q))
            T = a.fk(q[0])
            np.testing.assert_array_equal(
                back.ik(T, current=q[0], check_collisions=False), a.ik(T, current=q[0], check_collisions=False)
            )
            assert back.has_collision == a.has_collision
    assert arm != bare  # the missing meshes differ


def test_loader_errors_are_model_errors(tmp_path: Path) -> None:
    xml = SO101.read_text()
    # A mimic joint following itself through a circle.
    cycle = xml.replace("</robot>", """
  <link name="a"/><link name="b"/>
  <joint name="ja" type="revolute"><parent link="base_link"/><child link="a"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="jb"/></joint>
  <joint name="jb" type="revolute"><parent link="base_link"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="ja"/></joint>
</robot>""")
    with pytest.raises(lv5150.ModelError, match="mimic"):
        lv5150.Arm.from_urdf_string(cycle, base_dir=SO101.parent)
    # A collision model needs its meshes: the message names the mesh.
    with pytest.raises(lv5150.ModelError, match="mesh"):
        lv5150.Arm.from_urdf_string(xml, base_dir=tmp_path, collision=True)
    with pytest.raises(lv5150.ModelError, match="revolute joints"):
        lv5150.Arm.from_urdf(SO101, tool_link="upper_arm_link")


def _two_tips_urdf() -> str:
    """The corpus's minimal arm with a second tool-named link beside `tool`: a tie."""
    text = (Path(__file__).parents[3] / "tests/urdf_corpus/valid_minimal.urdf").read_text()
    extra = (
        '<link name="tool_b"/>'
        '<joint name="tool_b_joint" type="fixed"><parent link="l5"/><child link="tool_b"/>'
        '<origin xyz="0 0 -0.08"/></joint>'
    )
    return text.replace("</robot>", extra + "</robot>")


def test_tool_link_alternatives_name_the_tied_links() -> None:
    arm = lv5150.Arm.from_urdf_string(_two_tips_urdf())
    assert arm.tool_link == "tool" and arm.tool_link_alternatives == ["tool_b"]
    # Kept through a pickle; named, the choice is clear.
    assert pickle.loads(pickle.dumps(arm)).tool_link_alternatives == ["tool_b"]
    chosen = lv5150.Arm.from_urdf_string(_two_tips_urdf(), tool_link="tool_b")
    assert chosen.tool_link == "tool_b" and chosen.tool_link_alternatives == []
    assert lv5150.Arm.lab_volt_5150().tool_link_alternatives == []
