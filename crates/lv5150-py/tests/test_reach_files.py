"""The map files' reader and writers on hostile and failing cases (issue 25, items 6 and 7):
the same checks as the viewer's reader, bounded reads, no FIFO or device, atomic writes."""

from __future__ import annotations

import io
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest

from lv5150.reach import ReachabilityMap


def small(fractions: np.ndarray | None = None, **kw: object) -> ReachabilityMap:
    f = np.full((2, 3, 4), 0.5, dtype=np.float32) if fractions is None else fractions
    args = dict(fractions=f, origin=np.array([-0.1, 0.0, 0.2]), resolution=0.01, pitches=4, robot="r")
    args.update(kw)
    return ReachabilityMap(**args)  # type: ignore[arg-type]


def npz_of(path: Path, **arrays: object) -> Path:
    """An archive of our own: the given arrays (numpy's writer, any values)."""
    base: dict[str, object] = {
        "fractions": np.full((1, 1, 2), 0.5, dtype=np.float32),
        "origin": np.zeros(3),
        "resolution": np.float64(0.01),
        "pitches": np.int64(4),
    }
    base.update(arrays)
    np.savez(path, **base)  # type: ignore[arg-type]
    return path


@pytest.mark.parametrize(
    "arrays, needle",
    [
        ({"fractions": np.array([[[0.5, 2.0]]])}, "outside 0..1"),
        ({"fractions": np.array([[[0.5, np.nan]]])}, "outside 0..1"),
        ({"fractions": np.full((2, 2), 0.5)}, "not nx × ny × nz"),
        ({"fractions": np.zeros((0, 2, 2))}, "not nx × ny × nz"),
        ({"fractions": np.full((1, 1, 2), 0.5 + 0j)}, "not a real number"),
        ({"resolution": np.float64(0.0)}, "resolution"),
        ({"resolution": np.float64(-1.0)}, "resolution"),
        ({"pitches": np.int64(0)}, "pitches"),
        ({"pitches": np.float64(2.5)}, "pitches"),
        ({"origin": np.array([0.0, np.inf, 0.0])}, "origin"),
    ],
)
def test_the_viewer_s_checks_hold(tmp_path: Path, arrays: dict[str, object], needle: str) -> None:
    with pytest.raises(ValueError, match=needle):
        ReachabilityMap.load_npz(npz_of(tmp_path / "bad.npz", **arrays))


def test_a_header_claiming_more_than_the_bound_is_refused_unread(tmp_path: Path) -> None:
    # A header announcing 2^62 float32 values, with none behind it.
    npy = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        npy, {"descr": "<f4", "fortran_order": False, "shape": (1 << 31, 1 << 31, 1)}
    )
    path = tmp_path / "huge.npz"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("fractions.npy", npy.getvalue())
        for name, value in [("origin", np.zeros(3)), ("resolution", np.float64(0.01)), ("pitches", np.int64(4))]:
            data = io.BytesIO()
            np.lib.format.write_array(data, np.asarray(value))
            z.writestr(f"{name}.npy", data.getvalue())
    with pytest.raises(ValueError, match="more than the"):
        ReachabilityMap.load_npz(path)


def test_fifos_and_devices_are_refused(tmp_path: Path) -> None:
    fifo = tmp_path / "map.npz"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        ReachabilityMap.load_npz(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        ReachabilityMap.load_npz("/dev/zero")


def test_round_trip_keeps_the_robot_and_leaves_no_temporary(tmp_path: Path) -> None:
    m = small()
    m.save_npz(tmp_path / "map.npz")
    back = ReachabilityMap.load_npz(tmp_path / "map.npz")
    assert back == m and back.robot == "r" and back.fractions.dtype == np.float32
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.npz"]


def test_a_failed_write_leaves_the_old_file_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    old = small()
    old.save_npz(tmp_path / "map.npz")
    old.save_ply(tmp_path / "map.ply")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}

    def full_disk(file: object, **arrays: object) -> None:
        # As numpy does: open (truncating) what it is given, write part, then fail.
        f = open(file, "wb") if isinstance(file, (str, os.PathLike)) else file
        f.write(b"PK\x03\x04 half a map")  # type: ignore[union-attr]
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez_compressed", full_disk)
    with pytest.raises(OSError):
        small(np.zeros((2, 3, 4), dtype=np.float32)).save_npz(tmp_path / "map.npz")
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_ply_is_streamed_in_slabs_and_equals_the_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(5)
    f = (rng.random((7, 5, 9)) * (rng.random((7, 5, 9)) > 0.4)).astype(np.float32)
    m = small(f)
    n_whole = m.save_ply(tmp_path / "whole.ply")
    import lv5150.reach as reach

    monkeypatch.setattr(reach, "_PLY_CHUNK", 7)
    n_slabs = m.save_ply(tmp_path / "slabs.ply")
    assert n_whole == n_slabs == int(np.count_nonzero(f))
    assert (tmp_path / "whole.ply").read_bytes() == (tmp_path / "slabs.ply").read_bytes()
