"""Ctrl-C inside long core calls: planning and the collision model's pair search stop at a
SIGINT with KeyboardInterrupt, within a small part of their length, and leave the arm as it
was."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path
from typing import Callable, List
from xml.etree import ElementTree

import numpy as np
import pytest

import lv5150

ROOT = Path(__file__).resolve().parents[3]
LAB_VOLT_URDF = ROOT / "assets" / "lv5150" / "lv5150.urdf"


def interrupted_promptly(call: Callable[[], object]) -> float:
    """Sends SIGINT 50 ms into `call`; returns the seconds from the signal to the
    KeyboardInterrupt. Fails when the call ends normally after a signal sent during it.

    On a loaded machine the thread that sends the signal may not run before the call is over;
    such an attempt proves nothing and is made again (three at most)."""
    for _ in range(3):
        sent: List[float] = []
        timer = threading.Timer(
            0.05, lambda: (sent.append(time.perf_counter()), os.kill(os.getpid(), signal.SIGINT))
        )
        timer.start()
        try:
            call()
            finished = time.perf_counter()
            try:
                timer.join()
                time.sleep(0.01)  # a signal sent after the call is handled here
            except KeyboardInterrupt:
                pass
            assert not sent or sent[0] >= finished - 1e-3, "a signal during the call did not stop it"
            continue
        except KeyboardInterrupt:
            stopped = time.perf_counter()
        timer.join()
        return stopped - sent[0]
    pytest.skip("the signal thread never ran during the call (machine too loaded)")


def test_ctrl_c_stops_a_long_line() -> None:
    arm = lv5150.Arm.lab_volt_5150()
    start = arm.ik_xyzpr([0.2, -0.15, 0.08], np.radians(-90), 0.0)
    T = arm.fk(start)
    T[1, 3] += 0.3
    # A step that gives about a million samples: seconds of work.
    delay = interrupted_promptly(lambda: arm.plan_line(start, T, step=3.1e-7))
    assert delay < 0.5, delay
    # The arm is untouched: the same line at a usual step plans as before.
    plan = arm.plan_line(start, T)
    assert np.allclose(plan["tool"][-1], T[:3, 3])


def crowded_urdf(boxes: int) -> str:
    """The Lab-Volt's URDF with `boxes` collision boxes on the forearm and as many on the
    gripper: a pair search of boxes² part pairs at every sampled configuration."""
    tree = ElementTree.parse(LAB_VOLT_URDF)
    links = tree.getroot().findall("link")
    for link in (links[3], links[5]):
        for k in range(boxes):
            collision = ElementTree.SubElement(link, "collision")
            ElementTree.SubElement(collision, "origin", xyz=f"{0.0004 * k} 0 {0.0004 * k}", rpy="0 0 0")
            geometry = ElementTree.SubElement(collision, "geometry")
            ElementTree.SubElement(geometry, "box", size="0.04 0.04 0.04")
    return ElementTree.tostring(tree.getroot(), encoding="unicode")


def test_ctrl_c_stops_a_long_collision_model_build() -> None:
    xml = crowded_urdf(250)  # about 3.5 s of pair search uninterrupted (release, 2 cores)
    delay = interrupted_promptly(
        lambda: lv5150.Arm.from_urdf_string(xml, base_dir=str(LAB_VOLT_URDF.parent), collision=True)
    )
    assert delay < 0.5, delay
