#!/usr/bin/env bash
# microga replay --spread end to end: reproducible by seed (and for any
# --jobs), a plan that grazes obstacle1's wall end scores low and one that
# keeps clear scores high, the calibration's spread lines are what it uses
# (and are checked with file:line), bad arguments exit 2, and --png draws
# every sample.
# usage: replay_spread.sh MICROGA_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mg-spread-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect STATUS PATTERN -- command...: exit status and a stderr pattern
expect() {
  local want=$1 pattern=$2
  shift 3
  local rc=0
  "$@" >out.txt 2>err.txt || rc=$?
  [[ $rc == "$want" ]] || fail "$* exited $rc, expected $want: $(cat err.txt)"
  grep -q -- "$pattern" err.txt || fail "$*: stderr lacks '$pattern': $(cat err.txt)"
  [[ $want == 0 || ! -s out.txt ]] || fail "$*: failed but wrote to stdout"
}

# around obstacle1's wall end (x 0.5, y up to 0.375) by way of (0.5, y_pass),
# then to the goal (2, 0); the robot's radius is 0.106 m
around() {
  python3 - "$1" <<'PY'
import math, sys
y = float(sys.argv[1])
h1, d1 = math.atan2(y, 0.5), math.hypot(0.5, y)
h2, d2 = math.atan2(-y, 1.5), math.hypot(1.5, y)
print("turn %.17g\nadvance %.17g\nturn %.17g\nadvance %.17g"
      % (math.degrees(h1), d1 * 100, math.degrees(h2 - h1), d2 * 100))
PY
}
around 0.493 >graze.plan # passes the wall end by about 1 cm
around 0.75 >clear.plan
w=(--world "$src/worlds/obstacle1.world")
cal=$src/worlds/calibration/tuktuk-default.cal

key() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }

# reproducible by seed, the same for any --jobs, different for another seed
"$bin" replay "${w[@]}" --plan clear.plan --spread 24 --spread-seed 5 --jobs 2 --json >a.json
"$bin" replay "${w[@]}" --plan clear.plan --spread 24 --spread-seed 5 --jobs 1 --json >b.json
cmp a.json b.json || fail "--spread-seed 5 gave different output for --jobs 2 and 1"
"$bin" replay "${w[@]}" --plan graze.plan --spread 24 --spread-seed 5 >h1.txt
"$bin" replay "${w[@]}" --plan graze.plan --spread=24 --spread-seed=5 >h2.txt
cmp h1.txt h2.txt || fail "the summary differs between two identical runs"
"$bin" replay "${w[@]}" --plan graze.plan --spread 24 --spread-seed 6 >h3.txt
cmp -s h1.txt h3.txt && fail "--spread-seed 6 printed the same as seed 5"
grep -q '^spread 24 executions (seed 5): success ' h1.txt || fail "no success line: $(cat h1.txt)"
for k in spread_samples spread_successes spread_success_rate spread_wilson_lo spread_wilson_hi \
         spread_collisions spread_distance_q50_m spread_distance_q90_m; do
  key a.json "$k" >/dev/null || fail "--json lacks $k: $(cat a.json)"
done
[[ $(key a.json spread_samples) == 24 ]] || fail "spread_samples: $(cat a.json)"
# the nominal keys are still there and unchanged by --spread
"$bin" replay "${w[@]}" --plan clear.plan --json >nominal.json
python3 - a.json nominal.json <<'PY' || fail "--spread changed the nominal keys"
import json, sys
a, n = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
sys.exit(any(a[k] != v for k, v in n.items()))
PY

# the graze scores low with many collisions, the clear route high with none
"$bin" replay "${w[@]}" --plan graze.plan --spread 40 --spread-seed 1 --json >graze.json
"$bin" replay "${w[@]}" --plan clear.plan --spread 40 --spread-seed 1 --json >clear.json
python3 - graze.json clear.json <<'PY' || fail "graze $(cat graze.json) clear $(cat clear.json)"
import json, sys
g, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print("graze %d/40 (%d collisions), clear %d/40 (%d collisions)" % (
    g["spread_successes"], g["spread_collisions"], c["spread_successes"], c["spread_collisions"]))
assert g["spread_success_rate"] <= 0.75 and g["spread_collisions"] >= 10
assert c["spread_success_rate"] >= 0.95 and c["spread_collisions"] == 0
assert c["spread_wilson_lo"] < c["spread_success_rate"] <= c["spread_wilson_hi"]
assert g["spread_successes"] == round(g["spread_success_rate"] * 40)
assert g["spread_distance_q50_m"] <= g["spread_distance_q90_m"]
PY

# the calibration's spread is the one used: no spread at all, every sample is nominal
grep -v '^spread' "$cal" >zero.cal
printf 'spread turn 0 0\nspread advance 0 0\n' >>zero.cal
"$bin" replay "${w[@]}" --plan graze.plan --spread 10 --calibration zero.cal --json >zero.json
[[ $(key zero.json spread_successes) == 10 && $(key zero.json spread_collisions) == 0 ]] ||
  fail "a zero spread did not repeat the nominal execution: $(cat zero.json)"
# a spread twice as wide (the default written out twice as large) fails more often
grep -v '^spread' "$cal" >wide.cal
printf 'spread turn 4 0.024\nspread advance 4 0.1\n' >>wide.cal
"$bin" replay "${w[@]}" --plan clear.plan --spread 40 --spread-seed 1 --calibration wide.cal --json >wide.json
python3 -c "import json,sys; sys.exit(not json.load(open('wide.json'))['spread_successes'] < json.load(open('clear.json'))['spread_successes'])" ||
  fail "a wider spread did not lower the success: $(cat wide.json)"

# the spread lines' errors name the file and line
grep -v '^spread' "$cal" >base.cal
n=$(($(wc -l <base.cal) + 1))
bad() { { cat base.cal; printf '%s\n' "$@"; } >bad.cal; }
run_bad=("$bin" replay "${w[@]}" --plan clear.plan --spread 5 --calibration bad.cal)
bad 'spread turn 2 -0.1'
expect 3 "bad.cal:$n: spread turn 2 -0.1: the absolute term" -- "${run_bad[@]}"
bad 'spread advance 2 1.5'
expect 3 "bad.cal:$n: spread advance" -- "${run_bad[@]}"
bad 'spread advance x 0.05'
expect 3 "bad.cal:$n: spread: 'x' is not a finite number" -- "${run_bad[@]}"
bad 'spread sideways 1 0'
expect 3 "bad.cal:$n: spread takes" -- "${run_bad[@]}"
bad 'spread turn 1'
expect 3 "bad.cal:$n: spread takes" -- "${run_bad[@]}"
bad 'spread turn 1 0' 'spread advance 1 0' 'spread turn 2 0'
expect 3 "bad.cal:$((n + 2)): spread turn is set twice (first on line $n)" -- "${run_bad[@]}"
expect 3 "missing.cal" -- "$bin" replay "${w[@]}" --plan clear.plan --spread 5 --calibration missing.cal

# usage errors
for n in 0 -1 abc 100001 1.5 ''; do
  expect 2 "" -- "$bin" replay "${w[@]}" --plan clear.plan --spread "$n"
done
expect 2 "needs --spread" -- "$bin" replay "${w[@]}" --plan clear.plan --spread-seed 3
expect 2 "needs --spread" -- "$bin" replay "${w[@]}" --plan clear.plan --jobs 2
expect 2 "needs --spread" -- "$bin" replay "${w[@]}" --plan clear.plan --calibration "$cal"
expect 2 "given twice" -- "$bin" replay "${w[@]}" --plan clear.plan --spread 3 --spread 4
expect 2 "" -- "$bin" replay "${w[@]}" --plan clear.plan --spread 3 --spread-seed -1
expect 2 "" -- "$bin" replay "${w[@]}" --plan clear.plan --spread 3 --jobs 0

# an interrupt ends the executions with 128 + signal, nothing on stdout and
# no scratch file left (--png takes at most 500: replay_spread_stop.sh)
mkdir intr
rc=0
TMPDIR=$tmp/intr "$bin" replay "${w[@]}" --plan clear.plan --spread 100000 --jobs 2 \
  >intr.out 2>intr.err &
pid=$!
sleep 2
kill -INT "$pid"
wait "$pid" || rc=$?
[[ $rc == 130 ]] || fail "interrupted replay --spread exited $rc: $(cat intr.err)"
[[ ! -s intr.out && ! -e i.png && -z $(ls intr) ]] || fail "an interrupt left output: $(ls intr)"

# --png: every sample is drawn (the picture differs from the nominal one),
# the temporary logs are gone, and the same seed draws the same picture
if "$bin" replay "${w[@]}" --plan graze.plan --png nominal.png >/dev/null 2>png_err.txt; then
  mkdir scratch
  TMPDIR=$tmp/scratch "$bin" replay "${w[@]}" --plan graze.plan --spread 12 --png s1.png >/dev/null
  [[ -z $(ls scratch) ]] || fail "--spread --png left $(ls scratch)"
  "$bin" replay "${w[@]}" --plan graze.plan --spread 12 --png s2.png --log g.log >/dev/null
  cmp s1.png s2.png || fail "the spread picture differs between two runs"
  cmp -s s1.png nominal.png && fail "the spread picture is the nominal one"
  [[ $(head -c 8 s1.png | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "s1.png is no PNG"
  [[ -s g.log ]] || fail "--log with --spread --png wrote no log"
else
  grep -q "OSMesa" png_err.txt || fail "replay --png failed: $(cat png_err.txt)"
  echo "no OSMesa: picture checks skipped"
fi
echo "replay --spread: all checks passed"
