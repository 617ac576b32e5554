#!/usr/bin/env python3
"""A teleoperation stream benchmark of lv5150's Python front ends: 60 Hz for 60 s (3,600
ticks) on the three robots of ../shared/robots, each stream through

* ``lv5150.lerobot.RobotKinematics.inverse_kinematics`` (the LeRobot drop-in, one tracker
  tick a call, given the servo's measured joints as LeRobot's ``InverseKinematicsEEToJoints``
  does by default),
* ``lv5150.Tracker.step`` (the tracker on its own), and
* placo called the way LeRobot's own ``RobotKinematics`` calls it (the measured joints set as
  the start, one soft frame task, position weight 1, orientation weight 0.01, one
  ``solve(True)``, i.e. one QP step, a tick), when placo is importable;

with a perfect servo (it is where it was commanded) and a lagging one (a first-order lag of
80 ms). Streams:

* ``smooth``: FK of smooth joint paths inside the limits (reachable, < 1 rad/s);
* ``phone``: a phone-like 6-D pose drifting in and out of the workspace (the position on a
  slow Lissajous curve of 0.4 times the workspace's size about the start, out of reach on
  about half the ticks; the orientation turning by up to 40 degrees about all three axes; a
  hand's jitter);
* ``glitch``: ``phone`` with one-tick glitches of 10-20 cm on 1 % of the ticks.

Each measured series runs in a fresh Python process (``--series``). Printed per series: the
latency of the call (median, p99, max; ticks over the 16.7 ms tick), the largest step between
two consecutive commands (degrees) and the ticks stepping more than 20 degrees or more than the
URDF's velocity limit allows, the tracking error (tool of the servo vs the target, mm) and, on
the smooth stream, the share of ticks whose command reaches the target exactly (1e-9).

    python bench/bench_teleop.py [--seconds 60] [--fps 60] [--write-docs docs/teleop.md]

``--write-docs`` puts the table under the heading ``## Figures (Python)`` of that file
(replacing what that section held).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable, Dict, List, Tuple

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ROBOTS_DIR = ROOT.parent / "shared" / "robots"
ROBOTS = ("so101", "wx250", "youbot_arm")
STREAMS = ("smooth", "phone", "glitch")
SERVOS = ("perfect", "lagging")
SOLVERS = ("drop-in", "Tracker.step", "placo")
LAG_S = 0.08
# The phone's drift about the start, in workspace sizes (the 90th percentile of the tool's
# distance from its mean over the limits): about half the ticks out of reach.
SCALE = 0.4


def robot(name: str) -> Tuple[str, str]:
    """The URDF path and tool link of a robot of the shared manifest."""
    manifest = json.loads((ROBOTS_DIR / "manifest.json").read_text())["robots"][name]
    return str(ROBOTS_DIR / manifest["urdf"]), manifest["tip"]


# -- streams (the same numbers in every process) ------------------------------------------


def rotvec_matrix(w: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(w))
    if angle < 1e-15:
        return np.eye(3)
    k = w / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def limits(arm) -> np.ndarray:  # type: ignore[no-untyped-def]
    return np.clip(arm.limits, -np.pi, np.pi)


def middle(arm) -> np.ndarray:  # type: ignore[no-untyped-def]
    """A configuration inside the limits away from the stops and the stretched arm."""
    lim = limits(arm)
    q = lim.mean(axis=1)
    q[1:4] = lim[1:4, 0] + (lim[1:4, 1] - lim[1:4, 0]) * np.array([0.45, 0.6, 0.55])
    return q


def stream(arm, kind: str, ticks: int, fps: float) -> Tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """(start q (5,), targets (ticks, 4, 4)) of a stream kind."""
    rng = np.random.default_rng({"smooth": 1, "phone": 2, "glitch": 2}[kind])
    t = np.arange(ticks) / fps
    lim = limits(arm)
    if kind == "smooth":
        mid, half = lim.mean(axis=1), (lim[:, 1] - lim[:, 0]) / 2 * 0.6
        freq = rng.uniform(0.03, 0.1, size=5)
        freq = np.minimum(freq, 0.8 / (2 * np.pi * half))  # < 0.8 rad/s on every joint
        phase = rng.uniform(0, 2 * np.pi, size=5)
        q = mid + half * np.sin(2 * np.pi * freq * t[:, None] + phase)
        return q[0], arm.fk(q)
    q0 = middle(arm)
    home = arm.fk(q0)
    sample = arm.fk(rng.uniform(lim[:, 0], lim[:, 1], size=(2000, 5)))[:, :3, 3]
    centre = sample.mean(axis=0)
    size = np.percentile(np.linalg.norm(sample - centre, axis=1), 90)
    lissajous = np.stack(
        [np.sin(2 * np.pi * 0.07 * t), 0.8 * np.sin(2 * np.pi * 0.05 * t + 1.0), 0.6 * np.sin(2 * np.pi * 0.09 * t + 2.0)],
        axis=1,
    )
    jitter = np.cumsum(rng.normal(0.0, 2e-4, size=(ticks, 3)), axis=0)  # a hand's, ~1 cm a minute
    position = home[:3, 3] + SCALE * size * (lissajous - lissajous[0]) + jitter
    targets = np.repeat(home[None], ticks, axis=0)
    for k in range(ticks):
        w = 0.7 * np.sin(2 * np.pi * np.array([0.04, 0.06, 0.03]) * t[k])
        targets[k, :3, :3] = rotvec_matrix(w) @ home[:3, :3]
        targets[k, :3, 3] = position[k]
    if kind == "glitch":
        picks = rng.choice(np.arange(1, ticks), size=ticks // 100, replace=False)
        for k in picks:
            d = rng.normal(size=3)
            targets[k, :3, 3] += d / np.linalg.norm(d) * rng.uniform(0.10, 0.20)
    return q0, targets


# -- one series, in its own process --------------------------------------------------------


def solver(name: str, urdf: str, tip: str, arm, q0: np.ndarray, fps: float) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:  # type: ignore[no-untyped-def]
    """A function (measured joints rad, target) -> command rad."""
    import lv5150

    if name == "drop-in":
        from lv5150.lerobot import RobotKinematics

        kin = RobotKinematics(urdf, target_frame_name=tip, fps=fps)

        def drop_in(measured: np.ndarray, T: np.ndarray) -> np.ndarray:
            return kin.inverse_kinematics(measured, T)

        return drop_in
    if name == "Tracker.step":
        tracker = lv5150.Tracker(arm, q0)
        dt = 1.0 / fps

        def step(measured: np.ndarray, T: np.ndarray) -> np.ndarray:
            return tracker.step(T, dt)

        return step
    import placo  # type: ignore[import-not-found]

    with open(os.devnull, "w") as null, contextlib.redirect_stdout(null):
        robot = placo.RobotWrapper(urdf)
    ik = placo.KinematicsSolver(robot)
    ik.mask_fbase(True)
    task = ik.add_frame_task(tip, np.eye(4))
    names = arm.joint_names

    def placo_tick(measured_deg: np.ndarray, T: np.ndarray) -> np.ndarray:
        # What LeRobot's RobotKinematics.inverse_kinematics does with placo, in degrees.
        for n, v in zip(names, np.deg2rad(measured_deg)):
            robot.set_joint(n, v)
        task.T_world_frame = T
        task.configure(tip, "soft", 1.0, 0.01)
        ik.solve(True)
        robot.update_kinematics()
        return np.rad2deg([robot.get_joint(n) for n in names])

    return placo_tick


def run_series(robot_name: str, kind: str, servo: str, solver_name: str, seconds: float, fps: float) -> Dict[str, object]:
    import lv5150

    urdf, tip = robot(robot_name)
    arm = lv5150.Arm.from_urdf(urdf, tool_link=tip)
    ticks = int(round(seconds * fps))
    q0, targets = stream(arm, kind, ticks, fps)
    call = solver(solver_name, urdf, tip, arm, q0, fps)
    degrees = solver_name != "Tracker.step"  # the drop-in and placo speak degrees
    alpha = 1.0 if servo == "perfect" else 1.0 - np.exp(-1.0 / (fps * LAG_S))
    measured = np.degrees(q0) if degrees else q0.copy()
    commands = np.empty((ticks, 5))
    servo_q = np.empty((ticks, 5))
    lat = np.empty(ticks, dtype=np.int64)
    cpu = np.empty(ticks, dtype=np.int64)
    clock, cpu_clock = time.perf_counter_ns, time.thread_time_ns
    for k in range(ticks):
        T = targets[k]
        t0, c0 = clock(), cpu_clock()
        cmd = call(measured, T)
        c1, t1 = cpu_clock(), clock()
        lat[k], cpu[k] = t1 - t0, c1 - c0
        commands[k] = cmd
        measured = measured + alpha * (cmd - measured)
        servo_q[k] = measured
    if degrees:
        commands, servo_q = np.radians(commands), np.radians(servo_q)
    return summarise(arm, q0, targets, commands, servo_q, lat, cpu, fps, kind)


def summarise(arm, q0, targets, commands, servo_q, lat, cpu, fps, kind) -> Dict[str, object]:  # type: ignore[no-untyped-def]
    steps = np.abs(np.diff(np.vstack([q0, commands]), axis=0))
    limit = arm_velocity(arm) / fps
    finite = np.isfinite(commands).all(axis=1)
    reached = arm.fk(np.where(finite[:, None], servo_q, 0.0))[:, :3, 3]
    err = np.linalg.norm(reached - targets[:, :3, 3], axis=1) * 1e3
    exact = np.abs(arm.fk(np.where(finite[:, None], commands, 0.0)) - targets).max(axis=(1, 2)) < 1e-9
    us = lat / 1e3
    return {
        "median_us": float(np.median(us)),
        "p99_us": float(np.percentile(us, 99)),
        "max_us": float(us.max()),
        "over_tick": int((us > 1e6 / fps).sum()),
        "cpu_p99_us": float(np.percentile(cpu / 1e3, 99)),
        "cpu_max_us": float(cpu.max() / 1e3),
        "max_step_deg": float(np.degrees(np.nanmax(steps))) if finite.all() else float("nan"),
        "steps_over_20": int((np.degrees(steps.max(axis=1)) > 20.0).sum()),
        "over_limit": int((steps > limit * (1 + 1e-9) + 1e-12).any(axis=1).sum()),
        "err_median_mm": float(np.median(err)),
        "err_p99_mm": float(np.percentile(err, 99)),
        "exact_share": float(exact.mean()) if kind == "smooth" else None,
        "not_finite": int((~finite).sum()),
    }


def arm_velocity(arm) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The URDF's velocity limits, as the tracker takes them."""
    import lv5150

    return lv5150.Tracker(arm).max_velocity


# -- the driver -------------------------------------------------------------------------------


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}"


def placo_available() -> bool:
    try:
        import placo  # type: ignore[import-not-found]  # noqa: F401
    except ImportError:
        return False
    return True


def table(results: List[Tuple[str, str, str, str, Dict[str, object]]]) -> List[str]:
    head = (
        "| robot | stream | servo | solver | median µs | p99 µs | max µs | > tick | CPU p99 µs | CPU max µs | "
        "largest step ° | steps > 20° | over v·dt | error median mm | error p99 mm | exact |"
    )
    lines = [head, "|" + "---|" * 4 + "---:|" * 12]
    for r, s, v, name, m in results:
        exact = "" if m["exact_share"] is None else f"{100 * float(m['exact_share']):.1f} %"  # type: ignore[arg-type]
        lines.append(
            f"| {r} | {s} | {v} | {name} | {m['median_us']:.1f} | {m['p99_us']:.1f} | {m['max_us']:.0f} | "
            f"{m['over_tick']} | {m['cpu_p99_us']:.0f} | {m['cpu_max_us']:.0f} | {m['max_step_deg']:.2f} | {m['steps_over_20']} | {m['over_limit']} | "
            f"{m['err_median_mm']:.1f} | {m['err_p99_mm']:.1f} | {exact} |"
        )
    return lines


def write_docs(path: Path, text: str) -> None:
    heading = "## Figures (Python)"
    old = path.read_text() if path.exists() else "# Teleoperation: the tracker\n"
    if heading in old:
        start = old.index(heading)
        nxt = old.find("\n## ", start + len(heading))
        old = old[:start] + (old[nxt + 1 :] if nxt >= 0 else "")
        before, after = old[:start], old[start:]
    else:
        before, after = old.rstrip() + "\n\n", ""
    path.write_text(before + heading + "\n\n" + text.rstrip() + "\n" + ("\n" + after if after else ""))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--fps", type=float, default=60.0)
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--write-docs", type=Path, default=None)
    p.add_argument("--series", nargs=4, metavar=("ROBOT", "STREAM", "SERVO", "SOLVER"), help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.series:
        print(json.dumps(run_series(*args.series, seconds=args.seconds, fps=args.fps)))
        return
    solvers = [s for s in SOLVERS if s != "placo" or placo_available()]
    load_before = os.getloadavg()
    results = []
    t0 = time.perf_counter()
    for r in args.robots.split(","):
        for s in STREAMS:
            for v in SERVOS:
                for name in solvers:
                    out = subprocess.run(
                        [sys.executable, __file__, "--seconds", str(args.seconds), "--fps", str(args.fps), "--series", r, s, v, name],
                        capture_output=True, text=True, check=True,
                    )
                    m = json.loads(out.stdout.strip().splitlines()[-1])
                    results.append((r, s, v, name, m))
                    print(f"{r} {s} {v} {name}: {m}", file=sys.stderr, flush=True)
    load_after = os.getloadavg()
    ticks = int(round(args.seconds * args.fps))
    notes = [
        f"{ticks} ticks at {args.fps:g} Hz a series, each in a fresh Python process "
        f"(`python bench/bench_teleop.py`, {time.perf_counter() - t0:.0f} s in all). Machine: {machine()}; "
        f"load average {load_before[0]:.2f} before, {load_after[0]:.2f} after (the machine is shared).",
        "",
        "Latency: the call alone (`perf_counter_ns` around it), the first call of the process "
        "included; CPU: the thread's CPU time of the call (`thread_time_ns`, 1 µs and coarser "
        "granularity), which leaves out the time the process waited for a core. Steps: between consecutive commands, any arm joint; over v·dt: ticks where a joint "
        "moved more than its URDF velocity limit allows in a tick. Error: the servo's tool point "
        "(by the file's FK) to the target's position. Exact: ticks whose command's FK equals the "
        "target within 1e-9 (smooth stream only).",
    ]
    if "placo" not in solvers:
        notes.append("")
        notes.append("placo: not importable in this environment, so not measured.")
    text = "\n".join(notes + [""] + table(results))
    print(text)
    if args.write_docs:
        write_docs(args.write_docs, text)


if __name__ == "__main__":
    main()
