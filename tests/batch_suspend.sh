#!/usr/bin/env bash
# Ctrl-Z of a batch stops its runs too: they run in process groups of
# their own (so a terminal's ^C reaches them once, via the batch), which
# the terminal's SIGTSTP does not reach. SIGTSTP to the batch leaves the
# batch and its run (and the run's workers) stopped; SIGCONT to the batch
# alone continues them all; SIGINT then ends the batch with 130.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$bin" "$src" "$tmp" <<'PY'
import os, signal, subprocess, sys, time
binary, src, tmp = sys.argv[1:4]

def state(pid):
    with open(f"/proc/{pid}/stat") as f:
        return f.read().rsplit(")", 1)[1].split()[0]

def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(c) for c in f.read().split()]
    except FileNotFoundError:
        return []

def tree(pid):
    out = []
    for c in children(pid):
        out += [c] + tree(c)
    return out

p = subprocess.Popen([binary, "batch", "--worlds", f"{src}/worlds/maze2.world", "--seeds", "1",
                      "--algorithms", "paper", "--generations", "300", "--robust", "0",
                      "--quiet", "--out", f"{tmp}/b"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
deadline = time.monotonic() + 60
while time.monotonic() < deadline and len(tree(p.pid)) < 2:  # the run and its worker
    time.sleep(0.05)
procs = tree(p.pid)
if len(procs) < 2:
    p.kill(); p.wait()
    sys.exit(f"FAIL: the run and its worker never started ({procs})")
p.send_signal(signal.SIGTSTP)
time.sleep(1.0)
states = {pid: state(pid) for pid in [p.pid] + procs}
if any(s != "T" for s in states.values()):
    os.kill(p.pid, signal.SIGCONT); p.send_signal(signal.SIGINT); p.wait()
    sys.exit(f"FAIL: after SIGTSTP not all stopped: {states}")
os.kill(p.pid, signal.SIGCONT)
time.sleep(1.0)
states = {pid: state(pid) for pid in [p.pid] + procs if os.path.exists(f"/proc/{pid}")}
if any(s == "T" for s in states.values()):
    p.send_signal(signal.SIGINT); p.wait()
    sys.exit(f"FAIL: after SIGCONT still stopped: {states}")
p.send_signal(signal.SIGINT)
err = p.communicate(timeout=30)[1].decode()
if p.returncode != 130:
    sys.exit(f"FAIL: SIGINT after the resume: status {p.returncode} ({err!r})")
print("SIGTSTP stopped the batch and", len(procs), "processes of its run; SIGCONT went on")
PY
echo "batch suspend: ok"
