#!/usr/bin/env bash
# The ARSDK3 program `microga export --format arsdk` writes, linked against
# the stand-in library in tests/arsdk_stub/ and run: it must connect, send
# every turn as cap offsets of at most a quarter turn that add up to the
# plan's angle, hold every advance for distance / calibrated speed, stop
# after each command and settle, then stop and delete the controller.
# usage: export_arsdk.sh MICROGA SOURCE_DIR
set -euo pipefail
source "$2/tests/export_setup.sh"

run_plan() { # plan-file calibration-args...
  local plan=$1
  shift
  "$microga" export --plan "$plan" --format arsdk "$@" -o plan.c
  "${CC:-cc}" -std=c11 -Wall -Wextra -Werror -I "$src/tests/arsdk_stub" -o plan plan.c \
    "$src/tests/arsdk_stub/arsdk_stub.c"
  ./plan >calls.txt
}

check() { # plan-file advance-cm/s turn-deg/s advance-percent settle-s accel-cm/s2 accel-deg/s2
  "$py" - "$@" calls.txt <<'EOF'
import math, sys
from export_calls import Calls, hold, read_plan
plan_path, cm_s, deg_s, percent, settle, acc, yaw_acc = sys.argv[1:8]
cm_s, deg_s, percent, settle = float(cm_s), float(deg_s), int(percent), float(settle)
acc, yaw_acc = float(acc), float(yaw_acc)
plan = read_plan(plan_path)
c = Calls(sys.argv[8])
calls = c.calls
head = [call[0] for call in calls[:6]]
assert head == ['discovery_new', 'init_wifi', 'controller_new', 'discovery_delete',
                'add_callback', 'start'], head
assert calls[1][1:] == ['2306', 'JS', '192.168.2.1', '44444'], calls[1]
c.i = calls.index(['running']) + 1
take = c.take
for kind, value in plan:
    if kind == 'turn':
        want = math.radians(value)
        turn_s = hold(abs(value), deg_s, yaw_acc)
        done = 0.0
        while abs(want - done) > 1e-6:
            (piece,) = take('cap')
            assert abs(piece) <= math.pi / 2 + 1e-6 and piece * want > 0, piece
            (wait,) = take('sleep')
            assert abs(wait - (turn_s * abs(piece / want) + settle)) < 1e-6, (wait, piece)
            done += piece
    elif value > 0:
        assert take('pcmd') == [1, percent, 0]
        (wait,) = take('sleep')
        assert abs(wait - hold(value, cm_s, acc)) < 1e-6, (wait, value)
        assert take('pcmd') == [0, 0, 0]
        assert take('sleep') == [settle] or settle == 0
assert [call[0] for call in c.rest()] == ['pcmd', 'stop', 'controller_delete'], c.rest()
assert c.rest()[0][1:] == ['0', '0', '0']
EOF
}

# the default calibration: 180.5 cm/s and 200 deg/s at 50 %, settle 0.6 s,
# the model's ramps
ramps="150 1718.8733853924698"
run_plan "$data/sample.plan"
check "$data/sample.plan" 180.5 200 50 0.6 $ramps
# -200 deg goes as -90, -90, -20
[[ $(grep -c '^cap ' calls.txt) -eq 4 ]] || { echo "FAIL: expected 4 cap offsets"; exit 1; }

# a measured calibration, and an overridden percent: 80 % = 210 cm/s
run_plan "$data/sample.plan" --calibration "$data/measured.cal" --advance-percent 80
check "$data/sample.plan" 210 210 80 0.25 0 0

# a decoded chromosome, every turn and advance of it
"$microga" export --chromosome "$data/sample.chromosome" --format text -o chrom.plan
run_plan chrom.plan
check chrom.plan 180.5 200 50 0.6 $ramps
# Ctrl-C during the second advance: the robot stops at once, nothing more is
# sent but the stop, and the program disconnects and fails
rc=0
STUB_INTERRUPT_AT=2 ./plan >calls.txt 2>err.txt || rc=$?
[[ $rc -eq 1 ]] || { echo "FAIL: an interrupted plan exited $rc, expected 1"; exit 1; }
grep -q 'interrupted: stopping' err.txt || { echo "FAIL: no interruption message"; exit 1; }
"$py" - calls.txt <<'EOF'
import sys
calls = [l.split() for l in open(sys.argv[1])]
i = calls.index(['raise', 'SIGINT'])
rest = [c[0] for c in calls[i + 1:]]
assert rest == ['sleep', 'pcmd', 'pcmd', 'stop', 'controller_delete'], calls[i + 1:]
assert calls[i + 2][1:] == ['0', '0', '0'] and calls[i + 3][1:] == ['0', '0', '0']
assert sum(1 for c in calls if c[:2] == ['pcmd', '1']) == 2
EOF
echo "export_arsdk: all checks passed"
