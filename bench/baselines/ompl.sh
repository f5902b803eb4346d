#!/usr/bin/env bash
# The OMPL peer against microga on a list of worlds (docs/benchmarks.md,
# "A planner that never simulates"):
#
#   bash bench/baselines/ompl.sh [--moves N] [--seed S] WORLD...
#
# For each world: the peer (ompl_peer.cpp: RRT* for a disc of the robot's
# bounding radius, then the largest-margin plan that fits the move budget;
# it never simulates) and `microga --world W --seed S --jobs JOBS
# [--moves N]`. Both plans are replayed in microga's simulation, nominally
# and under the robot's spread (`microga replay --spread SPREAD`, the same
# samples for both), and one table row per planner gives the nominal
# distance to the goal, the nominal contact, the moves, the success under
# the spread and the planner's wall time.
#
# --moves N is microga's --moves and the peer's budget (default: microga's
# own choice, 6 for the peer); PEER_MOVES overrides the peer's budget alone
# (e.g. 40 to let it use what it needs).
# env: MICROGA (binary; default build/microga), OUT (kept runs; default
# bench/runs/ompl; a finished plan is not redone), JOBS (2), SPREAD (200),
# ITERATIONS (RRT* iterations a run: 20000), WEIGHTS (the clearance weights,
# one run each: 1,0.3,0.1,0.03,0), MICROGA_ARGS (more microga options),
# CXX (g++). Exits 77 where OMPL (Debian's libompl-dev) is absent.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${MICROGA:-$here/build/microga}
out=${OUT:-$here/bench/runs/ompl}
jobs=${JOBS:-2}
spread=${SPREAD:-200}
moves=
seed=1
while [ $# -gt 0 ]; do
  case $1 in
  --moves) moves=$2; shift 2 ;;
  --seed) seed=$2; shift 2 ;;
  -h | --help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: ompl.sh [--moves N] [--seed S] WORLD..." >&2; exit 2; }
if ! pkg-config --exists ompl 2>/dev/null; then
  echo "SKIP: OMPL not found by pkg-config (install libompl-dev)"
  exit 77
fi
mkdir -p "$out"
peer=$out/ompl_peer
src=$here/bench/baselines/ompl_peer.cpp
if [ ! -x "$peer" ] || [ "$src" -nt "$peer" ]; then
  # only -lompl: it carries its own Boost dependencies (ompl.pc names Boost's
  # development links, which its runtime does not need)
  # shellcheck disable=SC2046
  "${CXX:-g++}" -O2 -std=c++17 -Wall -Wextra -o "$peer.tmp" "$src" $(pkg-config --cflags ompl) -lompl
  mv "$peer.tmp" "$peer"
fi
peer_moves=${PEER_MOVES:-${moves:-6}}
moves_arg=()
[ -n "$moves" ] && moves_arg=(--moves "$moves")
# shellcheck disable=SC2206
extra=(${MICROGA_ARGS:-})

now() { date +%s.%N; }

# row WORLD NAME PLAN SECONDS: one table row from the plan's replays
row() {
  local w=$1 name=$2 plan=$3 secs=$4 nom spr
  nom=$("$bin" replay --world "$w" --plan "$plan" --json)
  spr=$("$bin" replay --world "$w" --plan "$plan" --spread "$spread" --jobs "$jobs" --json)
  python3 - "$name" "$plan" "$secs" "$nom" "$spr" "$(basename "$w" .world)" <<'PY'
import json, sys
name, plan, secs, nom, spr, world = sys.argv[1:]
n, s = json.loads(nom), json.loads(spr)
moves = sum(1 for l in open(plan) if l.split("#")[0].split()[:1] == ["advance"])
print(f"| {world} | {name} | {n['distance_m']:.3f} | {'yes' if n['collided'] else 'no'} | {moves} "
      f"| {s['spread_successes']}/{s['spread_samples']} ({100 * s['spread_success_rate']:.1f}%), "
      f"{s['spread_collisions']} collide | {float(secs):.1f} |")
PY
}

echo "| world | planner | nominal distance (m) | contact | moves | success under the spread | wall (s) |"
echo "|---|---|---|---|---|---|---|"
for w in "$@"; do
  name=$(basename "$w" .world)
  dir=$out/$name-s$seed-m${moves:-auto}-p$peer_moves
  mkdir -p "$dir"
  if [ ! -s "$dir/peer.plan" ]; then
    python3 "$here/bench/baselines/ompl_world.py" --microga "$bin" --world "$w" -o "$dir/scene.txt"
    t0=$(now)
    "$peer" --scene "$dir/scene.txt" --plan "$dir/peer.plan.tmp" --moves "$peer_moves" --seed "$seed" \
      --iterations "${ITERATIONS:-20000}" --weights "${WEIGHTS:-1,0.3,0.1,0.03,0}" >"$dir/peer.json"
    echo "$t0 $(now)" | awk '{printf "%.2f\n", $2 - $1}' >"$dir/peer.seconds"
    mv "$dir/peer.plan.tmp" "$dir/peer.plan"
  fi
  if [ ! -s "$dir/microga/summary.json" ]; then
    rm -rf "$dir/microga"
    t0=$(now)
    "$bin" --world "$w" --seed "$seed" --jobs "$jobs" "${moves_arg[@]}" "${extra[@]}" --quiet \
      --out "$dir/microga" >/dev/null
    echo "$t0 $(now)" | awk '{printf "%.2f\n", $2 - $1}' >"$dir/microga.seconds"
  fi
  row "$w" "OMPL peer" "$dir/peer.plan" "$(cat "$dir/peer.seconds")"
  row "$w" microga "$dir/microga/best.plan" "$(cat "$dir/microga.seconds")"
done
