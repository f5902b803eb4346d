#!/usr/bin/env bash
# Golden pin of the default algorithm (the improved micro-GA) on maze2. Its
# nominal search (--robust 0): the evaluation counts at which seed 11, with
# the default budget and --stop-at-goal, reaches the goal through the
# S-passage: 15 (the first
# generation: its first population holds the distance field's route) and,
# with --tolerance 0.004, 105 (the operators refine the route for nine more
# generations); and checks that
# the summary reports the plain straight-line distance (which a replay of the
# best chromosome confirms) and names the algorithm that ran. Why: the
# default's results must stay bit-identical unless the algorithm changes on
# purpose, and the count moves with any change to its operators, its RNG
# draws, the fitness or the simulation. To re-record, run
#   microga --world maze2.world --seed 11 --robust 0 --stop-at-goal --out DIR
# (and again with --tolerance 0.004) and copy `evaluations` from
# DIR/summary.json into want_evaluations / want_fine below, saying why in
# the commit. The default run (--robust 16): its start, well clear of the
# walls, passes 16 of 16 scored samples and the sequential test accepts it
# on its first 82 fresh ones, so it stops after the first generation (15
# evaluations, 345 simulations) with at least 95 % of 200 validation
# executions reaching the goal.
set -euo pipefail
bin=$1
seed=11
want_evaluations=15
want_fine=105
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
"$bin" --world maze2.world --seed "$seed" --robust 0 --stop-at-goal --quiet --out "$tmp/run"
"$bin" replay --world maze2.world --chromosome "$tmp/run/best.chromosome" --json >"$tmp/replay.json"
python3 - "$tmp/run/summary.json" "$tmp/replay.json" "$want_evaluations" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
r = json.load(open(sys.argv[2]))
assert s["algorithm"] == "microga", s["algorithm"]
assert s["reached_goal"] is True and s["collided"] is False, s
assert s["best_distance_m"] <= s["goal_tolerance_m"], s["best_distance_m"]
# the reported distance is the straight line from the final position, not the geodesic
assert abs(r["distance_m"] - s["best_distance_m"]) <= 1e-9, (r["distance_m"], s["best_distance_m"])
assert abs(math.hypot(r["final_x"] - 2.0, r["final_y"]) - s["best_distance_m"]) <= 1e-6
assert r["final_x"] > 1.0, r  # through both inner walls' ends
assert s["evaluations"] == int(sys.argv[3]), s["evaluations"]
PY
"$bin" --world maze2.world --seed "$seed" --robust 0 --stop-at-goal --tolerance 0.004 --quiet --out "$tmp/fine"
python3 - "$tmp/fine/summary.json" "$want_fine" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["reached_goal"] is True and s["best_distance_m"] <= 0.004, s
assert s["evaluations"] == int(sys.argv[2]), s["evaluations"]
PY
"$bin" --world maze2.world --seed "$seed" --quiet --out "$tmp/robust"
"$bin" replay --world maze2.world --chromosome "$tmp/robust/best.chromosome" --short-turns \
  --json >"$tmp/robust.json"
python3 - "$tmp/robust/summary.json" "$tmp/robust.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r = json.load(open(sys.argv[2]))
assert s["algorithm"] == "microga" and s["robust"] == 16, s
assert s["generations"] == 1 and s["evaluations"] == 15 and s["simulations"] == 345, s
assert s["stop_rule"]["end"] == "accepted" and s["stop_rule"]["fresh_samples"] == 82, s
assert s["reached_goal"] is True and s["spread_samples"] == 200, s
assert s["spread_success_rate"] >= 0.95, s["spread_success_rate"]
assert abs(r["distance_m"] - s["best_distance_m"]) <= 1e-9, (r, s["best_distance_m"])
PY
echo "alg maze2: ok"
