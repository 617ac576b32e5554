"""The examples of every docstring (the package, `Arm`, `Candidate`, `Tracker`, `TrackStatus`,
`lv5150.lerobot`, `lv5150.calibration`) run as
doctests, so that what `help(lv5150.Arm)` shows is what the code does."""

from __future__ import annotations

import doctest
import inspect
from pathlib import Path
from typing import Iterator, Tuple

import numpy as np
import pytest

import lv5150
import lv5150.calibration
import lv5150.lerobot

ROOT = Path(__file__).resolve().parents[3]
SO101 = ROOT.parent / "shared" / "robots" / "so101" / "so101.urdf"
GLOBS = {
    "np": np,
    "lv5150": lv5150,
    "LAB_VOLT_URDF": str(ROOT / "assets" / "lv5150" / "lv5150.urdf"),
    "SO101_URDF": str(SO101),
    "RobotKinematics": lv5150.lerobot.RobotKinematics,
    # lv5150.calibration's names, as its own docstrings use them.
    **{name: getattr(lv5150.calibration, name) for name in lv5150.calibration.__all__},
}


CLASSES = (
    lv5150.Arm,
    lv5150.Candidate,
    lv5150.Tracker,
    lv5150.TrackStatus,
    lv5150.lerobot.RobotKinematics,
    lv5150.calibration.Calibration,
    lv5150.calibration.MotorCalibration,
)


def documented() -> Iterator[Tuple[str, object]]:
    yield "lv5150", lv5150
    yield "lv5150.lerobot", lv5150.lerobot
    yield "lv5150.calibration", lv5150.calibration
    for fn in (
        lv5150.calibration.read_calibration,
        lv5150.calibration.write_calibration,
        lv5150.calibration.calibration_from_dict,
        lv5150.calibration.normalize,
        lv5150.calibration.unnormalize,
    ):
        yield f"lv5150.calibration.{fn.__name__}", fn
    for cls in CLASSES:
        yield cls.__name__, cls
        for name, member in vars(cls).items():
            if not name.startswith("_") and getattr(member, "__doc__", None):
                yield f"{cls.__name__}.{name}", member


def public_members(cls: type) -> Iterator[str]:
    for name, member in vars(cls).items():
        if not name.startswith("_") and (callable(member) or inspect.isdatadescriptor(member)):
            yield name


@pytest.mark.parametrize(("name", "obj"), list(documented()), ids=lambda v: v if isinstance(v, str) else "")
def test_docstring_examples(name: str, obj: object) -> None:
    doc = inspect.getdoc(obj) or ""
    if "SO101_URDF" in doc and not SO101.exists():
        pytest.skip("../shared/robots/so101 not present")
    test = doctest.DocTestParser().get_doctest(doc, dict(GLOBS), name, None, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list = []
    runner.run(test, out=report.append)
    assert runner.failures == 0, f"in {name}'s docstring:\n" + "".join(report)


@pytest.mark.parametrize("cls", CLASSES)
def test_every_public_member_has_a_docstring_with_an_example(cls: type) -> None:
    missing = []
    for name in public_members(cls):
        doc = inspect.getdoc(getattr(cls, name)) or ""
        if ">>>" not in doc:
            missing.append(name)
    assert not missing, f"{cls.__name__} members without an example: {missing}"


def test_help_reads_like_a_reference() -> None:
    text = lv5150.Arm.__doc__ or ""
    assert "Metres and radians" in text
    ik = inspect.getdoc(lv5150.Arm.ik) or ""
    for word in ("Args:", "Returns:", "Raises:", "UnreachableError", "(4, 4)", "(5,)"):
        assert word in ik
