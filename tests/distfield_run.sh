#!/usr/bin/env bash
# The distance field in the optimiser (--algorithm microga, the default).
# 1. An obstacle at (1e6, 1e6) beside obstacle1 used to grow the field's
#    cells to hundreds of metres: the progress line showed "best 798.8 m"
#    for a plan 2.06 m from the goal, and the broken guide found worse plans.
#    Now the grid keeps to the robot's reach: the run does as well as on
#    obstacle1 itself, and its last progress line, its summary and a replay
#    of its best chromosome all give the same plain distance.
# 2. A SIGTERM already pending (blocked) when the run starts stops it in
#    the field's build with 143 and "interrupted by SIGTERM", no summary.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
export MICROGA_MODEL_PATH=$src/worlds/models
fail() { echo "FAIL: $*"; exit 1; }
python3 - "$src/worlds/obstacle1.world" "$tmp/far.world" <<'PY'
import sys
text = open(sys.argv[1]).read()
far = '''<model name="far">
      <static>true</static>
      <pose>1000000 1000000 0.1 0 0 0</pose>
      <link name="link"><collision name="c"><geometry><box><size>0.1 0.1 0.2</size></box></geometry></collision></link>
    </model>

    <model name="goal">'''
assert '<model name="goal">' in text
open(sys.argv[2], "w").write(text.replace('<model name="goal">', far, 1))
PY
run=(--seed 1 --generations 10 --jobs 2 --robust 0)
"$bin" --world "$src/worlds/obstacle1.world" "${run[@]}" --quiet --out "$tmp/near" > /dev/null
# a terminal, so that every generation prints its progress line
script -qec "$(printf '%q ' "$bin" --world "$tmp/far.world" "${run[@]}" --out "$tmp/far")" \
  /dev/null > "$tmp/tty" || fail "far run: status $?"
"$bin" replay --world "$tmp/far.world" --chromosome "$tmp/far/best.chromosome" --json > "$tmp/replay.json"
python3 - "$tmp/tty" "$tmp/far/summary.json" "$tmp/near/summary.json" "$tmp/replay.json" <<'PY'
import json, re, sys
lines = [l for l in open(sys.argv[1], newline="").read().replace("\r", "\n").split("\n")
         if l.startswith("search: generation ")]
assert lines, "no progress line"
shown = float(re.search(r"best plan ([0-9.]+) m", lines[-1]).group(1))
far, near, replay = (json.load(open(p)) for p in sys.argv[2:5])
best = far["best_distance_m"]
# the progress line shows the plain distance the summary reports (4 decimals)
assert abs(shown - best) <= 5e-5, (lines[-1], best)
assert abs(replay["distance_m"] - best) <= 1e-9, (replay["distance_m"], best)
# as good as obstacle1 alone (1.052 m there, 1.051 m here; 2.058 m with the coarse field)
assert best <= near["best_distance_m"] + 0.25, (best, near["best_distance_m"])
PY
# SIGTERM blocked and pending across exec, as a signal during loading leaves it
rc=0
python3 - "$bin" "$tmp/far.world" "$tmp/sig" 2> "$tmp/sig.err" <<'PY' || rc=$?
import os, signal, sys
signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGTERM])
os.kill(os.getpid(), signal.SIGTERM)
os.execv(sys.argv[1], [sys.argv[1], "--world", sys.argv[2], "--seed", "1", "--quiet",
                       "--out", sys.argv[3]])
PY
[ $rc -eq 143 ] || fail "pending SIGTERM: status $rc, want 143: $(cat "$tmp/sig.err")"
grep -qx "microga: interrupted by SIGTERM" "$tmp/sig.err" || fail "message: $(cat "$tmp/sig.err")"
[ ! -e "$tmp/sig/summary.json" ] || fail "pending SIGTERM: a summary was written"
echo "distfield run: ok"
