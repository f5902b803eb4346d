#!/usr/bin/env bash
# The comparison harness in short mode: one world, one seed, 22 evaluations
# per baseline (two CMA-ES generations), one micro-GA generation. Checks the
# table and per-run CSVs, that each run's best fitness is what `microga eval`
# gives its best chromosome, that the budget holds, that a baseline run
# repeats exactly from its seed, that a resumed call reuses the finished
# runs, and that the CMA-ES gene encoding is the chromosome's (LSB first).
# Exits 77 (skipped) where Debian's python3-deap is missing.
set -euo pipefail
bin=$1
src=$2
py=${MICROGA_BASELINES_PYTHON:-/usr/bin/python3}  # Debian's, which sees python3-deap
if ! "$py" -c 'import deap, numpy' 2>/dev/null; then
  echo "SKIP: $py cannot import deap and numpy (install python3-deap)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
export TMPDIR=$tmp PYTHONDONTWRITEBYTECODE=1  # no __pycache__ in the source tree
bl="$src/bench/baselines"
budget=22

"$py" "$bl/compare.py" --microga "$bin" --worlds obstacle1 --seeds 0 --budget $budget \
  --microga-generations 1 --paper-generations 1 --runs "$tmp/runs" --csv "$tmp/out/compare.csv" > "$tmp/table.md"
# resuming runs nothing and tabulates the same runs
"$py" "$bl/compare.py" --microga "$bin" --worlds obstacle1 --seeds 0 --budget $budget \
  --microga-generations 1 --paper-generations 1 --runs "$tmp/runs" --csv "$tmp/out/again.csv" --table-only > "$tmp/again.md"
cmp "$tmp/table.md" "$tmp/again.md"
cmp "$tmp/out/compare.csv" "$tmp/out/again.csv"
# the same CMA-ES run outside the harness repeats it bit for bit
"$py" "$bl/deap_cmaes.py" --microga "$bin" --world obstacle1.world --seed 0 --budget $budget \
  --stop-at-goal --out "$tmp/cma-again" --quiet

for alg in paper deap-ga deap-cmaes; do
  "$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["best_chromosome"])' \
    "$tmp/runs/$alg/obstacle1-0/summary.json"
done > "$tmp/best.txt"
"$bin" eval --world obstacle1.world --jobs 1 < "$tmp/best.txt" > "$tmp/best.json"

# encoding: genes (0.5, 1, then 0) are turn ~0 deg, advance 50 cm, then
# turn -360, advance 0 five times; the chromosome must drive like that plan
"$py" - "$bl" > "$tmp/enc.txt" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import microga_eval
g = [0.5, 1.0] + [0.0] * 10
print(microga_eval.encode_genes(g))
turn = -360 + 8192 * 720 / 16383
print("; ".join([f"turn {turn!r}", "advance 50"] + ["turn -360", "advance 0"] * 5))
PY
head -1 "$tmp/enc.txt" | "$bin" eval --world obstacle1.world > "$tmp/enc.json"
tail -1 "$tmp/enc.txt" | "$bin" eval --world obstacle1.world --format plan >> "$tmp/enc.json"

"$py" - "$tmp" "$bl" $budget <<'PY'
import csv, json, math, os, sys
tmp, bl, budget = sys.argv[1], sys.argv[2], int(sys.argv[3])
sys.path.insert(0, bl)
import microga_eval, deap_cmaes

table = list(csv.DictReader(open(f"{tmp}/out/compare.csv")))
runs = list(csv.DictReader(open(f"{tmp}/out/compare-runs.csv")))
assert [t["algorithm"] for t in table] == ["paper", "microga", "deap-ga", "deap-cmaes"], table
assert all(t["world"] == "obstacle1" for t in table)
md = open(f"{tmp}/table.md").read().splitlines()
assert md[0].startswith("| algorithm | world | reached |") and len(md) == 2 + len(table), md
# one seed: "1/1" exactly when the run's best is within the tolerance
mg = table[1]
ms = json.load(open(f"{tmp}/runs/microga/obstacle1-0/summary.json"))
assert mg["reached"] == ("1/1" if ms["best_distance_m"] <= ms["goal_tolerance_m"] else "0/1"), (mg, ms)

best = [json.loads(l) for l in open(f"{tmp}/best.json")]
for k, alg in enumerate(["paper", "deap-ga", "deap-cmaes"]):
    d = f"{tmp}/runs/{alg}/obstacle1-0"
    s = json.load(open(f"{d}/summary.json"))
    row = next(r for r in runs if r["algorithm"] == alg)
    t = next(r for r in table if r["algorithm"] == alg)
    # the reported best is exactly what microga eval says of the best chromosome
    assert best[k]["fitness"] == s["best_distance_m"], (alg, best[k], s["best_distance_m"])
    assert float(row["best_distance_m"]) == s["best_distance_m"]
    assert float(t["min_best_distance_m"]) == s["best_distance_m"]
    assert t["reached"] == ("1/1" if s["best_distance_m"] <= 0.2 else "0/1"), (alg, t["reached"])
    assert (row["reached_goal"] == "True") == (s["best_distance_m"] <= 0.2), row
    assert len(s["best_chromosome"]) == 144 and set(s["best_chromosome"]) <= {"0", "1"}
    conv = list(csv.DictReader(open(f"{d}/convergence.csv")))
    col = "best_distance_m"
    bests = [float(c[col]) for c in conv]
    assert all(b <= a for a, b in zip(bests, bests[1:])), bests  # best so far never rises
    assert bests[-1] == s["best_distance_m"]
    assert int(conv[-1]["evaluations"]) == s["evaluations"]
    if alg == "paper":
        assert s["evaluations"] == 15, s["evaluations"]       # 5 + 10 children
    else:
        assert s["budget"] == budget and s["stop_at_goal"] is True
        if s["reached_goal"]:
            assert 1 <= s["evaluations_to_goal"] <= s["evaluations"] <= budget
        else:
            assert s["evaluations"] == budget and s["evaluations_to_goal"] is None, s
        assert s["simulations"] <= s["evaluations"]
        assert s["best_eval"] == best[k], (s["best_eval"], best[k])

a = json.load(open(f"{tmp}/runs/deap-cmaes/obstacle1-0/summary.json"))
b = json.load(open(f"{tmp}/cma-again/summary.json"))
for key in ("best_chromosome", "best_distance_m", "evaluations", "simulations", "restarts"):
    assert a[key] == b[key], (key, a[key], b[key])
assert a["settings"]["bounds"] == "mirror" and a["settings"]["lambda0"] == 11

# mirrored bounds fold with period 2; encoding is LSB first per gene
for x, want in ((0.3, 0.3), (-0.3, 0.3), (1.7, 0.3), (2.3, 0.3), (-1.2, 0.8), (1.0, 1.0)):
    assert abs(deap_cmaes.mirror(x) - want) < 1e-12, (x, deap_cmaes.mirror(x))
assert microga_eval.encode_genes([0.0] * 12) == "0" * 144
assert microga_eval.encode_genes([1.0] * 12) == "1" * 144
assert microga_eval.encode_genes([1 / 16383] + [0.0] * 11) == "1" + "0" * 143
assert microga_eval.encode_genes([0.0, 1 / 1023] + [0.0] * 10) == "0" * 14 + "1" + "0" * 129
enc = [json.loads(l) for l in open(f"{tmp}/enc.json")]
assert enc[0]["final_x"] > 0.2 or enc[0]["collided"], enc[0]      # it drove forward
for key in ("final_x", "final_y", "distance_m", "fitness"):
    assert abs(enc[0][key] - enc[1][key]) < 1e-6, (key, enc)
print("baselines: ok")
PY
