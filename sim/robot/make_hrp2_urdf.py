#!/usr/bin/env python3
"""Generates sim/robot/hrp2.urdf, the approximate HRP-2 reconstruction of walkreach.

    python3 sim/robot/make_hrp2_urdf.py            # writes sim/robot/hrp2.urdf, prints checks
    python3 sim/robot/make_hrp2_urdf.py --check    # only prints the checks

No complete HRP-2 model is public; this builds one from public figures (sources cited in
the URDF header and in docs/model.md "Sources"). Link masses are HRP-2's (hrp2_14 model as
quoted in public planner code), scaled uniformly so that the total is the published 58 kg;
BODY's inertia is the VRML one; every other inertia is a solid box of the link's
approximate size (listed in BOX below). Plain Python, no numpy.
"""
import math
import os
import sys

# ---------------------------------------------------------------------------------------
# Published masses [kg] (docs/model.md "Sources"). The hand (0.492) is rigidly fixed to the
# wrist-pitch link and is merged into RARM_LINK5 / LARM_LINK5 (combined CoM and inertia), so
# that every massive URDF link is moved by a joint (simulators need no fixed-joint merging).
PUBLISHED_TOTAL = 58.0  # Kaneko et al., ICRA 2004
LEG_MASS = [1.235, 0.806, 2.076, 1.748, 0.654, 1.639]
ARM_MASS = [0.810, 1.034, 1.599, 0.777, 0.555, 0.574, 0.080]
HAND_MASS = 0.492
MASS = {"BODY": 15.030, "CHEST_LINK0": 0.786, "CHEST_LINK1": 11.525,
        "HEAD_LINK0": 0.3748, "HEAD_LINK1": 0.9934}
for side in "RL":
    for i, m in enumerate(LEG_MASS):
        MASS[f"{side}LEG_LINK{i}"] = m
    for i, m in enumerate(ARM_MASS):
        MASS[f"{side}ARM_LINK{i}"] = m
PUBLISHED_SUM = sum(MASS.values()) + 2 * HAND_MASS  # about 56.9
SCALE = PUBLISHED_TOTAL / PUBLISHED_SUM  # uniform: unmodelled covers and cabling

# ---------------------------------------------------------------------------------------
# Approximated geometry: (CoM in the link frame [m], solid box size x, y, z [m]).
# s = -1 for the right side, +1 for the left side.
def box_table(s):
    return {
        f"LEG_LINK0": ((0.0, 0.0, 0.035), (0.10, 0.08, 0.10)),      # hip yaw housing
        f"LEG_LINK1": ((0.0, 0.0, 0.0), (0.08, 0.08, 0.08)),        # hip roll
        f"LEG_LINK2": ((0.0, s * 0.0175, -0.12), (0.10, 0.10, 0.30)),  # thigh
        f"LEG_LINK3": ((0.0, 0.0, -0.12), (0.09, 0.09, 0.30)),      # shank
        f"LEG_LINK4": ((0.0, 0.0, 0.0), (0.07, 0.07, 0.07)),        # ankle pitch
        f"LEG_LINK5": ((0.0, 0.0, -0.075), (0.2172, 0.138, 0.06)),  # foot, sole plate
        f"ARM_LINK0": ((0.0, 0.0, 0.0), (0.08, 0.08, 0.08)),        # shoulder pitch
        f"ARM_LINK1": ((0.0, 0.0, -0.03), (0.08, 0.08, 0.10)),      # shoulder roll
        f"ARM_LINK2": ((0.0, 0.0, -0.13), (0.08, 0.08, 0.22)),      # upper arm
        f"ARM_LINK3": ((0.0, 0.0, -0.05), (0.07, 0.07, 0.10)),      # elbow
        f"ARM_LINK4": ((0.0, 0.0, -0.07), (0.06, 0.06, 0.15)),      # forearm
        f"ARM_LINK5": ((0.0, 0.0, -0.03), (0.06, 0.06, 0.06)),      # wrist pitch
        f"ARM_HAND": ((0.0, 0.0, -0.09), (0.05, 0.08, 0.12)),       # hand (merged into LINK5)
        f"ARM_LINK6": ((0.0, 0.0, -0.04), (0.02, 0.03, 0.08)),      # gripper finger
    }

BOX_CENTRAL = {
    "CHEST_LINK0": ((0.0, 0.0, 0.0), (0.08, 0.08, 0.06)),
    "CHEST_LINK1": ((-0.05, 0.0, 0.15), (0.25, 0.35, 0.30)),
    "HEAD_LINK0": ((0.0, 0.0, 0.02), (0.05, 0.05, 0.05)),
    "HEAD_LINK1": ((0.01, 0.0, 0.08), (0.15, 0.15, 0.15)),
}

# BODY: CoM and inertia about the CoM from the HRP-2 VRML (quoted in public inverse-dynamics
# code; docs/model.md "Sources"). Ixy = Iyz = 0.
BODY_COM = (-0.01435, 0.0, 0.22308)
BODY_INERTIA = (0.16103, 0.0, 0.000707, 0.09528, 0.0, 0.19191)  # ixx ixy ixz iyy iyz izz


def box_inertia(m, size):
    a, b, c = size
    return (m / 12 * (b * b + c * c), 0.0, 0.0, m / 12 * (a * a + c * c), 0.0, m / 12 * (a * a + b * b))


def merge(m1, c1, i1, m2, c2, i2):
    """Two rigid bodies in the same frame -> one (mass, CoM, inertia about the CoM)."""
    m = m1 + m2
    c = tuple((m1 * x1 + m2 * x2) / m for x1, x2 in zip(c1, c2))

    def shift(mass, ci, inertia):  # parallel axis from ci to c
        d = [ci[k] - c[k] for k in range(3)]
        ixx, ixy, ixz, iyy, iyz, izz = inertia
        return (ixx + mass * (d[1] ** 2 + d[2] ** 2), ixy - mass * d[0] * d[1], ixz - mass * d[0] * d[2],
                iyy + mass * (d[0] ** 2 + d[2] ** 2), iyz - mass * d[1] * d[2], izz + mass * (d[0] ** 2 + d[1] ** 2))

    a = shift(m1, c1, i1)
    b = shift(m2, c2, i2)
    return m, c, tuple(x + y for x, y in zip(a, b))


def inertials():
    """name -> (mass, com, inertia) after the uniform scale."""
    out = {"BODY": (MASS["BODY"], BODY_COM, BODY_INERTIA)}
    for name, (com, size) in BOX_CENTRAL.items():
        out[name] = (MASS[name], com, box_inertia(MASS[name], size))
    for side, s in (("R", -1), ("L", 1)):
        boxes = box_table(s)
        for key, (com, size) in boxes.items():
            if key == "ARM_HAND":
                continue
            name = side + key
            out[name] = (MASS[name], com, box_inertia(MASS[name], size))
        hc, hs = boxes["ARM_HAND"]
        m, c, i = out[side + "ARM_LINK5"]
        out[side + "ARM_LINK5"] = merge(m, c, i, HAND_MASS, hc, box_inertia(HAND_MASS, hs))
    return {k: (m * SCALE, c, tuple(x * SCALE for x in i)) for k, (m, c, i) in out.items()}


# ---------------------------------------------------------------------------------------
# Kinematic tree: (joint, parent link, child link, type, xyz [m] in the parent frame,
# axis, lower, upper [rad], velocity [rad/s], effort [Nm]). All joint frames are parallel
# to BODY in the zero posture (rpy 0): x forward, y left, z up.
D = math.pi / 180
UNVERIFIED = "approximated"


def joints():
    j = []
    for side, s in (("R", -1), ("L", 1)):
        leg = side + "LEG"
        # Lower/upper limits mirror between the sides for yaw and roll.
        def mirror(lo, hi):
            return (lo, hi) if s < 0 else (-hi, -lo)
        j += [
            (f"{leg}_JOINT0", "BODY", f"{leg}_LINK0", "revolute", (0, s * 0.06, 0), (0, 0, 1), *mirror(-45 * D, 30 * D), 3.2, 120),
            (f"{leg}_JOINT1", f"{leg}_LINK0", f"{leg}_LINK1", "revolute", (0, 0, 0), (1, 0, 0), *mirror(-35 * D, 20 * D), 3.0, 200),
            (f"{leg}_JOINT2", f"{leg}_LINK1", f"{leg}_LINK2", "revolute", (0, 0, 0), (0, 1, 0), -125 * D, 42 * D, 4.0, 250),
            (f"{leg}_JOINT3", f"{leg}_LINK2", f"{leg}_LINK3", "revolute", (0, s * 0.035, -0.30), (0, 1, 0), -2 * D, 150 * D, 4.0, 300),
            (f"{leg}_JOINT4", f"{leg}_LINK3", f"{leg}_LINK4", "revolute", (0, 0, -0.30), (0, 1, 0), -75 * D, 42 * D, 3.4, 200),
            (f"{leg}_JOINT5", f"{leg}_LINK4", f"{leg}_LINK5", "revolute", (0, 0, 0), (1, 0, 0), *mirror(-20 * D, 35 * D), 3.0, 120),
        ]
    j += [
        ("CHEST_JOINT0", "BODY", "CHEST_LINK0", "revolute", (0.032, 0, 0.3507), (0, 0, 1), -45 * D, 45 * D, 4.402, 151.1),
        ("CHEST_JOINT1", "CHEST_LINK0", "CHEST_LINK1", "revolute", (0, 0, 0), (0, 1, 0), -5 * D, 60 * D, 2.396, 278.9),
        ("HEAD_JOINT0", "CHEST_LINK1", "HEAD_LINK0", "revolute", (-0.007, 0, 0.2973), (0, 0, 1), -45 * D, 45 * D, 6.877, 9.6),
        ("HEAD_JOINT1", "HEAD_LINK0", "HEAD_LINK1", "revolute", (0, 0, 0), (0, 1, 0), -30 * D, 45 * D, 6.877, 9.6),
    ]
    for side, s in (("R", -1), ("L", 1)):
        arm = side + "ARM"
        def mirror(lo, hi):
            return (lo, hi) if s < 0 else (-hi, -lo)
        j += [
            (f"{arm}_JOINT0", "CHEST_LINK1", f"{arm}_LINK0", "revolute", (0.008, s * 0.250, 0.181), (0, 1, 0), -180 * D, 60 * D, 4.0, 60),
            (f"{arm}_JOINT1", f"{arm}_LINK0", f"{arm}_LINK1", "revolute", (0, 0, 0), (1, 0, 0), *mirror(-95 * D, 10 * D), 4.0, 60),
            (f"{arm}_JOINT2", f"{arm}_LINK1", f"{arm}_LINK2", "revolute", (0, 0, 0), (0, 0, 1), -90 * D, 90 * D, 4.0, 40),
            (f"{arm}_JOINT3", f"{arm}_LINK2", f"{arm}_LINK3", "revolute", (0, 0, -0.25), (0, 1, 0), -135 * D, 0 * D, 4.0, 40),
            (f"{arm}_JOINT4", f"{arm}_LINK3", f"{arm}_LINK4", "revolute", (0, 0, -0.10), (0, 0, 1), -90 * D, 90 * D, 5.0, 20),
            (f"{arm}_JOINT5", f"{arm}_LINK4", f"{arm}_LINK5", "revolute", (0, 0, -0.15), (0, 1, 0), -90 * D, 90 * D, 5.0, 20),
            (f"{arm}_JOINT6", f"{arm}_LINK5", f"{arm}_LINK6", "revolute", (0, 0, -0.07), (0, 1, 0), -16 * D, 60 * D, 5.0, 10),
        ]
    return j


# Operational frames: massless links on fixed joints (frame, parent link, xyz [m]).
FRAMES = [
    ("RLEG_SOLE", "RLEG_LINK5", (0, 0, -0.105), "sole centre, on the ground plane when the foot is flat"),
    ("LLEG_SOLE", "LLEG_LINK5", (0, 0, -0.105), "sole centre, on the ground plane when the foot is flat"),
    ("RLEG_FORCE_SENSOR", "RLEG_LINK5", (0, 0, -0.07), "6-axis force sensor between ankle and sole (approximated)"),
    ("LLEG_FORCE_SENSOR", "LLEG_LINK5", (0, 0, -0.07), "6-axis force sensor between ankle and sole (approximated)"),
    ("RARM_HAND", "RARM_LINK5", (0, 0, -0.12), "grasp point between the gripper fingers (approximated)"),
    ("LARM_HAND", "LARM_LINK5", (0, 0, -0.12), "grasp point between the gripper fingers (approximated)"),
    ("CHEST_IMU", "CHEST_LINK1", (-0.13, 0, 0.118), "chest IMU (public HRP-2 configuration files)"),
]

# Half-sitting (public HRP-2 configuration files, docs/model.md "Sources"): same order as
# firmware/model/hrp2_robot.hpp.
LEG_HS = [0.0, 0.0, -0.4538, 0.8727, -0.4189, 0.0]
HALF_SITTING = (LEG_HS + LEG_HS + [0.0, 0.0, 0.0, 0.0] +
                [0.2618, -0.1745, 0.0, -0.5236, 0.0, 0.0, 0.1745] +
                [0.2618, 0.1745, 0.0, -0.5236, 0.0, 0.0, 0.1745])
WAIST_HEIGHT = 0.648702  # [m] BODY origin above the ground in half-sitting (published)


# ---------------------------------------------------------------------------------------
def rot(axis, q):
    x, y, z = axis
    c, s = math.cos(q), math.sin(q)
    t = 1 - c
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def forward_kinematics(q_by_joint, base_z):
    """link -> (R, p) in the world, BODY at (0, 0, base_z) with identity orientation."""
    pose = {"BODY": ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, base_z])}
    for (name, parent, child, _t, xyz, axis, *_rest) in joints():
        R, p = pose[parent]
        pc = [p[k] + mat_vec(R, xyz)[k] for k in range(3)]
        pose[child] = (mat_mul(R, rot(axis, q_by_joint[name])), pc)
    for (name, parent, xyz, _doc) in FRAMES:
        R, p = pose[parent]
        pose[name] = (R, [p[k] + mat_vec(R, xyz)[k] for k in range(3)])
    return pose


def checks():
    names = [j[0] for j in joints()]
    order = ([f"RLEG_JOINT{i}" for i in range(6)] + [f"LLEG_JOINT{i}" for i in range(6)] +
             ["CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0", "HEAD_JOINT1"] +
             [f"RARM_JOINT{i}" for i in range(7)] + [f"LARM_JOINT{i}" for i in range(7)])
    assert names == order, "joint order must match firmware/model/hrp2_robot.hpp"
    q = dict(zip(order, HALF_SITTING))
    pose0 = forward_kinematics(q, 0.0)
    sole_z = pose0["RLEG_SOLE"][1][2]
    waist = -sole_z  # soles flat on z = 0
    pose = forward_kinematics(q, waist)
    inert = inertials()
    total = sum(m for m, _c, _i in inert.values())
    com = [0.0, 0.0, 0.0]
    for link, (m, c, _i) in inert.items():
        R, p = pose[link]
        w = [p[k] + mat_vec(R, c)[k] for k in range(3)]
        for k in range(3):
            com[k] += m * w[k] / total
    tilt = max(abs(pose[f][0][i][j] - (1 if i == j else 0)) for f in ("RLEG_SOLE", "LLEG_SOLE") for i in range(3) for j in range(3))
    return total, waist, com, tilt, pose


def fmt(v):
    return " ".join(f"{x:.9g}" if abs(x) > 1e-15 else "0" for x in v)


def urdf():
    total, waist, com, tilt, pose = checks()
    inert = inertials()
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w('<!--')
    w('  hrp2.urdf - APPROXIMATE HRP-2 RECONSTRUCTION for walkreach. NOT the manufacturer\'s model.')
    w('  Generated by sim/robot/make_hrp2_urdf.py (edit that script, then re-run it); see docs/model.md.')
    w('')
    w('  No complete HRP-2 model (URDF or OpenHRP VRML) is public. Built from public figures')
    w('  (the sources, also listed in docs/model.md):')
    w('   - structure, 30 joints, HRP-2 joint names and axis order; height 1.539 m, mass 58 kg:')
    w('     K. Kaneko et al., "Humanoid robot HRP-2", ICRA 2004;')
    w('   - link masses: the hrp2_14 model as quoted in public planner code (sum 56.867 kg), scaled')
    w(f'     uniformly by {SCALE:.6f} to the published 58 kg (unmodelled covers and cabling);')
    w('   - BODY CoM and inertia: the HRP-2 VRML as quoted in public inverse-dynamics code;')
    w('   - CHEST_JOINT0/HEAD_JOINT0 positions, chest and head limits, chest IMU position,')
    w('     ankle height 0.105 m, thigh and shank 0.30 m, half-sitting posture and waist height')
    w('     0.648702 m: public HRP-2 configuration files (jrl-walkgen / robot description packages);')
    w('   - sole 0.2172 x 0.1380 m: HRP-2 configuration of open walking pattern generators.')
    w('  APPROXIMATED (no public HRP-2 data):')
    w('   - inertias of every link except BODY: solid boxes of the link\'s approximate size with')
    w('     the link\'s mass (sizes in make_hrp2_urdf.py); CoM positions of every link except BODY;')
    w('   - the hand (0.492 kg) is merged into RARM_LINK5 / LARM_LINK5 (combined CoM and inertia);')
    w('   - hip lateral offset 0.06 m and knee lateral offset 0.035 m (unverified), shoulder at')
    w('     (0.008, +-0.25, 0.181) from CHEST_LINK1, arm segment lengths 0.25 / 0.10 + 0.15 m,')
    w('     gripper hinge and grasp point, force-sensor height 0.035 m above the sole;')
    w('   - position limits of legs and arms (HRP-2 ranges as commonly quoted), velocity and')
    w('     effort limits of legs and arms (JVRC-1-like values), HEAD_JOINT1 velocity and effort.')
    w('')
    w('  Frames: the root link is BODY (the floating base, at the waist); every joint frame is')
    w('  parallel to BODY in the zero posture: x forward, y left, z up. [m], [rad], [kg], [kg m^2].')
    w('  Operational frames are massless links on fixed joints: *_SOLE (sole centre), *_FORCE_SENSOR,')
    w('  *_HAND (grasp point), CHEST_IMU.')
    w('')
    w('  Checks (printed by make_hrp2_urdf.py, tested in tests/model):')
    w(f'   total mass {total:.4f} kg (58 +- 1); waist height in half-sitting with soles flat')
    w(f'   {waist:.6f} m (0.6487 +- 0.005); CoM in half-sitting, soles on z = 0:')
    w(f'   ({com[0]:.4f}, {com[1]:.4f}, {com[2]:.4f}) m -> LIPM height {com[2]:.4f} m.')
    w('-->')
    w('<robot name="hrp2_approx" xmlns:walkreach="https://walkreach.invalid/urdf">')
    w('')
    w('  <!-- Named configuration, read by `walkreach model build` (urdfdom ignores it).')
    w('       half_sitting: HRP-2\'s reference posture; BODY above the ground with the soles flat on z = 0 (0.648702 m published).')
    w('       Joint positions [rad]; base_xyz [m] is BODY in the world, base_rpy [rad]. -->')
    w(f'  <walkreach:configuration name="half_sitting" base_xyz="0 0 {waist:.6f}" base_rpy="0 0 0">')
    names = [j[0] for j in joints()]
    for n, v in zip(names, HALF_SITTING):
        w(f'    <walkreach:joint name="{n}" position="{v}"/>')
    w('  </walkreach:configuration>')
    w('')
    parent_of = {}
    for (name, parent, child, *_r) in joints():
        parent_of[child] = name

    def link(name):
        m, c, i = inert[name]
        w(f'  <link name="{name}">')
        w('    <inertial>')
        w(f'      <origin xyz="{fmt(c)}" rpy="0 0 0"/>')
        w(f'      <mass value="{m:.9g}"/>')
        w(f'      <inertia ixx="{i[0]:.9g}" ixy="{i[1]:.9g}" ixz="{i[2]:.9g}" iyy="{i[3]:.9g}" iyz="{i[4]:.9g}" izz="{i[5]:.9g}"/>')
        w('    </inertial>')
        w('  </link>')

    link("BODY")
    for (name, parent, child, typ, xyz, axis, lo, hi, vel, eff) in joints():
        w('')
        w(f'  <joint name="{name}" type="{typ}">')
        w(f'    <parent link="{parent}"/>')
        w(f'    <child link="{child}"/>')
        w(f'    <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>')
        w(f'    <axis xyz="{fmt(axis)}"/>')
        w(f'    <limit lower="{lo:.6f}" upper="{hi:.6f}" velocity="{vel}" effort="{eff}"/>')
        w('  </joint>')
        link(child)
    for (name, parent, xyz, doc) in FRAMES:
        w('')
        w(f'  <!-- {doc} -->')
        w(f'  <joint name="{name}_JOINT" type="fixed">')
        w(f'    <parent link="{parent}"/>')
        w(f'    <child link="{name}"/>')
        w(f'    <origin xyz="{fmt(xyz)}" rpy="0 0 0"/>')
        w('  </joint>')
        w(f'  <link name="{name}"/>')
    w('</robot>')
    return "\n".join(out) + "\n"


def main():
    total, waist, com, tilt, _pose = checks()
    print(f"total mass   {total:.4f} kg   (58 +- 1)")
    print(f"waist height {waist:.6f} m  (0.6487 +- 0.005), sole tilt {tilt:.2e}")
    print(f"CoM          ({com[0]:.4f}, {com[1]:.4f}, {com[2]:.4f}) m in half-sitting, soles on z = 0")
    ok = abs(total - 58.0) <= 1.0 and abs(waist - 0.6487) <= 0.005 and tilt < 1e-3
    if "--check" not in sys.argv:
        path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "hrp2.urdf")
        with open(path, "w") as f:
            f.write(urdf())
        print(f"wrote {path}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
