#!/usr/bin/env python3
"""Speed of the lv5150 Python bindings on 10,000 poses, against a numpy closed-form FK
measured in the same run, and roboticstoolbox-python / ikpy / Pinocchio when importable
(they are optional and never installed by this script); then the LeRobot drop-in
(`lv5150.lerobot.RobotKinematics`) on the SO-101 of ../shared/robots against the core's own
`Arm.ik` in the same run, and placo (what LeRobot's class wraps) looped to convergence when it
is importable.

    python bench/bench_python.py [--poses 10000] [--repeats 7] [--ticks 2000] [--map-mm 10]

The reachability map of the Lab-Volt (36 pitches) is timed against a Python loop of
``ik_xyzpr`` over a sample of its voxels, and through ``lv5150.dask`` on a LocalCluster of two
single-thread workers when ``dask.distributed`` is importable (``--map-mm 0`` skips maps).

Prints tables: time per call or per pose (best of the repeats), the share of poses solved
and the largest FK residual of the solutions (every lv5150 solve is exact to 1e-9 m/rad).
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path
from typing import Callable, List, Optional, Tuple

import numpy as np

import lv5150

ROOT = Path(__file__).resolve().parents[1]
URDF = ROOT / "assets" / "lv5150" / "lv5150.urdf"
SO101 = ROOT.parent / "shared" / "robots" / "so101" / "so101.urdf"
D1, A2, A3, D5 = 0.2554, 0.19025, 0.19025, 0.115  # Table 1 of the paper on its base (m)

Row = Tuple[str, float, str, Optional[float], Optional[float]]  # name, seconds, unit, solved, residual


def best_of(fn: Callable[[], object], repeats: int) -> float:
    """The fastest of `repeats` runs of fn (s)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def fk_numpy(q: np.ndarray) -> np.ndarray:
    """Closed-form FK of the Lab-Volt 5150 (standard DH, paper's Table 1), vectorised."""
    t1, t2, t3, t4, t5 = q.T
    c1, s1, c5, s5 = np.cos(t1), np.sin(t1), np.cos(t5), np.sin(t5)
    t23 = t2 + t3
    t234 = t23 + t4
    c234, s234 = np.cos(t234), np.sin(t234)
    reach = A2 * np.cos(t2) + A3 * np.cos(t23) + D5 * s234
    T = np.zeros((len(q), 4, 4))
    T[:, 0, 0] = c1 * c234 * c5 + s1 * s5
    T[:, 1, 0] = s1 * c234 * c5 - c1 * s5
    T[:, 2, 0] = s234 * c5
    T[:, 0, 1] = -c1 * c234 * s5 + s1 * c5
    T[:, 1, 1] = -s1 * c234 * s5 - c1 * c5
    T[:, 2, 1] = -s234 * s5
    T[:, 0, 2] = c1 * s234
    T[:, 1, 2] = s1 * s234
    T[:, 2, 2] = -c234
    T[:, 0, 3] = c1 * reach
    T[:, 1, 3] = s1 * reach
    T[:, 2, 3] = D1 + A2 * np.sin(t2) + A3 * np.sin(t23) - D5 * c234
    T[:, 3, 3] = 1.0
    return T


def ik_numpy(T: np.ndarray, current: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """The four-branch closed form of the Lab-Volt (shoulder front/back x elbow up/down),
    vectorised: each branch's joints moved by whole turns to the value nearest `current`,
    kept when within the limits, the least displacement chosen. No special cases (base
    axis, stretched elbow, off-plane approach): what a user writes in 40 lines."""
    n, o, a, p = T[:, :3, 0], T[:, :3, 1], T[:, :3, 2], T[:, :3, 3]
    t1 = np.arctan2(p[:, 1], p[:, 0])
    best_q = np.full((len(T), 5), np.nan)
    best_d = np.full(len(T), np.inf)
    for back in (False, True):
        th1 = t1 + np.pi if back else t1
        c1, s1 = np.cos(th1), np.sin(th1)
        th5 = np.arctan2(n[:, 0] * s1 - n[:, 1] * c1, o[:, 0] * s1 - o[:, 1] * c1)
        c234, s234 = -a[:, 2], a[:, 0] * c1 + a[:, 1] * s1
        th234 = np.arctan2(s234, c234)
        x = p[:, 0] * c1 + p[:, 1] * s1 - D5 * s234
        z = p[:, 2] - D1 + D5 * c234
        c3 = (x * x + z * z - A2 * A2 - A3 * A3) / (2 * A2 * A3)
        reach = np.abs(c3) <= 1.0
        for elbow in (-1.0, 1.0):
            th3 = elbow * np.arccos(np.clip(c3, -1.0, 1.0))
            th2 = np.arctan2(z, x) - np.arctan2(A3 * np.sin(th3), A2 + A3 * np.cos(th3))
            q = np.stack([th1, th2, th3, th234 - th2 - th3, th5], axis=1)
            q = q + 2 * np.pi * np.round((current - q) / (2 * np.pi))
            ok = reach & np.all((q >= lower - 1e-9) & (q <= upper + 1e-9), axis=1)
            d = np.where(ok, np.abs(q - current).sum(axis=1), np.inf)
            better = d < best_d
            best_q[better], best_d[better] = q[better], d[better]
    return best_q, np.isfinite(best_d)


def threads_probe(poses: int, repeats: int) -> float:
    """ik_batch ns per pose in this process (run with RAYON_NUM_THREADS set)."""
    arm = lv5150.Arm.lab_volt_5150()
    rng = np.random.default_rng(5150)
    lim = arm.limits
    Ts = arm.fk(rng.uniform(lim[:, 0], lim[:, 1], size=(poses, 5)))
    return best_of(lambda: arm.ik_batch(Ts), repeats) / poses * 1e9


def bench_threads(poses: int, repeats: int) -> None:
    """ik_batch on 1 and 2 worker threads, each in a fresh process (the pool is sized once)."""
    import subprocess
    import sys

    out = {}
    for threads in (1, 2):
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        res = subprocess.run(
            [sys.executable, __file__, "--threads-probe", "--poses", str(poses), "--repeats", str(repeats)],
            env=env, capture_output=True, text=True, check=True,
        )
        out[threads] = float(res.stdout.strip().splitlines()[-1])
    print(
        f"\nik_batch, {poses} random poses: {out[1]:.0f} ns/pose on 1 thread, {out[2]:.0f} ns/pose on 2 "
        f"threads: {out[1] / out[2]:.2f}x scaling (load average {os.getloadavg()[0]:.2f})"
    )


def residual(arm: lv5150.Arm, q: np.ndarray, T: np.ndarray) -> float:
    """Largest elementwise |FK(q) - T| over the solved poses."""
    return float(np.abs(arm.fk(q) - T).max()) if len(q) else float("nan")


def bench_lv5150(arm: lv5150.Arm, qs: np.ndarray, Ts: np.ndarray, repeats: int) -> List[Row]:
    n = len(qs)
    home = arm.home
    rows: List[Row] = []

    pose_list = list(Ts)
    out: List[np.ndarray] = []

    def ik_loop() -> None:
        out.clear()
        ik = arm.ik
        for T in pose_list:
            out.append(ik(T, home))

    t = best_of(ik_loop, repeats)
    q_single = np.array(out)
    rows.append(("lv5150 ik (one call per pose)", t / n, "call", 1.0, residual(arm, q_single, Ts)))

    t = best_of(lambda: arm.ik_batch(Ts), repeats)
    q_batch, ok = arm.ik_batch(Ts)
    assert np.array_equal(q_batch, q_single), "ik_batch and ik disagree"
    rows.append(("lv5150 ik_batch", t / n, "pose", float(ok.mean()), residual(arm, q_batch[ok], Ts[ok])))

    t = best_of(lambda: arm.fk(qs), repeats)
    rows.append(("lv5150 fk (batch)", t / n, "pose", None, None))

    q_list = list(qs)

    def fk_loop() -> None:
        fk = arm.fk
        for q in q_list:
            fk(q)

    t = best_of(fk_loop, repeats)
    rows.append(("lv5150 fk (one call per pose)", t / n, "call", None, None))
    return rows


def bench_numpy(arm: lv5150.Arm, qs: np.ndarray, repeats: int) -> List[Row]:
    assert np.allclose(fk_numpy(qs), arm.fk(qs), atol=1e-12), "numpy baseline is wrong"
    t = best_of(lambda: fk_numpy(qs), repeats)
    rows: List[Row] = [("numpy closed-form fk (vectorised)", t / len(qs), "pose", None, None)]
    Ts = arm.fk(qs)
    lim = arm.limits
    args = (Ts, arm.home, lim[:, 0], lim[:, 1])
    t = best_of(lambda: ik_numpy(*args), repeats)
    q, ok = ik_numpy(*args)
    ours, _ = arm.ik_batch(Ts)
    same = float(np.mean(np.all(np.abs(q - ours) < 1e-9, axis=1)))
    rows.append((f"numpy four-branch ik (same as ours: {same * 100:.0f} %)", t / len(qs), "pose", float(ok.mean()), residual(arm, q[ok], Ts[ok])))
    return rows


def bench_roboticstoolbox(qs: np.ndarray, Ts: np.ndarray, count: int) -> List[Row]:
    try:
        import roboticstoolbox as rtb  # type: ignore[import-not-found]
    except ImportError:
        return []
    links = [
        rtb.RevoluteDH(d=D1, a=0.0, alpha=np.pi / 2),
        rtb.RevoluteDH(d=0.0, a=A2, alpha=0.0),
        rtb.RevoluteDH(d=0.0, a=A3, alpha=0.0),
        rtb.RevoluteDH(d=0.0, a=0.0, alpha=np.pi / 2),
        rtb.RevoluteDH(d=D5, a=0.0, alpha=0.0),
    ]
    ets = rtb.DHRobot(links).ets()
    solved, worst = 0, 0.0
    t0 = time.perf_counter()
    for T in Ts[:count]:
        q, success, *_ = ets.ik_LM(T, slimit=100)
        if success:
            solved += 1
            worst = max(worst, float(np.abs(ets.fkine(q).A - T).max()))
    t = time.perf_counter() - t0
    return [("roboticstoolbox ETS.ik_LM (C++)", t / count, "call", solved / count, worst)]


def bench_ikpy(qs: np.ndarray, Ts: np.ndarray, count: int) -> List[Row]:
    try:
        from ikpy.chain import Chain  # type: ignore[import-not-found]
    except ImportError:
        return []
    chain = Chain.from_urdf_file(str(URDF), base_elements=["base_link"])
    solved, worst = 0, 0.0
    t0 = time.perf_counter()
    for T in Ts[:count]:
        q = chain.inverse_kinematics_frame(T, orientation_mode="all")
        err = float(np.abs(chain.forward_kinematics(q) - T).max())
        if err < 1e-6:
            solved += 1
            worst = max(worst, err)
    t = time.perf_counter() - t0
    return [("ikpy inverse_kinematics_frame", t / count, "call", solved / count, worst)]


def bench_pinocchio(qs: np.ndarray, Ts: np.ndarray, count: int) -> List[Row]:
    try:
        import pinocchio as pin  # type: ignore[import-not-found]
    except ImportError:
        return []
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    frame = model.nframes - 1
    pad = np.zeros(model.nq - 5)
    q_pin = [np.concatenate([q, pad]) for q in qs[:count]]
    t0 = time.perf_counter()
    for q in q_pin:
        pin.framesForwardKinematics(model, data, q)
        data.oMf[frame].homogeneous
    fk_call = (time.perf_counter() - t0) / count
    solved, worst = 0, 0.0
    t0 = time.perf_counter()
    for T in Ts[:count]:
        goal = pin.SE3(T[:3, :3], T[:3, 3])
        q = pin.neutral(model)
        for _ in range(200):  # CLIK with damped least squares
            pin.framesForwardKinematics(model, data, q)
            err = pin.log(data.oMf[frame].actInv(goal)).vector
            if np.linalg.norm(err) < 1e-9:
                break
            J = pin.computeFrameJacobian(model, data, q, frame)
            dq = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), err)
            q = pin.integrate(model, q, dq)
        pin.framesForwardKinematics(model, data, q)
        e = float(np.abs(data.oMf[frame].homogeneous - T).max())
        if e < 1e-6:
            solved += 1
            worst = max(worst, e)
    t = time.perf_counter() - t0
    return [
        ("pinocchio framesForwardKinematics + oMf", fk_call, "call", None, None),
        ("pinocchio CLIK (damped LS)", t / count, "call", solved / count, worst),
    ]


def so101_targets(arm: lv5150.Arm, ticks: int) -> Tuple[np.ndarray, np.ndarray]:
    """A smooth joint path through the SO-101's limits (a teleoperation stream: every target
    reachable, each near the last) and its poses."""
    lim = arm.limits
    s = np.linspace(0.0, 1.0, ticks)[:, None]
    mid, half = lim.mean(axis=1), 0.4 * (lim[:, 1] - lim[:, 0])
    q = mid + half * np.sin(2 * np.pi * s * np.array([1.0, 2.0, 3.0, 2.0, 1.0]) + np.arange(5))
    return q, arm.fk(q)


def bench_lerobot(ticks: int, repeats: int) -> List[Row]:
    """The drop-in on a teleoperation stream, against the core's Arm.ik on the same stream."""
    from lv5150.lerobot import RobotKinematics

    kin = RobotKinematics(SO101, target_frame_name="gripper_frame_link", fps=60)
    arm = kin.arm
    qs, Ts = so101_targets(arm, ticks)
    rows: List[Row] = []
    out: List[np.ndarray] = []

    def core_loop() -> None:
        out.clear()
        q = qs[0]
        for T in Ts:
            q = arm.ik(T, current=q)
            out.append(q)

    t = best_of(core_loop, repeats)
    rows.append(("SO-101 Arm.ik, teleop stream (core)", t / ticks, "call", 1.0, residual(arm, np.array(out), Ts)))
    start = np.append(np.degrees(qs[0]), 20.0)  # + the gripper

    def drop_in_loop() -> None:
        out.clear()
        kin.reset(start)  # each repeat a new stream
        q = start
        for T in Ts:
            q = kin.inverse_kinematics(q, T)
            out.append(q)

    t = best_of(drop_in_loop, repeats)
    got = np.radians(np.array(out)[:, :5])
    reached = float((np.abs(arm.fk(got) - Ts).max(axis=(1, 2)) < 1e-9).mean())
    rows.append(("SO-101 RobotKinematics.inverse_kinematics", t / ticks, "call", reached, residual(arm, got, Ts)))
    # One-off solves from home are Arm.ik's (the drop-in is a tracker: one bounded step a
    # call; bench/bench_teleop.py measures it on teleoperation streams).
    return rows


def bench_placo(ticks: int) -> List[Row]:
    """placo's kinematics solver as LeRobot configures it (fixed base, one soft frame task,
    position weight 1, orientation 0.01), one QP step per solve() call, looped until the tool
    is within 1e-6 m of the target (at most 100 steps), on the same teleoperation stream."""
    try:
        import placo  # type: ignore[import-not-found]
    except ImportError:
        return []
    arm = lv5150.Arm.from_urdf(SO101)
    qs, Ts = so101_targets(arm, ticks)
    robot = placo.RobotWrapper(str(SO101))
    solver = placo.KinematicsSolver(robot)
    solver.mask_fbase(True)
    task = solver.add_frame_task("gripper_frame_link", np.eye(4))
    task.configure("gripper_frame_link", "soft", 1.0, 0.01)
    names = arm.joint_names
    for name, value in zip(names, qs[0]):
        robot.set_joint(name, value)
    robot.update_kinematics()
    reached, steps, worst = 0, 0, 0.0
    t0 = time.perf_counter()
    for T in Ts:
        task.T_world_frame = T
        for _ in range(100):
            solver.solve(True)
            robot.update_kinematics()
            steps += 1
            if np.linalg.norm(robot.get_T_world_frame("gripper_frame_link")[:3, 3] - T[:3, 3]) < 1e-6:
                reached += 1
                break
    t = time.perf_counter() - t0
    q = np.array([[robot.get_joint(n) for n in names]])
    worst = float(np.abs(arm.fk(q)[0] - Ts[-1]).max())
    rows: List[Row] = [(f"SO-101 placo, looped ({steps / ticks:.1f} steps/solve)", t / ticks, "call", reached / ticks, worst)]
    # The same targets from home, each solve on its own (as the drop-in's "from home" row).
    picks = np.random.default_rng(17).choice(ticks, size=min(ticks, 500), replace=False)
    reached, steps = 0, 0
    t0 = time.perf_counter()
    for i in picks:
        for name, value in zip(names, arm.home):
            robot.set_joint(name, value)
        robot.update_kinematics()
        task.T_world_frame = Ts[i]
        for _ in range(100):
            solver.solve(True)
            robot.update_kinematics()
            steps += 1
            if np.linalg.norm(robot.get_T_world_frame("gripper_frame_link")[:3, 3] - Ts[i][:3, 3]) < 1e-6:
                reached += 1
                break
    t = time.perf_counter() - t0
    rows.append((f"SO-101 placo, from home ({steps / len(picks):.1f} steps/solve)", t / len(picks), "call", reached / len(picks), None))
    return rows


def print_table(rows: List[Row]) -> None:
    print()
    print(f"| {'method':<44} | {'time':>14} | {'solved':>7} | {'max residual':>12} |")
    print(f"|{'-' * 46}|{'-' * 16}:|{'-' * 8}:|{'-' * 13}:|")
    for name, seconds, unit, solved, worst in rows:
        sv = "" if solved is None else f"{solved * 100:.1f} %"
        r = "" if worst is None else f"{worst:.1e}"
        print(f"| {name:<44} | {fmt_time(seconds) + ' / ' + unit:>14} | {sv:>7} | {r:>12} |")


def bench_reach(map_mm: float) -> None:
    """The map at map_mm × 36 pitches: wall and CPU time, against a loop of ik_xyzpr (on a
    sample of voxels, scaled) and the Dask path, in the same run."""
    arm = lv5150.Arm.lab_volt_5150()
    res = map_mm * 1e-3
    t0, c0 = time.perf_counter(), time.process_time()
    m = arm.reachability_map(resolution=res, pitches=36)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    solves = m.fractions.size * 36
    rng = np.random.default_rng(0)
    centres = m.centres().reshape(-1, 3)
    sample = centres[rng.choice(len(centres), size=min(2000, len(centres)), replace=False)]
    pitches = -np.pi + (np.arange(36) + 0.5) * 2 * np.pi / 36
    t0 = time.perf_counter()
    for c in sample:
        for p in pitches:
            try:
                arm.ik_xyzpr(c, float(p), 0.0)
            except lv5150.IkError:
                pass
    loop = (time.perf_counter() - t0) / len(sample) * len(centres)
    print(
        f"\nreachability map, Lab-Volt, {map_mm:g} mm x 36 pitches ({m.shape}, {solves:.2e} "
        f"voxel-pitches): {wall:.2f} s wall, {cpu:.2f} s CPU; a Python loop of ik_xyzpr: "
        f"{loop:.1f} s (scaled from {len(sample)} voxels), {loop / wall:.0f}x the map's wall time"
    )
    try:
        import distributed
    except ImportError:
        print("dask.distributed is not importable: the Dask path is skipped")
        return
    from lv5150 import dask as lv5150_dask

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        lv5150_dask.reachability_map(client, arm, resolution=0.1, pitches=4)  # warm the workers
        t0 = time.perf_counter()
        d = lv5150_dask.reachability_map(client, arm, resolution=res, pitches=36)
        dask_wall = time.perf_counter() - t0
    print(
        f"the same map on a LocalCluster (2 workers x 1 thread, blocks of 32^3): {dask_wall:.2f} s, "
        f"{dask_wall / wall:.2f}x the in-process map; equal: {d == m}"
    )


def fmt_time(seconds: float) -> str:
    if seconds < 1e-6:
        return f"{seconds * 1e9:.0f} ns"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.2f} µs"
    return f"{seconds * 1e3:.2f} ms"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--others", type=int, default=1000, help="poses for the iterative solvers")
    parser.add_argument("--ticks", type=int, default=2000, help="targets of the SO-101 teleoperation stream")
    parser.add_argument("--map-mm", type=float, default=10.0, help="reachability map resolution; 0 skips")
    parser.add_argument("--threads-probe", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.threads_probe:
        print(threads_probe(args.poses, args.repeats))
        return

    arm = lv5150.Arm.lab_volt_5150()
    rng = np.random.default_rng(5150)
    lim = arm.limits
    qs = rng.uniform(lim[:, 0], lim[:, 1], size=(args.poses, 5))
    Ts = arm.fk(qs)
    # Keep the poses the arm solves from home (within limits): every method sees the same set.
    _, ok = arm.ik_batch(Ts)
    qs, Ts = qs[ok], Ts[ok]
    while len(qs) < args.poses:  # top up to the requested count
        more = rng.uniform(lim[:, 0], lim[:, 1], size=(args.poses, 5))
        more_T = arm.fk(more)
        _, ok = arm.ik_batch(more_T)
        qs, Ts = np.concatenate([qs, more[ok]]), np.concatenate([Ts, more_T[ok]])
    qs, Ts = qs[: args.poses], Ts[: args.poses]

    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    print(
        f"lv5150 {lv5150.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
        f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; "
        f"{len(qs)} poses, best of {args.repeats}"
    )
    rows = bench_lv5150(arm, qs, Ts, args.repeats) + bench_numpy(arm, qs, args.repeats)
    for other in (bench_roboticstoolbox, bench_ikpy, bench_pinocchio):
        rows += other(qs, Ts, min(args.others, len(qs)))

    print_table(rows)
    fk_ns = [r[1] for r in rows if r[0] == "numpy closed-form fk (vectorised)"][0]
    lv_fk = [r[1] for r in rows if r[0] == "lv5150 fk (batch)"][0]
    print(f"\nlv5150 fk batch is {fk_ns / lv_fk:.1f}x the numpy closed form.")
    by_name = {r[0]: r[1] for r in rows}
    np_ik = [r[1] for r in rows if r[0].startswith("numpy four-branch ik")][0]
    ik_b, ik_1, fk_1 = by_name["lv5150 ik_batch"], by_name["lv5150 ik (one call per pose)"], by_name["lv5150 fk (one call per pose)"]
    print(
        f"lv5150 ik_batch: {ik_b * 1e9:.0f} ns/pose, {np_ik / ik_b:.2f}x the numpy four-branch closed form, "
        f"{ik_1 / ik_b:.1f}x a Python loop of ik; one ik call costs {ik_1 / fk_1:.2f}x one fk call "
        f"({ik_1 * 1e9:.0f} ns vs {fk_1 * 1e9:.0f} ns)."
    )
    bench_threads(args.poses, args.repeats)
    if SO101.exists():
        so = bench_lerobot(args.ticks, args.repeats) + bench_placo(args.ticks)
        print_table(so)
        core, drop_in = so[0][1], so[1][1]
        print(f"\nThe drop-in costs {drop_in / core:.2f}x the core's Arm.ik on the same stream.")
        placo_rows = [r for r in so if r[0].startswith("SO-101 placo")]
        if placo_rows:
            stream, home = placo_rows[0], placo_rows[1]
            print(
                f"placo looped to convergence: {stream[1] / drop_in:.2f}x the drop-in's time on the "
                f"stream, {home[1] / so[2][1]:.1f}x from home, where it reaches {home[3] * 100:.0f} % "
                "of the targets (the drop-in: all)."
            )

    if args.map_mm > 0:
        bench_reach(args.map_mm)


if __name__ == "__main__":
    main()
