#!/usr/bin/env bash
# A world holds at most 100,000 obstacles: one more is refused with exit 3
# and the file:line of the collision that passes the limit, quickly (a world
# whose includes fan out to a million boxes used to take 10 s and 300 MB
# before the first simulation); exactly 100,000 loads.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export MICROGA_MODEL_PATH=$src/worlds/models
fail() { echo "FAIL: $*"; exit 1; }
# world N: one static model with N small boxes far from the start and goal,
# each collision on a line of its own (line 6 + k for box k)
world() {
  python3 - "$1" "$2" <<'PY'
import sys
n, path = int(sys.argv[1]), sys.argv[2]
with open(path, "w") as f:
    f.write('<?xml version="1.0"?>\n<sdf version="1.6">\n<world name="many">\n'
            '<include><uri>model://ground_plane</uri></include>\n'
            '<model name="boxes"><static>true</static><link name="l">\n')
    for k in range(n):
        f.write(f'<collision name="c{k}"><pose>{5 + k % 300 * 0.02} {5 + k // 300 * 0.02} 0.005 0 0 0</pose>'
                '<geometry><box><size>0.01 0.01 0.01</size></box></geometry></collision>\n')
    f.write('</link></model>\n<include><uri>model://tuktuk</uri></include>\n'
            '<model name="goal"><static>true</static><pose>2 0 0 0 0 0</pose><link name="l">'
            '<visual name="v"><geometry><cylinder><radius>0.2</radius><length>0.001</length>'
            '</cylinder></geometry></visual></link></model>\n</world>\n</sdf>\n')
PY
}
world 100001 "$tmp/over.world"
rc=0
"$bin" world --world "$tmp/over.world" > /dev/null 2> "$tmp/err" || rc=$?
[ $rc -eq 3 ] || fail "100,001 obstacles: status $rc, want 3"
grep -q "over.world:100006: more than 100000 obstacles" "$tmp/err" || fail "message: $(cat "$tmp/err")"
world 100000 "$tmp/full.world"
"$bin" world --world "$tmp/full.world" > "$tmp/out" || fail "100,000 obstacles refused: $?"
grep -qx "obstacles 100000" "$tmp/out" || fail "world output: $(head -5 "$tmp/out")"
echo "world obstacle cap: ok"
