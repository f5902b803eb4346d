#!/usr/bin/env bash
# The node-sumo program `microga export --format node-sumo` writes: it must
# pass `node --check`, and run against the stand-in node-sumo module in
# tests/data/export/node-stub/ it must drive each command for its calibrated
# time (left for + turns, right for - turns, forward for advances), stop and
# settle after each, and exit 0. Without node the test is skipped (exit 77,
# CTest's SKIP_RETURN_CODE) with a message, never passed silently.
# usage: export_node.sh MICROGA SOURCE_DIR
set -euo pipefail
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node is not installed, so the node-sumo export cannot be checked" >&2
  exit 77
fi
source "$2/tests/export_setup.sh"

run_plan() { # plan-file export-args...
  local plan=$1
  shift
  "$microga" export --plan "$plan" --format node-sumo "$@" -o plan.js
  node --check plan.js
  NODE_PATH="$data/node-stub" node plan.js >calls.txt
}

check() { # plan-file cm/s deg/s advance-percent turn-percent settle-s accel-cm/s2 accel-deg/s2
  "$py" - "$@" calls.txt <<'EOF'
import sys
from export_calls import Calls, hold, read_plan
plan_path = sys.argv[1]
cm_s, deg_s = float(sys.argv[2]), float(sys.argv[3])
adv_pct, turn_pct, settle_ms = int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]) * 1000
acc, yaw_acc = float(sys.argv[7]), float(sys.argv[8])
plan = read_plan(plan_path)
c = Calls(sys.argv[9])
assert c.calls[:4] == [['createClient'], ['wait', '10000'], ['connect'], ['cancel']], c.calls[:4]
c.i = 4
take = c.take
for kind, value in plan:
    if value == 0:
        continue
    if kind == 'turn':
        assert take('left' if value > 0 else 'right') == [turn_pct]
        (ms,) = take('wait')
        assert abs(ms - hold(abs(value), deg_s, yaw_acc) * 1000) < 1e-6, (ms, value)
    else:
        assert take('forward') == [adv_pct]
        (ms,) = take('wait')
        assert abs(ms - hold(value, cm_s, acc) * 1000) < 1e-6, (ms, value)
    take('stop')
    assert take('wait') == [settle_ms]
assert c.rest() == [['stop'], ['wait', '%g' % settle_ms], ['exit', '0']], c.rest()
EOF
}

ramps="150 1718.8733853924698" # the default calibration's, the model's
run_plan "$data/sample.plan"
check "$data/sample.plan" 180.5 200 50 50 0.6 $ramps
run_plan "$data/sample.plan" --calibration "$data/measured.cal" --turn-percent 80
check "$data/sample.plan" 150 330 60 80 0.25 0 0
"$microga" export --chromosome "$data/sample.chromosome" --format text -o chrom.plan
run_plan chrom.plan
check chrom.plan 180.5 200 50 50 0.6 $ramps
echo "export_node: all checks passed"
