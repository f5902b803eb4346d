#!/usr/bin/env bash
# Stop signals during a run. SIGINT, SIGTERM and SIGHUP after the first
# checkpoint: microga exits 130 / 143 / 129, summary.json parses with
# "interrupted": true, best.chromosome evaluates (microga eval) to the
# summary's best distance, convergence.csv has a row per completed
# generation, the checkpoint stays for --resume, and no process of the run
# (parent or worker) and no scratch file is left. A second SIGINT while the
# best so far is written ends the run before it finishes, and every file
# under its final name still parses. SIGINT to the whole process group
# (a terminal's ^C) kills no worker before the parent: no failed simulation,
# and --resume ends with the uninterrupted run's result. SIGKILL of the parent while a worker
# hangs: the worker dies with it (PR_SET_PDEATHSIG).
set -euo pipefail
set -m # background jobs keep SIGINT (without job control bash ignores it for them)
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/scratch"
export TMPDIR=$tmp/scratch
tag="interrupt-$$-$RANDOM"

fail() { echo "FAIL: $*"; exit 1; }
# pids of the processes that carry this test's tag in their environment
tagged() { grep -las "MICROGA_TEST_TAG=$tag" /proc/[0-9]*/environ 2>/dev/null | cut -d/ -f3 || true; }
# starts a long run in the background (pid in $pid) and waits for its first checkpoint
start() {
  local name=$1
  shift
  MICROGA_TEST_TAG=$tag "$bin" --world obstacle1.world --robust 0 --seed 5 --generations 100000 --cycle 3 --jobs 2 \
    --out "$tmp/$name" "$@" > "$tmp/$name.out" 2> "$tmp/$name.err" &
  pid=$!
  for _ in $(seq 1200); do
    [ -e "$tmp/$name/checkpoint" ] && return 0
    sleep 0.05
  done
  kill -KILL $pid
  fail "$name: no checkpoint after 60 s: $(cat "$tmp/$name.err")"
}
# waits for $pid; checks its status, the run directory, and that nothing is left
finish() {
  local name=$1 want=$2 rc=0
  wait $pid || rc=$?
  [ $rc -eq "$want" ] || fail "$name: status $rc, want $want: $(cat "$tmp/$name.err")"
  [ -z "$(tagged)" ] || fail "$name: processes left: $(tagged)"
  [ -z "$(ls -A "$tmp/scratch")" ] || fail "$name: scratch left: $(ls -AR "$tmp/scratch")"
}
# every file under its final name parses; summary says interrupted
parses() {
  python3 - "$tmp/$1" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["interrupted"] is True, s
g = s["generations"]
assert g >= 3, g  # the first checkpoint came after the first cycle
rows = list(csv.reader(open(f"{d}/convergence.csv")))
assert rows[0][0] == "generation" and len(rows) == g + 1, (len(rows), g)
assert [int(r[0]) for r in rows[1:]] == list(range(1, g + 1))
assert float(rows[-1][2]) >= s["best_distance_m"]
bits = open(f"{d}/best.chromosome").read().splitlines()[-1]
assert bits == s["best_chromosome"] and len(bits) == 144
plan = [l for l in open(f"{d}/best.plan") if l.strip() and not l.startswith("#")]
assert len(plan) == 12
log = open(f"{d}/best.log").read().splitlines()
assert log[0].startswith("#") and log[-1].startswith("final "), log[-1]
assert open(f"{d}/checkpoint").read().endswith("\nend\n")
PY
}
# the summary's best distance is what microga eval gives best.chromosome
replays() {
  "$bin" eval --world obstacle1.world --jobs 1 < "$tmp/$1/best.chromosome" > "$tmp/$1.eval"
  python3 - "$tmp/$1/summary.json" "$tmp/$1.eval" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
e = json.loads(open(sys.argv[2]).read())
assert abs(e["fitness"] - s["best_distance_m"]) <= 1e-9, (e, s["best_distance_m"])
PY
}

# waits until at least one worker of the run $1 (a pid) is alive; its pids
# in $workers. Workers live for one batch, so one look can find none
workers_of() {
  workers=
  for _ in $(seq 400); do
    workers=$(cat /proc/"$1"/task/*/children 2>/dev/null || true)
    [ -n "$workers" ] && return 0
    sleep 0.005
  done
  fail "no worker of $1 seen in 2 s"
}

for case in INT:130 TERM:143 HUP:129; do
  sig=${case%:*}
  start "$sig" --quiet
  workers_of $pid
  kill -"$sig" $pid
  finish "$sig" "${case#*:}"
  for c in $workers; do
    [ ! -e "/proc/$c" ] || fail "$sig: worker $c outlived the run"
  done
  parses "$sig"
  replays "$sig"
  ls "$tmp/$sig" | grep -q '\.tmp\.' && fail "$sig: temporary file left: $(ls "$tmp/$sig")"
done

# ^C at a terminal: SIGINT to the whole process group, workers included,
# while they simulate. No simulation counts as failed, and --resume ends
# exactly where the uninterrupted run ends
MICROGA_TEST_TAG=$tag "$bin" --world obstacle1.world --robust 0 --seed 5 --generations 30 --cycle 3 --jobs 2 \
  --quiet --out "$tmp/whole" > /dev/null
MICROGA_TEST_TAG=$tag setsid --wait "$bin" --world obstacle1.world --robust 0 --seed 5 --generations 30 \
  --cycle 3 --jobs 2 --quiet --out "$tmp/group" > /dev/null 2> "$tmp/group.err" &
pid=$!
leader=
for _ in $(seq 1200); do
  leader=$(cat /proc/$pid/task/*/children 2>/dev/null | tr -d " \n" || true)
  [ -n "$leader" ] && [ -e "$tmp/group/checkpoint" ] && break
  sleep 0.05
done
[ -e "$tmp/group/checkpoint" ] || fail "group: no checkpoint after 60 s"
workers_of "$leader"
kill -INT -- -"$leader"
finish group 130
python3 - "$tmp/group/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["interrupted"] is True and s["failed_evaluations"] == 0, s
assert s["generations"] < 30, s
PY
MICROGA_TEST_TAG=$tag "$bin" --resume "$tmp/group" --quiet > /dev/null
python3 - "$tmp/whole/summary.json" "$tmp/group/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["failed_evaluations"] == 0 and b["interrupted"] is False, b
for k in ("generations", "evaluations", "simulations", "best_distance_m", "best_chromosome"):
    assert a[k] == b[k], (k, a[k], b[k])
PY

# a second SIGINT while the best so far is written (the PNG render makes
# that take a while) ends the run at once: no summary on stdout; what is
# there parses, and only a "<name>.tmp.<pid>" file may be left beside it.
# The second signal must land in that window (~0.2 s): up to 3 tries
cut=0
for try in 1 2 3; do
  rm -rf "$tmp/double"
  start double --png
  kill -INT $pid
  for _ in $(seq 2000); do
    grep -q "writing the best so far" "$tmp/double.err" && break
    sleep 0.005
  done
  kill -INT $pid
  t0=$(date +%s%N)
  finish double 130
  echo "second SIGINT (try $try): exit after $(( ($(date +%s%N) - t0) / 1000000 )) ms"
  grep -q "run directory:" "$tmp/double.out" || { cut=1; break; }
done
[ $cut -eq 1 ] || fail "a second SIGINT never stopped the writing"
# a stop is named one way, as every command names it (stop.h)
grep -Eq "^microga: interrupted by SIGINT after [0-9]+ generations; writing the best so far$" \
  "$tmp/double.err" || fail "stop message: $(cat "$tmp/double.err")"
python3 - "$tmp/double" <<'PY'
import csv, json, os, re, sys
d = sys.argv[1]
for f in os.listdir(d):
    p = os.path.join(d, f)
    if re.fullmatch(r".+\.tmp\.[A-Za-z0-9]{6}", f):
        continue
    if f == ".lock":
        assert os.path.getsize(p) == 0
        continue
    if f == "summary.json":
        assert json.load(open(p))["interrupted"] is True
    elif f == "convergence.csv":
        rows = list(csv.reader(open(p)))
        assert rows[0][0] == "generation" and all(len(r) == 6 for r in rows)
    elif f == "best.chromosome":
        assert re.fullmatch(r"[01]{144}\n", open(p).read())
    elif f in ("best.log", "best.plan"):
        assert open(p).read().endswith("\n")
    elif f == "checkpoint":
        assert open(p).read().endswith("\nend\n")
    elif f == "best.png":
        assert open(p, "rb").read()[:8] == b"\x89PNG\r\n\x1a\n"
    else:
        raise AssertionError(f"unexpected file {f}")
PY

# SIGKILL cannot be caught: the workers must die with their parent. Sim 3
# hangs, so without PR_SET_PDEATHSIG its worker would sleep on forever
MICROGA_TEST_TAG=$tag MICROGA_TEST_FAULT=hang:3 "$bin" --world obstacle1.world --robust 0 --seed 5 \
  --generations 2 --jobs 2 --quiet --out "$tmp/kill" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ "$(tagged | wc -l)" -ge 2 ] && break
  sleep 0.05
done
[ "$(tagged | wc -l)" -ge 2 ] || fail "kill: no worker started"
sleep 0.5
kill -KILL $pid
wait $pid || true
for _ in $(seq 100); do
  [ -z "$(tagged)" ] && break
  sleep 0.05
done
[ -z "$(tagged)" ] || fail "kill: workers outlived their parent: $(tagged)"
echo "interrupt: ok"
