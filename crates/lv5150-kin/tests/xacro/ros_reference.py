"""ROS's xacro output for our own xacro files, the reference the expander is tested against.

Runs the `xacro` package of PyPI (2.2.0, ROS 2's xacro; it runs without ROS) on each case of
CASES and writes its output to ros/NAME.urdf; `cargo test -p lv5150-kin --test it xacro`
compares our expansion with these files as canonical XML. `--check` compares instead of
writing (exit 1 on a difference).

PyPI's xacro resolves `$(find pkg)` only through ament_index_python, which is not on PyPI:
a shim of its one function (`get_package_share_directory`, answering from this folder) is put
on the path for the run. `$(dirname)` does not work in that xacro at all (it never sets the
file it substitutes), so the cases do not use it; the Rust tests check it alone.

    python -m venv /tmp/x && /tmp/x/bin/pip install xacro==2.2.0
    /tmp/x/bin/python crates/lv5150-kin/tests/xacro/ros_reference.py
"""

import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# name: (file, xacro arguments)
CASES = {
    "constructs": ("xacro_test/urdf/constructs.urdf.xacro", []),
    "constructs_args": (
        "xacro_test/urdf/constructs.urdf.xacro",
        ["prefix:=x_", "with_tool:=false", "scale:=3"],
    ),
    "wx250": ("arms/wx250.urdf.xacro", []),
    "wx250_meshes": ("arms/wx250.urdf.xacro", ["meshes:=true", "robot_name:=wx250"]),
}

SHIM = '''import os
def get_package_share_directory(pkg):
    path = os.path.join(os.environ["XACRO_TEST_PACKAGES"], pkg)
    if not os.path.isdir(path):
        raise LookupError(pkg)
    return path
'''


def run(name, path, args, shim):
    env = dict(os.environ, PYTHONPATH=shim, XACRO_TEST_PACKAGES=HERE)
    cmd = [sys.executable, "-c", "import sys, xacro; sys.exit(xacro.main())", os.path.join(HERE, path), *args]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
    # The banner names the absolute path of the input: comments are dropped (they are not
    # compared).
    return re.sub(r"<!--.*?-->\n?", "", out, flags=re.S)


def main():
    check = "--check" in sys.argv
    bad = 0
    with tempfile.TemporaryDirectory() as shim:
        os.makedirs(os.path.join(shim, "ament_index_python"))
        open(os.path.join(shim, "ament_index_python", "__init__.py"), "w").close()
        with open(os.path.join(shim, "ament_index_python", "packages.py"), "w") as f:
            f.write(SHIM)
        for name, (path, args) in CASES.items():
            text = run(name, path, args, shim)
            target = os.path.join(HERE, "ros", name + ".urdf")
            if check:
                with open(target) as f:
                    if f.read() != text:
                        print(f"{name}: differs from {target}")
                        bad += 1
            else:
                with open(target, "w") as f:
                    f.write(text)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
