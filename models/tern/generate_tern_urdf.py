#!/usr/bin/env python3
"""Generate models/tern/tern.urdf: "Tern", gaitmix's second robot.

Python 3.11, standard library only, deterministic output.

    python3 models/tern/generate_tern_urdf.py [--out PATH]

Tern is not a copy of any robot. It is a small humanoid made up for gaitmix so that the
project walks a robot it was not tuned for, with everything H6 does not have:

- 33 kg and about 1.05 m tall (H6: 55 kg, 1.36 m);
- hips in pitch-roll-yaw order whose axes do not meet (roll 30 mm below pitch, yaw 40 mm
  below roll), and an ankle roll axis 15 mm below the ankle pitch axis: the analytic leg IK
  does not apply, the numerical one must;
- right-leg axes NOT mirrored: every joint axis of the right leg points the same way as the
  left leg's, so a joint angle means the opposite motion on the two sides for roll and yaw;
- the centre of mass off the mid-plane: the torso carries its battery 25 mm to the left;
- narrow feet: a 150 x 52 mm sole, with +-15 deg of ankle roll, and only 4 load cells per sole
  (at +-55 mm along and +-18 mm across the sole centre);
- 3-DOF arms and a fixed head.

Frames: metres, kilograms, radians; REP-103 axes; every frame world-aligned at zero pose; the
root link PELVIS has its origin at the midpoint of the hip-pitch joints. Inertias are solid
boxes of each link's mass and box, about the link's CoM (diagonal). Geometry: one box per
massive link, visual and collision alike.
"""
import argparse
import os

# name, parent, joint type, joint origin relative to the parent joint (m), axis, limits (deg),
# effort (N m), link mass (kg), link box centre relative to the joint (m), box size (m).
# The right leg repeats the left leg's axes (not mirrored).
HIP_Y = 0.075


def leg(side, sign):
    s = side
    y = sign * HIP_Y
    return [
        (f"{s}_HIP_P", "PELVIS", "revolute", (0.0, y, 0.0), (0, 1, 0), (-120, 45), 60,
         0.8, (0.0, 0.0, -0.015), (0.07, 0.06, 0.05)),
        (f"{s}_HIP_R", f"{s}_HIP_P", "revolute", (0.0, 0.0, -0.030), (1, 0, 0),
         (-25, 35) if sign > 0 else (-35, 25), 60, 0.9, (0.0, 0.0, -0.02), (0.07, 0.07, 0.05)),
        (f"{s}_HIP_Y", f"{s}_HIP_R", "revolute", (0.0, 0.0, -0.040), (0, 0, 1), (-40, 40), 40,
         2.4, (0.0, 0.0, -0.13), (0.09, 0.08, 0.26)),
        (f"{s}_KNEE_P", f"{s}_HIP_Y", "revolute", (0.0, 0.0, -0.260), (0, 1, 0), (0, 140), 80,
         1.5, (0.0, 0.0, -0.13), (0.08, 0.07, 0.26)),
        (f"{s}_ANKLE_P", f"{s}_KNEE_P", "revolute", (0.0, 0.0, -0.260), (0, 1, 0), (-60, 60), 60,
         0.4, (0.0, 0.0, -0.0075), (0.05, 0.05, 0.04)),
        (f"{s}_ANKLE_R", f"{s}_ANKLE_P", "revolute", (0.0, 0.0, -0.015), (1, 0, 0), (-15, 15), 40,
         0.7, (0.020, 0.0, -0.025), (0.150, 0.052, 0.055)),
    ]


ARM_Y = 0.16
ARM_Z = 0.33


def arm(side, sign):
    s = side
    return [
        (f"{s}_SHOULDER_P", "PELVIS", "revolute", (0.0, sign * ARM_Y, ARM_Z), (0, 1, 0),
         (-180, 60), 20, 0.6, (0.0, 0.0, 0.0), (0.06, 0.06, 0.06)),
        (f"{s}_SHOULDER_R", f"{s}_SHOULDER_P", "revolute", (0.0, 0.0, 0.0), (1, 0, 0),
         (-10, 100) if sign > 0 else (-100, 10), 20, 0.9, (0.0, 0.0, -0.10), (0.06, 0.06, 0.20)),
        (f"{s}_ELBOW_P", f"{s}_SHOULDER_R", "revolute", (0.0, 0.0, -0.200), (0, 1, 0),
         (-130, 0), 15, 0.7, (0.0, 0.0, -0.10), (0.05, 0.05, 0.20)),
    ]


TORSO_MASS = 13.5
TORSO_COM = (0.010, 0.025, 0.180)  # the battery sits to the left
TORSO_BOX = ((0.0, 0.0, 0.17), (0.16, 0.26, 0.36))
HEAD_MASS = 1.7
HEAD = ((0.0, 0.0, 0.44), (0.14, 0.14, 0.16))
SOLE = (0.020, 0.0, -0.055)  # sole frame in the ankle-roll frame
CELLS = [(-0.055, -0.018), (-0.055, 0.018), (0.055, -0.018), (0.055, 0.018)]  # about the sole


def f(v):
    s = f"{v:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def xyz(v):
    return " ".join(f(c) for c in v)


def box_inertia(m, size):
    x, y, z = size
    return (m / 12 * (y * y + z * z), m / 12 * (x * x + z * z), m / 12 * (x * x + y * y))


def link(name, mass, com, box_centre, size, color="grey"):
    ixx, iyy, izz = box_inertia(mass, size)
    return f"""  <link name="{name}">
    <inertial>
      <origin xyz="{xyz(com)}" rpy="0 0 0"/>
      <mass value="{f(mass)}"/>
      <inertia ixx="{ixx:.8g}" ixy="0" ixz="0" iyy="{iyy:.8g}" iyz="0" izz="{izz:.8g}"/>
    </inertial>
    <visual>
      <origin xyz="{xyz(box_centre)}" rpy="0 0 0"/>
      <geometry><box size="{xyz(size)}"/></geometry>
      <material name="{color}"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="{xyz(box_centre)}" rpy="0 0 0"/>
      <geometry><box size="{xyz(size)}"/></geometry>
    </collision>
  </link>
"""


def joint(name, kind, parent, child, origin, axis=None, lim=None, effort=None):
    out = f'  <joint name="{name}" type="{kind}">\n'
    out += f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    out += f'    <origin xyz="{xyz(origin)}" rpy="0 0 0"/>\n'
    if axis is not None:
        out += f'    <axis xyz="{xyz(axis)}"/>\n'
        lo, hi = (a * 3.141592653589793 / 180 for a in lim)
        out += f'    <limit lower="{lo:.6f}" upper="{hi:.6f}" effort="{effort}" velocity="8"/>\n'
    out += "  </joint>\n"
    return out


def urdf():
    parts = ['<?xml version="1.0"?>\n', "<!--\n", __doc__.strip().replace("--", "- -"), "\n-->\n",
             '<robot name="tern">\n']
    parts.append(link("PELVIS", TORSO_MASS, TORSO_COM, *TORSO_BOX))
    parts.append(link("HEAD", HEAD_MASS, HEAD[0], *HEAD))
    parts.append(joint("HEAD_FIXED", "fixed", "PELVIS", "HEAD", (0.0, 0.0, 0.0)))
    total = TORSO_MASS + HEAD_MASS
    for side, sign in (("L", 1), ("R", -1)):
        for (jn, parent, kind, origin, axis, lim, effort, mass, centre, size) in leg(side, sign) + arm(side, sign):
            ln = jn + "_LINK"
            parent_link = parent if parent == "PELVIS" else parent + "_LINK"
            parts.append(link(ln, mass, centre, centre, size))
            parts.append(joint(jn, kind, parent_link, ln, origin, axis, lim, effort))
            total += mass
        foot = f"{side}_ANKLE_R_LINK"
        parts.append(f'  <link name="{side}_SOLE"/>\n')
        parts.append(joint(f"{side}_SOLE_FIXED", "fixed", foot, f"{side}_SOLE", SOLE))
        for k, (cx, cy) in enumerate(CELLS):
            parts.append(f'  <link name="{side}_FSENSOR{k}"/>\n')
            parts.append(joint(f"{side}_FSENSOR{k}_FIXED", "fixed", foot, f"{side}_FSENSOR{k}",
                               (SOLE[0] + cx, cy, SOLE[2])))
    parts.append("</robot>\n")
    assert abs(total - 33.0) < 1e-9, total
    return "".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "tern.urdf"))
    args = ap.parse_args()
    with open(args.out, "w") as fh:
        fh.write(urdf())
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
