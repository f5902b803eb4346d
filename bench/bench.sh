#!/usr/bin/env bash
# The speed benchmark: builds microga and bench/mgbench in Release mode,
# measures this machine and prints a markdown table; writes the figures to
# bench/results/bench.csv and the table to bench/results/latest.md.
#
# usage: bench/bench.sh [--quick]
#   --quick              small counts (a smoke run of every section, ~2 min)
# environment (defaults in brackets):
#   BUILD_DIR            [<repo>/build-benchmark] Release build used
#   EVAL_COUNT           [200] random chromosomes for the per-evaluation figures
#   SCALE_COUNT          [50]  chromosomes per scaling row (moves 12 / 24, maze10x10)
#   RUN_SEEDS            [5]   seeds 1..N of the 300-generation maze2 run
#   GOAL_SEEDS           [10]  seeds 1..N of each time-to-goal world
#   GENERATIONS          [300] generations of the paper run (and of the time-to-goal
#                        runs with --quick; otherwise each algorithm runs with its own
#                        default budget: paper 300 generations, microga 450)
#   JOBS                 [2]   --jobs of the optimiser runs
#   GOAL_WORLDS          [obstacle1 obstacle2 maze2] worlds of the time-to-goal runs
#   GOAL_ALGORITHMS      [every built one] algorithms of the time-to-goal runs
#   REUSE_SEEDS          [RUN_SEEDS] seeds of bench/reuse.sh's off / on runs
#   RESULTS              [<repo>/bench/results] where the CSV and table go
#
# Sections (bench/results/bench.csv columns: section,world,moves,metric,value,unit):
#   sim     mgbench: ODE cost per step and per evaluation in process, the
#           same evaluations through the forked pool (one per batch), and
#           the whole set as one batch with 1 and 2 jobs
#   scale   the in-process cost at 6 / 12 / 24 moves, and maze2 vs maze10x10
#   paper   the paper's 300-generation run on maze2 (summary.json counters,
#           wall and CPU time of the process and its children, peak RSS)
#   memory  microga eval's parent and one worker, read from /proc
#   reuse   bench/reuse.sh: prefix reuse off and on back to back (paper
#           300-generation run and a nominal (--robust 0) microga run on maze2), with
#           its own targets (bench/results/reuse.csv)
#   goal    --stop-at-goal runs: wall seconds until the best is within the
#           tolerance; unreached seeds count as never (median over all seeds),
#           for --algorithm paper and microga (when built); the target is
#           judged on the algorithm a run uses without --algorithm
#   goaloff the default algorithm's maze2 time-to-goal runs again with
#           MICROGA_PREFIX_REUSE=0, each right before its reuse-on run
# The output ends with the speed targets, reuse off and on side by side from
# this same run, each marked met or not met (the run-time targets not with
# --quick), and for each target not met a line on where its time goes.
# CPU seconds are reported beside wall seconds because the machine may be
# shared: the load average at the start and end is recorded.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
quick=0
[ "${1:-}" = "--quick" ] && quick=1
quick_goal=
if [ $quick = 1 ]; then
  quick_goal=1
  : "${EVAL_COUNT:=30}" "${SCALE_COUNT:=10}" "${RUN_SEEDS:=1}" "${GOAL_SEEDS:=2}" "${GENERATIONS:=20}"
fi
build=${BUILD_DIR:-$repo/build-benchmark}
eval_count=${EVAL_COUNT:-200}
scale_count=${SCALE_COUNT:-50}
run_seeds=${RUN_SEEDS:-5}
goal_seeds=${GOAL_SEEDS:-10}
jobs=${JOBS:-2}
generations=${GENERATIONS:-300}
results=${RESULTS:-$repo/bench/results}
paper_wall_s=115200 # the paper: about 1,920 minutes for one 300-generation run

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMICROGA_TESTS=OFF > /dev/null
cmake --build "$build" -j2 --target microga mgbench > /dev/null
bin=$build/microga
mgbench=$build/bench/mgbench
mkdir -p "$results"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export TMPDIR=$work MICROGA_WORLD_PATH=$repo/worlds
csv=$work/bench.csv
echo "section,world,moves,metric,value,unit" > "$csv"
loadavg() { cut -d' ' -f1-3 /proc/loadavg; }
meta() { echo "meta,,,$1,$2,$3" >> "$csv"; }
meta load_start "\"$(loadavg)\"" loadavg
meta cpus "$(nproc)" count
meta commit "$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)" id

echo "sim: $eval_count maze2 evaluations in process and through the pool" >&2
"$mgbench" --world "$repo/worlds/maze2.world" --count "$eval_count" --pool | sed 's/^/sim,/' >> "$csv"

echo "scale: moves 6 / 12 / 24 on maze2, 6 on maze10x10 ($scale_count each)" >&2
for m in 6 12 24; do
  "$mgbench" --world "$repo/worlds/maze2.world" --moves $m --count "$scale_count" | sed 's/^/scale,/' >> "$csv"
done
"$mgbench" --world "$repo/worlds/maze10x10.world" --count "$scale_count" | sed 's/^/scale,/' >> "$csv"

# memory of the real binary: microga eval on long plans in the empty world,
# sampled from /proc while a pool worker simulates (RSS counts the shared
# library pages and the pages a worker shares with its parent after fork;
# Private_Dirty is what a worker adds of its own)
echo "memory: microga eval parent and worker from /proc" >&2
# distinct first turns, so neither the fitness cache nor prefix reuse
# finishes the 400 plans before the worker is sampled
for i in $(seq 400); do echo "turn $((360 - i)); advance 50; turn -360; advance 50; turn 360; advance 50"; done \
  > "$work/long.plans"
"$bin" eval --world empty.world --format plan --jobs 1 < "$work/long.plans" > /dev/null 2>&1 &
evalpid=$!
memrow() { # WHO PID: one line of figures, or nothing when the process is gone
  local who=$1 pid=$2 st sm
  st=$(cat /proc/$pid/status 2>/dev/null) && sm=$(cat /proc/$pid/smaps_rollup 2>/dev/null) || return 1
  for k in VmHWM RssAnon RssFile; do
    echo "memory,empty.world,6,${who}_${k},$(awk -v k="$k:" '$1 == k {print $2}' <<< "$st"),kB"
  done
  echo "memory,empty.world,6,${who}_Private_Dirty,$(awk '$1 == "Private_Dirty:" {print $2}' <<< "$sm"),kB"
}
sleep 1
got=0
for _ in $(seq 100); do
  child=$(pgrep -P $evalpid | head -1 || true)
  if [ -n "$child" ] && w=$(memrow worker "$child") && p=$(memrow parent $evalpid); then
    printf '%s\n%s\n' "$p" "$w" >> "$csv"
    got=1
    break
  fi
  sleep 0.05
done
[ $got = 1 ] || echo "memory: no worker seen" >&2
kill $evalpid 2>/dev/null || true
wait $evalpid 2>/dev/null || true

# one optimiser run: summary.json plus wall / CPU / peak RSS of the process
# tree from GNU time (%M is the largest of the parent and its children)
optimise() { # SECTION WORLD SEED [ARGS...]
  local section=$1 world=$2 seed=$3
  shift 3
  local out=$work/$section-$world-$seed
  MICROGA_PREFIX_REUSE=${REUSE:-1} /usr/bin/time -f "%e %U %S %M" -o "$out.time" \
    "$bin" --world "$world.world" --seed "$seed" --jobs "$jobs" --quiet --out "$out" "$@" > /dev/null
  python3 - "$out/summary.json" "$out.time" "$section" "$world" "$seed" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall, user, sys_s, rss = open(sys.argv[2]).read().split()[-4:]
sec, world, seed = sys.argv[3:6]
row = lambda m, v, u: print(f"{sec},{world}.world,6,seed{seed}_{m},{v},{u}")
row("wall_s", s["wall_seconds"], "s")
row("cpu_s", float(user) + float(sys_s), "s")
row("generations", s["generations"], "count")
row("evaluations", s["evaluations"], "count")
row("simulations", s["simulations"], "count")
row("reached", int(s["reached_goal"]), "bool")
row("best_m", s["best_distance_m"], "m")
row("tree_maxrss_kb", rss, "kB")
row("simulated_steps", s.get("simulated_steps", 0), "count")
PY
}

echo "paper: $generations generations on maze2, seeds 1..$run_seeds, --jobs $jobs" >&2
for seed in $(seq 1 "$run_seeds"); do optimise paper maze2 "$seed" --algorithm paper --generations "$generations"; done

# which algorithm a run uses without --algorithm: the target is judged on it
"$bin" --world maze2.world --generations 1 --quiet --out "$work/probe-default" > /dev/null
default_alg=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1])).get("algorithm", "paper"))' \
  "$work/probe-default/summary.json")
meta default_algorithm "$default_alg" name
algorithms=(paper)
if "$bin" --world maze2.world --algorithm microga --generations 1 --quiet --out "$work/probe" \
     > /dev/null 2>&1; then
  algorithms+=(microga)
  meta algorithm_microga built bool
else
  meta algorithm_microga not_built bool
fi
goal_worlds=${GOAL_WORLDS:-obstacle1 obstacle2 maze2}
echo "goal: --stop-at-goal on $goal_worlds, seeds 1..$goal_seeds, ${algorithms[*]}" >&2
for seed in $(seq 1 "$goal_seeds"); do
  for w in $goal_worlds; do
    for alg in "${algorithms[@]}"; do
      [ -z "${GOAL_ALGORITHMS:-}" ] || [[ " $GOAL_ALGORITHMS " == *" $alg "* ]] || continue
      # the speed targets are on the nominal search (a robust run: bench/robust.sh)
      nominal=()
      [ "$alg" = microga ] && nominal=(--robust 0)
      # the default algorithm on maze2 also with prefix reuse off, right before
      [ "$w" = maze2 ] && [ "$alg" = "$default_alg" ] &&
        REUSE=0 optimise "goaloff_$alg" "$w" "$seed" --stop-at-goal --algorithm "$alg" "${nominal[@]}" \
          ${quick_goal:+--generations "$generations"}
      optimise "goal_$alg" "$w" "$seed" --stop-at-goal --algorithm "$alg" "${nominal[@]}" \
        ${quick_goal:+--generations "$generations"}
    done
  done
done
meta load_end "\"$(loadavg)\"" loadavg

python3 - "$csv" "$paper_wall_s" "$jobs" "$generations" "$quick" > "$work/latest.md" <<'PY'
import csv, math, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
paper_wall_s, jobs, gens = float(sys.argv[2]), sys.argv[3], int(sys.argv[4])
# time-to-goal budget: --quick gives every algorithm GENERATIONS, a full run its own default
goal_budget = f"at most {gens} generations" if sys.argv[5] == "1" else "each algorithm's default budget: paper 300 generations, microga 450"
# the paper's 115,200 s are for 300 generations: a shorter run is compared pro rata
paper_wall_s *= gens / 300
def get(section, metric, world="maze2.world", moves="6"):
    for r in rows:
        if r["section"] == section and r["metric"] == metric and r["world"] in (world, "") \
           and r["moves"] in (moves, ""):
            return r["value"]
    return None
def num(*a):
    v = get(*a)
    return float(v) if v is not None else math.nan
def per_seed(section, world, metric):
    return [float(r["value"]) for r in rows if r["section"] == section and
            r["world"] == world and r["metric"].split("_", 1)[1:] == [metric]]
med = lambda v: statistics.median(v) if v else math.nan
print(f"Machine: {get('meta','cpus')} CPUs, load average {get('meta','load_start')} at the start, "
      f"{get('meta','load_end')} at the end; commit {get('meta','commit')}.\n")
print("| figure | value | target |")
print("|---|---|---|")
print(f"| ODE cost per physics step, maze2 (CPU) | {num('sim','us_per_step_cpu'):.2f} us | |")
print(f"| simulated s per CPU s / per wall s | {num('sim','sim_s_per_cpu_s'):.0f} / "
      f"{num('sim','sim_s_per_wall_s'):.0f} | |")
print(f"| one evaluation in process, CPU median / p90 | {num('sim','inproc_cpu_ms_median'):.1f} / "
      f"{num('sim','inproc_cpu_ms_p90'):.1f} ms | |")
print(f"| one evaluation in process, wall median / p90 | {num('sim','inproc_wall_ms_median'):.1f} / "
      f"{num('sim','inproc_wall_ms_p90'):.1f} ms | |")
print(f"| one evaluation through the pool, wall median / p90 | {num('sim','pool_wall_ms_median'):.1f} / "
      f"{num('sim','pool_wall_ms_p90'):.1f} ms | |")
print(f"| pool / in process, batches of {num('sim','pool_batch_plans'):.0f} plans, 1 job: CPU / wall | "
      f"{num('sim','pool_overhead_cpu_batch'):.2f}x / {num('sim','pool_overhead_wall_batch'):.2f}x | <= 1.05x (CPU) |")
print(f"| pool / in process, one plan per batch: CPU (mean) / wall (median) | "
      f"{num('sim','pool_overhead_cpu_single'):.2f}x / {num('sim','pool_overhead_wall_median'):.2f}x | |")
print(f"| evaluations per wall s, jobs 1 / 2 | {num('sim','evals_per_wall_s_jobs1'):.1f} / "
      f"{num('sim','evals_per_wall_s_jobs2'):.1f} (speed-up {num('sim','speedup_jobs2'):.2f}x) | |")
print(f"| evaluations per CPU s, jobs 1 / 2 | {num('sim','evals_per_cpu_s_jobs1'):.1f} / "
      f"{num('sim','evals_per_cpu_s_jobs2'):.1f} | |")
wall = per_seed("paper", "maze2.world", "wall_s")
cpu = per_seed("paper", "maze2.world", "cpu_s")
ev = per_seed("paper", "maze2.world", "evaluations")
sims = per_seed("paper", "maze2.world", "simulations")
rss = per_seed("paper", "maze2.world", "tree_maxrss_kb")
n = len(wall)
print(f"| {gens}-generation maze2 run, --algorithm paper, jobs {jobs}: wall s, median of {n} | {med(wall):.1f} s "
      f"({paper_wall_s / med(wall):,.0f}x the paper's {paper_wall_s:,.0f} s) | <= 10 s at 300 |")
print(f"| same run: CPU s (parent + children), median | {med(cpu):.1f} s "
      f"(CPU / {jobs} = {med(cpu) / float(jobs):.1f} s) | |")
print(f"| same run: evaluations / simulations (cache hits apart), median | {med(ev):.0f} / "
      f"{med(sims):.0f} | |")
mem = lambda k: num("memory", k, "empty.world") / 1024
print(f"| peak RSS of the microga parent (anonymous + shared library files) | {mem('parent_VmHWM'):.1f} MB "
      f"({mem('parent_RssAnon'):.1f} + {mem('parent_RssFile'):.1f}) | <= 64 MB |")
print(f"| RSS of one pool worker (anonymous + files) / its private dirty pages | {mem('worker_VmHWM'):.1f} MB "
      f"({mem('worker_RssAnon'):.1f} + {mem('worker_RssFile'):.1f}) / {mem('worker_Private_Dirty'):.2f} MB | |")
print(f"| peak RSS: optimiser runs (GNU time, largest) / mgbench parent / mgbench child | "
      f"{max(rss) / 1024 if rss else math.nan:.1f} / {num('sim','parent_maxrss_kb') / 1024:.1f} / "
      f"{num('sim','child_maxrss_kb') / 1024:.1f} MB | |")
print()
print(f"Time to goal (--stop-at-goal, {goal_budget}, jobs {jobs}): wall s until the best is within the tolerance; "
      "a seed that never reaches it counts as never.\n")
print("| algorithm | world | seeds | reached | median wall s | median CPU s | wall s of the reaching seeds | target |")
print("|---|---|---|---|---|---|---|---|")
state = get("meta", "algorithm_microga")
default_alg = get("meta", "default_algorithm") or "paper"
goal_median = {}
for alg in ("paper", "microga"):
    for w in ("obstacle1", "obstacle2", "maze2"):
        if alg == "microga" and state == "not_built":
            print(f"| microga | {w} | - | not built | - | - | - | |")
            continue
        wl = per_seed(f"goal_{alg}", f"{w}.world", "wall_s")
        cl = per_seed(f"goal_{alg}", f"{w}.world", "cpu_s")
        ok = per_seed(f"goal_{alg}", f"{w}.world", "reached")
        if not wl:
            continue
        inf = float("inf")
        wv = [x if r else inf for x, r in zip(wl, ok)]
        cv = [x if r else inf for x, r in zip(cl, ok)]
        fmt = lambda v: "never" if v == inf else f"{v:.1f}"
        target = "<= 2 s (default algorithm)" if w == "maze2" and alg == default_alg else ""
        goal_median[(alg, w)] = (med(wv), int(sum(ok)), len(wl))
        hit = ", ".join(f"{x:.1f}" for x, r in zip(wl, ok) if r) or "-"
        print(f"| {alg} | {w} | {len(wl)} | {int(sum(ok))}/{len(wl)} | {fmt(med(wv))} | {fmt(med(cv))} | {hit} | {target} |")
print()
print("Scaling (in process, CPU, random chromosomes; stop at first contact):\n")
print("| world | moves | plans | collided | us per step | ms per evaluation, median | simulated s per evaluation |")
print("|---|---|---|---|---|---|---|")
for w, m in (("maze2.world", "6"), ("maze2.world", "12"), ("maze2.world", "24"), ("maze10x10.world", "6")):
    p = num("scale", "plans", w, m)
    print(f"| {w[:-6]} | {m} | {p:.0f} | {num('scale','collided', w, m):.0f} | "
          f"{num('scale','us_per_step_cpu', w, m):.2f} | {num('scale','inproc_cpu_ms_median', w, m):.1f} | "
          f"{num('scale','steps', w, m) * num('scale','step_s', w, m) / p:.2f} |")
print(f"\nWith jobs (the {num('sim','plans'):.0f} maze2 plans as one pool batch): jobs 1 "
      f"{num('sim','evals_per_wall_s_jobs1'):.1f}, jobs 2 {num('sim','evals_per_wall_s_jobs2'):.1f} "
      f"evaluations per wall s (speed-up {num('sim','speedup_jobs2'):.2f}x).")

PY
# prefix reuse off / on back to back (its table; the targets follow)
echo "reuse: off / on back to back" >&2
[ $quick = 1 ] && export MICROGA_GENERATIONS=$generations # a short microga run too
{ echo; REUSE_SEEDS=${REUSE_SEEDS:-$run_seeds} GENERATIONS=$generations JOBS=$jobs RESULTS=$results \
    REUSE_NO_TARGETS=1 bash "$repo/bench/reuse.sh" "$bin"; } >> "$work/latest.md"
# the speed targets, reuse off and on from this same run
python3 - "$csv" "$results/reuse.csv" "$generations" "$quick" "$jobs" >> "$work/latest.md" <<'PY'
import csv, math, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
reuse = list(csv.DictReader(open(sys.argv[2])))
gens, quick, jobs = int(sys.argv[3]), sys.argv[4] == "1", sys.argv[5]
med = lambda v: statistics.median(v) if v else math.nan
def get(section, metric):
    for r in rows:
        if r["section"] == section and r["metric"] == metric and r["world"] in ("maze2.world", ""):
            return float(r["value"]) if section != "meta" else r["value"]
    return math.nan
def per_seed(section, metric):
    return [float(r["value"]) for r in rows if r["section"] == section and
            r["world"] == "maze2.world" and r["metric"].split("_", 1)[1:] == [metric]]
def rcol(run, on, k):
    return [float(r[k]) for r in reuse if r["run"] == run and r["reuse"] == ("1" if on else "0")]
verdict = lambda ok: "**met**" if ok else "**not met**"
us = get("sim", "us_per_step_cpu")
print("\nSpeed targets (reuse on is what a run does; reuse off was measured right before it; "
      "wall times on a shared machine are noisy, so CPU s and ratios are given too):\n")
print("| target | reuse off | reuse on | on / off | met |")
print("|---|---|---|---|---|")
notes = []
def physics(run):  # CPU s the steps simulated cost in process (mgbench: ODE step, collision, world set-up)
    return med(rcol(run, True, "simulated_steps")) * us * 1e-6
per = lambda on: med([s / e for s, e in zip(rcol("paper", on, "simulated_steps"), rcol("paper", on, "evaluations"))])
cut = 1 - per(True) / per(False)
print(f"| paper {gens}-generation maze2 run: steps simulated per evaluation, >= 40% fewer | {per(False):.0f} | "
      f"{per(True):.0f} | {100 * cut:.1f}% fewer | {verdict(cut >= 0.40)} |")
if cut < 0.40:
    notes.append("steps: reuse resumes at command boundaries only; the rest of the steps follow a "
                 "command no earlier plan had after the same prefix (nothing was evicted, and --jobs 1 "
                 "removes only 0.3% more: docs/benchmarks.md)")
for run, label, limit, cond in (("paper", f"paper {gens}-generation maze2 run, wall, jobs {jobs}", 10, gens == 300),
                                ("microga", "nominal microga run (--robust 0, full budget) on maze2, wall", 12, True)):
    off, on = med(rcol(run, False, "wall_s")), med(rcol(run, True, "wall_s"))
    coff, con = med(rcol(run, False, "cpu_s")), med(rcol(run, True, "cpu_s"))
    ok = verdict(on <= limit) if cond and not quick else "not judged (--quick)"
    print(f"| {label} <= {limit} s | {off:.1f} s | {on:.1f} s | {on / off:.2f}x | {ok} |")
    print(f"| (same run, CPU s of the process tree) | {coff:.1f} s | {con:.1f} s | {con / coff:.2f}x | |")
    if not on <= limit:
        ph = physics(run)
        notes.append(f"{run} run: {con:.1f} CPU s, of which simulating its "
                     f"{med(rcol(run, True, 'simulated_steps')):,.0f} steps at the in-process {us:.2f} us "
                     f"per step is {ph:.1f} s ({100 * ph / con:.0f}%; ODE's dWorldStep ~80% of the CPU "
                     f"and collision ~8% by bench/profile.sh), the rest the pool and the parent (GA, "
                     f"prefix cache, state logs, sockets); {jobs} jobs cannot take the wall below "
                     f"CPU / {jobs} = {con / float(jobs):.1f} s")
default_alg = get("meta", "default_algorithm")
def goal(section):
    wl, ok = per_seed(section, "wall_s"), per_seed(section, "reached")
    return med([w if r else float("inf") for w, r in zip(wl, ok)]), int(sum(ok)), len(wl), med(per_seed(section, "cpu_s"))
fmt = lambda v: "never" if v == float("inf") else f"{v:.1f} s"
ratio = lambda a, b: f"{a / b:.2f}x" if 0 < b < float("inf") and a < float("inf") else "-"
goff, gon = goal(f"goaloff_{default_alg}"), goal(f"goal_{default_alg}")
print(f"| median time to the maze2 goal, default algorithm ({default_alg}), jobs {jobs} <= 2 s | "
      f"{fmt(goff[0])} ({goff[1]}/{goff[2]}) | {fmt(gon[0])} ({gon[1]}/{gon[2]}) | "
      f"{ratio(gon[0], goff[0])} | "
      f"{verdict(gon[0] <= 2) if not quick else 'not judged (--quick)'} |")
if not gon[0] <= 2:
    notes.append(f"time to goal: a run to the goal takes {gon[3]:.1f} CPU s (median over the seeds, reuse on), split as "
                 f"the default run's above, so {jobs} jobs cannot take it below {gon[3] / float(jobs):.1f} s")
oc_off, oc_on = get("sim", "pool_overhead_cpu_batch_reuse_off"), get("sim", "pool_overhead_cpu_batch")
print(f"| pool / in process, batches of {get('sim', 'pool_batch_plans'):.0f}, 1 job, CPU <= 1.05x | "
      f"{oc_off:.3f}x | {oc_on:.3f}x | | {verdict(oc_on <= 1.05)} |")
print(f"| (same, wall) | {get('sim', 'pool_overhead_wall_batch_reuse_off'):.2f}x | "
      f"{get('sim', 'pool_overhead_wall_batch'):.2f}x | | |")
if not oc_on <= 1.05:
    notes.append("pool overhead: per plan the worker writes a state log the parent parses, and the "
                 "snapshots at each boundary go over the socket; on a loaded machine the ratio "
                 "swings by +-0.2 between runs (docs/benchmarks.md)")
roff, ron = max(rcol("microga", False, "parent_hwm_kb") or [math.nan]), max(rcol("microga", True, "parent_hwm_kb") or [math.nan])
ev = max(rcol("microga", True, "evaluations") or [math.nan])
print(f"| parent peak RSS, {ev:.0f}-evaluation microga run, <= 64 MB | {roff / 1024:.1f} MB | "
      f"{ron / 1024:.1f} MB | | {verdict(ron / 1024 <= 64)} |")
if notes:
    print("\nWhere the time goes, for each target not met:\n")
    for n in notes:
        print(f"- {n}")
PY
cp "$csv" "$results/bench.csv"
cp "$work/latest.md" "$results/latest.md"
cat "$work/latest.md"
