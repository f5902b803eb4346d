#!/usr/bin/env bash
# Two runs into one --out: the second is refused at once with exit 1 and
# "DIR is in use by process N" (N the first run's pid) and the first run's
# files are its own; a run killed with SIGKILL leaves a lock file that does
# not block the next run, which then finishes normally.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'kill -9 "${first:-}" 2>/dev/null || true; rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" --world obstacle1.world --seed 3 --algorithm paper --jobs 1 --out runs/x --quiet >a.out 2>a.err &
first=$!
for _ in $(seq 600); do [ -e runs/x/.lock ] && break; sleep 0.1; done
[ -e runs/x/.lock ] || fail "the first run made no lock file"
rc=0
"$bin" --world obstacle1.world --seed 4 --algorithm paper --generations 1 --out runs/x --quiet \
  >b.out 2>b.err || rc=$?
[ "$rc" -eq 1 ] || fail "second run: exit $rc, expected 1: $(cat b.err)"
grep -qxF "microga: runs/x is in use by process $first" b.err || fail "second run said: $(cat b.err)"
kill -0 "$first" || fail "the first run did not survive the second"

# SIGKILL: the lock file stays, its lock does not
kill -9 "$first"
wait "$first" || true
first=
[ -e runs/x/.lock ] || fail "the lock file went with the killed run"
"$bin" --world obstacle1.world --seed 5 --algorithm paper --generations 2 --out runs/x --quiet >c.out 2>c.err ||
  fail "after a killed run: $(cat c.err)"
python3 -c "
import json, sys
s = json.load(open('runs/x/summary.json'))
assert s['seed'] == 5 and s['generations'] == 2, s
"
echo "run lock: ok"
