"""MuJoCo's own FK of our MJCF models, the reference `cargo test -p lv5150-kin --test it mjcf`
compares the reader with: for each model, configurations of its five arm joints drawn within
their ranges (seeded), the tool site's position and rotation matrix in the world after
`mj_kinematics`, written to NAME.mujoco.json. `--check` compares with the files instead.

    python -m venv /tmp/m && /tmp/m/bin/pip install mujoco
    /tmp/m/bin/python crates/lv5150-kin/tests/mjcf/mujoco_reference.py
"""

import json
import os
import sys

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
# model: (file, the arm's joints, the tool site)
MODELS = {
    "wx250": ("wx250.xml", ["waist", "shoulder", "elbow", "wrist_angle", "wrist_rotate"], "ee_gripper"),
}


def poses(path, joints, site, n=200, seed=7):
    m = mujoco.MjModel.from_xml_path(path)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q = []
        for name in joints:
            j = m.joint(name)
            lo, hi = m.jnt_range[j.id]
            v = float(rng.uniform(lo, hi))
            d.qpos[m.jnt_qposadr[j.id]] = v
            q.append(v)
        mujoco.mj_kinematics(m, d)
        s = m.site(site).id
        out.append({"q": q, "pos": d.site_xpos[s].tolist(), "mat": d.site_xmat[s].tolist()})
    return {"mujoco": mujoco.__version__, "site": site, "joints": joints, "poses": out}


def main():
    check = "--check" in sys.argv
    bad = 0
    for name, (file, joints, site) in MODELS.items():
        data = poses(os.path.join(HERE, file), joints, site)
        target = os.path.join(HERE, name + ".mujoco.json")
        if check:
            with open(target) as f:
                old = json.load(f)
            for a, b in zip(old["poses"], data["poses"]):
                if not np.allclose(a["pos"] + a["mat"], b["pos"] + b["mat"], atol=1e-15, rtol=0):
                    bad += 1
        else:
            with open(target, "w") as f:
                json.dump(data, f, indent=1)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
