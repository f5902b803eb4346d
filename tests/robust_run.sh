#!/usr/bin/env bash
# --robust K: a robust run is a pure function of (seed, world, options):
# the same best chromosome, plan, convergence and summary for --jobs 1 and
# --jobs 2 (timing and the step split aside); its summary reports the robust
# K and a validation of the best plan on 200 samples of the validate stream
# (a rate with its Wilson interval); --robust needs --algorithm microga.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cd "$tmp"
cp "$2/worlds/obstacle1.world" w.world
args=(--world w.world --seed 3 --robust 6 --generations 20 --moves 3 --quiet)
"$bin" "${args[@]}" --jobs 1 --out a > /dev/null
"$bin" "${args[@]}" --jobs 2 --out b > /dev/null
for f in best.chromosome best.plan best.log; do cmp "a/$f" "b/$f"; done
cmp <(cut -d, -f1-5 a/convergence.csv) <(cut -d, -f1-5 b/convergence.csv)
python3 - a/summary.json b/summary.json <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for k in ("wall_seconds", "jobs", "simulated_steps", "reused_steps"):
    a.pop(k), b.pop(k)
assert a == b, (a, b)
assert a["robust"] == 6 and a["spread_samples"] == 200, a
lo, hi = a["spread_wilson"]
assert 0 <= lo <= a["spread_success_rate"] <= hi <= 1, a
# every robust candidate costs more than its nominal simulation
assert a["simulations"] > a["evaluations"], a
PY
# the stop rule: on an empty floor with the goal 40 cm ahead the first
# generation's best passes all 8 scored samples and the sequential test
# accepts it on its first 82 fresh ones (the fewest that can), so the run
# stops there (without the rule it would run its 100 generations), the same
# for --jobs 1 and 2; the summary gives the test's exact error rates
cp "$2/worlds/empty.world" e.world
stop=(--world e.world --goal 0.4,0 --seed 3 --robust 8 --moves 1 --generations 100 --spread-samples 20)
"$bin" "${stop[@]}" --jobs 1 --out s1 > s1.out 2> s1.err
# off a terminal, plain progress lines name each phase in order, with the
# simulations against the budget and the time left
phases=$(sed -n 's/^\([a-z ]*\): .*/\1/p' s1.err | uniq | tr '\n' ,)
[ "$phases" = "route,search,confirming a plan,validating," ] || fail "progress phases: $(cat s1.err)"
grep -q '^search: generation 1/100, [0-9]* of 200 simulations, .*, about [0-9]* s left$' s1.err ||
  fail "progress line: $(cat s1.err)"
"$bin" "${stop[@]}" --jobs 2 --out s2 --quiet > /dev/null
grep -q "optimised under the spread: 8 of 8 scored samples reach the goal; the stop rule's test on fresh samples: accepted after 82 (0 failed)" s1.out ||
  fail "no confirmed stop: $(cat s1.out)"
cmp s1/best.plan s2/best.plan
python3 - s1/summary.json s2/summary.json <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["generations"] == 1 and a["evaluations"] == 15, a
assert a["simulations"] == b["simulations"], (a, b)
assert a["reached_goal"] and a["spread_success_rate"] >= 0.95, a
r = a["stop_rule"]
assert r["end"] == "accepted" and r["test"] == "accepted", r
assert r["fresh_samples"] == 82 and r["fresh_failures"] == 0, r
assert abs(r["alpha"] - 0.0500) < 5e-5 and abs(r["beta"] - 0.1217) < 5e-5, r
assert r["p0"] == 0.95 and r["p1"] == 0.985 and r["budget_simulations"] == 200, r
PY
# a --robust run decodes turns the short way round, where the lowest turn
# gene is exactly 0 deg (no spread) and not the plain codec's -360 deg;
# export and replay --short-turns decode a chromosome as the run did
straight=000000000000001111111111 # turn gene 0, then an advance of 50 cm
"$bin" export --chromosome "$straight" --short-turns --format text -o short.plan
grep -qx 'turn 0' short.plan && grep -qx 'advance 50' short.plan || fail "--short-turns: $(cat short.plan)"
"$bin" export --chromosome "$straight" --format text -o plain.plan
grep -qx 'turn -360' plain.plan || fail "plain codec: $(cat plain.plan)"
"$bin" replay --world e.world --chromosome "$straight" --short-turns --json > r1.json
"$bin" replay --world e.world --plan short.plan --json > r2.json
cmp r1.json r2.json
rc=0
"$bin" replay --world e.world --plan short.plan --short-turns 2> err || rc=$?
[ $rc -eq 2 ] && grep -q "short-turns needs --chromosome" err || fail "--short-turns with --plan: status $rc"
# --robust 16 is the improved micro-GA's default, --robust 0 its nominal
# search; the paper's algorithm stays nominal
"$bin" --world w.world --seed 3 --generations 2 --moves 3 --quiet --out d > /dev/null
"$bin" --world w.world --algorithm paper --seed 3 --generations 2 --moves 3 --quiet --out dp > /dev/null
python3 -c "import json; s = json.load(open('d/summary.json')); p = json.load(open('dp/summary.json')); assert s['robust'] == 16 and s['spread_samples'] == 200 and p['robust'] == 0, (s, p)"
# a nominal run validates nothing unless asked, and then on the same stream
"$bin" --world w.world --seed 3 --generations 5 --moves 3 --robust 0 --quiet --out n > /dev/null
python3 -c "import json; s = json.load(open('n/summary.json')); assert s['robust'] == 0 and s['spread_success_rate'] is None and s['stop_rule'] is None, s"
"$bin" --world w.world --seed 3 --generations 5 --moves 3 --robust 0 --quiet --out v --spread-samples 20 > /dev/null
python3 -c "import json; s = json.load(open('v/summary.json')); assert s['spread_samples'] == 20 and 0 <= s['spread_success_rate'] <= 1, s"
rc=0
"$bin" --world w.world --algorithm paper --robust 4 --out p 2> err || rc=$?
[ $rc -eq 2 ] && grep -q "needs --algorithm microga" err || fail "--robust with paper: status $rc"
rc=0
"$bin" --world w.world --robust 999 --out p 2> err || rc=$?
[ $rc -eq 2 ] || fail "--robust 999: status $rc"
echo "robust run: ok"
