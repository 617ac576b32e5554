"""Reachability maps: the result of ``Arm.reachability_map`` and its writers.

A map holds, for each voxel of a grid, the fraction of the approach angles (pitches) at which
the arm's IK of the voxel centre succeeds. ``save_npz`` writes numpy's ``.npz`` (read back with
``ReachabilityMap.load_npz``), ``save_ply`` a PLY point cloud of the reached voxel centres
coloured by fraction (MeshLab, CloudCompare, Blender, Open3D read it).
"""

from __future__ import annotations

import io
import os
import stat
import tempfile
import zipfile
from contextlib import contextmanager
from dataclasses import dataclass
from typing import IO, Any, Iterator, Optional, Union, cast

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["MAX_NPZ_BYTES", "ReachabilityMap", "fraction_colours"]

#: The largest ``.npz`` read (bytes), and the most data its arrays may hold together, as the
#: viewer's reader (``lv5150 view --reach``): a map of 2.5e8 float32 voxels.
MAX_NPZ_BYTES = 1 << 30

#: Voxels written to a PLY at a time (the file is streamed, never built whole).
_PLY_CHUNK = 1 << 18


@contextmanager
def _atomic(path: PathLike) -> Iterator[IO[bytes]]:
    """A temporary file beside ``path``, renamed over it when the block ends without an
    exception (after a flush and an fsync); removed otherwise, leaving ``path`` untouched."""
    target = os.path.realpath(os.fspath(path))
    folder, name = os.path.split(target)
    fd, temp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder or ".")
    try:
        with os.fdopen(fd, "wb") as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        if os.path.exists(target):
            os.chmod(temp, stat.S_IMODE(os.stat(target).st_mode))
        else:
            os.chmod(temp, 0o666 & ~_umask())
        os.replace(temp, target)
    except BaseException:
        try:
            os.unlink(temp)
        except FileNotFoundError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _array(archive: zipfile.ZipFile, name: str, budget: list[int]) -> np.ndarray:
    """One array of the archive, its header checked before its data is read: a shape's
    product in Python integers (never wrapped), at most ``budget[0]`` bytes in all, exactly
    the bytes the header announces (whatever the zip entry claims)."""
    try:
        member = archive.open(f"{name}.npy")
    except KeyError:
        raise ValueError(f"no `{name}` array in the file") from None
    # A zip member is a buffered reader (zipfile.ZipExtFile): it reads into a buffer.
    reader = cast(io.BufferedIOBase, member)
    with member:
        version = np.lib.format.read_magic(member)
        if version == (1, 0):
            shape, fortran, dtype = np.lib.format.read_array_header_1_0(member)
        elif version in ((2, 0), (3, 0)):
            shape, fortran, dtype = np.lib.format.read_array_header_2_0(member)
        else:
            raise ValueError(f"{name}.npy: .npy version {version} is not known")
        if fortran:
            raise ValueError(f"{name}.npy: Fortran order is not supported (save it in C order)")
        if dtype.hasobject or dtype.kind not in "fiuU" or dtype.byteorder == ">":
            raise ValueError(f"{name}.npy: type {dtype.str} is not a real number or text")
        count = 1
        for d in shape:
            count *= int(d)
        size = count * dtype.itemsize
        if size > budget[0]:
            raise ValueError(
                f"{name}.npy: shape {shape} needs {size} bytes, more than the {MAX_NPZ_BYTES} read"
            )
        budget[0] -= size
        data = np.empty(count, dtype=dtype)
        view = data.view(np.uint8).reshape(-1).data  # a writable memoryview of the buffer
        done = 0
        while done < size:
            n = reader.readinto(view[done : min(size, done + (1 << 20))])
            if not n:
                raise ValueError(f"{name}.npy: cut short ({done} of {size} bytes)")
            done += n
        if member.read(1):
            raise ValueError(f"{name}.npy: more data than its shape {shape}")
        return data.reshape(shape)


def _check_map(fractions: np.ndarray, origin: np.ndarray, resolution: Any, pitches: Any) -> None:
    """The checks of the viewer's reader: a 3-D map of at least one voxel, fractions in
    [0, 1] (no NaN), a finite origin of 3 values, a positive finite resolution, whole pitches
    from 1."""
    if fractions.ndim != 3 or 0 in fractions.shape:
        raise ValueError(f"fractions has shape {fractions.shape}, not nx × ny × nz voxels")
    if fractions.dtype.kind != "f":
        raise ValueError(f"fractions of type {fractions.dtype} are not real numbers")
    if not bool(np.all((fractions >= 0.0) & (fractions <= 1.0))):
        raise ValueError("a fraction is outside 0..1 (or NaN)")
    if origin.shape != (3,) or not bool(np.all(np.isfinite(origin))):
        raise ValueError(f"origin {origin!r} is not 3 finite values (m)")
    r = np.asarray(resolution)
    if r.shape != () or r.dtype.kind not in "fiu" or not (np.isfinite(r) and r > 0):
        raise ValueError(f"resolution {resolution!r} is not a positive number (m)")
    p = np.asarray(pitches)
    if p.shape != () or p.dtype.kind not in "fiu" or not (np.isfinite(p) and p >= 1 and p == np.floor(p)):
        raise ValueError(f"pitches {pitches!r} is not a whole number from 1")


def fraction_colours(fractions: np.ndarray) -> np.ndarray:
    """RGB (..., 3) uint8 of fractions in [0, 1]: pale pink (few angles) to dark crimson (all).

    The viewer's ramp (its slice and cloud, and ``lv5150 reach``'s PLY), one hue that no part
    of the arms uses.
    """
    f = np.clip(np.asarray(fractions, dtype=np.float64), 0.0, 1.0)[..., None]
    low = np.array([252.0, 205.0, 185.0])
    mid = np.array([239.0, 90.0, 70.0])
    high = np.array([140.0, 10.0, 35.0])
    rgb = np.where(f < 0.5, low + (mid - low) * (2 * f), mid + (high - mid) * (2 * f - 1))
    return np.rint(rgb).astype(np.uint8)


@dataclass(frozen=True, eq=False)
class ReachabilityMap:
    """Fractions (nx, ny, nz) of reached approach angles on a voxel grid.

    Voxel (i, j, k) has its centre at ``origin + (index + 0.5) * resolution`` (m, the arm's
    root frame); ``pitches`` approach angles were tried there. ``robot`` is the name of the
    arm the map was computed for (``Arm.name``; ``None`` for files that do not say), stored in
    the ``.npz`` so that another arm's map is refused (``load_npz(path, arm=...)``, the viewer).
    Equality compares the map, not the name.
    """

    fractions: np.ndarray
    origin: np.ndarray
    resolution: float
    pitches: int
    robot: Optional[str] = None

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
        """Writes ``fractions``, ``origin``, ``resolution``, ``pitches`` and ``robot`` with
        numpy's ``savez_compressed``, streamed into a temporary file beside ``path`` that is
        renamed over it only when whole (a full disk leaves the old file as it was)."""
        arrays: dict[str, Any] = {
            "fractions": self.fractions,
            "origin": self.origin,
            "resolution": np.float64(self.resolution),
            "pitches": np.int64(self.pitches),
        }
        if self.robot is not None:
            arrays["robot"] = np.str_(self.robot)
        with _atomic(path) as f:
            np.savez_compressed(f, **arrays)

    @classmethod
    def load_npz(cls, path: PathLike, arm: Any = None) -> ReachabilityMap:
        """Reads a map written by ``save_npz`` (or by ``lv5150 reach --out map.npz``), with the
        viewer's bounds and checks: a regular file (no FIFO or device) of at most
        ``MAX_NPZ_BYTES``, each array's header checked before its data is read, fractions in
        [0, 1] (no NaN), a 3-D shape, a positive resolution, whole pitches from 1. With
        ``arm``, a map computed for another arm (by the stored name) is refused."""
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise ValueError(f"{os.fspath(path)}: not a regular file (a FIFO, a device or a folder)")
        if info.st_size > MAX_NPZ_BYTES:
            raise ValueError(f"{os.fspath(path)}: {info.st_size} bytes, larger than the {MAX_NPZ_BYTES} read")
        budget = [MAX_NPZ_BYTES]
        try:
            with open(path, "rb") as raw, zipfile.ZipFile(raw) as archive:
                if not stat.S_ISREG(os.fstat(raw.fileno()).st_mode):
                    raise ValueError("not a regular file")
                fractions = _array(archive, "fractions", budget)
                origin = _array(archive, "origin", budget)
                resolution = _array(archive, "resolution", budget)
                pitches = _array(archive, "pitches", budget)
                robot = None
                if "robot.npy" in archive.namelist():
                    name = _array(archive, "robot", budget)
                    if name.dtype.kind != "U" or name.shape != ():
                        raise ValueError("robot is not one string")
                    robot = str(name[()])
        except zipfile.BadZipFile as e:
            raise ValueError(f"{os.fspath(path)}: not an .npz (zip) file: {e}") from None
        except ValueError as e:
            raise ValueError(f"{os.fspath(path)}: {e}") from None
        try:
            _check_map(fractions, origin, resolution, pitches)
        except ValueError as e:
            raise ValueError(f"{os.fspath(path)}: {e}") from None
        if arm is not None and robot is not None and robot != arm.name:
            raise ValueError(
                f"{os.fspath(path)}: the map was computed for the robot {robot!r}, not for {arm.name!r}"
            )
        return cls(
            fractions=fractions.astype(np.float32, copy=False),
            origin=origin.astype(np.float64, copy=False),
            resolution=float(resolution),
            pitches=int(pitches),
            robot=robot,
        )

    def save_ply(self, path: PathLike, threshold: float = 0.0) -> int:
        """Writes the voxel centres with a fraction above ``threshold`` as a binary PLY point
        cloud (x, y, z float32 in m, red, green, blue uchar, fraction float32), streamed a
        slab of voxels at a time into a temporary file renamed over ``path`` when whole.
        Returns the number of points."""
        flat = self.fractions.reshape(-1)
        count = int(np.count_nonzero(self.fractions > threshold))
        header = (
            "ply\nformat binary_little_endian 1.0\n"
            f"comment lv5150 reachability map: resolution {self.resolution} m, "
            f"{self.pitches} pitches\n"
            f"element vertex {count}\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float fraction\nend_header\n"
        )
        record = np.dtype(
            [
                ("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                ("red", "u1"), ("green", "u1"), ("blue", "u1"),
                ("fraction", "<f4"),
            ]
        )
        with _atomic(path) as f:
            f.write(header.encode("ascii"))
            for start in range(0, flat.size, _PLY_CHUNK):
                chunk = flat[start : start + _PLY_CHUNK]
                (kept,) = np.nonzero(chunk > threshold)
                if kept.size == 0:
                    continue
                ijk = np.unravel_index(kept + start, self.shape)
                vertex = np.empty(kept.size, dtype=record)
                for axis, name in enumerate("xyz"):
                    vertex[name] = self.origin[axis] + (ijk[axis] + 0.5) * self.resolution
                fractions = chunk[kept].astype("<f4")
                rgb = fraction_colours(fractions)
                vertex["red"], vertex["green"], vertex["blue"] = rgb.T
                vertex["fraction"] = fractions
                f.write(vertex.tobytes())
        return count
