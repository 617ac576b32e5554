"""Reachability maps on a Dask cluster (``dask.distributed``, ``pip install "dask[distributed]"``).

For maps too large for one machine (1 mm voxels, sweeps over arms, tools or obstacle layouts):
the grid is split into blocks of voxels, one task per block, each computed by
``Arm.reachability_block`` on a worker (all its cores), and the blocks are gathered into the
same array ``Arm.reachability_map`` returns. The arm pickles, so it is sent to every worker once.

>>> from dask.distributed import Client, LocalCluster  # doctest: +SKIP
>>> with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
...     m = lv5150.dask.reachability_map(client, arm, resolution=0.005)  # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from distributed import Client

from . import Arm
from .reach import ReachabilityMap

__all__ = ["blocks", "reachability_map"]


def blocks(
    shape: Sequence[int], block: int
) -> list[tuple[tuple[int, int, int], tuple[int, int, int]]]:
    """The (start, size) of the blocks of at most ``block`` voxels an axis covering ``shape``."""
    if block < 1:
        raise ValueError(f"block must be at least 1 voxel, got {block}")
    ranges = [
        [(s, min(block, n - s)) for s in range(0, n, block)] for n in shape
    ]
    return [
        ((x0, y0, z0), (xs, ys, zs))
        for (x0, xs) in ranges[0]
        for (y0, ys) in ranges[1]
        for (z0, zs) in ranges[2]
    ]


def _block(
    arm: Arm,
    grid: tuple[Any, float, tuple[int, int, int], int, bool],
    start: tuple[int, int, int],
    size: tuple[int, int, int],
) -> np.ndarray:
    origin, resolution, shape, pitches, check = grid
    return arm.reachability_block(origin, resolution, shape, pitches, check, start, size)


def reachability_map(
    client: Client,
    arm: Arm,
    resolution: float = 0.01,
    pitches: int = 36,
    check_collisions: bool = False,
    bounds: Optional[tuple[Any, Any]] = None,
    block: int = 32,
) -> ReachabilityMap:
    """``arm.reachability_map(...)`` computed on ``client``'s cluster, one task per block of at
    most ``block`` voxels an axis; the result equals the single-process map."""
    origin, shape = arm.reachability_grid(resolution, pitches, check_collisions, bounds)
    grid = (origin, float(resolution), shape, int(pitches), bool(check_collisions))
    parts = blocks(shape, block)
    [remote_arm] = client.scatter([arm], broadcast=True, hash=False)
    futures = [
        client.submit(_block, remote_arm, grid, start, size, pure=False)
        for start, size in parts
    ]
    fractions = np.zeros(shape, dtype=np.float32)
    for (start, size), values in zip(parts, client.gather(futures)):
        x, y, z = start
        fractions[x : x + size[0], y : y + size[1], z : z + size[2]] = values
    return ReachabilityMap(
        fractions, np.asarray(origin), float(resolution), int(pitches), robot=arm.name
    )
