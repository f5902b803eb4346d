#!/usr/bin/env python3
"""The obstacles of a world as the OMPL peer (ompl_peer.cpp) reads them.

Reads `microga world --json` (shapes, sizes, start, goal, tolerance). The
world pose of each collision is taken from the JSON where a collision
carries one ("world_pose" or "pose", x y z roll pitch yaw); where it does
not, from the `obstacle MODEL/COLLISION ... at x y z rpy r p y` line of
the text listing `microga world` prints, as is the robot's bounding radius.

Writes one line per item (metres, radians), the footprint on the ground:
  radius R                   the robot's bounding radius
  start X Y YAW
  goal X Y TOLERANCE
  box CX CY HX HY YAW        an upright box (or a lying shape's bounding box, YAW 0)
  disc CX CY R               an upright cylinder or a sphere
  halfplane PX PY NX NY      a wall plane, solid behind the unit normal (NX, NY)

usage: ompl_world.py --microga BIN --world W [-o FILE]
"""
import argparse
import json
import math
import re
import subprocess
import sys

sys.dont_write_bytecode = True


def rotation(r, p, y):
    """SDF's rpy as a 3x3 row-major matrix (Rz(y) Ry(p) Rx(r))"""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def text_poses(listing):
    """collision name -> [x y z r p y] and the bounding radius, from the text listing"""
    poses, radius = {}, None
    for line in listing.splitlines():
        m = re.match(r"obstacle (\S+) .* at (\S+) (\S+) (\S+) rpy (\S+) (\S+) (\S+)$", line)
        if m:
            poses[m.group(1)] = [float(v) for v in m.groups()[1:]]
        m = re.search(r"bounding radius (\S+) m", line)
        if m and line.startswith("robot "):
            radius = float(m.group(1))
    return poses, radius


def footprint(shape, pose):
    x, y, z, r, p, yaw = pose
    rot = rotation(r, p, yaw)
    upright = abs(rot[2][2]) > 0.99
    kind = shape["shape"]
    if kind == "sphere" or (kind == "cylinder" and upright):
        return f"disc {x!r} {y!r} {shape['radius']!r}"
    if kind == "plane":
        n = [sum(rot[i][k] * shape["normal"][k] for k in range(3)) for i in range(3)]
        h = math.hypot(n[0], n[1])
        if h < 0.1:
            return None  # a floor or ceiling
        return f"halfplane {x!r} {y!r} {n[0] / h!r} {n[1] / h!r}"
    if kind == "cylinder":
        he = [shape["radius"], shape["radius"], shape["length"] / 2]
    else:
        he = [s / 2 for s in shape["size"]]
    if upright:
        return f"box {x!r} {y!r} {he[0]!r} {he[1]!r} {yaw!r}"
    # a lying shape: the bounding box of its corners on the ground
    xs, ys = [], []
    for c in range(8):
        l = [he[0] * (1 if c & 1 else -1), he[1] * (1 if c & 2 else -1), he[2] * (1 if c & 4 else -1)]
        xs.append(x + sum(rot[0][k] * l[k] for k in range(3)))
        ys.append(y + sum(rot[1][k] * l[k] for k in range(3)))
    return (f"box {(min(xs) + max(xs)) / 2!r} {(min(ys) + max(ys)) / 2!r} "
            f"{(max(xs) - min(xs)) / 2!r} {(max(ys) - min(ys)) / 2!r} 0.0")


def scene(binary, world):
    doc = json.loads(subprocess.run([binary, "world", "--json", "--world", world], check=True,
                                    capture_output=True, text=True).stdout)
    listing = subprocess.run([binary, "world", "--world", world], check=True, capture_output=True,
                             text=True).stdout
    poses, radius = text_poses(listing)
    if radius is None:
        sys.exit(f"ompl_world.py: {world}: no bounding radius in `microga world`")
    sx, sy, _, _, _, syaw = doc["start"]
    lines = [f"radius {radius!r}", f"start {sx!r} {sy!r} {syaw!r}",
             f"goal {doc['goal'][0]!r} {doc['goal'][1]!r} {doc['goal_tolerance_m']!r}"]
    for model in doc["models"]:
        if model.get("kind") != "static":
            continue
        for link in model.get("links", []):
            for col in link.get("collisions", []):
                pose = col.get("world_pose", col.get("pose"))
                if pose is None:
                    pose = poses.get(f"{model['name']}/{col['name']}")
                if pose is None:
                    sys.exit(f"ompl_world.py: {world}: no pose for {model['name']}/{col['name']}")
                item = footprint(col, pose)
                if item:
                    lines.append(item)
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--microga", required=True)
    ap.add_argument("--world", required=True)
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    text = scene(a.microga, a.world)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
