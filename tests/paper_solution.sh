#!/usr/bin/env bash
# The paper's published maze solution (worlds/paper-solution.plan) replayed
# in microga's ODE simulation of maze2 ends where the authors' robot actor
# ends, (1.944, -0.036), within 5 mm, without touching a wall; and
# paper-maze.world (11 cm inner walls) is the maze2 layout with those walls.
# usage: paper_solution.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mg-solution-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH

plan=$src/worlds/paper-solution.plan
[ "$(grep -c '^turn ' "$plan")" -eq 6 ] && [ "$(grep -c '^advance ' "$plan")" -eq 6 ] ||
  fail "the published solution has six turn/advance pairs"
"$bin" replay --world maze2.world --plan "$plan" --json >out.json 2>err.txt ||
  fail "replay: $(cat err.txt)"
python3 - out.json <<'EOF' || fail "the replay does not end at the authors' last waypoint: $(cat out.json)"
import json, math, sys
r = json.load(open(sys.argv[1]))
off = math.hypot(r["final_x"] - 1.944, r["final_y"] - (-0.036))
print("end (%.4f, %.4f), %.2f mm from the last waypoint, collided %s"
      % (r["final_x"], r["final_y"], off * 1000, r["collided"]))
sys.exit(0 if off <= 0.005 and r["collided"] is False else 1)
EOF

# paper-maze: maze2 with 0.11 m inner walls, nothing else changed
"$bin" world --world paper-maze.world >pm.txt 2>err.txt || fail "paper-maze.world: $(cat err.txt)"
"$bin" world --world maze2.world >m2.txt 2>err.txt || fail "maze2.world: $(cat err.txt)"
grep -qxF "obstacle inner_wall_1/collision box size 0.11 0.75 0.2 at 0.5 -0.375 0.1 rpy 0 0 0" pm.txt ||
  fail "paper-maze: inner_wall_1"
grep -qxF "obstacle inner_wall_2/collision box size 0.11 0.75 0.2 at 1 0.375 0.1 rpy 0 0 0" pm.txt ||
  fail "paper-maze: inner_wall_2"
diff <(grep -v -e '^world ' -e inner_wall pm.txt) <(grep -v -e '^world ' -e inner_wall m2.txt) >/dev/null ||
  fail "paper-maze differs from maze2 in more than its inner walls"
echo ok
