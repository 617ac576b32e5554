"""An independent URDF forward kinematics for the tests: a plain product of joint origins
and joint motions from the root link to a named link, read with ElementTree (no lv5150)."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Mapping, Tuple
from xml.etree import ElementTree

import numpy as np


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()])


class UrdfChain:
    """The joints of a URDF file, and FK of any link as the product from the root."""

    def __init__(self, path: Path) -> None:
        root = ElementTree.parse(path).getroot()
        # child link -> (joint name, type, parent link, origin (4, 4), axis (3,))
        self.parent_joint: Dict[str, Tuple[str, str, str, np.ndarray, np.ndarray]] = {}
        self.limits: Dict[str, Tuple[float, float]] = {}
        for joint in root.findall("joint"):
            origin = joint.find("origin")
            xyz = _floats(origin.get("xyz") if origin is not None else None, "0 0 0")
            rpy = _floats(origin.get("rpy") if origin is not None else None, "0 0 0")
            frame = np.eye(4)
            frame[:3, :3] = _rpy(*rpy)
            frame[:3, 3] = xyz
            axis_el = joint.find("axis")
            axis = _floats(axis_el.get("xyz") if axis_el is not None else None, "1 0 0")
            parent = joint.find("parent").get("link")  # type: ignore[union-attr]
            child = joint.find("child").get("link")  # type: ignore[union-attr]
            name, kind = joint.get("name", ""), joint.get("type", "")
            self.parent_joint[child] = (name, kind, parent, frame, axis)
            limit = joint.find("limit")
            if limit is not None and kind == "revolute":
                self.limits[name] = (float(limit.get("lower", "0")), float(limit.get("upper", "0")))

    def joints_to(self, link: str) -> List[str]:
        """The moving joints from the root to `link`, root first."""
        names: List[str] = []
        while link in self.parent_joint:
            name, kind, parent, _, _ = self.parent_joint[link]
            if kind in ("revolute", "continuous"):
                names.append(name)
            link = parent
        return names[::-1]

    def fk(self, link: str, values: Mapping[str, float]) -> np.ndarray:
        """`root_from_link` for joint values (rad) by name; missing joints are zero."""
        out = np.eye(4)
        while link in self.parent_joint:
            name, kind, parent, frame, axis = self.parent_joint[link]
            step = frame.copy()
            if kind in ("revolute", "continuous"):
                motion = np.eye(4)
                motion[:3, :3] = _axis_angle(axis, values.get(name, 0.0))
                step = step @ motion
            out = step @ out
            link = parent
        return out
