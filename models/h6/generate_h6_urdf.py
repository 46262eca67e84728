#!/usr/bin/env python3
"""Generate models/h6/h6.urdf for the H6 humanoid (gaitmix).

Python 3.11, standard library only, deterministic output.

Usage:
    python3 generate_h6_urdf.py [--figures PATH] [--out PATH]

The figure lines below are copied verbatim from h6_model_figures.txt (the
public EusLisp h6-robot.l model at zero joint angles; mm, g, deg; x forward,
y left, z up; origin at the hip-joint midpoint). The script parses this
embedded copy unless --figures points at another copy of the file, so it runs
without /work/shared being present.
"""
import argparse
import math
import os
import re
import sys

FIGURES = r"""
joint28  :head-neck-p       parent=:root            pos=[-53.5  -0.  509.5] local_off=[-53.5  -0.  509.5] axis_world=[0. 1. 0.] range=[-90.0,90.0]
joint29  :head-neck-y       parent=:head-neck-p     pos=[-66.5  -0.  628.5] local_off=[-13. 119.   0.] axis_world=[ 0.  0. -1.] range=[-90.0,90.0]
joint16  :lleg-crotch-y     parent=:root            pos=[-0. 88.  0.] local_off=[-0. 88.  0.] axis_world=[0. 0. 1.] range=[-30.0,90.0]
joint17  :lleg-crotch-r     parent=:lleg-crotch-y   pos=[-0. 88.  0.] local_off=[0. 0. 0.] axis_world=[1. 0. 0.] range=[-30.0,30.0]
joint18  :lleg-crotch-p     parent=:lleg-crotch-r   pos=[-0. 88.  0.] local_off=[0. 0. 0.] axis_world=[0. 1. 0.] range=[-135.0,40.0]
joint19  :lleg-knee-p       parent=:lleg-crotch-p   pos=[ -20.   88. -250.] local_off=[ -20. -250.    0.] axis_world=[0. 1. 0.] range=[0.0,150.0]
joint20  :lleg-ankle-p      parent=:lleg-knee-p     pos=[ -20.   88. -500.] local_off=[   0. -250.    0.] axis_world=[0. 1. 0.] range=[-82.0,80.0]
joint21  :lleg-ankle-r      parent=:lleg-ankle-p    pos=[ -20.   88. -500.] local_off=[0. 0. 0.] axis_world=[1. 0. 0.] range=[-30.0,30.0]
joint22  :rleg-crotch-y     parent=:root            pos=[  0. -88.   0.] local_off=[  0. -88.   0.] axis_world=[ 0.  0. -1.] range=[-30.0,90.0]
joint23  :rleg-crotch-r     parent=:rleg-crotch-y   pos=[  0. -88.   0.] local_off=[0. 0. 0.] axis_world=[-1.  0.  0.] range=[-30.0,30.0]
joint24  :rleg-crotch-p     parent=:rleg-crotch-r   pos=[  0. -88.   0.] local_off=[0. 0. 0.] axis_world=[0. 1. 0.] range=[-135.0,40.0]
joint25  :rleg-knee-p       parent=:rleg-crotch-p   pos=[ -20.  -88. -250.] local_off=[ -20. -250.   -0.] axis_world=[0. 1. 0.] range=[0.0,150.0]
joint26  :rleg-ankle-p      parent=:rleg-knee-p     pos=[ -20.  -88. -500.] local_off=[   0. -250.    0.] axis_world=[0. 1. 0.] range=[-82.0,80.0]
joint27  :rleg-ankle-r      parent=:rleg-ankle-p    pos=[ -20.  -88. -500.] local_off=[0. 0. 0.] axis_world=[-1.  0.  0.] range=[-30.0,30.0]
joint0   :larm-shoulder-y   parent=:root            pos=[ 28. 105. 456.] local_off=[ 28. 105. 456.] axis_world=[0. 0. 1.] range=[-90.0,0.0]
joint1   :larm-shoulder-p   parent=:larm-shoulder-y pos=[ 28. 252. 456.] local_off=[  -0. -147.    0.] axis_world=[0. 1. 0.] range=[-180.0,90.0]
joint2   :larm-shoulder-r   parent=:larm-shoulder-p pos=[ 10. 252. 456.] local_off=[-18.   0.   0.] axis_world=[1. 0. 0.] range=[-20.0,95.0]
joint3   :larm-elbow-p      parent=:larm-shoulder-r pos=[ 28. 260. 206.] local_off=[-250.    8.  -18.] axis_world=[0. 1. 0.] range=[-137.0,0.0]
joint4   :larm-wrist-y      parent=:larm-elbow-p    pos=[  9. 260. 136.] local_off=[-19. -70.   0.] axis_world=[0. 0. 1.] range=[-180.0,150.0]
joint5   :larm-wrist-p      parent=:larm-elbow-y    pos=[  9. 260. -44.] local_off=[  0.   0. 180.] axis_world=[0. 1. 0.] range=[-30.0,30.0]
joint6   :larm-wrist-r      parent=:larm-wrist-p    pos=[  9. 260. -44.] local_off=[0. 0. 0.] axis_world=[1. 0. 0.] range=[-85.0,90.0]
joint7   :larm-gripper      parent=:larm-wrist-r    pos=[   9.  294. -129.] local_off=[85. 34.  0.] axis_world=[1. 0. 0.] range=[-90.0,0.0]
joint8   :rarm-shoulder-y   parent=:root            pos=[  28. -105.  456.] local_off=[  28. -105.  456.] axis_world=[ 0.  0. -1.] range=[-90.0,0.0]
joint9   :rarm-shoulder-p   parent=:rarm-shoulder-y pos=[  28. -252.  456.] local_off=[   0. -147.    0.] axis_world=[0. 1. 0.] range=[-180.0,90.0]
joint10  :rarm-shoulder-r   parent=:rarm-shoulder-p pos=[  10. -252.  456.] local_off=[-18.   0.   0.] axis_world=[-1.  0.  0.] range=[-20.0,95.0]
joint11  :rarm-elbow-p      parent=:rarm-shoulder-r pos=[  28. -260.  206.] local_off=[-250.    8.   18.] axis_world=[0. 1. 0.] range=[-137.0,0.0]
joint12  :rarm-wrist-y      parent=:rarm-elbow-p    pos=[   9. -260.  136.] local_off=[-19. -70.   0.] axis_world=[ 0.  0. -1.] range=[-180.0,150.0]
joint13  :rarm-wrist-p      parent=:rarm-elbow-y    pos=[   9. -260.  -44.] local_off=[   0.    0. -180.] axis_world=[0. 1. 0.] range=[-30.0,30.0]
joint14  :rarm-wrist-r      parent=:rarm-wrist-p    pos=[   9. -260.  -44.] local_off=[0. 0. 0.] axis_world=[-1.  0.  0.] range=[-85.0,90.0]
joint15  :rarm-gripper      parent=:rarm-wrist-r    pos=[   9. -294. -129.] local_off=[85. 34.  0.] axis_world=[-1.  0.  0.] range=[-90.0,0.0]
blink0   :root              m= 16411.3 com_world=[-43.3   0.  308.1] bbox_min=[-170.5 -197.    80.5] bbox_max=[ 80.  197.  534.5]
blink1   :larm-shoulder-y   m=  1150.2 com_world=[ 28. 105. 456.] bbox_min=[ -4.   73.  419.5] bbox_max=[ 60.1 198.  527. ]
blink2   :larm-shoulder-p   m=  1190.9 com_world=[ 28. 252. 456.] bbox_min=[-39. 204. 425.] bbox_max=[ 62.  298.7 533. ]
blink3   :larm-shoulder-r   m=  2106.7 com_world=[ 10. 252. 456.] bbox_min=[-26. 221. 174.] bbox_max=[ 60. 299. 487.]
blink4   :larm-elbow-p      m=   572.4 com_world=[ 28. 260. 206.] bbox_min=[-29. 217. 141.] bbox_max=[ 61. 303. 239.]
blink5   :larm-elbow-y      m=   867.5 com_world=[  9. 260. 136.] bbox_min=[-27. 224. -17.] bbox_max=[ 45. 296. 136.]
blink6   :larm-wrist-p      m=   654.6 com_world=[  9. 260. -44.] bbox_min=[-21.  226.5 -79. ] bbox_max=[ 39.  293.5 -15.6]
blink7   :larm-wrist-r      m=   242.4 com_world=[  9. 260. -44.] bbox_min=[ -32.5  216.5 -195. ] bbox_max=[ 50.5 310.4 -33. ]
blink8   :larm-finger       m=   123.2 com_world=[   9.  294. -129.] bbox_min=[ -16.5  278.4 -207.6] bbox_max=[  34.5  306.8 -125.1]
blink9   :rarm-shoulder-y   m=  1150.2 com_world=[  28. -105.  456.] bbox_min=[  -4.  -198.   419.5] bbox_max=[ 60.1 -73.  527. ]
blink10  :rarm-shoulder-p   m=  1190.9 com_world=[  28. -252.  456.] bbox_min=[ -39.  -298.7  425. ] bbox_max=[  62. -204.  533.]
blink11  :rarm-shoulder-r   m=  2106.7 com_world=[  10. -252.  456.] bbox_min=[ -26. -299.  174.] bbox_max=[  60. -221.  487.]
blink12  :rarm-elbow-p      m=   572.4 com_world=[  28. -260.  206.] bbox_min=[ -29. -303.  141.] bbox_max=[  61. -217.  239.]
blink13  :rarm-elbow-y      m=   867.5 com_world=[   9. -260.  136.] bbox_min=[ -27. -296.  -17.] bbox_max=[  45. -224.  136.]
blink14  :rarm-wrist-p      m=   654.6 com_world=[   9. -260.  -44.] bbox_min=[ -21.  -293.5  -79. ] bbox_max=[  39.  -226.5  -15.6]
blink15  :rarm-wrist-r      m=   242.4 com_world=[   9. -260.  -44.] bbox_min=[ -32.5 -310.4 -195. ] bbox_max=[  50.5 -216.5  -33. ]
blink16  :rarm-finger       m=   123.2 com_world=[   9. -294. -129.] bbox_min=[ -16.5 -306.8 -207.6] bbox_max=[  34.5 -278.4 -125.1]
blink17  :lleg-crotch-y     m=  1136.4 com_world=[-0. 88.  0.] bbox_min=[-80.  54. -31.] bbox_max=[ 45.  122.   80.5]
blink18  :lleg-crotch-r     m=   729.5 com_world=[-0. 88.  0.] bbox_min=[-31.  51. -31.] bbox_max=[ 31. 125.  31.]
blink19  :lleg-crotch-p     m=  2312.4 com_world=[-0. 88.  0.] bbox_min=[ -98.    29.5 -286. ] bbox_max=[ 38.  146.5  31. ]
blink20  :lleg-knee-p       m=  1682.6 com_world=[ -20.   88. -250.] bbox_min=[ -88.    35.5 -531. ] bbox_max=[  38.   140.5 -214. ]
blink21  :lleg-ankle-p      m=  1010.7 com_world=[ -20.   88. -500.] bbox_min=[ -51.    46.5 -531. ] bbox_max=[  11.   129.5 -469. ]
blink22  :lleg-ankle-r      m=   702.7 com_world=[ -20.   88. -500.] bbox_min=[-100.   18. -580.] bbox_max=[ 120.  158. -469.]
blink23  :rleg-crotch-y     m=  1136.4 com_world=[  0. -88.   0.] bbox_min=[ -80. -122.  -31.] bbox_max=[ 45.  -54.   80.5]
blink24  :rleg-crotch-r     m=   729.5 com_world=[  0. -88.   0.] bbox_min=[ -31. -125.  -31.] bbox_max=[ 31. -51.  31.]
blink25  :rleg-crotch-p     m=  2312.4 com_world=[  0. -88.   0.] bbox_min=[ -98.  -146.5 -286. ] bbox_max=[ 38.  -29.5  31. ]
blink26  :rleg-knee-p       m=  1682.6 com_world=[ -20.  -88. -250.] bbox_min=[ -88.  -140.5 -531. ] bbox_max=[  38.   -35.5 -214. ]
blink27  :rleg-ankle-p      m=  1010.7 com_world=[ -20.  -88. -500.] bbox_min=[ -51.  -129.5 -531. ] bbox_max=[  11.   -46.5 -469. ]
blink28  :rleg-ankle-r      m=   702.7 com_world=[ -20.  -88. -500.] bbox_min=[-100. -158. -580.] bbox_max=[ 120.  -18. -469.]
blink29  :head-neck-p       m=   245.9 com_world=[-53.5  -0.  509.5] bbox_min=[-95.5 -43.5 489.5] bbox_max=[-11.5  43.5 679.5]
blink30  :head-neck-y       m=  1009.4 com_world=[-66.5  -0.  628.5] bbox_min=[-100.  -115.   578.5] bbox_max=[ 96.4 115.  773.5]
lleg-force-sensor11 [ 100.   137.  -579.5] rel ankle [120.   49.  -79.5]
lleg-force-sensor10 [ 100.   104.3 -579.5] rel ankle [120.   16.3 -79.5]
lleg-force-sensor9 [ 100.    71.7 -579.5] rel ankle [120.  -16.3 -79.5]
lleg-force-sensor8 [ 100.    39.  -579.5] rel ankle [120.  -49.  -79.5]
lleg-force-sensor7 [  38.3  137.  -579.5] rel ankle [ 58.3  49.  -79.5]
lleg-force-sensor6 [  38.3   39.  -579.5] rel ankle [ 58.3 -49.  -79.5]
lleg-force-sensor5 [ -23.3  137.  -579.5] rel ankle [ -3.3  49.  -79.5]
lleg-force-sensor4 [ -23.3   39.  -579.5] rel ankle [ -3.3 -49.  -79.5]
lleg-force-sensor3 [ -85.   137.  -579.5] rel ankle [-65.   49.  -79.5]
lleg-force-sensor2 [ -85.   104.3 -579.5] rel ankle [-65.   16.3 -79.5]
lleg-force-sensor1 [ -85.    71.7 -579.5] rel ankle [-65.  -16.3 -79.5]
lleg-force-sensor0 [ -85.    39.  -579.5] rel ankle [-65.  -49.  -79.5]
total mass g 46631.187999999995
"""

# Paper values (these win over the model figures).
PAPER_MASS_KG = 55.0
PAPER_HEIGHT_MM = 1361.0
HEAD_TOP_RAISED_MM = 781.0  # -580 (sole) + 1361

# Toe estimates (after H7): toe axis 115 mm ahead of, 45 mm below the ankle axis.
TOE_JOINT_MM = (95.0, 88.0, -545.0)
TOE_RANGE_DEG = (-60.0, 10.0)
TOE_MASS_G = 200.0
FOOT_BOX_MM = ((-100.0, 18.0, -580.0), (95.0, 158.0, -469.0))   # left foot, y = 88 +- 70
TOE_BOX_MM = ((95.0, 18.0, -580.0), (120.0, 158.0, -545.0))     # left toe
SOLE_MM = (10.0, 88.0, -580.0)

EFFORT_LEG, EFFORT_ARM, EFFORT_SMALL, VELOCITY = 200.0, 60.0, 20.0, 10.0

# (urdf joint suffix, figure joint name, figure link name, effort)
LEG_CHAIN = [
    ("HIP_Y", "crotch-y", "crotch-y", EFFORT_LEG),
    ("HIP_R", "crotch-r", "crotch-r", EFFORT_LEG),
    ("HIP_P", "crotch-p", "crotch-p", EFFORT_LEG),
    ("KNEE_P", "knee-p", "knee-p", EFFORT_LEG),
    ("ANKLE_P", "ankle-p", "ankle-p", EFFORT_LEG),
    ("ANKLE_R", "ankle-r", "ankle-r", EFFORT_LEG),
]
ARM_CHAIN = [
    ("SHOULDER_Y", "shoulder-y", "shoulder-y", EFFORT_ARM),
    ("SHOULDER_P", "shoulder-p", "shoulder-p", EFFORT_ARM),
    ("SHOULDER_R", "shoulder-r", "shoulder-r", EFFORT_ARM),
    ("ELBOW_P", "elbow-p", "elbow-p", EFFORT_ARM),
    ("WRIST_Y", "wrist-y", "elbow-y", EFFORT_ARM),
    ("WRIST_P", "wrist-p", "wrist-p", EFFORT_ARM),
    ("WRIST_R", "wrist-r", "wrist-r", EFFORT_ARM),
    ("GRIPPER", "gripper", "finger", EFFORT_SMALL),
]
HEAD_CHAIN = [
    ("HEAD_NECK_P", "head-neck-p", "head-neck-p", "HEAD_LINK0"),
    ("HEAD_NECK_Y", "head-neck-y", "head-neck-y", "HEAD_LINK1"),
]

COLORS = {
    "BODY": ("grey", "0.6 0.6 0.65 1"),
    "LEG": ("blue", "0.2 0.3 0.7 1"),
    "FOOT": ("dark", "0.15 0.15 0.15 1"),
    "ARM": ("silver", "0.75 0.75 0.8 1"),
    "HEAD": ("white", "0.9 0.9 0.9 1"),
}

VEC = r"\[\s*([^\]]+)\]"


def vec(text):
    return tuple(float(t) for t in text.split())


def parse_figures(text):
    joints, links, sensors = {}, {}, {}
    jre = re.compile(r"^joint\d+\s+:(\S+)\s+parent=:(\S+)\s+pos=" + VEC + r"\s+local_off=" + VEC
                     + r"\s+axis_world=" + VEC + r"\s+range=\[([^,]+),([^\]]+)\]")
    lre = re.compile(r"^blink\d+\s+:(\S+)\s+m=\s*(\S+)\s+com_world=" + VEC + r"\s+bbox_min=" + VEC
                     + r"\s+bbox_max=" + VEC)
    sre = re.compile(r"^lleg-force-sensor(\d+)\s+" + VEC)
    tre = re.compile(r"^total mass g\s+(\S+)")
    total_g = None
    for line in text.splitlines():
        line = line.strip()
        m = tre.match(line)
        if m:
            total_g = float(m.group(1))
            continue
        m = jre.match(line)
        if m:
            joints[m.group(1)] = {"pos": vec(m.group(3)), "axis": vec(m.group(5)),
                                  "range": (float(m.group(6)), float(m.group(7)))}
            continue
        m = lre.match(line)
        if m:
            links[m.group(1)] = {"mass": float(m.group(2)), "com": vec(m.group(3)),
                                 "bmin": vec(m.group(4)), "bmax": vec(m.group(5))}
            continue
        m = sre.match(line)
        if m:
            sensors[int(m.group(1))] = vec(m.group(2))
    if len(joints) != 30 or len(links) != 31 or len(sensors) != 12 or total_g is None:
        sys.exit(f"figures parse failed: {len(joints)} joints, {len(links)} links, {len(sensors)} sensors")
    return joints, links, sensors, total_g


def fmt(v):
    v = round(float(v), 9)
    s = f"{v:.6g}"
    return "0" if s in ("-0", "0") else s


def fv(vs):
    return " ".join(fmt(v) for v in vs)


def mm(vs):
    return tuple(v / 1000.0 for v in vs)


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def mirror(p):
    return (p[0], -p[1], p[2])


def mirror_box(box):
    (x0, y0, z0), (x1, y1, z1) = box
    return ((x0, -y1, z0), (x1, -y0, z1))


class Builder:
    def __init__(self, scale):
        self.scale = scale
        self.out = []
        self.wpos = {}  # link name -> world position (mm) of its frame
        self.mass_total = 0.0

    def link(self, name, world_mm, mass_g=None, box_mm=None, com_mm=None, color=None, note=None):
        """box_mm = (min, max) in world mm; com_mm world mm (default: box centre)."""
        self.wpos[name] = world_mm
        o = self.out
        if note:
            o.append(f"  <!-- {note} -->")
        if mass_g is None:
            o.append(f'  <link name="{name}"/>')
            return
        bmin, bmax = box_mm
        size = mm(sub(bmax, bmin))
        centre = tuple((a + b) / 2.0 for a, b in zip(bmin, bmax))
        com = com_mm if com_mm is not None else centre
        m = mass_g / 1000.0 * self.scale
        self.mass_total += m
        dx, dy, dz = size
        ixx = m / 12.0 * (dy * dy + dz * dz)
        iyy = m / 12.0 * (dx * dx + dz * dz)
        izz = m / 12.0 * (dx * dx + dy * dy)
        geo_xyz = fv(mm(sub(centre, world_mm)))
        cname, rgba = COLORS[color]
        o.append(f'  <link name="{name}">')
        o.append("    <inertial>")
        o.append(f'      <origin xyz="{fv(mm(sub(com, world_mm)))}" rpy="0 0 0"/>')
        o.append(f'      <mass value="{fmt(m)}"/>')
        o.append(f'      <inertia ixx="{fmt(ixx)}" ixy="0" ixz="0" iyy="{fmt(iyy)}" iyz="0" izz="{fmt(izz)}"/>')
        o.append("    </inertial>")
        o.append("    <visual>")
        o.append(f'      <origin xyz="{geo_xyz}" rpy="0 0 0"/>')
        o.append(f'      <geometry><box size="{fv(size)}"/></geometry>')
        o.append(f'      <material name="{cname}"><color rgba="{rgba}"/></material>')
        o.append("    </visual>")
        o.append("    <collision>")
        o.append(f'      <origin xyz="{geo_xyz}" rpy="0 0 0"/>')
        o.append(f'      <geometry><box size="{fv(size)}"/></geometry>')
        o.append("    </collision>")
        o.append("  </link>")

    def joint(self, name, parent, child, world_mm, axis=None, rng=None, effort=None):
        xyz = fv(mm(sub(world_mm, self.wpos[parent])))
        o = self.out
        if axis is None:
            o.append(f'  <joint name="{name}" type="fixed">')
        else:
            o.append(f'  <joint name="{name}" type="revolute">')
        o.append(f'    <parent link="{parent}"/>')
        o.append(f'    <child link="{child}"/>')
        o.append(f'    <origin xyz="{xyz}" rpy="0 0 0"/>')
        if axis is not None:
            o.append(f'    <axis xyz="{fv(axis)}"/>')
            lo, hi = (math.radians(r) for r in rng)
            o.append(f'    <limit lower="{fmt(lo)}" upper="{fmt(hi)}" effort="{fmt(effort)}" velocity="{fmt(VELOCITY)}"/>')
        o.append("  </joint>")


HEADER = """<!--
  H6 humanoid (University of Tokyo), URDF for gaitmix. Generated by
  models/h6/generate_h6_urdf.py; do not edit by hand.

  Sources
  - Joint world positions, world axes and ranges, link masses, the torso CoM,
    link geometry bounding boxes and the 12 sole force-sensor points: figures
    read off the public EusLisp model of H6 (h6-robot.l) at zero joint angles
    (mm, g, deg; x forward, y left, z up; origin at the hip-joint midpoint).
  - Paper values win where they differ: height 1361 mm, mass 55 kg,
    hip joint to ankle joint 500 mm, 35 DOF.

  Conventions
  - Metres, kilograms, radians; REP-103 axes. Root link BODY has its frame at
    the hip-joint midpoint. Every frame is world-aligned at zero pose, so all
    joint origins have rpy 0 0 0 and xyz = (joint world position) minus
    (parent joint world position); axes are the figures' world axes.
  - Effort limits (estimates, not in the figures): 200 legs, 60 arms and head,
    20 grippers and toes; velocity 10 rad/s for all joints.

  Estimates
  - Masses: figure masses scaled by 55 / {listed:.6f} = {scale:.9f}
    (the sum of the listed link masses; the figures state {fig_total:.6f} kg)
    so the total is {scaled_sum:.4f} kg, the paper's 55 kg.
  - Toe (H6 model has none; placed after H7): joint xTOE_P 115 mm ahead of and
    45 mm below the ankle axis, world (95, +-88, -545) mm, axis 0 1 0,
    range -60/+10 deg. The toe link takes 200 g (before scaling) out of the
    ankle-roll link (702.7 g to 502.7 g foot plus 200 g toe). Foot box
    x[-100,95] y +-88+-70 z[-580,-469] mm; toe box x[95,120] y +-88+-70
    z[-580,-545] mm.
  - CoM: BODY uses the figure torso CoM. For every other link the figure CoMs
    coincide with the joint positions (no data), so the CoM is the centre of
    the link's geometry bounding box.
  - Inertia: solid box with the link's bounding-box dimensions and mass, about
    the CoM, diagonal only (ixx = m/12 (dy^2 + dz^2) etc.).
  - Geometry: one box per massive link (the bounding box), same for visual and
    collision; no meshes.
  - Height: the figures' head top is z = 773.5 mm and the sole z = -580 mm
    (1353.5 mm); the paper says 1361 mm, so the head link (HEAD_LINK1) box top
    is raised to z = 781 mm (box z[578.5,781] mm; its CoM and inertia use the
    raised box).
  - Hip pitch to ankle pitch distance is 500.4 mm (knee 20 mm behind the hip).
  - DOF: the paper counts 35 (legs 7+7, arms 7+7 with gripper, head 4, plus 1);
    the model has 32 revolute joints (legs incl. toes 14, arms 16, neck 2). Three
    fixed, mass-less placeholders stand in for the rest: HEAD_FIXED_R and
    HEAD_FIXED_P2 (the two head DOF the model lacks, on HEAD_LINK1 at its
    origin) and DOF35_FIXED (on BODY at its origin). Nothing in walking uses them.
  - Sole frames: xLEG_SOLE at the sole centre on the ground plane, world
    (10, +-88, -580) mm. Force sensors xLEG_FSENSOR0..11 at the figure sensor
    points (z = -579.5 mm); the figures give left points only, so the right
    ones are the left ones mirrored in y with the same index.
  - Camera frames are omitted.
-->
<!-- gaitmix:dof paper=35 revolute=32 fixed_placeholders=3 -->"""


def build(figtext):
    fj, fl, fs, fig_total_g = parse_figures(figtext)
    listed_g = sum(l["mass"] for l in fl.values())
    # Scale by the sum of the listed (0.1 g) masses so the model weighs exactly the paper's 55 kg.
    scale = PAPER_MASS_KG / (listed_g / 1000.0)
    b = Builder(scale)
    origin = (0.0, 0.0, 0.0)

    body = fl["root"]
    b.link("BODY", origin, body["mass"], (body["bmin"], body["bmax"]), com_mm=body["com"], color="BODY",
           note="Root: torso, frame at the hip-joint midpoint")

    # Legs
    for side, pre in (("l", "LLEG"), ("r", "RLEG")):
        mir = (lambda p: p) if side == "l" else mirror
        mirb = (lambda bx: bx) if side == "l" else mirror_box
        b.out.append(f"\n  <!-- {pre}: hip yaw, roll, pitch, knee, ankle pitch, roll, toe -->")
        parent = "BODY"
        for i, (suffix, jfig, lfig, effort) in enumerate(LEG_CHAIN):
            j = fj[f"{side}leg-{jfig}"]
            l = fl[f"{side}leg-{lfig}"]
            child = f"{pre}_LINK{i}"
            if suffix == "ANKLE_R":
                b.link(child, j["pos"], l["mass"] - TOE_MASS_G, mirb(FOOT_BOX_MM), color="FOOT",
                       note=f"{pre}_LINK5 = foot ({l['mass']} g minus {TOE_MASS_G} g toe)")
            else:
                b.link(child, j["pos"], l["mass"], (l["bmin"], l["bmax"]), color="LEG")
            b.joint(f"{pre}_{suffix}", parent, child, j["pos"], j["axis"], j["range"], effort)
            parent = child
        foot = parent
        toe_pos = mir(TOE_JOINT_MM)
        b.link(f"{pre}_TOE", toe_pos, TOE_MASS_G, mirb(TOE_BOX_MM), color="FOOT",
               note="toe link (estimate after H7, 200 g)")
        b.joint(f"{pre}_TOE_P", foot, f"{pre}_TOE", toe_pos, (0.0, 1.0, 0.0), TOE_RANGE_DEG, EFFORT_SMALL)
        sole = mir(SOLE_MM)
        b.link(f"{pre}_SOLE", sole, note="sole centre on the ground plane")
        b.joint(f"{pre}_SOLE_FIXED", foot, f"{pre}_SOLE", sole)
        for k in range(12):
            p = mir(fs[k])
            b.link(f"{pre}_FSENSOR{k}", p)
            b.joint(f"{pre}_FSENSOR{k}_FIXED", foot, f"{pre}_FSENSOR{k}", p)

    # Arms
    for side, pre in (("l", "LARM"), ("r", "RARM")):
        b.out.append(f"\n  <!-- {pre}: shoulder yaw, pitch, roll, elbow, wrist yaw, pitch, roll, gripper -->")
        parent = "BODY"
        for i, (suffix, jfig, lfig, effort) in enumerate(ARM_CHAIN):
            j = fj[f"{side}arm-{jfig}"]
            l = fl[f"{side}arm-{lfig}"]
            child = f"{pre}_LINK{i}"
            b.link(child, j["pos"], l["mass"], (l["bmin"], l["bmax"]), color="ARM",
                   note="gripper finger" if suffix == "GRIPPER" else None)
            b.joint(f"{pre}_{suffix}", parent, child, j["pos"], j["axis"], j["range"], effort)
            parent = child

    # Head
    b.out.append("\n  <!-- HEAD: neck pitch, neck yaw -->")
    parent = "BODY"
    for jname, jfig, lfig, child in HEAD_CHAIN:
        j, l = fj[jfig], fl[lfig]
        bmin, bmax = l["bmin"], l["bmax"]
        note = None
        if child == "HEAD_LINK1":
            bmax = (bmax[0], bmax[1], HEAD_TOP_RAISED_MM)
            note = f"head: box top raised from z={l['bmax'][2]} to {HEAD_TOP_RAISED_MM} mm for the paper's 1361 mm height"
        b.link(child, j["pos"], l["mass"], (bmin, bmax), color="HEAD", note=note)
        b.joint(jname, parent, child, j["pos"], j["axis"], j["range"], EFFORT_ARM)
        parent = child
    head_pos = b.wpos["HEAD_LINK1"]
    b.out.append("\n  <!-- Placeholders for the paper's 35 DOF: two head DOF the model lacks, and the 35th -->")
    for jname, child in (("HEAD_FIXED_R", "HEAD_FIXED_R_LINK"), ("HEAD_FIXED_P2", "HEAD_FIXED_P2_LINK")):
        b.link(child, head_pos)
        b.joint(jname, "HEAD_LINK1", child, head_pos)
    b.link("DOF35_LINK", origin)
    b.joint("DOF35_FIXED", "BODY", "DOF35_LINK", origin)

    header = HEADER.format(fig_total=fig_total_g / 1000.0, scale=scale, listed=listed_g / 1000.0,
                           scaled_sum=listed_g / 1000.0 * scale)
    text = ('<?xml version="1.0"?>\n' + header + '\n<robot name="h6">\n'
            + "\n".join(b.out) + "\n</robot>\n")
    return text, b.mass_total


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figures", help="path to h6_model_figures.txt (default: embedded copy)")
    ap.add_argument("--out", default=os.path.join(here, "h6.urdf"))
    args = ap.parse_args()
    figtext = FIGURES
    if args.figures:
        with open(args.figures, encoding="utf-8") as f:
            figtext = f.read()
    text, total = build(figtext)
    with open(args.out, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    print(f"wrote {args.out} (total mass {total:.4f} kg)")


if __name__ == "__main__":
    main()
