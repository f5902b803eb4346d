#!/usr/bin/env python3
"""Writes a world with N small static boxes (a deterministic LCG places,
sizes and turns them), for the static-index test and bench/obstacles.sh.

usage: sim_index_world.py N OUT [--into BASE] [--rect X0 Y0 X1 Y1] [--clear M] [--sink M] [--block]
  --into BASE  adds the boxes to a copy of the world file BASE (model://
               includes resolve as for BASE); default a world of its own
               with the ground, the tuktuk at (0, 0) and a goal at (2, 0)
  --rect       boxes in this rectangle (m), default -1 -1 2 1
  --clear M    no box within M (default 0.25) of the start (0, 0)
  --sink M     every box M lower (under the ground for M > 0.04 m)
  --block      also a 0.9 m block turned 45 degrees at (-1, 0), whose
               AABB covers many grid cells"""
import argparse
import math

ap = argparse.ArgumentParser()
ap.add_argument("n", type=int)
ap.add_argument("out")
ap.add_argument("--into")
ap.add_argument("--rect", type=float, nargs=4, default=[-1.0, -1.0, 2.0, 1.0])
ap.add_argument("--clear", type=float, default=0.25)
ap.add_argument("--sink", type=float, default=0.0)
ap.add_argument("--block", action="store_true")
a = ap.parse_args()
x0, y0, x1, y1 = a.rect
state = 12345


def rnd():
    """a uniform number in [0, 1) from a 64-bit LCG: the same everywhere"""
    global state
    state = (state * 6364136223846793005 + 1442695040888963407) % 2**64
    return (state >> 11) / 2**53


boxes = ['<model name="rubble"><static>true</static><link name="l">']
k = 0
while k < a.n:
    x, y = x0 + (x1 - x0) * rnd(), y0 + (y1 - y0) * rnd()
    s, yaw, roll = 0.01 + 0.03 * rnd(), math.pi * rnd(), 0.5 * rnd()
    if math.hypot(x, y) < a.clear:
        continue
    boxes.append(f'<collision name="c{k}"><pose>{x:.6f} {y:.6f} {s / 2 - a.sink:.6f} {roll:.6f} 0 {yaw:.6f}</pose>'
                 f'<geometry><box><size>{s:.6f} {s:.6f} {s:.6f}</size></box></geometry></collision>')
    k += 1
if a.block:
    boxes.append('<collision name="block"><pose>-1 0 0.1 0 0 0.785398</pose>'
                 '<geometry><box><size>0.9 0.9 0.2</size></box></geometry></collision>')
boxes.append('</link></model>')
model = "\n".join(boxes) + "\n"

if a.into:
    with open(a.into) as f:
        base = f.read()
    at = base.rindex("</world>")
    text = base[:at] + model + base[at:]
else:
    text = ('<?xml version="1.0"?>\n<sdf version="1.6">\n<world name="rubble">\n'
            '<physics name="p" default="true" type="ode"><max_step_size>0.003</max_step_size>'
            '<ode><solver><type>world</type><iters>50</iters></solver></ode></physics>\n'
            '<include><uri>model://ground_plane</uri></include>\n' + model +
            '<include><uri>model://tuktuk</uri></include>\n'
            '<model name="goal"><static>true</static><pose>2 0 0 0 0 0</pose><link name="l">'
            '<visual name="v"><geometry><cylinder><radius>0.2</radius><length>0.001</length>'
            '</cylinder></geometry></visual></link></model>\n</world>\n</sdf>\n')
with open(a.out, "w") as f:
    f.write(text)
