#!/usr/bin/env bash
# Without OSMesa (MICROGA_OSMESA_LIBRARY names a library that does not
# exist), every command that draws a picture fails with status 1 and a
# message naming OSMesa, leaving no PNG; an optimiser run without --png
# never loads it and succeeds.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export MICROGA_WORLD_PATH="$src/worlds" MICROGA_OSMESA_LIBRARY=libmicroga-no-such-osmesa.so.0
cd "$tmp"

expect1() { # png-that-must-not-exist command...
  local png=$1 got=0; shift
  "$@" >out.txt 2>err.txt || got=$?
  [[ $got == 1 ]] || fail "$* exited $got, not 1: $(cat err.txt)"
  grep -q "OSMesa" err.txt || fail "$*: message '$(cat err.txt)' does not name OSMesa"
  grep -q "libmicroga-no-such-osmesa.so.0" err.txt || fail "$*: message does not name the library"
  [[ ! -e $png ]] || fail "$* left $png"
  ! ls -A | grep -q '\.tmp\.' || fail "$* left a temporary file: $(ls -A)"
}
expect1 top.png "$bin" render --world maze2.world -o top.png
echo "advance 10" > one.plan
expect1 replay.png "$bin" replay --world maze2.world --plan one.plan --png replay.png
expect1 run/best.png "$bin" --world maze2.world --robust 0 --generations 1 --seed 3 --png --quiet --out run

"$bin" --world maze2.world --robust 0 --generations 1 --seed 3 --quiet --out plain > /dev/null ||
  fail "a run without --png needs OSMesa"
[[ -s plain/summary.json && ! -e plain/best.png ]] || fail "run without --png: $(ls plain)"
echo "render without OSMesa: all checks passed"
