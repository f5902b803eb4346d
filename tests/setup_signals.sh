#!/usr/bin/env bash
# Stop signals while a run loads its world. The world's includes fan out to
# 83,521 one-box models (17 wide, four deep): loading it parses 88,740
# files, seconds of CPU. SIGTERM, SIGINT and SIGHUP 0.3 s after the start
# end the run within 2 s (a bound for a loaded machine, not a timing test;
# without the polling in the loader the load alone runs on for seconds,
# then the distance field) with status 143 / 130 / 129 as an exit (not a
# death by the signal: python's wait tells them apart), "microga:
# interrupted by SIGTERM" (INT, HUP) on stderr, and no run directory.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export MICROGA_MODEL_PATH=$tmp/models:$src/worlds/models
python3 "$src/tests/setup_signals.py" 17 "$tmp"
python3 - "$bin" "$tmp" <<'PY'
import os, signal, subprocess, sys, time
binary, tmp = sys.argv[1], sys.argv[2]
for name, want in (("SIGTERM", 143), ("SIGINT", 130), ("SIGHUP", 129)):
    out = f"{tmp}/run-{name}"
    # the child keeps SIGINT (a non-interactive shell's & would ignore it)
    p = subprocess.Popen([binary, "--world", f"{tmp}/slow.world", "--seed", "1", "--out", out],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(0.3)
    sent = time.monotonic()
    p.send_signal(getattr(signal, name))
    try:
        err = p.communicate(timeout=2)[1].decode()
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        sys.exit(f"FAIL: {name}: still running 2 s after the signal")
    took = time.monotonic() - sent
    if p.returncode != want:
        sys.exit(f"FAIL: {name}: status {p.returncode}, want {want} (stderr: {err!r})")
    if f"microga: interrupted by {name}" not in err:
        sys.exit(f"FAIL: {name}: stderr {err!r}")
    if os.path.exists(out):
        sys.exit(f"FAIL: {name}: {out} exists: {os.listdir(out)}")
    print(f"{name}: status {want} {took:.2f} s after the signal")
PY
echo "stop signals while loading: ok"
