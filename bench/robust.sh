#!/usr/bin/env bash
# Robust plans (--robust K) against nominal ones and the paper's algorithm,
# per world: each run's best plan validated on N = 200 perturbed executions
# of the validate stream in the full simulation (the run's own
# spread_success_rate; the nominal and paper runs ask for it with
# --spread-samples 200).
#   bash bench/robust.sh [BINARY]
# env:
#   WORLDS       obstacle1 obstacle2 maze2 stages (stages: the ten worlds of
#                gen-maze --set DIR --count 10 --first-seed 1000); also
#                stages6, the held-out 6-move stages (the same with
#                --max-moves 6, as bench/hard.sh's)
#   MODES        robust nominal paper
#   SEEDS        seeds of obstacle1, obstacle2 and maze2 (0..9); SEEDS_<world>
#                overrides one world's (SEEDS_maze2="0 1 2")
#   STAGE_SEEDS  seeds of each generated stage (0)
#   STAGE_FIRST  the generated stages' first gen-maze seed (1000; 1200 is
#                a second held-out set of ten)
#   K JOBS OUT   --robust K (16), --jobs (2), the run directories (a new
#                temporary one); runs finished in OUT are not run again,
#                interrupted ones are resumed
#   RUN=0        only print the table of the runs in OUT
# Prints one line per run, then the table (success rate median and min,
# nominal reach, median nominal distance, evaluations, simulations, reused
# steps, wall s and CPU s) and every target as met or not met: success
# (median >= 98 %, min >= 95 %), nominal reach, and a robust run's wall
# time (obstacle1, obstacle2, maze2: every run <= 10 s, median <= 3 s;
# stages and stages6: 90 % of runs within 60 s), which means something
# only on an otherwise idle machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/microga}
worlds=${WORLDS:-"obstacle1 obstacle2 maze2 stages"}
modes=${MODES:-"robust nominal paper"}
seeds=${SEEDS:-"0 1 2 3 4 5 6 7 8 9"}
stage_seeds=${STAGE_SEEDS:-0}
k=${K:-16}
jobs=${JOBS:-2}
out=${OUT:-$(mktemp -d)}
mkdir -p "$out"
python=/usr/bin/python3
[ -x $python ] || python=python3

# "world-file name" pairs of one bench world
worldFiles() {
  if [ "$1" = stages ] || [ "$1" = stages6 ]; then
    local more=()
    [ "$1" = stages6 ] && more=(--max-moves 6)
    local first=${STAGE_FIRST:-1000}
    [ -e "$out/$1/stage-$((first + 9)).world" ] ||
      $python "$here/scripts/gen-maze" --set "$out/$1" --count 10 --first-seed "$first" "${more[@]}" \
        > /dev/null
    for s in $(seq "$first" $((first + 9))); do echo "$out/$1/stage-$s.world stage-$s"; done
  else
    echo "$here/worlds/$1.world $1"
  fi
}

worldSeeds() {
  local var="SEEDS_$1"
  if [ "$1" = stages ] || [ "$1" = stages6 ]; then echo "$stage_seeds"; else echo "${!var:-$seeds}"; fi
}

if [ "${RUN:-1}" != 0 ]; then
  for w in $worlds; do
    for mode in $modes; do
      worldFiles "$w" | while read -r file name; do
        for s in $(worldSeeds "$w"); do
          d=$out/$mode/$w/$name-$s
          [ -e "$d/summary.json" ] && ! grep -q '"interrupted": true' "$d/summary.json" && continue
          case $mode in
            robust) extra=(--robust "$k") ;;
            nominal) extra=(--robust 0 --spread-samples 200) ;;
            paper) extra=(--algorithm paper --spread-samples 200) ;;
          esac
          mkdir -p "$(dirname "$d")"
          if [ -e "$d/checkpoint" ]; then
            # an interrupted run goes on from its checkpoint (CPU s: this part only)
            /usr/bin/time -f "%U %S" -o "$d.cpu" "$bin" --resume "$d" --jobs "$jobs" --quiet \
              < /dev/null > /dev/null
          else
            /usr/bin/time -f "%U %S" -o "$d.cpu" "$bin" --world "$file" --seed "$s" --jobs "$jobs" \
              --out "$d" --quiet "${extra[@]}" < /dev/null > /dev/null
          fi
          $python - "$d" "$mode $name seed $s" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
cpu = sum(float(x) for x in open(sys.argv[1] + ".cpu").read().split()[-2:])
print(f"{sys.argv[2]}: success {s['spread_success_rate']:.3f}, reached {s['reached_goal']}, "
      f"distance {s['best_distance_m']:.4f} m, {s['evaluations']} evaluations, "
      f"{s['simulations']} simulations, {s['reused_steps']} reused steps, "
      f"{s['wall_seconds']:.1f} s wall, {cpu:.1f} s CPU")
PY
        done
      done
    done
  done
fi

$python - "$out" "$worlds" "$modes" <<'PY'
import json, os, statistics as st, sys
out, worlds, modes = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()

def cpu(d):
    try:
        return sum(float(x) for x in open(d + ".cpu").read().split()[-2:])
    except (OSError, ValueError):
        return float("nan")

print("\n| world | mode | runs | success median | success min | nominal reach | "
      "nominal distance median (m) | evaluations | simulations | reused steps | wall s | CPU s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
verdict = []
for w in worlds:
    for m in modes:
        base = os.path.join(out, m, w)
        dirs = sorted(os.path.join(base, d) for d in os.listdir(base)
                      if os.path.exists(os.path.join(base, d, "summary.json"))) \
            if os.path.isdir(base) else []
        # an interrupted run's best is not a result
        dirs = [d for d in dirs if not json.load(open(d + "/summary.json"))["interrupted"]]
        runs = [json.load(open(d + "/summary.json")) for d in dirs]
        if not runs:
            continue
        rate = [r["spread_success_rate"] for r in runs]
        reach = sum(r["reached_goal"] for r in runs)
        med = lambda key: st.median(r[key] for r in runs)
        print(f"| {w} | {m} | {len(runs)} | {100*st.median(rate):.1f}% | {100*min(rate):.1f}% | "
              f"{reach}/{len(runs)} | {med('best_distance_m'):.4f} | {med('evaluations'):.0f} | "
              f"{med('simulations'):.0f} | {med('reused_steps'):.0f} | {med('wall_seconds'):.1f} | "
              f"{st.median(cpu(d) for d in dirs):.1f} |")
        if m != "robust":
            continue
        walls = [r["wall_seconds"] for r in runs]
        if w.startswith("stages"):
            ok = st.median(rate) >= 0.90
            verdict.append(f"{w} ({len(runs)} runs): success median {100*st.median(rate):.1f}% "
                           f">= 90%: {'met' if ok else 'not met'}")
            within = sum(x <= 60 for x in walls)
            verdict.append(f"{w}: {within}/{len(runs)} runs within 60 s wall (max "
                           f"{max(walls):.1f} s) >= 90% with {runs[0]['jobs']} jobs: "
                           f"{'met' if within >= 0.9 * len(runs) else 'not met'}")
            continue
        ok = min(rate) >= 0.95 and st.median(rate) >= 0.98
        verdict.append(f"{w} ({len(runs)} seeds): success min {100*min(rate):.1f}% >= 95%, "
                       f"median {100*st.median(rate):.1f}% >= 98%: {'met' if ok else 'not met'}")
        verdict.append(f"{w}: nominal reach {reach}/{len(runs)} = all: "
                       f"{'met' if reach == len(runs) else 'not met'}")
        ok = max(walls) <= 10 and st.median(walls) <= 3
        verdict.append(f"{w}: wall max {max(walls):.1f} s <= 10 s, median "
                       f"{st.median(walls):.1f} s <= 3 s with {runs[0]['jobs']} jobs: "
                       f"{'met' if ok else 'not met'}")
        if w == "maze2":
            wall = med("wall_seconds")
            verdict.append(f"maze2: median wall {wall:.1f} s <= 60 s with {runs[0]['jobs']} jobs: "
                           f"{'met' if wall <= 60 else 'not met'} (moonshot 20 s: "
                           f"{'met' if wall <= 20 else 'not met'})")
            c = st.median(cpu(d) for d in dirs) / runs[0]["jobs"]
            verdict.append(f"maze2: median CPU s / jobs = {c:.1f} s (what the wall would be on "
                           f"an otherwise idle machine, at best)")
print()
for v in verdict:
    print(v)
PY
