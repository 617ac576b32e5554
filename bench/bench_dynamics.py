#!/usr/bin/env python3
"""Speed of lv5150's dynamics from Python on the WidowX-250 of ../shared/robots, against
Pinocchio's `rnea` / `crba` called from Python in the same run (when importable).

    python bench/bench_dynamics.py [--rows 10000] [--repeats 7]

Prints the time per row of the batch calls and per single call (best of the repeats), and
the ratio to Pinocchio's per-call time.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path
from typing import Callable

import numpy as np

import lv5150

ROOT = Path(__file__).resolve().parents[1]
URDF = ROOT / ".." / "shared" / "robots" / "wx250" / "wx250.urdf"


def best_of(fn: Callable[[], object], repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rows", type=int, default=10000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    arm = lv5150.Arm.from_urdf(URDF)
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.uniform(-2, 2, size=(3, args.rows, 5))
    single = min(args.rows, 2000)
    rows = []

    def per_row(name: str, fn: Callable[[], object], n: int) -> float:
        t = best_of(fn, args.repeats) / n
        rows.append((name, t))
        return t

    per_row("lv5150 inverse_dynamics batch", lambda: arm.inverse_dynamics(q, qd, qdd), args.rows)
    per_row("lv5150 mass_matrix batch", lambda: arm.mass_matrix(q), args.rows)
    ours = per_row(
        "lv5150 inverse_dynamics per call",
        lambda: [arm.inverse_dynamics(q[i], qd[i], qdd[i]) for i in range(single)],
        single,
    )
    ours_m = per_row(
        "lv5150 mass_matrix per call", lambda: [arm.mass_matrix(q[i]) for i in range(single)], single
    )
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
    if pin is not None:
        full = pin.buildModelFromUrdf(str(URDF))
        names = list(arm.joint_names)
        lock = [i for i in range(1, full.njoints) if full.names[i] not in names]
        model = pin.buildReducedModel(full, lock, pin.neutral(full))
        data = model.createData()
        index = [model.joints[model.getJointId(n)].idx_q for n in names]
        pq, pqd, pqdd = (np.ascontiguousarray(x[:, np.argsort(index)]) for x in (q, qd, qdd))
        theirs = per_row(
            "pinocchio rnea per call",
            lambda: [pin.rnea(model, data, pq[i], pqd[i], pqdd[i]) for i in range(single)],
            single,
        )
        theirs_m = per_row(
            "pinocchio crba per call",
            lambda: [pin.crba(model, data, pq[i]) for i in range(single)],
            single,
        )
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    for name, t in rows:
        print(f"{name:36s} {t * 1e9:10.0f} ns")
    if pin is not None:
        print(f"per call, lv5150 / pinocchio: rnea {ours / theirs:.2f}, mass matrix {ours_m / theirs_m:.2f}")


if __name__ == "__main__":
    main()
