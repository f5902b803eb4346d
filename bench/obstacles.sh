#!/usr/bin/env bash
# Simulation cost per evaluation with many static obstacles (the static
# geometry index in src/sim/sim.c): obstacle1 against obstacle1 plus 5,000 small
# boxes, the same N random chromosomes through `microga eval --jobs 1` for
# each. Two box worlds:
#   far    the boxes at ground level in x 3..10 m, y -3.5..3.5 m, beyond the
#          reach of these plans
#   under  the boxes spread over the plans' own area (x -1.5..2.5, y -1.5..1.5)
#          but 0.5 m under the ground, so every step the grid hands the
#          nearby ones to the exact AABB test, which rejects them on z
# In both the robot never touches a box, so the results must equal
# obstacle1's byte for byte (checked): the same simulations, and the ratio is
# the obstacles' overhead alone. The cost of an evaluation is CPU seconds
# (eval and its worker, GNU time) of N chromosomes minus those of none (world
# loading and pool start), divided by N. Target: at most 2x obstacle1.
#
# usage: bench/obstacles.sh [MICROGA_BINARY] ; environment: N [40] chromosomes
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$repo/build/microga}
n=${N:-40}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export MICROGA_MODEL_PATH=$repo/worlds/models
export MICROGA_PREFIX_REUSE=0 # one whole simulation per evaluation
gen=$repo/tests/sim_index_world.py
base=$repo/worlds/obstacle1.world
python3 "$gen" 5000 "$work/far.world" --into "$base" --rect 3 -3.5 10 3.5
python3 "$gen" 5000 "$work/under.world" --into "$base" --rect -1.5 -1.5 2.5 1.5 --clear 0 --sink 0.5
python3 - "$n" > "$work/chromosomes" <<'PY'
import sys
state = 99  # a 64-bit LCG: the same chromosomes everywhere
for _ in range(int(sys.argv[1])):
    bits = []
    for _ in range(144):
        state = (state * 6364136223846793005 + 1442695040888963407) % 2**64
        bits.append("1" if state >> 63 else "0")
    print("".join(bits))
PY
# cpu WORLD INPUT OUT: CPU seconds (user + system, children included)
cpu() {
  /usr/bin/time -f "%U %S" -o "$work/time" "$bin" eval --world "$1" --jobs 1 < "$2" > "$3"
  awk '{printf "%.3f", $1 + $2}' "$work/time"
}
per_eval() { # WORLD NAME: CPU seconds per evaluation, results into $work/NAME.out
  local full none
  full=$(cpu "$1" "$work/chromosomes" "$work/$2.out")
  none=$(cpu "$1" /dev/null /dev/null)
  awk -v f="$full" -v z="$none" -v n="$n" 'BEGIN {printf "%.5f", (f - z) / n}'
}
ref=$(per_eval "$base" obstacle1)
printf "%-10s %10s %12s %8s %s\n" world obstacles "cpu_s/eval" ratio target
printf "%-10s %10d %12s %8s\n" obstacle1 1 "$ref" 1.00
for w in far under; do
  cost=$(per_eval "$work/$w.world" "$w")
  cmp -s "$work/obstacle1.out" "$work/$w.out" || { echo "$w: results differ from obstacle1's"; exit 1; }
  ratio=$(awk -v c="$cost" -v r="$ref" 'BEGIN {printf "%.2f", c / r}')
  met=$(awk -v x="$ratio" 'BEGIN {print (x <= 2 ? "met (<= 2x)" : "not met (> 2x)")}')
  printf "%-10s %10d %12s %8s %s\n" "$w" 5001 "$cost" "$ratio" "$met"
done
echo "($n chromosomes each, the same results as obstacle1; CPU seconds from GNU time)"
