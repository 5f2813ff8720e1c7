#!/usr/bin/env python3
"""Writes our own model of the DLR/HIT hand II (datasets/hands/dlr_hit2/dlr_hit2.urdf).

Sources: the published kinematic facts collected in shared/notes/dlr-hit-hand-ii.md (five
identical fingers; modified-DH rows per finger; finger base poses in the palm frame; joint ranges;
a 0.09 x 0.10 x 0.03 m palm box). No freely licensed model of the hand exists.

Reading of the DH table: row i holds (d_i, theta_i) of joint i and (a, alpha) applied before it,
i.e. Craig's modified convention T = Rx(alpha) Tx(a) Rz(theta) Tz(d). Under that reading J0
(abduction) is perpendicular to J1, J1 || J2 || J3, and the finger is straight at q = 0 with
the fingertip 55 + 25 + 25 mm from J1, which the other reading does not give.

Simplifications: capsules for the phalanges (radii 9, 8.5, 8 mm), a box palm, no visual meshes,
J3 coupled to J2 by <mimic multiplier="1">, the ring base x offset taken as 0.
Run from the repository root: python3 scripts/make_dlr_hit2.py (deterministic).
"""
import math

ROWS = [  # d (m), theta (rad), a (m), alpha (rad)
    (0.0, 0.0, 0.0, 0.0),
    (0.0, 0.0, 0.0, math.pi / 2),
    (0.0, 0.0, 0.055, 0.0),
    (0.0, -math.pi / 2, 0.025, 0.0),
    (0.025, math.pi, 0.0, -math.pi / 2),
]
BASES = {
    "thumb": ((0.06217593, 0.044372912, 0.078734808), (0.22581, -1.083656, 0.411355)),
    "index": ((-0.002529881, 0.03680013, 0.107783545), (3.054326, -math.pi / 2, 0.0)),
    "middle": ((-0.0037, 0.01, 0.117783545), (-math.pi, -math.pi / 2, 0.0)),
    "ring": ((0.0, -0.01680013, 0.11258354), (-3.054326, -math.pi / 2, 0.0)),
    "little": ((0.000971571, -0.0433963, 0.093583545), (-2.96706, -math.pi / 2, 0.0)),
}
LIMITS = [(-math.radians(15), math.radians(15)), (0.0, math.radians(85)), (0.0, math.radians(65)), (0.0, math.radians(65))]
RADII = {"proximal": 0.009, "medial": 0.0085, "distal": 0.008}
# Joint torque limits (N m), from the published fingertip force of about 10 N: the force times the
# lever from the joint to the fingertip of the straight finger (J1: 55 + 25 + 25 mm, J2: 25 + 25 mm,
# J3: 25 mm), rounded; abduction (J0) taken as J1. The physics validation drives each joint with at
# most this torque.
FINGERTIP_FORCE = 10.0
EFFORTS = [1.0, 1.0, 0.5, 0.25]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rx(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def rz(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def trans(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def row_transform(d, theta, a, alpha):
    return matmul(matmul(matmul(rx(alpha), trans(a, 0, 0)), rz(theta)), trans(0, 0, d))


def xyz_rpy(m):
    """URDF origin of a homogeneous transform: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    pitch = math.asin(max(-1.0, min(1.0, -m[2][0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll, yaw = math.atan2(m[2][1], m[2][2]), math.atan2(m[1][0], m[0][0])
    else:
        roll, yaw = math.atan2(-m[1][2], m[1][1]), 0.0
    fmt = lambda v: " ".join(f"{x:.9f}" for x in v)
    return f'xyz="{fmt([m[0][3], m[1][3], m[2][3]])}" rpy="{fmt([roll, pitch, yaw])}"'


def capsule(length, radius, along):
    """A capsule collision from the link origin along +x or +y by `length`."""
    if along == "x":
        origin = f'xyz="{length / 2:.6f} 0 0" rpy="0 {math.pi / 2:.9f} 0"'
    else:
        origin = f'xyz="0 {length / 2:.6f} 0" rpy="{-math.pi / 2:.9f} 0 0"'
    return (f'    <collision><origin {origin}/>'
            f'<geometry><capsule radius="{radius}" length="{length}"/></geometry></collision>\n')


def main():
    out = ['<?xml version="1.0"?>\n',
           '<!-- warpgrasp model of the DLR/HIT hand II, written by scripts/make_dlr_hit2.py; see the\n'
           '     script for sources and simplifications. Units: metres, radians. -->\n',
           '<robot name="dlr_hit2">\n',
           '  <link name="palm">\n',
           '    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/>'
           '<geometry><box size="0.03 0.09 0.10"/></geometry></collision>\n',
           '  </link>\n']
    for finger, (xyz, rpy) in BASES.items():
        names = [f"{finger}_base", f"{finger}_knuckle", f"{finger}_proximal", f"{finger}_medial", f"{finger}_distal"]
        for name in names:
            out.append(f'  <link name="{name}">\n')
            part = name.split("_")[1]
            if part == "proximal":
                out.append(capsule(0.055, RADII["proximal"], "x"))
            elif part == "medial":
                out.append(capsule(0.025, RADII["medial"], "x"))
            elif part == "distal":
                out.append(capsule(0.025, RADII["distal"], "y"))
            out.append("  </link>\n")
        fmt = lambda v: " ".join(f"{x:.9f}" for x in v)
        out.append(f'  <joint name="{finger}_mount" type="fixed"><parent link="palm"/><child link="{names[0]}"/>'
                   f'<origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/></joint>\n')
        for j in range(4):
            d, theta, a, alpha = ROWS[j]
            lower, upper = LIMITS[j]
            out.append(f'  <joint name="{finger}_j{j}" type="revolute"><parent link="{names[j]}"/>'
                       f'<child link="{names[j + 1]}"/><origin {xyz_rpy(row_transform(d, theta, a, alpha))}/>'
                       f'<axis xyz="0 0 1"/><limit lower="{lower:.9f}" upper="{upper:.9f}" effort="{EFFORTS[j]}" velocity="1"/>')
            if j == 3:
                out.append(f'<mimic joint="{finger}_j2" multiplier="1" offset="0"/>')
            out.append("</joint>\n")
    out.append("</robot>\n")
    with open("datasets/hands/dlr_hit2/dlr_hit2.urdf", "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    main()


def sidecar():
    """The hand description: palm, fingers, open pose, closing directions, reference points.

    Checked by rendering: positive J1/J2 curl the fingers towards the palm's +x side and swing
    the thumb into opposition, so +1 closes. A proximal or medial link extends along its +x and
    flexes towards its +y, so its palmar surface is its +y side; the distal link extends along
    its +y and flexes towards its -x.
    """
    lines = ["# Hand description of the DLR/HIT hand II model, written by scripts/make_dlr_hit2.py.",
             'urdf = "dlr_hit2.urdf"', 'palm = "palm"',
             "# The approach direction (hand frame): the palm's normal, towards where the fingers curl.",
             'approach = [1.0, 0.0, 0.0]', ""]
    for finger in BASES:
        lines += ["[[finger]]", f'name = "{finger}"',
                  f'joints = ["{finger}_j0", "{finger}_j1", "{finger}_j2", "{finger}_j3"]',
                  f'closing = [0.0, 1.0, 1.0, 1.0]', ""]
    lines += ["[open]", "# Joint values (rad) of the pre-grasp; joints not listed are 0.", ""]
    for finger in BASES:
        for link, (point, normal) in {
            "proximal": ((0.0275, RADII["proximal"], 0.0), (0.0, 1.0, 0.0)),
            "medial": ((0.0125, RADII["medial"], 0.0), (0.0, 1.0, 0.0)),
            "distal": ((-RADII["distal"], 0.0125, 0.0), (-1.0, 0.0, 0.0)),
        }.items():
            lines += ["[[reference_point]]", f'link = "{finger}_{link}"',
                      f"point = [{point[0]}, {point[1]}, {point[2]}]",
                      f"normal = [{normal[0]}, {normal[1]}, {normal[2]}]", "weight = 1.0", ""]
    with open("datasets/hands/dlr_hit2/dlr_hit2.toml", "w") as f:
        f.write("\n".join(lines))


sidecar()
