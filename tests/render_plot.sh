#!/usr/bin/env bash
# scripts/plot-convergence on the fixture runs under tests/data/render/:
# a real PNG (signature, size), awkward run names, and clear failures that
# leave no output behind. Exits 77 (skipped) without gnuplot.
set -euo pipefail
src=$2
plot="$src/scripts/plot-convergence"
data="$src/tests/data/render"
if ! command -v gnuplot >/dev/null 2>&1; then
  echo "SKIP: gnuplot is not installed"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

is_png() { # file min_bytes
  [[ -f "$1" ]] || fail "$1 missing"
  [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] || fail "$1 is not a PNG"
  local n; n=$(stat -c %s "$1")
  (( n > $2 )) || fail "$1 is only $n bytes"
}

# two runs overlaid, one with a summary.json (0.2 m) and one without (default)
bash "$plot" "$data/run-a" "$data/run-b/" -o "$tmp/conv.png"
is_png "$tmp/conv.png" 10000
[[ $(ls -A "$tmp") == conv.png ]] || fail "temporary files left: $(ls -A "$tmp")"

# a run name with a quote and a space, a custom size and title
mkdir "$tmp/it's a run"
cp "$data/run-a/convergence.csv" "$tmp/it's a run/"
printf '{"goal_tolerance_m": 0.35000000000000003}\n' >"$tmp/it's a run/summary.json"
bash "$plot" "$tmp/it's a run" -o "$tmp/quoted.png" --size 400x300 --title "maze2, seed 1"
is_png "$tmp/quoted.png" 3000
[[ "$(head -c 24 "$tmp/quoted.png" | tail -c 8 | od -An -tx1 | tr -d ' \n')" == 000001900000012c ]] ||
  fail "quoted.png is not 400x300"

# failures: status and no output
expect() { # status args...
  local want=$1; shift
  local got=0
  bash "$plot" "$@" >"$tmp/out.txt" 2>"$tmp/err.txt" || got=$?
  [[ $got == "$want" ]] || fail "plot-convergence $* exited $got, not $want: $(cat "$tmp/err.txt")"
  [[ -s "$tmp/err.txt" ]] || fail "plot-convergence $* gave no message"
}
mkdir "$tmp/empty-run" "$tmp/header-only"
echo "generation,cycle,best_distance_m,mean_distance_m,evaluations,elapsed_s" >"$tmp/header-only/convergence.csv"
expect 3 "$tmp/empty-run" -o "$tmp/bad.png"
grep -q "empty-run/convergence.csv: no such file" "$tmp/err.txt" || fail "message: $(cat "$tmp/err.txt")"
expect 3 "$data/run-a" "$tmp/header-only" -o "$tmp/bad.png"
grep -q "header-only/convergence.csv:1:" "$tmp/err.txt" || fail "message: $(cat "$tmp/err.txt")"
mkdir "$tmp/bad-summary"
cp "$data/run-a/convergence.csv" "$tmp/bad-summary/"
printf '{"goal_tolerance_m": 1e}\n' >"$tmp/bad-summary/summary.json"
expect 3 "$tmp/bad-summary" -o "$tmp/bad.png"
grep -q "bad-summary/summary.json" "$tmp/err.txt" || fail "message: $(cat "$tmp/err.txt")"
expect 2 "$data/run-a"
expect 2 -o "$tmp/bad.png"
expect 2 "$data/run-a" -o "$tmp/bad.png" --size 800
expect 1 "$data/run-a" -o "$tmp/no-such-dir/bad.png"
[[ ! -e "$tmp/bad.png" ]] || fail "a failed plot left bad.png"
echo "plot-convergence: all checks passed"
