"""Reachability maps from Python: the fractions are those of a loop of ``ik_xyzpr``, blocks
tile the map, the writers round-trip, and the Dask path on a LocalCluster equals the
single-process map."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

import lv5150
from lv5150.reach import ReachabilityMap, fraction_colours

ROOT = Path(__file__).resolve().parents[3]


def by_ik_xyzpr(arm: lv5150.Arm, m: ReachabilityMap) -> np.ndarray:
    out = np.zeros(m.shape, dtype=np.float32)
    pitches = -np.pi + (np.arange(m.pitches) + 0.5) * 2 * np.pi / m.pitches
    centres = m.centres()
    for idx in np.ndindex(*m.shape):
        ok = 0
        for p in pitches:
            try:
                arm.ik_xyzpr(centres[idx], float(p), 0.0)
                ok += 1
            except lv5150.IkError:
                pass
        out[idx] = np.float32(ok / m.pitches)
    return out


def test_map_equals_a_loop_of_ik_xyzpr(arm: lv5150.Arm) -> None:
    m = arm.reachability_map(resolution=0.12, pitches=8)
    assert m.fractions.dtype == np.float32
    assert m.origin.shape == (3,) and m.resolution == 0.12 and m.pitches == 8
    np.testing.assert_array_equal(m.fractions, by_ik_xyzpr(arm, m))
    assert 0 < m.fractions.max() <= 1 and m.fractions.min() == 0


def test_centres_and_bounds(arm: lv5150.Arm) -> None:
    m = arm.reachability_map(resolution=0.05, pitches=2, bounds=((0.1, -0.1, 0.0), (0.3, 0.1, 0.2)))
    assert m.shape == (4, 4, 4)
    np.testing.assert_allclose(m.centres()[0, 0, 0], [0.125, -0.075, 0.025])
    np.testing.assert_allclose(m.centres()[3, 3, 3], [0.275, 0.075, 0.175])


def test_blocks_tile_the_map(arm: lv5150.Arm) -> None:
    m = arm.reachability_map(resolution=0.1, pitches=6)
    nx, ny, nz = m.shape
    got = np.zeros(m.shape, dtype=np.float32)
    for x0 in range(0, nx, 3):
        for z0 in range(0, nz, 4):
            size = (min(3, nx - x0), ny, min(4, nz - z0))
            got[x0 : x0 + size[0], :, z0 : z0 + size[2]] = arm.reachability_block(
                m.origin, 0.1, m.shape, 6, False, (x0, 0, z0), size
            )
    np.testing.assert_array_equal(got, m.fractions)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"resolution": 0.0},
        {"resolution": float("nan")},
        {"pitches": 0},
        {"resolution": 1e-5},
        {"bounds": ((0, 0, 0), (0, 1, 1))},
    ],
)
def test_bad_grids_raise_model_error(arm: lv5150.Arm, kwargs: dict) -> None:
    with pytest.raises(lv5150.ModelError):
        arm.reachability_map(**kwargs)


def test_bad_arguments_raise_value_error(arm: lv5150.Arm) -> None:
    with pytest.raises(ValueError, match="collision model"):
        arm.reachability_map(resolution=0.1, check_collisions=True)
    with pytest.raises(ValueError):
        arm.reachability_map(resolution=0.1, bounds=((0, 0), (1, 1)))
    m = arm.reachability_map(resolution=0.1, pitches=2)
    with pytest.raises(lv5150.ModelError, match="not within the grid"):
        arm.reachability_block(m.origin, 0.1, m.shape, 2, False, (9, 0, 0), (2, 1, 1))
    with pytest.raises(lv5150.ModelError, match="not ordered"):
        arm.reachability_block(m.origin, 0.1, (0, 3, 3), 2, False, (0, 0, 0), (0, 1, 1))


def test_collisions_only_remove_angles() -> None:
    arm = lv5150.Arm.from_urdf(str(ROOT / "assets" / "lv5150" / "lv5150.urdf"), collision=True)
    bounds = ((-0.3, -0.3, 0.0), (0.3, 0.3, 0.6))
    free = arm.reachability_map(resolution=0.1, pitches=6, bounds=bounds)
    walled = arm.reachability_map(resolution=0.1, pitches=6, check_collisions=True, bounds=bounds)
    assert np.all(walled.fractions <= free.fractions)
    assert not np.array_equal(walled.fractions, free.fractions)


def test_npz_round_trip(arm: lv5150.Arm, tmp_path: Path) -> None:
    m = arm.reachability_map(resolution=0.1, pitches=4)
    m.save_npz(tmp_path / "map.npz")
    back = ReachabilityMap.load_npz(tmp_path / "map.npz", arm=arm)
    assert back == m and back.robot == m.robot == arm.name
    with np.load(tmp_path / "map.npz") as data:
        assert set(data.files) == {"fractions", "origin", "resolution", "pitches", "robot"}
    other = lv5150.Arm.from_dh(0.2554, 0.19025, 0.19025, 0.115, name="another arm")
    with pytest.raises(ValueError, match="computed for the robot"):
        ReachabilityMap.load_npz(tmp_path / "map.npz", arm=other)


def test_ply_has_the_reached_voxels(arm: lv5150.Arm, tmp_path: Path) -> None:
    m = arm.reachability_map(resolution=0.1, pitches=4)
    n = m.save_ply(tmp_path / "map.ply")
    assert n == int(np.count_nonzero(m.fractions))
    data = (tmp_path / "map.ply").read_bytes()
    header, body = data.split(b"end_header\n", 1)
    assert f"element vertex {n}".encode() in header
    assert len(body) == n * (3 * 4 + 3 + 4)
    x, y, z, r, g, b, f = struct.unpack("<fffBBBf", body[:19])
    first = m.centres()[m.fractions > 0][0]
    np.testing.assert_allclose([x, y, z], first, atol=1e-6)
    assert f == m.fractions[m.fractions > 0][0]
    assert (r, g, b) == tuple(fraction_colours(np.float32(f)).tolist())


def test_colours_are_the_viewer_s_ramp() -> None:
    c = fraction_colours(np.array([0.0, 0.5, 1.0]))
    assert c.tolist() == [[252, 205, 185], [239, 90, 70], [140, 10, 35]]


def test_the_map_pickles_with_the_arm(arm: lv5150.Arm) -> None:
    import pickle

    m = arm.reachability_map(resolution=0.15, pitches=3)
    assert pickle.loads(pickle.dumps(m)) == m
    again = pickle.loads(pickle.dumps(arm)).reachability_map(resolution=0.15, pitches=3)
    assert again == m


def test_dask_local_cluster_equals_the_single_process_map(arm: lv5150.Arm) -> None:
    distributed = pytest.importorskip("distributed")
    import lv5150.dask

    single = arm.reachability_map(resolution=0.08, pitches=6)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        m = lv5150.dask.reachability_map(client, arm, resolution=0.08, pitches=6, block=5)
    assert m == single
    assert len(lv5150.dask.blocks(m.shape, 5)) > 2


def test_blocks_cover_the_grid_once() -> None:
    pytest.importorskip("distributed")
    import lv5150.dask

    seen = np.zeros((7, 3, 5), dtype=int)
    for (x, y, z), (a, b, c) in lv5150.dask.blocks((7, 3, 5), 2):
        seen[x : x + a, y : y + b, z : z + c] += 1
    assert np.all(seen == 1)
    with pytest.raises(ValueError):
        lv5150.dask.blocks((1, 1, 1), 0)


def test_a_block_is_checked_before_it_is_allocated(arm: lv5150.Arm) -> None:
    # Issue 25, item 8: a (2^20)^3 block was allocated before its size was checked (abort).
    m = arm.reachability_map(resolution=0.1, pitches=2)
    with pytest.raises(lv5150.ModelError, match="not within the grid"):
        arm.reachability_block(m.origin, 0.1, m.shape, 2, False, (0, 0, 0), (2**20, 2**20, 2**20))
