#!/usr/bin/env bash
# A fixed-seed short run is reproducible: the same summary.json (timing and
# jobs aside), convergence.csv (elapsed_s aside), best.chromosome, best.plan
# and best.log twice with --jobs 2 and once with --jobs 1; every documented
# field is present; best.log's final record matches the summary; the default
# run directory is runs/<world>-<seed> and the options that differ from the
# default run (here runs/maze2-<seed>-gen1-robust0).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
args=(--world maze2.world --algorithm paper --seed 4242 --generations 4 --cycle 2)
"$bin" "${args[@]}" --jobs 2 --out "$tmp/a" > "$tmp/a.out" 2> "$tmp/a.err"
"$bin" "${args[@]}" --jobs 2 --out "$tmp/b" --quiet > "$tmp/b.out" 2>&1
"$bin" "${args[@]}" --jobs 1 --out "$tmp/c" --quiet > /dev/null
# --quiet prints nothing; otherwise (not a terminal) a progress line at the
# first generation and at each cycle end
[ ! -s "$tmp/b.out" ]
[ "$(grep -c '^search: generation [24]/4, [0-9]* simulations, score ' "$tmp/a.err")" -eq 2 ]
[ "$(grep -c '^search: generation ' "$tmp/a.err")" -eq 3 ]
for f in best.chromosome best.plan best.log; do
  cmp "$tmp/a/$f" "$tmp/b/$f"
  cmp "$tmp/a/$f" "$tmp/c/$f"
done
python3 - "$tmp" <<'PY'
import csv, json, sys
tmp = sys.argv[1]
want = ["world", "seed", "algorithm", "restart", "stop_at_goal", "jobs", "interrupted", "generations",
        "evaluations", "simulations", "simulated_steps", "reused_steps", "best_distance_m", "goal", "goal_tolerance_m",
        "reached_goal", "collided", "best_chromosome", "best_plan", "plan_duration_s",
        "wall_seconds", "failed_evaluations", "failed_by_kind", "robust", "moves", "moves_chosen", "moves_reason", "spread_samples",
        "spread_success_rate", "spread_wilson", "spread_collisions", "stop_rule", "version"]
s = {k: json.load(open(f"{tmp}/{k}/summary.json")) for k in "abc"}
assert list(s["a"].keys()) == want, list(s["a"].keys())
# which prefixes are cached when a plan is dispatched depends on the order
# in which a batch's results arrive; only the total is fixed
steps = lambda d: d["simulated_steps"] + d["reused_steps"]
assert steps(s["a"]) == steps(s["b"]) == steps(s["c"]) > 0
strip = lambda d: {k: v for k, v in d.items()
                   if k not in ("wall_seconds", "jobs", "simulated_steps", "reused_steps")}
assert strip(s["a"]) == strip(s["b"]) == strip(s["c"]), (s["a"], s["c"])
assert s["a"]["jobs"] == 2 and s["c"]["jobs"] == 1
a = s["a"]
assert a["seed"] == 4242 and a["generations"] == 4 and a["world"] == "maze2.world"
# 5 initial + 10 per generation + 3 noise after the first cycle end
assert a["evaluations"] == 5 + 40 + 3, a["evaluations"]
assert 0 < a["simulations"] <= a["evaluations"]
assert a["failed_evaluations"] == 0 and set(a["failed_by_kind"]) == {"crash", "exit", "timeout", "log", "nan", "retried"}
assert a["algorithm"] == "paper" and a["restart"] == "none" and a["stop_at_goal"] is False
assert a["interrupted"] is False and a["stop_rule"] is None
assert len(a["best_chromosome"]) == 144 and set(a["best_chromosome"]) <= {"0", "1"}
assert len(a["best_plan"]) == 6 and all(set(m) == {"turn_deg", "advance_cm"} for m in a["best_plan"])
assert a["best_chromosome"] == open(f"{tmp}/a/best.chromosome").read().splitlines()[-1]
rows = {k: list(csv.reader(open(f"{tmp}/{k}/convergence.csv"))) for k in "abc"}
assert rows["a"][0] == ["generation", "cycle", "best_distance_m", "mean_distance_m", "evaluations", "elapsed_s"]
assert len(rows["a"]) == 5
cut = lambda rs: [r[:5] for r in rs]
assert cut(rows["a"]) == cut(rows["b"]) == cut(rows["c"])
assert [r[1] for r in rows["a"][1:]] == ["0", "0", "1", "1"]
best = [float(r[2]) for r in rows["a"][1:]]
assert best == sorted(best, reverse=True) and best[-1] == a["best_distance_m"]
# best.log's final record is the evaluation that made the plan the best
final = open(f"{tmp}/a/best.log").read().splitlines()[-1].split()
assert final[0] == "final", final
x, y = float(final[2]), float(final[3])
if not a["collided"]:
    d = ((x - a["goal"][0]) ** 2 + (y - a["goal"][1]) ** 2) ** 0.5
    assert d == a["best_distance_m"], (d, a["best_distance_m"])
# best.plan reads as the plan of the summary
cmds = [l.split() for l in open(f"{tmp}/a/best.plan") if l.strip() and not l.startswith("#")]
assert [float(c[1]) for c in cmds[0::2]] == [m["turn_deg"] for m in a["best_plan"]]
assert [float(c[1]) for c in cmds[1::2]] == [m["advance_cm"] for m in a["best_plan"]]
PY
grep -q "^run directory: $tmp/a$" "$tmp/a.out"
grep -q "^best distance: " "$tmp/a.out"
# default run directory and a drawn seed that is printed and recorded
(cd "$tmp" && "$bin" --world maze2.world --robust 0 --generations 1 --jobs 2 > d.out 2> d.err)
seed=$(sed -n 's/^microga: seed \([0-9]*\)$/\1/p' "$tmp/d.err")
[ -n "$seed" ]
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['seed']==int(sys.argv[2])" \
  "$tmp/runs/maze2-$seed-gen1-robust0/summary.json" "$seed"
# nothing left in the scratch area
[ -z "$(ls -A "$tmp" | grep -v -E '^(a|b|c|runs|[abd][.](out|err))$' || true)" ]
echo "determinism: ok"
