#!/usr/bin/env bash
# The ROS 2 program `microga export --format ros2` writes: it must compile,
# and run against the stand-in rclpy in tests/data/export/rclpy-stub/ with
# a fake clock it must publish each command's twist on the topic for the
# command's time at the default speeds (the calibration's) or the ones
# given, a zero twist and the settle time after each, a zero twist at the
# end, and exit 0; Ctrl-C (KeyboardInterrupt) mid-plan must publish a zero
# twist, shut down and exit 130. Exercised on a plan of a burger_class run.
# usage: export_ros2.sh MICROGA SOURCE_DIR
set -euo pipefail
source "$2/tests/export_setup.sh"
stub=$data/rclpy-stub

check() { # plan-file calls-file linear-m/s angular-rad/s settle-s topic
  "$py" - "$@" <<'PY'
import math, sys
from export_calls import read_plan
plan = read_plan(sys.argv[1])
lines = [l.split() for l in open(sys.argv[2])]
v, w, settle, topic = float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), sys.argv[6]
i = 0
def take(*head):
    global i
    l = lines[i]
    assert l[:len(head)] == list(head), (i, l, head)
    i += 1
    return l
assert lines[0][0] == 'init' and lines[1] == ['create_node', 'microga_plan'], lines[:2]
assert lines[2] == ['create_publisher', 'Twist', topic, '10'], lines[2]
i = 3
for kind, value in plan:
    take('log')
    seconds = abs(math.radians(value)) / w if kind == 'turn' else value / 100.0 / v
    want = (0.0, math.copysign(w, value)) if kind == 'turn' else (v, 0.0)
    slept = 0.0
    # the command's twist, republished, each followed by a sleep
    while seconds > 0 and lines[i][0] == 'publish' and \
            (float(lines[i][2]), float(lines[i][3])) == want:
        i += 1
        slept += float(take('sleep')[1])
    assert abs(slept - seconds) < 1e-9, (kind, value, slept, seconds)
    assert take('publish', topic)[2:] == ['0.0', '0.0']
    assert float(take('sleep')[1]) == settle
assert lines[i:] == [['publish', topic, '0.0', '0.0'], ['destroy_node'], ['shutdown']], lines[i:]
PY
}

# a plan with every kind of command: both turn signs, zero moves
printf 'turn 45\nadvance 20\nturn -30.5\nadvance 0\nturn 0\nadvance 12.5\n' >p.plan
"$microga" export --plan p.plan --format ros2 -o plan.py
"$py" -m py_compile plan.py
PYTHONPATH=$stub:$PYTHONPATH "$py" "$stub/fake_clock.py" plan.py >calls.txt
check p.plan calls.txt 1.805 "$("$py" -c 'import math; print(repr(math.radians(200)))')" 0.6 cmd_vel
# the speeds, settle and topic as options; ROS arguments pass through to rclpy.init
PYTHONPATH=$stub:$PYTHONPATH "$py" "$stub/fake_clock.py" plan.py --topic /tb3/cmd_vel --linear 0.2 \
  --angular 1.5 --settle 0.25 --ros-args -r __ns:=/tb3 >calls.txt
check p.plan calls.txt 0.2 1.5 0.25 /tb3/cmd_vel
grep -q "^init \['--ros-args', '-r', '__ns:=/tb3'\] NO$" calls.txt || fail_init=1
[[ -z ${fail_init:-} ]] || { echo "FAIL: ROS arguments: $(head -1 calls.txt)" >&2; exit 1; }
# a calibration's speeds are the defaults
"$microga" export --plan p.plan --format ros2 --calibration "$data/measured.cal" -o plan2.py
PYTHONPATH=$stub:$PYTHONPATH "$py" "$stub/fake_clock.py" plan2.py >calls.txt
check p.plan calls.txt 1.5 "$("$py" -c 'import math; print(repr(math.radians(210)))')" 0.25 cmd_vel
# a bad speed is refused before anything is published
if PYTHONPATH=$stub:$PYTHONPATH "$py" "$stub/fake_clock.py" plan.py --linear 0 >calls.txt 2>err.txt; then
  echo "FAIL: --linear 0 accepted" >&2; exit 1
fi
grep -q "publish" calls.txt && { echo "FAIL: published with --linear 0" >&2; exit 1; }
# Ctrl-C in the second command: a zero twist, shutdown, exit 130
set +e
STOP_AFTER_SLEEPS=4 PYTHONPATH=$stub:$PYTHONPATH "$py" "$stub/fake_clock.py" plan.py >calls.txt 2>err.txt
rc=$?
set -e
[[ $rc -eq 130 ]] || { echo "FAIL: Ctrl-C: exit $rc" >&2; cat err.txt >&2; exit 1; }
tail -3 calls.txt | tr '\n' '|' | grep -qx 'publish cmd_vel 0.0 0.0|destroy_node|shutdown|' ||
  { echo "FAIL: Ctrl-C did not stop the robot: $(tail -3 calls.txt)" >&2; exit 1; }
grep -q "interrupted: stopping" err.txt
# a short run for the TurtleBot-sized robot exports the program beside its plan
"$microga" --world obstacle1-burger.world --seed 3 --generations 2 --robust 0 --jobs 2 --quiet \
  --export ros2 --out run >/dev/null
"$py" -m py_compile run/best.py
PYTHONPATH=$stub:$PYTHONPATH "$py" "$stub/fake_clock.py" run/best.py >calls.txt
check run/best.plan calls.txt 1.805 "$("$py" -c 'import math; print(repr(math.radians(200)))')" 0.6 cmd_vel
echo "export_ros2: all checks passed"
