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
expect 2 eval --world ''
expect 2 eval --world=maze2.world --world maze2.world
expect 2 eval --world maze2.world --jobs=1 --jobs 2
expect 2 eval --world maze2.world --bogus
expect 2 eval --world maze2.world extra
expect 2 world --world ''
expect 2 world --world=maze2.world --world=maze2.world
expect 2 world --world maze2.world extra
expect 2 render --world maze2.world -o ''
expect 2 export --plan p.plan --format text -o ''
expect 2 export --plan p.plan --plan p.plan --format text
expect 2 replay --world maze2.world --plan ''
# --help and --version take nothing after them
expect 2 --version --bogus
expect 2 --help extra
expect 2 -h extra
expect 3 --world "$tmp/no-such.world" --seed 1
expect 3 eval --world "$tmp/no-such.world"
[ ! -e "$tmp/run" ] || { echo "FAIL: a usage error left a run directory"; fail=1; }
# every subcommand's --help: its usage on stdout, nothing on stderr, exit 0
for cmd in eval world replay render export; do
  "$bin" $cmd --help > "$tmp/out" 2> "$tmp/err" < /dev/null
  rc=$?
  if [ $rc -ne 0 ] || ! grep -q "^usage: microga $cmd" "$tmp/out" || [ -s "$tmp/err" ]; then
    echo "FAIL: microga $cmd --help -> $rc: $(cat "$tmp/out" "$tmp/err")"; fail=1
  fi
done
# a value given as --opt=value is the same as --opt value
eq=$(echo 'turn 30; advance 20' | "$bin" eval --world=maze2.world --format=plan --jobs=1)
sp=$(echo 'turn 30; advance 20' | "$bin" eval --world maze2.world --format plan --jobs 1)
case $eq in '{"fitness":'*) ;; *) echo "FAIL: eval --opt=value: $eq"; fail=1 ;; esac
[ "$eq" = "$sp" ] || { echo "FAIL: eval --opt=value differs: $eq vs $sp"; fail=1; }
"$bin" --version > "$tmp/out" 2>&1 && grep -q '^microga ' "$tmp/out" ||
  { echo "FAIL: --version"; fail=1; }
# the largest seed is accepted
"$bin" "${w[@]}" --seed 18446744073709551615 --generations 1 --robust 0 --quiet > /dev/null || fail=1
grep -q '"seed": 18446744073709551615,' "$tmp/run/summary.json" || fail=1
[ $fail -eq 0 ] && echo "usage: ok"
exit $fail
