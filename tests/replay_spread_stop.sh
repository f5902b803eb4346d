#!/usr/bin/env bash
# replay --spread N --png: N above 500 is a usage error with --png (each
# sample's trajectory is held until the picture is drawn, about 0.28 MB a
# sample; 100,000 would have needed 28 GB); and a SIGINT while the samples
# are replayed for the picture (the pool's scratch directory come and gone,
# the temporary log still there) ends it within 5 s with status 130 as an exit,
# "interrupted by SIGINT", no picture and nothing left in TMPDIR.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
printf 'turn 0\nadvance 40\nturn 30\nadvance 40\n' >p.plan
rc=0
"$bin" replay --world "$src/worlds/obstacle1.world" --plan p.plan --spread 501 --png x.png \
  >/dev/null 2>big.err || rc=$?
[ $rc -eq 2 ] || fail "--spread 501 --png: status $rc, want 2"
grep -q "at most 500 samples" big.err || fail "--spread 501 --png: $(cat big.err)"
[ ! -e x.png ] || fail "--spread 501 --png wrote a picture"
mkdir scratch
python3 - "$bin" "$src" "$tmp" <<'PY'
import os, signal, subprocess, sys, time
binary, src, tmp = sys.argv[1:4]
scratch = f"{tmp}/scratch"
env = dict(os.environ, TMPDIR=scratch)
p = subprocess.Popen([binary, "replay", "--world", f"{src}/worlds/obstacle1.world", "--plan",
                      f"{tmp}/p.plan", "--spread", "400", "--jobs", "2", "--png", f"{tmp}/s.png"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
deadline = time.monotonic() + 240
drawing = saw_pool = False
while time.monotonic() < deadline and p.poll() is None:
    names = os.listdir(scratch)
    pool = [n for n in names if n.startswith("microga-") and not n.startswith("microga-replay-")]
    saw_pool = saw_pool or bool(pool)
    if saw_pool and not pool and any(n.startswith("microga-replay-") for n in names):
        drawing = True
        break
    time.sleep(0.005)
if not drawing:
    p.kill()
    p.wait()
    sys.exit("FAIL: the picture's replays never started")
time.sleep(0.2)
p.send_signal(signal.SIGINT)
try:
    err = p.communicate(timeout=5)[1].decode()
except subprocess.TimeoutExpired:
    p.kill()
    p.wait()
    sys.exit("FAIL: SIGINT while drawing: still running 5 s later")
if p.returncode != 130 or "interrupted by SIGINT" not in err:
    sys.exit(f"FAIL: SIGINT while drawing: status {p.returncode}, stderr {err!r}")
if os.listdir(scratch):
    sys.exit(f"FAIL: left in TMPDIR: {os.listdir(scratch)}")
if os.path.exists(f"{tmp}/s.png"):
    sys.exit("FAIL: a picture was written")
print("SIGINT while drawing: status 130")
PY
echo "replay spread stop: ok"
