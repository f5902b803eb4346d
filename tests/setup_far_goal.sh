#!/usr/bin/env bash
# A goal 900 m away: the route the improved search starts from traces
# towards it for hundreds of metres, and the fewest-moves search over that
# trace's box once took minutes of CPU with stop signals blocked. It now
# keeps to the plan's reach around the start (seconds of CPU on these
# machines; 120 s is a bound for a loaded machine) and polls for a stop:
# SIGINT during the set-up ends the run within 5 s with status 130 and
# "microga: interrupted by SIGINT".
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(--world "$src/worlds/maze2.world" --robust 0 --generations 1 --goal 900,900 --seed 1 --quiet)
status=0
timeout -s KILL 120 "$bin" "${args[@]}" --out "$tmp/far" >"$tmp/out" 2>"$tmp/err" || status=$?
[ "$status" = 0 ] || { echo "FAIL: far goal: status $status (137: still running after 120 s)"; cat "$tmp/err"; exit 1; }
grep -q '"reached_goal": false' "$tmp/far/summary.json" || { echo "FAIL: far goal: no summary"; exit 1; }
python3 - "$bin" "$tmp" "${args[@]}" <<'PY'
import signal, subprocess, sys, time
binary, tmp, args = sys.argv[1], sys.argv[2], sys.argv[3:]
for delay in (0.3, 1.0):
    p = subprocess.Popen([binary, *args, "--out", f"{tmp}/int"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    try:
        err = p.communicate(timeout=5)[1].decode()
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        sys.exit(f"FAIL: SIGINT {delay} s into the set-up: still running 5 s later")
    if p.returncode != 130 or "microga: interrupted by SIGINT" not in err:
        sys.exit(f"FAIL: SIGINT {delay} s in: status {p.returncode}, stderr {err!r}")
    print(f"SIGINT {delay} s into the set-up: status 130")
PY
echo "far goal: ok"
