#!/usr/bin/env bash
# The paper's algorithm, default 300 generations, on the three shipped worlds
# for seeds the GA was never tuned on. Prints one row per run and a summary
# per world (mean wall time, evaluations, simulations, best distance, and
# how many runs reached the goal).
#
# usage: bench/paper-seeds.sh MICROGA_BINARY [OUT_DIR] [FIRST_SEED] [LAST_SEED] [WORLDS...]
#   defaults: OUT_DIR = bench-runs, seeds 101..110, worlds obstacle1 obstacle2 maze2
set -euo pipefail
bin=${1:?usage: $0 MICROGA_BINARY [OUT_DIR] [FIRST_SEED] [LAST_SEED] [WORLDS...]}
out=${2:-bench-runs}
first=${3:-101}
last=${4:-110}
shift $(( $# < 4 ? $# : 4 ))
worlds=("$@")
[ ${#worlds[@]} -gt 0 ] || worlds=(obstacle1 obstacle2 maze2)
mkdir -p "$out"
# seed-major, so an interrupted benchmark still covers every world; a run
# whose summary.json exists is not repeated (the script resumes)
for seed in $(seq "$first" "$last"); do
  for w in "${worlds[@]}"; do
    [ -f "$out/$w-$seed/summary.json" ] && continue
    "$bin" --world "$w.world" --algorithm paper --seed "$seed" --quiet --out "$out/$w-$seed" > /dev/null
  done
done
python3 - "$out" "$first" "$last" "${worlds[@]}" <<'PY'
import json, sys
out, first, last, worlds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
print("| world | seed | wall s | evaluations | simulations | best distance m | reached | collided |")
print("|---|---|---|---|---|---|---|---|")
rows = {}
for w in worlds:
    for seed in range(first, last + 1):
        s = json.load(open(f"{out}/{w}-{seed}/summary.json"))
        rows.setdefault(w, []).append(s)
        print(f"| {w} | {seed} | {s['wall_seconds']:.1f} | {s['evaluations']} | {s['simulations']} "
              f"| {s['best_distance_m']:.4f} | {s['reached_goal']} | {s['collided']} |")
print()
print("| world | runs | mean wall s | mean simulations | mean best m | min best m | reached |")
print("|---|---|---|---|---|---|---|")
for w, ss in rows.items():
    n = len(ss)
    mean = lambda k: sum(s[k] for s in ss) / n
    print(f"| {w} | {n} | {mean('wall_seconds'):.1f} | {mean('simulations'):.0f} "
          f"| {mean('best_distance_m'):.4f} | {min(s['best_distance_m'] for s in ss):.4f} "
          f"| {sum(s['reached_goal'] for s in ss)}/{n} |")
PY
