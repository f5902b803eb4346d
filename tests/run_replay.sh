#!/usr/bin/env bash
# The best chromosome of a run, replayed with `microga replay --json`, gives
# the summary's best distance when the best plan does not collide (replay
# runs the whole plan; the optimiser stops at the first contact, so for a
# colliding best only the collision itself is compared).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
for world in maze2 obstacle1; do
  "$bin" --world $world.world --seed 11 --generations 4 --robust 0 --jobs 2 --quiet --out "$tmp/$world" > /dev/null
  "$bin" replay --world $world.world --chromosome "$tmp/$world/best.chromosome" --json > "$tmp/$world.json"
  python3 - "$tmp/$world/summary.json" "$tmp/$world.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r = json.load(open(sys.argv[2]))
if s["collided"]:
    assert r["collided"] is True, r
else:
    assert r["collided"] is False, r
    assert r["distance_m"] == s["best_distance_m"], (r["distance_m"], s["best_distance_m"])
    assert r["sim_seconds"] == s["plan_duration_s"], (r["sim_seconds"], s["plan_duration_s"])
print(sys.argv[1], "collided" if s["collided"] else "free", s["best_distance_m"])
PY
done
echo "replay: ok"
