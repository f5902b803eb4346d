#!/usr/bin/env bash
# Bad command lines exit 2 with one clear message; a missing world exits 3.
set -uo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() { # status, then the arguments
  local want=$1; shift
  "$bin" "$@" > "$tmp/out" 2> "$tmp/err" < /dev/null
  local rc=$?
  if [ $rc -ne "$want" ] || [ ! -s "$tmp/err" ] || [ -s "$tmp/out" ]; then
    echo "FAIL: microga $* -> $rc (want $want): $(cat "$tmp/err")"; fail=1
  fi
  if [ "$want" -eq 2 ] && [ "$(wc -l < "$tmp/err")" -ne 1 ]; then
    echo "FAIL: microga $*: not one line: $(cat "$tmp/err")"; fail=1
  fi
}
w=(--world maze2.world --out "$tmp/run")
expect 2 --bogus
expect 2 "${w[@]}" --bogus
expect 2 --seed 1
expect 2 "${w[@]}" --seed
expect 2 "${w[@]}" --seed -1
expect 2 "${w[@]}" --seed 18446744073709551616
expect 2 "${w[@]}" --jobs 0
expect 2 "${w[@]}" --jobs 257
expect 2 "${w[@]}" --generations 0
expect 2 "${w[@]}" --generations 99999999999999999999
expect 2 "${w[@]}" --cycle 0
expect 2 "${w[@]}" --moves 0
expect 2 "${w[@]}" --moves 100
expect 2 "${w[@]}" --goal 1
expect 2 "${w[@]}" --goal a,b
expect 2 "${w[@]}" --tolerance 0
expect 2 "${w[@]}" --tolerance nan
expect 2 "${w[@]}" --algorithm best
expect 2 "${w[@]}" --restart sometimes
expect 2 "${w[@]}" --export nonsense
expect 2 "${w[@]}" --out ""
expect 2 eval
expect 2 eval --world maze2.world --format xml
expect 2 eval --world maze2.world --jobs 0
expect 3 --world "$tmp/no-such.world" --seed 1
expect 3 eval --world "$tmp/no-such.world"
[ ! -e "$tmp/run" ] || { echo "FAIL: a usage error left a run directory"; fail=1; }
# the largest seed is accepted
"$bin" "${w[@]}" --seed 18446744073709551615 --generations 1 --quiet > /dev/null || fail=1
grep -q '"seed": 18446744073709551615,' "$tmp/run/summary.json" || fail=1
[ $fail -eq 0 ] && echo "usage: ok"
exit $fail
