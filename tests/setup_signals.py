#!/usr/bin/env python3
"""Writes a world whose load takes seconds: includes four deep, FAN wide at
every level (FAN**4 one-box leaf models, FAN + ... + FAN**4 files parsed),
for tests/setup_signals.sh.

usage: setup_signals.py FAN DIR   (writes DIR/slow.world and DIR/models/)"""
import os
import sys

fan, out = int(sys.argv[1]), sys.argv[2]


def model(name, body):
    os.makedirs(f"{out}/models/{name}", exist_ok=True)
    with open(f"{out}/models/{name}/model.sdf", "w") as f:
        f.write(f'<?xml version="1.0"?>\n<sdf version="1.6"><model name="{name}">'
                f'<static>true</static>\n{body}</model></sdf>\n')


model("fan0", '<link name="l"><collision name="c"><geometry><box><size>0.01 0.01 0.01</size>'
      '</box></geometry></collision></link>\n')
for level in range(1, 4):
    model(f"fan{level}", "".join(
        f'<include><uri>model://fan{level - 1}</uri><name>m{k}</name>'
        f'<pose>0 {k * 0.02} 0 0 0 0</pose></include>\n' for k in range(fan)))
with open(f"{out}/slow.world", "w") as f:
    f.write('<?xml version="1.0"?>\n<sdf version="1.6">\n<world name="slow">\n'
            '<include><uri>model://ground_plane</uri></include>\n')
    f.write("".join(f'<include><uri>model://fan3</uri><name>top{k}</name>'
                    f'<pose>5 {k} 0 0 0 0</pose></include>\n' for k in range(fan)))
    f.write('<include><uri>model://tuktuk</uri></include>\n'
            '<model name="goal"><static>true</static><pose>2 0 0 0 0 0</pose><link name="l">'
            '<visual name="v"><geometry><cylinder><radius>0.2</radius><length>0.001</length>'
            '</cylinder></geometry></visual></link></model>\n</world>\n</sdf>\n')
