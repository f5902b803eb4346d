#!/usr/bin/env bash
# A plan too short for the way says so: on a generated grid maze that needs
# 12 moves, a 6-move run that misses the goal ends with "the way needs at
# least 12 moves; the plan has 6 (--moves)" on stderr (the start route's
# count); a 12-move run does not. Without --moves a nominal run chooses 14,
# the fewest whose legs keep 5 cm of clearance (widened to 11 cm), a robust
# one the legs that did best under the spread, simulated and kinematic;
# both reach the goal and say why; the paper's algorithm stays at 6.
# Skipped where python3 is missing.
set -euo pipefail
bin=$1
src=$2
command -v python3 >/dev/null || { echo "skipped: no python3"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
python3 "$src/scripts/gen-maze" --kind grid --size 4 --moves 12 -o g12.world
grep -q "reached in 12 moves" g12.world || fail "gen-maze: $(sed -n 3p g12.world)"
args=(--world g12.world --seed 1 --generations 1 --spread-samples 0)
"$bin" "${args[@]}" --moves 6 --out six >six.out 2>six.err
grep -q "(goal not reached)" six.out || fail "the 6-move plan reached the goal: $(head -1 six.out)"
grep -qxF "microga: the way needs at least 12 moves; the plan has 6 (--moves)" six.err ||
  fail "no hint: $(cat six.err)"
"$bin" "${args[@]}" --moves 12 --out twelve >twelve.out 2>twelve.err
! grep -q "the way needs" twelve.err || fail "a 12-move plan was told: $(cat twelve.err)"
# the run's own number: nominal, the first legs that keep 5 cm, widened
"$bin" "${args[@]}" --robust 0 --out auto >auto.out 2>auto.err
grep -qx "moves: 14 (14 moves keep 11.0 cm of clearance from the walls; the paper's 6 keep less than 5 cm)" auto.out ||
  fail "auto moves: $(cat auto.out)"
grep -q "(goal reached)" auto.out || fail "the chosen moves missed: $(head -1 auto.out)"
python3 - auto/summary.json <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["moves"] == 14 and s["moves_chosen"] == "auto", s
assert len(s["best_chromosome"]) == 14 * 24 and len(s["best_plan"]) == 14, s
PY
# robust: of the 59 ways (each margin cut for the fewest moves and for the
# fewest legs, the same legs once), the three the kinematic spread passes
# most often on 2000 samples of their own are polished, ranked again and
# simulated on 8 x K samples each; the best mean of the two rates wins
"$bin" --world g12.world --seed 2 --generations 1 --spread-samples 20 --robust 2 --out sampled \
  >sampled.out 2>sampled.err
grep -qx "moves: 15 (15 moves keep 11.9 cm of clearance from the walls; of 59 ways tried under the spread, these legs did best: 10 of 16 simulated and 1350 of 2000 kinematic executions reached the goal)" sampled.out ||
  fail "sampled moves: $(cat sampled.out)"
grep -q "(goal reached)" sampled.out || fail "the sampled legs missed: $(head -1 sampled.out)"
# the choice says how far it is: its steps (36 margins, 3 polished, 3 simulated)
grep -Eq "^route: the start's way to the goal, step [0-9]+ of 42, [0-9.]+ s" sampled.err ||
  fail "no progress of the moves' choice: $(cat sampled.err)"
# its validation (20 executions) is below 80 %: the summary says so
grep -Eq "^expect the robot to reach the goal in about [0-9]+% of executions: an open-loop plan of 15 moves drifts too far under the spread; the way is too long for an open-loop plan to be reliable$" sampled.out ||
  fail "no open-loop warning: $(cat sampled.out)"
"$bin" "${args[@]}" --algorithm paper --out paper >paper.out 2>paper.err
grep -qx "moves: 6 (the paper's 6)" paper.out || fail "paper moves: $(cat paper.out)"
grep -q '"moves_chosen": "fixed"' paper/summary.json || fail "paper: $(cat paper/summary.json)"
echo "moves hint: ok"
