#!/usr/bin/env python3
"""Writes lv5150.urdf: the Lab-Volt 5150 of the paper (Table 1) on its 255.4 mm base.

URDF primitives only (no meshes). Joint frames are aligned with the root at q = 0, which is
the DH zero of Table 1: upper arm and forearm horizontal along +x, gripper pointing down.
Pitch joints turn about -y so that a positive angle lifts the arm, as in the DH model; the
roll turns about -z, the approach direction at q = 0. Limits are those of
`Arm::lab_volt_5150()` (degrees below), written in radians with full precision.

Run: python3 assets/lv5150/generate.py > assets/lv5150/lv5150.urdf
"""
import math

BASE_TOP = 0.12          # height of the base box (m); the turntable sits on it
SHOULDER = 0.2554        # shoulder axis above the table top
A2 = A3 = 0.19025        # upper arm, forearm
D5 = 0.115               # wrist-pitch axis to the tool point
WRIST = 0.05             # wrist-pitch axis to the roll joint (gripper frame)

LIMITS_DEG = {
    "waist": (-155, 155),
    "shoulder": (-30, 150),
    "elbow": (-145, 145),
    "wrist_pitch": (-40, 220),
    "wrist_roll": (-180, 180),
}

def r(deg):
    return repr(math.radians(deg))

def limit(name, effort, velocity):
    lo, hi = LIMITS_DEG[name]
    return f'<limit lower="{r(lo)}" upper="{r(hi)}" effort="{effort}" velocity="{velocity}"/>'

def box(size, xyz="0 0 0", rpy="0 0 0"):
    return f'<origin xyz="{xyz}" rpy="{rpy}"/><geometry><box size="{size}"/></geometry>'

def cyl(radius, length, xyz="0 0 0", rpy="0 0 0"):
    return (f'<origin xyz="{xyz}" rpy="{rpy}"/>'
            f'<geometry><cylinder radius="{radius}" length="{length}"/></geometry>')

def visual(shape, material):
    return f'    <visual>{shape}<material name="{material}"/></visual>'

def collision(shape):
    return f'    <collision>{shape}</collision>'

HALF_PI = repr(math.pi / 2)
PI = repr(math.pi)
shoulder_rise = SHOULDER - BASE_TOP

links = {
    "base": [
        # The base box reaches back, behind the waist axis: the paper's Table 2 picks at
        # (90, 90, 33) mm, so nothing of the base may stand within ~110 mm in front of the axis.
        visual(box("0.22 0.17 0.12", xyz="-0.07 0 0.06"), "labvolt_grey"),
        visual(box("0.05 0.12 0.02", xyz="-0.15 0 0.13"), "dark_grey"),
        collision(box("0.22 0.17 0.12", xyz="-0.07 0 0.06")),
    ],
    "turntable": [
        visual(cyl(0.075, 0.025, xyz="0 0 0.0125"), "dark_grey"),
        # The upright shoulder: two side plates carrying the shoulder axis.
        visual(box("0.07 0.012 0.135", xyz="0 0.045 0.0925"), "labvolt_blue"),
        visual(box("0.07 0.012 0.135", xyz="0 -0.045 0.0925"), "labvolt_blue"),
        visual(cyl(0.02, 0.11, xyz=f"0 0 {shoulder_rise}", rpy=f"{HALF_PI} 0 0"), "dark_grey"),
        collision(cyl(0.075, 0.025, xyz="0 0 0.0125")),
        collision(box("0.08 0.11 0.16", xyz="0 0 0.08")),
    ],
    "upper_arm": [
        visual(box(f"{A2 + 0.04} 0.014 0.05", xyz=f"{A2 / 2} 0 0"), "labvolt_orange"),
        visual(cyl(0.022, 0.07, rpy=f"{HALF_PI} 0 0"), "dark_grey"),
        collision(box(f"{A2 + 0.05} 0.072 0.045", xyz=f"{A2 / 2} 0 0")),
    ],
    "forearm": [
        visual(box(f"{A3 + 0.04} 0.014 0.05", xyz=f"{A3 / 2} 0 0"), "labvolt_orange"),
        visual(cyl(0.02, 0.065, rpy=f"{HALF_PI} 0 0"), "dark_grey"),
        collision(box(f"{A3 + 0.05} 0.068 0.042", xyz=f"{A3 / 2} 0 0")),
    ],
    "wrist": [
        visual(cyl(0.018, 0.06, rpy=f"{HALF_PI} 0 0"), "dark_grey"),
        visual(cyl(0.02, WRIST, xyz=f"0 0 {-WRIST / 2}"), "labvolt_blue"),
        collision(cyl(0.03, WRIST + 0.04, xyz=f"0 0 {-WRIST / 2}")),
    ],
    "gripper": [
        visual(box("0.03 0.09 0.02", xyz="0 0 -0.01"), "aluminium"),
        collision(box("0.04 0.1 0.03", xyz="0 0 -0.01")),
    ],
    "finger_left": [
        visual(box("0.02 0.008 0.05", xyz="0 0.004 -0.025"), "black"),
        collision(box("0.024 0.012 0.054", xyz="0 0.004 -0.025")),
    ],
    "finger_right": [
        visual(box("0.02 0.008 0.05", xyz="0 -0.004 -0.025"), "black"),
        collision(box("0.024 0.012 0.054", xyz="0 -0.004 -0.025")),
    ],
    "tool": [],
}

joints = [
    ("waist", "revolute", "base", "turntable", f"0 0 {BASE_TOP}", "0 0 0", "0 0 1",
     limit("waist", 10, 0.8)),
    ("shoulder", "revolute", "turntable", "upper_arm", f"0 0 {shoulder_rise}", "0 0 0", "0 -1 0",
     limit("shoulder", 10, 0.8)),
    ("elbow", "revolute", "upper_arm", "forearm", f"{A2} 0 0", "0 0 0", "0 -1 0",
     limit("elbow", 10, 0.8)),
    ("wrist_pitch", "revolute", "forearm", "wrist", f"{A3} 0 0", "0 0 0", "0 -1 0",
     limit("wrist_pitch", 5, 1.0)),
    ("wrist_roll", "revolute", "wrist", "gripper", f"0 0 {-WRIST}", "0 0 0", "0 0 -1",
     limit("wrist_roll", 5, 1.0)),
    ("finger_left_joint", "prismatic", "gripper", "finger_left", "0 0.008 -0.02", "0 0 0",
     "0 1 0", '<limit lower="0" upper="0.025" effort="20" velocity="0.05"/>'),
    ("finger_right_joint", "prismatic", "gripper", "finger_right", "0 -0.008 -0.02", "0 0 0",
     "0 -1 0", '<limit lower="0" upper="0.025" effort="20" velocity="0.05"/>'
     '<mimic joint="finger_left_joint" multiplier="1" offset="0"/>'),
    # The tool frame of Table 1: DH frame 5 at the tool point, z along the approach.
    ("tool_joint", "fixed", "gripper", "tool", f"0 0 {-(D5 - WRIST)}", f"{PI} 0 0", None, ""),
]

materials = {
    "labvolt_grey": "0.55 0.57 0.6 1",
    "dark_grey": "0.2 0.2 0.22 1",
    "labvolt_blue": "0.12 0.3 0.62 1",
    "labvolt_orange": "0.93 0.5 0.12 1",
    "aluminium": "0.78 0.8 0.82 1",
    "black": "0.05 0.05 0.05 1",
}

out = ['<?xml version="1.0"?>',
       '<!-- Generated by assets/lv5150/generate.py; edit that, not this. -->',
       '<robot name="lab_volt_5150">']
for name, rgba in materials.items():
    out.append(f'  <material name="{name}"><color rgba="{rgba}"/></material>')
for name, elements in links.items():
    if elements:
        out.append(f'  <link name="{name}">')
        out.extend(elements)
        out.append('  </link>')
    else:
        out.append(f'  <link name="{name}"/>')
for name, kind, parent, child, xyz, rpy, axis, extra in joints:
    out.append(f'  <joint name="{name}" type="{kind}">')
    out.append(f'    <parent link="{parent}"/><child link="{child}"/>')
    out.append(f'    <origin xyz="{xyz}" rpy="{rpy}"/>')
    if axis:
        out.append(f'    <axis xyz="{axis}"/>')
    if extra:
        out.append(f'    {extra}')
    out.append('  </joint>')
out.append('</robot>')
print("\n".join(out))
