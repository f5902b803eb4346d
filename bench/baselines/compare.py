#!/usr/bin/python3
"""The side-by-side comparison: every algorithm on every world for every seed,
one table and two CSV files.

Algorithms
  paper       `microga --algorithm paper` (the paper's micro-GA, 300 generations)
  microga     `microga --algorithm microga` (the improved micro-GA, 450
              generations = at most 4,500 evaluations)
  deap-ga     deap_ga.py     (eaSimple, population 50, two-point, bit flip)
  deap-cmaes  deap_cmaes.py  (CMA-ES, mirrored bounds, IPOP restarts)
Worlds: names microga resolves (obstacle1, obstacle2, maze2) and `generated`,
the --generated-count stage worlds scripts/gen-maze writes from
--generated-first-seed on, each needing at most --generated-max-moves moves
(default 4; 5 and 6 are the hard stages; held out: nothing is tuned on them).

Every run is stopped at the goal by default (micro-GA --stop-at-goal, the
baselines' --stop-at-goal); --full-budget spends the whole budget instead.
Runs are kept under --runs as RUNS/ALGORITHM/WORLD-SEED/summary.json and a
finished run is never repeated, so the command can be interrupted and
resumed, or completed world by world (`--worlds maze2 --seeds 0-9`); the table
and CSVs always cover everything asked for that has finished.

Columns, over the seeds of one (algorithm, world):
  reached        runs whose best fitness came within the goal tolerance
  evals to goal  median over the runs that reached it of the evaluation that
                 first did. Baselines: the exact 1-based index of that
                 evaluation. micro-GA: convergence.csv's `evaluations` at the
                 first generation whose best_distance_m <= tolerance, i.e. the
                 count at the end of that generation (at most 10 late).
  evals used     median evaluations the run spent
  wall s         median wall-clock seconds of a run (microga's summary
                 wall_seconds; for the baselines, their process's own clock,
                 microga eval's start-up included)
  best m         median and minimum of the runs' best fitness (m)

usage: compare.py [--worlds obstacle1,obstacle2,maze2,generated] [--seeds 0-9]
                  [--generated-count 10] [--generated-first-seed 1000] [--generated-max-moves 4]
                  [--algorithms paper,microga,deap-ga,deap-cmaes] [--budget 4500]
                  [--paper-generations 300] [--microga-generations 450] [--jobs 2] [--full-budget]
                  [--runs bench/runs] [--csv bench/results/compare-all.csv]
                  [--microga BIN] [--table-only]
"""
import argparse
import csv
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, HERE)
import microga_eval  # noqa: E402

ALGORITHMS = ["paper", "microga", "deap-ga", "deap-cmaes"]
SCRIPTS = {"deap-ga": "deap_ga.py", "deap-cmaes": "deap_cmaes.py"}
RUN_FIELDS = ["algorithm", "world", "seed", "status", "reached_goal", "evaluations_to_goal",
              "evaluations", "simulations", "best_distance_m", "collided", "wall_seconds",
              "best_chromosome"]
TABLE_FIELDS = ["algorithm", "world", "runs", "reached", "median_evaluations_to_goal",
                "median_evaluations", "median_wall_seconds", "median_best_distance_m",
                "min_best_distance_m"]


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        seeds.extend(range(int(a), int(b or a) + 1))
    return seeds


def default_microga():
    if os.environ.get("MICROGA"):
        return os.environ["MICROGA"]
    built = os.path.join(REPO, "build", "microga")
    return built if os.access(built, os.X_OK) else "microga"


def resolve_worlds(names, args):
    """[(table name, argument for microga --world)]"""
    out = []
    for name in names:
        if name == "generated":
            wdir = os.path.join(args.runs, "worlds")
            os.makedirs(wdir, exist_ok=True)
            paths = subprocess.run(
                [sys.executable, os.path.join(REPO, "scripts", "gen-maze"), "--set", wdir,
                 "--count", str(args.generated_count), "--first-seed", str(args.generated_first_seed),
                 "--max-moves", str(args.generated_max_moves)],
                check=True, capture_output=True, text=True).stdout.split()
            out += [(os.path.splitext(os.path.basename(p))[0], os.path.abspath(p)) for p in paths]
        else:
            out.append((name[:-len(".world")] if name.endswith(".world") else name,
                        name if name.endswith(".world") or os.sep in name else name + ".world"))
    return out


def goal_generation_evaluations(run_dir, tolerance_m):
    """micro-GA: evaluations at the first generation whose best is within tolerance."""
    with open(os.path.join(run_dir, "convergence.csv")) as fp:
        for row in csv.DictReader(fp):
            if float(row["best_distance_m"]) <= tolerance_m:
                return int(row["evaluations"])
    return None


def read_run(alg, run_dir):
    """The CSV row of a finished run, or None."""
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        return None
    s = json.load(open(path))
    if alg in SCRIPTS:
        to_goal = s["evaluations_to_goal"]
    else:
        to_goal = goal_generation_evaluations(run_dir, s["goal_tolerance_m"])
    return {"status": "done", "reached_goal": bool(s["reached_goal"]), "evaluations_to_goal": to_goal,
            "evaluations": s["evaluations"], "simulations": s["simulations"],
            "best_distance_m": s["best_distance_m"], "collided": s["collided"],
            "wall_seconds": s["wall_seconds"], "best_chromosome": s["best_chromosome"]}


def world_sha256(world_arg):
    """The world file's hash, so a kept run of an older world is redone. A
    bare name is looked up as microga does last: among the bundled worlds."""
    path = world_arg if os.path.exists(world_arg) else os.path.join(REPO, "worlds", world_arg)
    with open(path, "rb") as fp:
        return hashlib.sha256(fp.read()).hexdigest()


def run_settings(alg, world_arg, args):
    """What a kept run must have been run with to be reused."""
    want = {"world_sha256": world_sha256(world_arg), "stop_at_goal": not args.full_budget}
    if alg in SCRIPTS:
        want["budget"] = args.budget
    else:
        want["generations"] = generations(alg, args)
    return want


def generations(alg, args):
    return args.paper_generations if alg == "paper" else args.microga_generations


def run_one(alg, world_arg, seed, run_dir, args):
    """Runs one (algorithm, world, seed) unless it is already done; returns its row."""
    settings_path = os.path.join(run_dir, "compare-settings.json")
    want = run_settings(alg, world_arg, args)
    if os.path.exists(settings_path) and json.load(open(settings_path)) == want:
        row = read_run(alg, run_dir)
        if row:
            return row
    if args.table_only:
        return {"status": "not run"}
    os.makedirs(run_dir, exist_ok=True)
    if alg in SCRIPTS:
        cmd = [sys.executable, os.path.join(HERE, SCRIPTS[alg]), "--microga", args.microga,
               "--world", world_arg, "--seed", str(seed), "--budget", str(args.budget),
               "--jobs", str(args.jobs), "--out", run_dir, "--quiet"]
    else:
        cmd = [args.microga, "--world", world_arg, "--seed", str(seed), "--algorithm", alg,
               "--generations", str(generations(alg, args)), "--jobs", str(args.jobs),
               "--out", run_dir, "--quiet"]
        if alg == "microga":
            cmd += ["--robust", "0"]  # the nominal search; robust runs: bench/robust.sh
    if not args.full_budget:
        cmd.append("--stop-at-goal")
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"compare: {' '.join(cmd)} failed with status {p.returncode}:\n{p.stderr}")
    with open(settings_path, "w") as fp:
        json.dump(want, fp)
    return read_run(alg, run_dir)


def median(values):
    return statistics.median(values) if values else None


def summarise(rows):
    """One table row per (algorithm, world), plus a `generated` row per
    algorithm over all generated worlds."""
    groups, pooled = {}, {}
    for r in rows:
        groups.setdefault((r["algorithm"], r["world"]), []).append(r)
        if r["generated"]:
            pooled.setdefault((r["algorithm"], f"generated ({r['generated_count']} worlds)"), []).append(r)
    table = []
    for (alg, world), rs in list(groups.items()) + list(pooled.items()):
        done = [r for r in rs if r["status"] == "done"]
        t = {"algorithm": alg, "world": world, "runs": len(done)}
        if not done:
            t["reached"] = rs[0]["status"] if rs else "-"
            table.append(t)
            continue
        hit = [r for r in done if r["reached_goal"]]
        t["reached"] = f"{len(hit)}/{len(done)}"
        t["median_evaluations_to_goal"] = median([r["evaluations_to_goal"] for r in hit])
        t["median_evaluations"] = median([r["evaluations"] for r in done])
        t["median_wall_seconds"] = median([r["wall_seconds"] for r in done])
        t["median_best_distance_m"] = median([r["best_distance_m"] for r in done])
        t["min_best_distance_m"] = min(r["best_distance_m"] for r in done)
        table.append(t)
    return table


def fmt(v, digits):
    if v is None:
        return "-"
    return f"{v:.{digits}f}" if isinstance(v, float) else str(v)


def print_table(table, out):
    out.write("| algorithm | world | reached | evals to goal (median) | evals used (median) "
              "| wall s (median) | best m (median) | best m (min) |\n")
    out.write("|---|---|---|---|---|---|---|---|\n")
    for t in table:
        out.write(f"| {t['algorithm']} | {t['world']} | {t['reached']} "
                  f"| {fmt(t.get('median_evaluations_to_goal'), 0)} "
                  f"| {fmt(t.get('median_evaluations'), 0)} | {fmt(t.get('median_wall_seconds'), 1)} "
                  f"| {fmt(t.get('median_best_distance_m'), 3)} | {fmt(t.get('min_best_distance_m'), 3)} |\n")


def write_csv(path, fields, rows):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", newline="") as fp:
        w = csv.DictWriter(fp, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--microga", default=default_microga(),
                    help="microga binary (default: $MICROGA, else build/microga, else PATH)")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS))
    ap.add_argument("--worlds", default="obstacle1,obstacle2,maze2,generated")
    ap.add_argument("--generated-count", type=int, default=10)
    ap.add_argument("--generated-first-seed", type=int, default=1000)
    ap.add_argument("--generated-max-moves", type=int, default=4,
                    help="most moves a generated stage may need (gen-maze --max-moves)")
    ap.add_argument("--seeds", default="0-9", help="e.g. 0-9 or 0,3,5-7")
    ap.add_argument("--budget", type=int, default=4500, help="baselines' evaluations")
    ap.add_argument("--paper-generations", type=int, default=300)
    ap.add_argument("--microga-generations", type=int, default=450,
                    help="the improved micro-GA's budget: 10 evaluations a generation")
    ap.add_argument("--jobs", type=int, default=2, help="simulations in parallel per run")
    ap.add_argument("--full-budget", action="store_true", help="do not stop runs at the goal")
    ap.add_argument("--runs", default=os.path.join(REPO, "bench", "runs"))
    ap.add_argument("--csv", default=os.path.join(REPO, "bench", "results", "compare-all.csv"),
                    help="table CSV; the per-run CSV goes beside it as NAME-runs.csv")
    ap.add_argument("--table-only", action="store_true", help="run nothing, tabulate what is done")
    args = ap.parse_args()
    algs = args.algorithms.split(",")
    for a in algs:
        if a not in ALGORITHMS:
            ap.error(f"unknown algorithm {a!r} (known: {', '.join(ALGORITHMS)})")
    seeds = parse_seeds(args.seeds)
    worlds = resolve_worlds(args.worlds.split(","), args)
    generated = {name for name, path in worlds if os.path.isabs(path) and
                 os.path.dirname(path) == os.path.abspath(os.path.join(args.runs, "worlds"))}
    rows = []
    for name, world_arg in worlds:
        for alg in algs:
            for seed in seeds:
                t0 = time.monotonic()
                row = run_one(alg, world_arg, seed, os.path.join(args.runs, alg, f"{name}-{seed}"), args)
                row.update({"algorithm": alg, "world": name, "seed": seed,
                            "generated": name in generated, "generated_count": len(generated)})
                rows.append(row)
                if row["status"] == "done":
                    sys.stderr.write(f"compare: {alg} {name} seed {seed}: best {row['best_distance_m']:.4f} m, "
                                     f"{'goal at ' + str(row['evaluations_to_goal']) if row['reached_goal'] else 'no goal'}, "
                                     f"{row['evaluations']} evaluations ({time.monotonic() - t0:.0f} s)\n")
                else:
                    sys.stderr.write(f"compare: {alg} {name} seed {seed}: {row['status']}\n")
    table = summarise(rows)
    print_table(table, sys.stdout)
    write_csv(args.csv, TABLE_FIELDS, table)
    base, ext = os.path.splitext(args.csv)
    write_csv(f"{base}-runs{ext or '.csv'}", RUN_FIELDS, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
