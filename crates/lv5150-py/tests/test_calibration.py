"""lv5150.calibration: LeRobot calibration files, LeRobot's normalisation formulas, servo
readings <-> URDF joints, the calibrated ranges as limits, and a recorded command replayed
through FK and the tracker giving the same joints. The calibration file is the project's own
(tests/data/so101_follower_calibration.json, made-up values of the kind LeRobot writes)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import lv5150
from lv5150.calibration import (
    Calibration,
    MotorCalibration,
    normalize,
    read_calibration,
    unnormalize,
    write_calibration,
)
from lv5150.lerobot import RobotKinematics

HERE = Path(__file__).resolve().parent
FILE = HERE / "data" / "so101_follower_calibration.json"
ROOT = Path(__file__).resolve().parents[3]
SO101 = ROOT.parent / "shared" / "robots" / "so101" / "so101.urdf"
needs_so101 = pytest.mark.skipif(not SO101.exists(), reason="../shared/robots/so101 not present")
MOTORS = ["shoulder_pan", "shoulder_lift", "elbow_flex", "wrist_flex", "wrist_roll"]


@pytest.fixture(scope="module")
def so101() -> lv5150.Arm:
    if not SO101.exists():
        pytest.skip("../shared/robots/so101 not present")
    return lv5150.Arm.from_urdf(SO101)


def test_reads_and_writes_the_file(tmp_path: Path) -> None:
    motors = read_calibration(FILE)
    assert list(motors) == MOTORS + ["gripper"]
    assert motors["elbow_flex"] == MotorCalibration(3, 0, 905, 960, 3010)
    out = tmp_path / "again.json"
    write_calibration(out, motors)
    assert read_calibration(out) == motors
    assert json.loads(out.read_text()) == json.loads(FILE.read_text())


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"id": 1, "drive_mode": 0, "homing_offset": 0, "range_min": 5}, "missing"),
        ({"id": 1, "drive_mode": 0, "homing_offset": 0.5, "range_min": 5, "range_max": 9}, "integer"),
        ({"id": 1, "drive_mode": 0, "homing_offset": 0, "range_min": 5, "range_max": 5}, "equal"),
        ("nope", "expected an object"),
    ],
)
def test_refuses_bad_entries(tmp_path: Path, entry: object, message: str) -> None:
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"m": entry}))
    with pytest.raises(ValueError, match=message):
        read_calibration(p)


def test_lerobot_formulas() -> None:
    """LeRobot's MotorsBus._normalize / _unnormalize, worked by hand for a 4096-tick servo."""
    m = MotorCalibration(1, 0, 0, 1000, 3000)  # mid 2000
    # degrees: (present - mid) * 360 / 4095, not clamped.
    assert normalize(m, 2000.0) == 0.0
    assert normalize(m, 4095.0) == pytest.approx(2095 * 360 / 4095)
    assert unnormalize(m, 90.0) == pytest.approx(2000 + 90 * 4095 / 360)
    # range_m100_100: clamped to the range, negated for drive_mode 1.
    assert normalize(m, [500, 1000, 1500, 3000, 3500], "range_m100_100").tolist() == [-100, -100, -50, 100, 100]
    flipped = MotorCalibration(1, 1, 0, 1000, 3000)
    assert normalize(flipped, 1500, "range_m100_100") == 50.0
    assert unnormalize(flipped, 50.0, "range_m100_100") == 1500.0
    # range_0_100 (the gripper): 100 - value for drive_mode 1.
    assert normalize(m, 2500, "range_0_100") == 75.0
    assert normalize(flipped, 2500, "range_0_100") == 25.0
    assert unnormalize(m, 150.0, "range_0_100") == 3000.0
    with pytest.raises(ValueError, match="mode"):
        normalize(m, 1.0, "radians")
    with pytest.raises(TypeError):
        normalize(m, np.array([1j]))


def test_round_trips_of_the_conversions() -> None:
    rng = np.random.default_rng(0)
    for mode in ("degrees", "range_m100_100"):
        for signs in (np.ones(5), np.array([1, -1, 1, -1, 1])):
            c = Calibration(FILE, MOTORS, norm_mode=mode, signs=signs, offsets=rng.uniform(-0.3, 0.3, 5))
            lo = np.array([m.range_min for m in c.motors], dtype=float)
            hi = np.array([m.range_max for m in c.motors], dtype=float)
            present = rng.uniform(lo, hi, size=(50, 5))
            q = c.joints_from_present(present)
            np.testing.assert_allclose(c.present_from_joints(q), present, atol=1e-9)
            values = c.normalized_from_present(present)
            np.testing.assert_allclose(c.joints_from_normalized(values), q, atol=1e-12)
            np.testing.assert_allclose(c.normalized_from_joints(q), values, atol=1e-9)
            # The limits are the range's ends, ordered.
            ends = np.sort(c.joints_from_present(np.stack([lo, hi])), axis=0).T
            np.testing.assert_allclose(c.limits, ends)
            assert (c.limits[:, 0] < c.limits[:, 1]).all()
    # Homing: the firmware's Present_Position = Actual_Position - homing_offset.
    c = Calibration(FILE, MOTORS)
    offsets = np.array([112, -1008, 905, -331, 1520])
    np.testing.assert_array_equal(c.present_from_actual(offsets + 2000), np.full(5, 2000.0))


def test_refuses_bad_arguments() -> None:
    with pytest.raises(ValueError, match="no motor"):
        Calibration(FILE, MOTORS[:4] + ["wrist_twist"])
    with pytest.raises(ValueError, match="five"):
        Calibration(FILE, MOTORS[:4])
    with pytest.raises(ValueError, match="signs"):
        Calibration(FILE, MOTORS, signs=[1, 1, 1, 1, 2])
    with pytest.raises(ValueError, match="mode"):
        Calibration(FILE, MOTORS, norm_mode="range_0_100")
    c = Calibration(FILE, MOTORS)
    with pytest.raises(ValueError, match=r"\(\.\.\., 5\)"):
        c.joints_from_present([1.0, 2.0])
    with pytest.raises(TypeError):
        c.joints_from_present(np.zeros(5, dtype=complex))
    assert "Calibration(" in repr(c)


@needs_so101
def test_calibrated_ranges_are_the_limits(so101: lv5150.Arm) -> None:
    c = Calibration(FILE, so101)
    arm = c.apply(so101)
    deg = np.degrees(arm.limits)
    file_deg = np.degrees(so101.limits)
    # Wider than the file's: the pan (110.8 vs 110), the roll (a full turn vs -157/+163).
    assert deg[0, 1] == pytest.approx(1260 * 360 / 4095) and deg[0, 1] > file_deg[0, 1]
    np.testing.assert_allclose(deg[4], [-180.0, 180.0])
    # Narrower than the file's: the elbow (90.1 vs 96.8).
    assert deg[2, 1] == pytest.approx(1025 * 360 / 4095) and deg[2, 1] < file_deg[2, 1]
    # Only the limits changed.
    q = np.radians([10.0, 20.0, 30.0, 40.0, 50.0])
    np.testing.assert_array_equal(arm.fk(q), so101.fk(q))
    with pytest.raises(ValueError, match="not this calibration's"):
        Calibration(FILE, list("abcde"), motor_names=MOTORS).apply(so101)


@needs_so101
def test_recorded_command_replayed_through_fk_and_the_tracker(so101: lv5150.Arm) -> None:
    """A command recorded as LeRobot records it (normalised degrees, 30 fps, the roll turning
    to 170 degrees, past the file's limit but within the calibrated full turn): its FK replayed
    through the tracker on the calibrated arm gives the same joints back, tick by tick."""
    c = Calibration(FILE, so101)
    arm = c.apply(so101)
    t = np.arange(300) / 30.0
    recorded = np.stack(
        [
            40 * np.sin(0.5 * t),
            -20 + 30 * np.sin(0.3 * t + 1),
            10 + 40 * np.sin(0.4 * t),
            50 * np.sin(0.6 * t + 0.5),
            170 * np.sin(0.25 * t),
        ],
        axis=1,
    )
    q_recorded = c.joints_from_normalized(recorded)
    poses = arm.fk(q_recorded)
    tracker = lv5150.Tracker(arm, q_recorded[0])
    replayed = np.array([tracker.step(T, 1 / 30) for T in poses])
    np.testing.assert_allclose(arm.fk(replayed), poses, atol=1e-10)
    np.testing.assert_allclose(c.normalized_from_joints(replayed), recorded, atol=1e-7)
    # The same through the servo ticks.
    ticks = c.present_from_normalized(recorded)
    np.testing.assert_allclose(c.present_from_joints(replayed), ticks, atol=1e-7)
    # On the file's own limits the roll cannot follow past 163 degrees.
    plain = lv5150.Tracker(so101, np.clip(q_recorded[0], so101.limits[:, 0], so101.limits[:, 1]))
    capped = np.array([plain.step(T, 1 / 30) for T in poses])
    assert np.degrees(capped[:, 4]).max() <= np.degrees(so101.limits[4, 1]) + 1e-9


@needs_so101
def test_robot_kinematics_on_lerobot_values(so101: lv5150.Arm) -> None:
    """With calibration=, the drop-in reads and returns the bus's normalised values."""
    for mode in ("degrees", "range_m100_100"):
        c = Calibration(FILE, so101, norm_mode=mode)
        kin = RobotKinematics(SO101, calibration=c, joint_names=MOTORS + ["gripper"], fps=30)
        np.testing.assert_allclose(kin.arm.limits, c.limits)
        obs = c.normalized_from_joints(np.radians([5.0, -10.0, 20.0, 30.0, 170.0]))
        obs = np.append(obs, 42.0)  # the gripper, range_0_100
        T = kin.forward_kinematics(obs)
        np.testing.assert_array_equal(T, kin.arm.fk(c.joints_from_normalized(obs[:5])))
        got = kin.inverse_kinematics(obs, T)
        np.testing.assert_allclose(got, obs, atol=1e-7)
        assert got[5] == 42.0
