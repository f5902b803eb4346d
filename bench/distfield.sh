#!/usr/bin/env bash
# The distance field's build time on worlds of many small boxes: a
# 5,000-box and a 100,000-box world (2 cm boxes on a 30 cm lattice around
# the start and the goal, none within 35 cm of either), each built as the
# optimiser builds it (grid bound to the default plan's reach, 6 x 50 cm)
# and over the whole world (reach 0), plus obstacle1 and maze2.
#   bash bench/distfield.sh [BUILD_DIR]
# Prints a line per build (grid, CPU seconds, hash of every cell) and checks
# the target: the 5,000-box world's field in at most 1 s.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
cmake --build "$build" --target distfield_bench -j2 > /dev/null
prog=$build/bench/distfield_bench
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export MICROGA_MODEL_PATH=$here/worlds/models
# world N COLUMNS PATH: N boxes, COLUMNS to a row, centred on the start
world() {
  python3 - "$1" "$2" "$3" <<'PY'
import math, sys
n, cols, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rows = (n + cols - 1) // cols + 2
with open(path, "w") as f:
    f.write('<?xml version="1.0"?>\n<sdf version="1.6">\n<world name="boxes">\n'
            '<include><uri>model://ground_plane</uri></include>\n'
            '<model name="boxes"><static>true</static><link name="l">\n')
    k = 0
    for r in range(rows):
        for c in range(cols):
            x, y = (c - cols // 2) * 0.3 + 0.15, (r - rows // 2) * 0.3 + 0.15
            if k == n or math.hypot(x, y) < 0.35 or math.hypot(x - 2, y) < 0.35:
                continue
            f.write(f'<collision name="c{k}"><pose>{x:.2f} {y:.2f} 0.01 0 0 0</pose>'
                    '<geometry><box><size>0.02 0.02 0.02</size></box></geometry></collision>\n')
            k += 1
    assert k == n, k
    f.write('</link></model>\n<include><uri>model://tuktuk</uri></include>\n'
            '<model name="goal"><static>true</static><pose>2 0 0 0 0 0</pose><link name="l">'
            '<visual name="v"><geometry><cylinder><radius>0.2</radius><length>0.001</length>'
            '</cylinder></geometry></visual></link></model>\n</world>\n</sdf>\n')
PY
}
world 5000 100 "$tmp/boxes5000.world"
world 100000 400 "$tmp/boxes100000.world"
for w in "$here/worlds/obstacle1.world" "$here/worlds/maze2.world" "$tmp/boxes5000.world" \
         "$tmp/boxes100000.world"; do
  for reach in 3 0; do
    "$prog" "$w" "$reach" | sed "s|^|reach $reach m: |; s|$tmp/||; s|$here/||" | tee -a "$tmp/out"
  done
done
python3 - "$tmp/out" <<'PY'
import re, sys
for line in open(sys.argv[1]):
    if line.startswith("reach 3 m: boxes5000.world"):
        s = float(re.search(r"build ([0-9.]+) s", line).group(1))
        print(f"target: 5,000 boxes in {s:.3f} s CPU (at most 1 s): {'met' if s <= 1 else 'MISSED'}")
PY
