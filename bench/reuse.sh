#!/usr/bin/env bash
# Prefix reuse, off and on back to back (bench/bench.sh runs it; it also
# runs alone): for each seed, the paper's 300-generation maze2 run and a
# default microga run (full budget, no --stop-at-goal), each once with
# MICROGA_PREFIX_REUSE=0 and once with reuse on, one right after the other,
# so a shared machine's load hits both alike. Prints a markdown table with
# the issue's targets marked met or not met, and the rows as CSV into
# $RESULTS/reuse.csv.
#
# usage: bench/reuse.sh [MICROGA_BINARY]
# environment: REUSE_SEEDS [3] seeds 1..N; JOBS [2]; GENERATIONS [300] of
#   the paper run; MICROGA_GENERATIONS [its default budget] of the microga
#   run (bench.sh --quick sets it); RESULTS [<repo>/bench/results];
#   REUSE_NO_TARGETS [unset] 1: the table only (bench.sh prints the targets)
#
# Peak RSS of the parent is its own VmHWM, read from /proc while it runs
# (GNU time's %M would be the largest of the parent and its workers). CPU
# seconds (parent and workers, GNU time) are printed beside wall seconds:
# a loaded shared machine inflates the wall figures, not the CPU ones.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$repo/build-benchmark/microga}
seeds=${REUSE_SEEDS:-3}
jobs=${JOBS:-2}
generations=${GENERATIONS:-300}
results=${RESULTS:-$repo/bench/results}
mkdir -p "$results"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export MICROGA_WORLD_PATH=$repo/worlds
csv=$work/reuse.csv
echo "run,seed,reuse,wall_s,cpu_s,evaluations,simulations,simulated_steps,reused_steps,parent_hwm_kb" > "$csv"

run() { # NAME SEED REUSE ARGS...
  local name=$1 seed=$2 reuse=$3
  shift 3
  local out=$work/$name-$seed-$reuse hwm=0 h
  MICROGA_PREFIX_REUSE=$reuse /usr/bin/time -f "%U %S" -o "$out.time" \
    "$bin" --world maze2.world --seed "$seed" --jobs "$jobs" --quiet --out "$out" "$@" > /dev/null &
  local tpid=$! pid=
  while kill -0 $tpid 2>/dev/null; do
    [ -n "$pid" ] || pid=$(pgrep -P $tpid | head -1 || true)
    h=$([ -n "$pid" ] && awk '$1 == "VmHWM:" {print $2}' /proc/$pid/status 2>/dev/null || true)
    [ -n "$h" ] && hwm=$h
    sleep 0.1
  done
  wait $tpid
  python3 - "$out/summary.json" "$out.time" "$name" "$seed" "$reuse" "$hwm" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
cpu = sum(float(x) for x in open(sys.argv[2]).read().split()[-2:])
name, seed, reuse, hwm = sys.argv[3:7]
print(f"{name},{seed},{reuse},{s['wall_seconds']},{cpu},{s['evaluations']},{s['simulations']},"
      f"{s['simulated_steps']},{s['reused_steps']},{hwm}")
PY
}

for seed in $(seq 1 "$seeds"); do
  echo "reuse: seed $seed: paper $generations generations, off / on" >&2
  run paper "$seed" 0 --algorithm paper --generations "$generations"
  run paper "$seed" 1 --algorithm paper --generations "$generations"
  echo "reuse: seed $seed: microga full budget, off / on" >&2
  run microga "$seed" 0 --algorithm microga --robust 0 ${MICROGA_GENERATIONS:+--generations "$MICROGA_GENERATIONS"}
  run microga "$seed" 1 --algorithm microga --robust 0 ${MICROGA_GENERATIONS:+--generations "$MICROGA_GENERATIONS"}
done
cp "$csv" "$results/reuse.csv"

python3 - "$csv" "$jobs" "$generations" "${REUSE_NO_TARGETS:-0}" "${MICROGA_GENERATIONS:-}" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
jobs, gens = sys.argv[2], int(sys.argv[3])
def col(run, reuse, k):
    return [float(r[k]) for r in rows if r["run"] == run and r["reuse"] == reuse]
med = statistics.median
verdict = lambda ok: "**met**" if ok else "**not met**"
print(f"Prefix reuse, off / on back to back, jobs {jobs}, seeds 1..{len(col('paper', '1', 'wall_s'))}"
      " (medians):\n")
print("| run | reuse | wall s | CPU s (process tree) | evaluations | simulations | steps simulated per evaluation | steps reused | parent peak RSS |")
print("|---|---|---|---|---|---|---|---|---|")
for run in ("paper", "microga"):
    for reuse in ("0", "1"):
        ev = col(run, reuse, "evaluations")
        per = [s / e for s, e in zip(col(run, reuse, "simulated_steps"), ev)]
        print(f"| {run} | {'on' if reuse == '1' else 'off'} | {med(col(run, reuse, 'wall_s')):.1f} | {med(col(run, reuse, 'cpu_s')):.1f} | "
              f"{med(ev):.0f} | {med(col(run, reuse, 'simulations')):.0f} | {med(per):.0f} | "
              f"{med(col(run, reuse, 'reused_steps')):.0f} | {med(col(run, reuse, 'parent_hwm_kb')) / 1024:.1f} MB |")
per = lambda run, reuse: med([s / e for s, e in zip(col(run, reuse, "simulated_steps"),
                                                    col(run, reuse, "evaluations"))])
cut = 1 - per("paper", "1") / per("paper", "0")
pw_off, pw_on = med(col("paper", "0", "wall_s")), med(col("paper", "1", "wall_s"))
mw_off, mw_on = med(col("microga", "0", "wall_s")), med(col("microga", "1", "wall_s"))
pc_off, pc_on = med(col("paper", "0", "cpu_s")), med(col("paper", "1", "cpu_s"))
mc_off, mc_on = med(col("microga", "0", "cpu_s")), med(col("microga", "1", "cpu_s"))
big = [(float(r["parent_hwm_kb"]) / 1024, float(r["evaluations"])) for r in rows if r["reuse"] == "1"]
rss, rss_ev = max(big)
if sys.argv[4] == "1":
    sys.exit(0)
full = sys.argv[5] == ""  # the microga run spent its default budget
print("\nTargets (reuse on; the ratios to reuse off were measured back to back):\n")
print("| target | measured | met |")
print("|---|---|---|")
print(f"| paper {gens}-generation maze2 run: >= 40% fewer simulated steps per evaluation | "
      f"{100 * cut:.1f}% fewer ({per('paper', '0'):.0f} -> {per('paper', '1'):.0f}) | {verdict(cut >= 0.40)} |")
print(f"| same run <= 10 s wall, jobs {jobs} | {pw_on:.1f} s (off: {pw_off:.1f} s, {pw_off / pw_on:.2f}x) | "
      f"{verdict(pw_on <= 10) if gens == 300 else 'not judged (needs 300 generations)'} |")
print(f"| (same run, CPU s of the process tree) | {pc_on:.1f} s (off: {pc_off:.1f} s, {pc_off / pc_on:.2f}x) | |")
print(f"| default microga run, full budget, maze2 <= 12 s | {mw_on:.1f} s (off: {mw_off:.1f} s, "
      f"{mw_off / mw_on:.2f}x) | {verdict(mw_on <= 12) if full else 'not judged (a shorter budget)'} |")
print(f"| (same run, CPU s of the process tree) | {mc_on:.1f} s (off: {mc_off:.1f} s, {mc_off / mc_on:.2f}x) | |")
print(f"| parent peak RSS with the cache <= 64 MB (4,500-evaluation run) | {rss:.1f} MB "
      f"(largest, a {rss_ev:.0f}-evaluation run) | {verdict(rss <= 64)} |")
PY
