#!/usr/bin/env bash
# Hard mazes, two measurements (docs/optimiser.md, "Hard mazes"):
#
#   bash bench/hard.sh table [BINARY]   the comparison table (microga, paper,
#       DEAP GA, DEAP CMA-ES; bench/baselines/compare.py) on the held-out
#       hard stages: ten `gen-maze --max-moves 6` stages from seed 1000 and
#       ten `--max-moves 5` stages from seed 1100 (never tuned on)
#   bash bench/hard.sh robust [BINARY]  `microga --robust K` on the same
#       held-out hard stages: nominal reach, the evaluation that first
#       reached the goal, the best plan's success under the robot's spread
#       (spread_success_rate, N = 200), simulations
#   bash bench/hard.sh curve [BINARY]   evaluations to the goal against the
#       moves a maze needs: for N in MOVES, `gen-maze --kind grid --moves N`
#       (3, 4 and 5 m mazes of 1 m cells for 6, 12 and 24) solved by
#       `microga --moves N --stop-at-goal` within BUDGET evaluations
#
# env: OUT (kept runs; a finished run is not repeated), SEEDS (table: 0-9;
# robust: "0"; curve: "0 1"), K (robust: 16), ALGORITHMS (table), MOVES ("6 12 24"), BUDGET (20000),
# MAZE_SEEDS (the curve's mazes, gen-maze --seed: "1 2 3 4 5"), JOBS (2:
# simulations in parallel per run). The DEAP
# baselines need Debian's /usr/bin/python3 (python3-deap), PY overrides.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
mode=${1:-table}
bin=${2:-$here/build/microga}
out=${OUT:-$here/bench/runs/hard}
jobs=${JOBS:-2}
py=${PY:-/usr/bin/python3}
mkdir -p "$out"

case $mode in
table)
  seeds=${SEEDS:-0-9}
  algs=${ALGORITHMS:-microga,paper,deap-ga,deap-cmaes}
  for set in "6 1000" "5 1100"; do
    read -r most first <<<"$set"
    echo "## held-out stages: gen-maze --max-moves $most, seeds $first-$((first + 9)); run seeds $seeds"
    "$py" "$here/bench/baselines/compare.py" --microga "$bin" --worlds generated \
      --generated-max-moves "$most" --generated-first-seed "$first" --generated-count 10 \
      --seeds "$seeds" --algorithms "$algs" --jobs "$jobs" --runs "$out/max$most" \
      --csv "$out/max$most.csv"
  done
  ;;
robust)
  seeds=${SEEDS:-0}
  for set in "6 1000" "5 1100"; do
    read -r most first <<<"$set"
    dir=$out/robust$most
    mkdir -p "$dir"
    [ -e "$dir/worlds/stage-$((first + 9)).world" ] ||
      python3 "$here/scripts/gen-maze" --set "$dir/worlds" --count 10 --max-moves "$most" \
        --first-seed "$first" >/dev/null
    for st in $(seq "$first" $((first + 9))); do
      for s in $seeds; do
        d=$dir/stage-$st-$s
        [ -e "$d/summary.json" ] ||
          "$bin" --world "$dir/worlds/stage-$st.world" --seed "$s" --robust "${K:-16}" \
            --jobs "$jobs" --quiet --out "$d" >/dev/null
      done
    done
  done
  python3 - "$out" "$seeds" <<'PY'
import csv, json, os, statistics as st, sys
root, seeds = sys.argv[1], sys.argv[2].split()
print("| stages | runs | nominal reach | evaluations to goal (median) | success median | success min | simulations (median) |")
print("|---|---|---|---|---|---|---|")
for most, first in (("6", 1000), ("5", 1100)):
    sums, goal = [], []
    for stage in range(first, first + 10):
        for s in seeds:
            d = os.path.join(root, f"robust{most}", f"stage-{stage}-{s}")
            j = json.load(open(os.path.join(d, "summary.json")))
            sums.append(j)
            for row in csv.DictReader(open(os.path.join(d, "convergence.csv"))):
                if float(row["best_distance_m"]) <= j["goal_tolerance_m"]:
                    goal.append(int(row["evaluations"]))
                    break
    rates = [100 * j["spread_success_rate"] for j in sums]
    reach = sum(j["reached_goal"] for j in sums)
    print(f"| --max-moves {most}, {first}-{first + 9} | {len(sums)} | {reach}/{len(sums)} | "
          f"{st.median(goal) if goal else '-'} | {st.median(rates):.1f}% | {min(rates):.1f}% | "
          f"{st.median(j['simulations'] for j in sums):.0f} |")
PY
  ;;
curve)
  seeds=${SEEDS:-"0 1"}
  budget=${BUDGET:-20000}
  mazes=${MAZE_SEEDS:-"1 2 3 4 5"}
  mkdir -p "$out/curve"
  for n in ${MOVES:-6 12 24}; do
    case $n in 6) size=3 ;; 12) size=4 ;; 24) size=5 ;; *) size=$((n / 5 + 1)) ;; esac
    for m in $mazes; do
      w=$out/curve/grid-$size-$n-$m.world
      [ -e "$w" ] || python3 "$here/scripts/gen-maze" --kind grid --size "$size" --moves "$n" \
        --seed "$m" -o "$w"
      for s in $seeds; do
        d=$out/curve/moves$n-maze$m-seed$s
        [ -e "$d/summary.json" ] ||
          "$bin" --world "$w" --moves "$n" --seed "$s" --robust 0 --generations $((budget / 10)) \
            --stop-at-goal --jobs "$jobs" --quiet --out "$d" >/dev/null
      done
    done
  done
  python3 - "$out/curve" "${MOVES:-6 12 24}" "$mazes" "$seeds" "$budget" <<'PY'
import csv, json, os, statistics as st, sys
root, moves, mazes, seeds, budget = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split(), sys.argv[5]
def to_goal(d, tol):
    for row in csv.DictReader(open(os.path.join(d, "convergence.csv"))):
        if float(row["best_distance_m"]) <= tol:
            return int(row["evaluations"])
print(f"| moves | mazes (gen-maze --seed) | reached (budget {budget}) | evaluations to goal | median | best m of the misses |")
print("|---|---|---|---|---|---|")
for n in moves:
    runs = [(s, os.path.join(root, f"moves{n}-maze{m}-seed{s}")) for m in mazes for s in seeds]
    sums = [(s, d, json.load(open(os.path.join(d, "summary.json")))) for s, d in runs]
    hit = [to_goal(d, j["goal_tolerance_m"]) for s, d, j in sums if j["reached_goal"]]
    miss = [f"{j['best_distance_m']:.2f}" for s, d, j in sums if not j["reached_goal"]]
    print(f"| {n} | {' '.join(mazes)} | {len(hit)}/{len(sums)} | "
          f"{', '.join(map(str, sorted(hit))) or '-'} | {st.median(hit) if hit else '-'} | "
          f"{', '.join(miss) or '-'} |")
PY
  ;;
*)
  echo "usage: bench/hard.sh table|robust|curve [BINARY]" >&2
  exit 2
  ;;
esac
