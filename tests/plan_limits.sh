#!/usr/bin/env bash
# The plan reader bounds a whole plan: 10,000 cm of advances and 36,000
# degrees of turning in all. 200 x "advance 100000" in one eval line once
# ran for hours (the time limit grows with the plan); it is now a per-line
# error at once and eval goes on with the next line. Plans at the limits
# read; one command more is refused at its line. A subnormal value is a
# value, not "not a finite number".
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }

{ for i in $(seq 200); do printf 'advance 100000; '; done; echo; echo 'turn 10'; } >lines
rc=0
timeout 60 "$bin" eval --world empty.world --format plan <lines >out || rc=$?
[ "$rc" -eq 0 ] || fail "eval: exit $rc"
python3 - out <<'PY'
import json, sys
r = [json.loads(l) for l in open(sys.argv[1])]
assert len(r) == 2, r
assert r[0] == {"error": "stdin:1: the plan advances 100000 cm in all, more than the limit of 10000 cm"}, r[0]
assert "fitness" in r[1], r[1]
PY

# at the limits: 200 x 50 cm and 100 x 360 degrees read back
for i in $(seq 100); do printf 'advance 50\nturn 360\nadvance 50\n'; done >limit.plan
"$bin" export --plan limit.plan --format text -o back.plan || fail "a plan at the limits was refused"
[ "$(grep -c '^advance 50$' back.plan)" -eq 200 ] || fail "limit.plan did not read back"
# one command more: refused at its line, exit 3
expect() {
  local want=$1 rc=0
  shift
  "$bin" export --plan "$@" --format text >/dev/null 2>err || rc=$?
  [ "$rc" -eq 3 ] && grep -qF "$want" err || fail "$*: exit $rc: $(cat err)"
}
{ cat limit.plan; echo 'advance 0.5'; } >far.plan
expect "far.plan:301: the plan advances 10000.5 cm in all, more than the limit of 10000 cm" far.plan
{ cat limit.plan; echo 'turn -1'; } >spin.plan
expect "spin.plan:301: the plan turns 36001 degrees in all, more than the limit of 36000 degrees" spin.plan

printf 'turn 10\nadvance 1e-310\n' >tiny.plan
"$bin" export --plan tiny.plan --format text | grep -qx 'advance 9.9999999999999694e-311' ||
  fail "a subnormal advance was refused or changed"
echo "plan limits: ok"
