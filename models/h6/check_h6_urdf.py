#!/usr/bin/env python3
"""Sanity check for models/h6/h6.urdf (stdlib only).

Prints total mass, zero-pose height (lowest geometry z to highest, i.e. sole to
head top), hip-to-ankle distance and the revolute joint count. Exits nonzero if
mass != 55.0 +- 0.1 kg, height != 1361 +- 10 mm, hip-ankle != 500 +- 1 mm, or
the kinematic tree is malformed (missing parent/child link, a link with more
than one parent, a parentless link other than BODY, a cycle).
"""
import math
import os
import sys
import xml.etree.ElementTree as ET


def vec(s):
    return tuple(float(t) for t in (s or "0 0 0").split())


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "h6.urdf")
    root = ET.parse(path).getroot()
    errors = []
    links = {l.get("name"): l for l in root.findall("link")}
    joints = root.findall("joint")
    if len(links) != len(root.findall("link")):
        errors.append("duplicate link names")
    if len({j.get("name") for j in joints}) != len(joints):
        errors.append("duplicate joint names")

    parent_of, origin_of, jpos_by_name = {}, {}, {}
    for j in joints:
        p, c = j.find("parent").get("link"), j.find("child").get("link")
        if p not in links:
            errors.append(f"joint {j.get('name')}: parent link {p} missing")
        if c not in links:
            errors.append(f"joint {j.get('name')}: child link {c} missing")
        if c in parent_of:
            errors.append(f"link {c} has more than one parent")
        o = j.find("origin")
        if o is not None and vec(o.get("rpy")) != (0.0, 0.0, 0.0):
            errors.append(f"joint {j.get('name')}: rpy not zero")
        parent_of[c] = (p, j.get("name"))
        origin_of[c] = vec(o.get("xyz")) if o is not None else (0.0, 0.0, 0.0)
    for name in links:
        if name != "BODY" and name not in parent_of:
            errors.append(f"link {name} has no parent")
    if "BODY" in parent_of:
        errors.append("BODY has a parent")

    world = {"BODY": (0.0, 0.0, 0.0)}

    def wpos(name, seen=()):
        if name in world:
            return world[name]
        if name in seen or name not in parent_of:
            errors.append(f"cannot reach BODY from {name}")
            world[name] = (math.nan,) * 3
            return world[name]
        p = wpos(parent_of[name][0], seen + (name,))
        world[name] = tuple(a + b for a, b in zip(p, origin_of[name]))
        return world[name]

    for name in links:
        wpos(name)
    for c, (p, jn) in parent_of.items():
        jpos_by_name[jn] = world[c]

    total = 0.0
    zmin, zmax = math.inf, -math.inf
    for name, l in links.items():
        m = l.find("inertial/mass")
        if m is not None:
            total += float(m.get("value"))
        for g in l.findall("collision") + l.findall("visual"):
            box = g.find("geometry/box")
            if box is None:
                continue
            size = vec(box.get("size"))
            o = g.find("origin")
            c = tuple(a + b for a, b in zip(world[name], vec(o.get("xyz")) if o is not None else (0, 0, 0)))
            zmin = min(zmin, c[2] - size[2] / 2)
            zmax = max(zmax, c[2] + size[2] / 2)
    height_mm = (zmax - zmin) * 1000.0
    revolute = sum(1 for j in joints if j.get("type") == "revolute")
    fixed = sum(1 for j in joints if j.get("type") == "fixed")

    print(f"links {len(links)}, joints {len(joints)} (revolute {revolute}, fixed {fixed})")
    print(f"total mass      {total:.4f} kg")
    print(f"zero-pose height {height_mm:.2f} mm (lowest z {zmin * 1000:.2f} mm, head top {zmax * 1000:.2f} mm)")
    for side in ("LLEG", "RLEG"):
        h, a = jpos_by_name.get(f"{side}_HIP_P"), jpos_by_name.get(f"{side}_ANKLE_P")
        if h is None or a is None:
            errors.append(f"{side}_HIP_P or {side}_ANKLE_P missing")
            continue
        d = math.dist(h, a) * 1000.0
        print(f"{side} hip-ankle     {d:.2f} mm")
        if abs(d - 500.0) > 1.0:
            errors.append(f"{side} hip-ankle {d:.2f} mm not 500 +- 1")
    print(f"revolute joints {revolute}")

    if abs(total - 55.0) > 0.1:
        errors.append(f"mass {total:.4f} kg not 55.0 +- 0.1")
    if abs(height_mm - 1361.0) > 10.0:
        errors.append(f"height {height_mm:.2f} mm not 1361 +- 10")
    if revolute != 32:
        errors.append(f"revolute count {revolute}, expected 32")
    if "<!-- gaitmix:dof paper=35 revolute=32 fixed_placeholders=3 -->" not in open(path, encoding="utf-8").read():
        errors.append("gaitmix:dof comment missing")

    for e in errors:
        print("FAIL:", e)
    print("OK" if not errors else f"{len(errors)} failure(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
