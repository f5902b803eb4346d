#!/usr/bin/env bash
# The OMPL peer (bench/baselines/ompl.sh) in short mode on obstacle1: two
# RRT* runs of 1,500 iterations, one nominal microga generation, 10 spread
# samples. Checks the table's two rows, that the peer's plan is microga's
# plan format within the 6-move budget, advances at most 50 cm, a split
# leg's moves turning exactly 0 deg between equal advances, and that its
# plan reaches the goal nominally without contact in microga's simulation.
# Exits 77 (skipped) where OMPL (libompl-dev) is absent.
set -euo pipefail
bin=$1
src=$2
if ! pkg-config --exists ompl 2>/dev/null; then
  echo "SKIP: OMPL not found by pkg-config (install libompl-dev)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
export TMPDIR=$tmp PYTHONDONTWRITEBYTECODE=1
MICROGA=$bin OUT=$tmp/runs ITERATIONS=1500 WEIGHTS=0.1,0 SPREAD=10 JOBS=2 \
  MICROGA_ARGS="--robust 0 --generations 1" \
  bash "$src/bench/baselines/ompl.sh" --seed 1 obstacle1.world >"$tmp/table.md"
cat "$tmp/table.md"
[ "$(grep -c '^| obstacle1 | ' "$tmp/table.md")" -eq 2 ]
grep -q '^| obstacle1 | OMPL peer | 0\.[0-9]* | no | [1-6] | [0-9]*/10 ' "$tmp/table.md"
plan=$(ls "$tmp"/runs/obstacle1-*/peer.plan)
python3 - "$plan" <<'PY'
import sys
cmds = [l.split("#")[0].split() for l in open(sys.argv[1])]
cmds = [c for c in cmds if c]
assert all(c[0] in ("turn", "advance") and len(c) == 2 for c in cmds), cmds
assert [c[0] for c in cmds] == ["turn", "advance"] * (len(cmds) // 2), cmds
moves = [(float(cmds[i][1]), float(cmds[i + 1][1])) for i in range(0, len(cmds), 2)]
assert 1 <= len(moves) <= 6, moves
assert all(0 < a <= 50.0 + 1e-9 for _, a in moves), moves
for (t0, a0), (t1, a1) in zip(moves, moves[1:]):
    # a 0 deg turn only between the equal advances of one split leg
    if t1 == 0.0:
        assert a1 == a0, moves
PY
"$bin" replay --world obstacle1.world --plan "$plan" --json >"$tmp/replay.json"
python3 - "$tmp/replay.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["collided"] is False and r["distance_m"] <= 0.2, r
PY
echo "ompl peer: ok"
