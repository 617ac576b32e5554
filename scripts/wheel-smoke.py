"""The smoke test of an installed lv5150 (a wheel or a build from the sdist): it imports,
solves a pose of the paper exactly, and the LeRobot drop-in imports too.

    python scripts/wheel-smoke.py [PREFIX]

PREFIX (default: the interpreter's sys.prefix) is where the package must have been imported
from, so that a source tree on sys.path cannot pass for the installed package. Run by
scripts/build-wheel (x86_64 wheels, the sdist) and scripts/test-aarch64 (the aarch64 wheel
under qemu).
"""

import platform
import sys

import numpy as np

import lv5150

prefix = sys.argv[1] if len(sys.argv) > 1 else sys.prefix
arm = lv5150.Arm.lab_volt_5150()
q = np.radians([45.0, 19.12, -81.12, 62.01, 0.0])  # the paper's Table 2, case 3
solved = arm.ik(arm.fk(q))
assert np.allclose(solved, q, atol=1e-9), solved
qs = np.tile(q, (64, 1))  # the batch path (rayon's pool, the SIMD lanes)
batch, ok = arm.ik_batch(arm.fk(qs), current=qs)
assert ok.all() and np.allclose(batch, qs, atol=1e-9), batch
assert lv5150.__file__.startswith(prefix), (lv5150.__file__, prefix)
from lv5150.lerobot import RobotKinematics  # noqa: E402, F401  (the drop-in imports too)

print(
    f"lv5150 {lv5150.__version__} on {platform.machine()} (Python {platform.python_version()},"
    f" numpy {np.__version__}) from {lv5150.__file__}: solved Table 2 case 3 exactly"
)
