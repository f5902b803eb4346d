#!/usr/bin/env bash
# SIGTERM during a run: the pool stops and reaps its children, the run exits
# with status 1 and "interrupted by signal 15", and nothing is left in the
# scratch area; no summary.json is written for the unfinished run.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/scratch"
TMPDIR=$tmp/scratch "$bin" --world maze2.world --seed 5 --generations 100000 --jobs 2 --quiet \
  --out "$tmp/run" 2> "$tmp/err" &
pid=$!
# wait until the pool exists and simulations are under way
for _ in $(seq 600); do
  [ -n "$(ls -A "$tmp/scratch")" ] && break
  sleep 0.1
done
[ -n "$(ls -A "$tmp/scratch")" ] || { echo "the run never started"; kill -KILL $pid; exit 1; }
sleep 0.5
kill -TERM $pid
set +e
wait $pid
rc=$?
set -e
[ $rc -eq 1 ] || { echo "status $rc, want 1: $(cat "$tmp/err")"; exit 1; }
grep -q "interrupted by signal 15" "$tmp/err"
[ -z "$(ls -A "$tmp/scratch")" ] || { echo "scratch left: $(ls -AR "$tmp/scratch")"; exit 1; }
[ ! -e "$tmp/run/summary.json" ]
echo "interrupt: ok"
