#!/usr/bin/env bash
# The text export is the plan itself: replaying it in the simulator must
# give exactly the final pose that replaying the chromosome it came from
# gives (same world, same plan, deterministic ODE). Fails loudly when
# `microga replay` does not work, rather than passing without checking.
# usage: export_replay.sh MICROGA SOURCE_DIR
set -euo pipefail
source "$2/tests/export_setup.sh"
world=$src/worlds/maze2.world

replay() { # output-file replay-args...
  local out=$1 rc=0
  shift
  "$microga" replay --world "$world" "$@" --json >"$out" 2>replay.err || rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "FAIL: 'microga replay $*' exited $rc: $(cat replay.err)" >&2
    echo "FAIL: the export-vs-replay check needs a working replay; it did not run" >&2
    exit 1
  fi
}

bits=$(tr -d '\n' <"$data/sample.chromosome")
"$microga" export --chromosome "$bits" --format text --world maze2.world -o exported.plan
replay by-chromosome.json --chromosome "$bits"
replay by-plan.json --plan exported.plan
# a hand-written plan, exported and replayed, against the original file
"$microga" export --plan "$data/sample.plan" --format text -o sample-exported.plan
replay sample-original.json --plan "$data/sample.plan"
replay sample-exported.json --plan sample-exported.plan

"$py" - by-chromosome.json by-plan.json sample-original.json sample-exported.json <<'EOF'
import json, sys
a, b, c, d = (json.load(open(f)) for f in sys.argv[1:5])
keys = ['final_x', 'final_y', 'final_yaw_deg', 'distance_m', 'collided', 'sim_seconds']
for x, y, what in ((a, b, 'chromosome vs exported plan'), (c, d, 'plan vs exported plan')):
    for k in keys:
        assert k in x and k in y, (what, k, x, y)
        assert x[k] == y[k], (what, k, x[k], y[k])
# the robot moved: the check compares a real trajectory, not two zeros
assert abs(a['final_x']) + abs(a['final_y']) > 0.01, a
assert abs(c['final_x']) + abs(c['final_y']) > 0.01, c
print('final pose %.6f %.6f %.3f deg matches' % (a['final_x'], a['final_y'], a['final_yaw_deg']))
EOF
echo "export_replay: all checks passed"
