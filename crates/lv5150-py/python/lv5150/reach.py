"""Reachability maps: the result of ``Arm.reachability_map`` and its writers.

A map holds, for each voxel of a grid, the fraction of the approach angles (pitches) at which
the arm's IK of the voxel centre succeeds. ``save_npz`` writes numpy's ``.npz`` (read back with
``ReachabilityMap.load_npz``), ``save_ply`` a PLY point cloud of the reached voxel centres
coloured by fraction (MeshLab, CloudCompare, Blender, Open3D read it).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Union

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["ReachabilityMap", "fraction_colours"]


def fraction_colours(fractions: np.ndarray) -> np.ndarray:
    """RGB (..., 3) uint8 of fractions in [0, 1]: dark blue (few angles) to yellow (all)."""
    f = np.clip(np.asarray(fractions, dtype=np.float64), 0.0, 1.0)[..., None]
    low = np.array([48.0, 18.0, 120.0])
    mid = np.array([32.0, 150.0, 140.0])
    high = np.array([250.0, 230.0, 40.0])
    rgb = np.where(f < 0.5, low + (mid - low) * (2 * f), mid + (high - mid) * (2 * f - 1))
    return np.rint(rgb).astype(np.uint8)


@dataclass(frozen=True, eq=False)
class ReachabilityMap:
    """Fractions (nx, ny, nz) of reached approach angles on a voxel grid.

    Voxel (i, j, k) has its centre at ``origin + (index + 0.5) * resolution`` (m, the arm's
    root frame); ``pitches`` approach angles were tried there.
    """

    fractions: np.ndarray
    origin: np.ndarray
    resolution: float
    pitches: int

    @property
    def shape(self) -> tuple[int, int, int]:
        """Voxels along x, y, z."""
        nx, ny, nz = self.fractions.shape
        return (nx, ny, nz)

    def centres(self) -> np.ndarray:
        """The voxel centres, (nx, ny, nz, 3) (m)."""
        axes = [
            self.origin[a] + (np.arange(n) + 0.5) * self.resolution
            for a, n in enumerate(self.shape)
        ]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ReachabilityMap):
            return NotImplemented
        return (
            self.pitches == other.pitches
            and self.resolution == other.resolution
            and np.array_equal(self.origin, other.origin)
            and np.array_equal(self.fractions, other.fractions)
        )

    __hash__ = None  # type: ignore[assignment]

    def save_npz(self, path: PathLike) -> None:
        """Writes ``fractions``, ``origin``, ``resolution`` and ``pitches`` with numpy's savez."""
        np.savez_compressed(
            path,
            fractions=self.fractions,
            origin=self.origin,
            resolution=np.float64(self.resolution),
            pitches=np.int64(self.pitches),
        )

    @classmethod
    def load_npz(cls, path: PathLike) -> ReachabilityMap:
        """Reads a map written by ``save_npz`` (or by ``lv5150 reach --out map.npz``)."""
        with np.load(path) as data:
            return cls(
                fractions=data["fractions"].astype(np.float32),
                origin=data["origin"].astype(np.float64),
                resolution=float(data["resolution"]),
                pitches=int(data["pitches"]),
            )

    def save_ply(self, path: PathLike, threshold: float = 0.0) -> int:
        """Writes the voxel centres with a fraction above ``threshold`` as a binary PLY point
        cloud (x, y, z float32 in m, red, green, blue uchar, fraction float32). Returns the
        number of points."""
        keep = self.fractions > threshold
        points = self.centres()[keep].astype("<f4")
        fractions = self.fractions[keep].astype("<f4")
        rgb = fraction_colours(fractions)
        vertex = np.empty(
            len(points),
            dtype=[
                ("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                ("red", "u1"), ("green", "u1"), ("blue", "u1"),
                ("fraction", "<f4"),
            ],
        )
        vertex["x"], vertex["y"], vertex["z"] = points.T
        vertex["red"], vertex["green"], vertex["blue"] = rgb.T
        vertex["fraction"] = fractions
        header = (
            "ply\nformat binary_little_endian 1.0\n"
            f"comment lv5150 reachability map: resolution {self.resolution} m, "
            f"{self.pitches} pitches\n"
            f"element vertex {len(points)}\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float fraction\nend_header\n"
        )
        with open(path, "wb") as f:
            f.write(header.encode("ascii"))
            f.write(vertex.tobytes())
        return len(points)
