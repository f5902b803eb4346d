#!/usr/bin/env bash
# Runs test_oom (out of memory in the readers) with a checkpoint a real run
# left: under `ulimit -f 100` the run's best.log (360 kB) cannot be
# written, so it stops with exit 1 after its last checkpoint, which stays.
set -euo pipefail
bin=$1
src=$2
test_oom=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rc=0
(ulimit -f 100 && exec "$bin" --world "$src/worlds/maze2.world" --robust 0 --generations 2 \
  --seed 4 --quiet --out "$tmp/run") >/dev/null 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] && [ -s "$tmp/run/checkpoint" ] || {
  echo "FAIL: no checkpoint left (status $rc: $(cat "$tmp/err"))"
  exit 1
}
# full stacks, so that lsan.supp's entry for libxml2's own leak on a failed
# allocation matches (the fast unwinder stops inside libxml2)
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:fast_unwind_on_malloc=0"
"$test_oom" "$tmp/run/checkpoint"
