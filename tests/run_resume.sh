#!/usr/bin/env bash
# Checkpoints and --resume, for one algorithm ($3: paper or microga). A short
# fixed-seed run uninterrupted, and the same run stopped with SIGTERM after
# its first checkpoint and resumed (with another --jobs): the same
# best.chromosome and best.plan bytes, the same convergence.csv bytes apart
# from the elapsed_s column, the same summary apart from timing (every
# counter, a retry's included; the physics steps' sum), and no
# checkpoint once the run has finished; a run without --generations
# records its algorithm's default budget. For paper also: a stop before
# the first checkpoint leaves a resumable one; --resume refuses
# other options (2), a missing or garbled checkpoint and a changed world (3).
set -euo pipefail
bin=$1
alg=${3:-paper}
extra=()
# microga: the improved micro-GA's nominal search (--robust 0); robust: with
# --robust 4 (its cached sample scores and the validation of the best must
# come out the same after a resume)
[ "$alg" = microga ] && extra=(--robust 0)
robust=0
[ "$alg" = robust ] && alg=microga && extra=(--robust 4) && robust=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cp "$(dirname "$0")/../worlds/obstacle1.world" "$tmp/w.world"
cd "$tmp"
# paper checkpoints at every cycle end (4, 8, 12), microga every 10 generations;
# 3 moves make short simulations
gens=12
[ "$alg" = paper ] || gens=16
args=(--world w.world --algorithm "$alg" --seed 31 --generations $gens --cycle 4 --moves 3 "${extra[@]}")

# a worker killed at simulation 3 and its plan run again: the retry is
# counted, and the count must survive the checkpoint (a robust run's
# budget is its simulations without retries)
MICROGA_TEST_FAULT=kill:3 "$bin" "${args[@]}" --jobs 2 --quiet --out full
[ ! -e full/checkpoint ] || fail "a finished run kept its checkpoint"

MICROGA_TEST_FAULT=kill:3 "$bin" "${args[@]}" --jobs 2 --quiet --out part 2> part.err &
pid=$!
for _ in $(seq 1200); do
  [ -e part/checkpoint ] && break
  sleep 0.05
done
kill -TERM $pid
rc=0
wait $pid || rc=$?
[ $rc -eq 143 ] || fail "interrupted run: status $rc, want 143: $(cat part.err)"
python3 -c "import json; s = json.load(open('part/summary.json')); assert s['interrupted'] and s['generations'] < $gens, s"
gen=$(sed -n 's/^\(ga\|imp\)\.generation //p' part/checkpoint)
echo "$alg ${extra[*]}: interrupted after generation $(python3 -c "import json; print(json.load(open('part/summary.json'))['generations'])"), checkpoint at $gen, $(wc -c < part/checkpoint) bytes"

MICROGA_TEST_FAULT=kill:3 "$bin" --resume part --jobs 1 --quiet
[ ! -e part/checkpoint ] || fail "the resumed run kept its checkpoint"
cmp full/best.chromosome part/best.chromosome
cmp full/best.plan part/best.plan
cmp full/best.log part/best.log
cmp <(cut -d, -f1-5 full/convergence.csv) <(cut -d, -f1-5 part/convergence.csv)
python3 - full/summary.json part/summary.json <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["interrupted"] is False and a["failed_by_kind"]["retried"] == 1, (a, b)
# every counter is in the checkpoint; the prefix cache is not, so a resumed
# run takes fewer of its steps from it (and with --jobs 2 the split depends
# on which worker's snapshot came first): the steps' sum is the same
steps = [s.pop("simulated_steps") + s.pop("reused_steps") for s in (a, b)]
assert steps[0] == steps[1], steps
for k in ("wall_seconds", "jobs"):
    a.pop(k), b.pop(k)
assert a == b, (a, b)
PY
# without --generations the checkpoint records the algorithm's own default
# budget (microga 450, robust 900; paper 30 cycles of --cycle), which --resume then runs to
"$bin" --world w.world --algorithm "$alg" --seed 31 --cycle 4 --moves 3 "${extra[@]}" --quiet --out dflt &
pid=$!
for _ in $(seq 1200); do
  [ -e dflt/checkpoint ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid || true
want=450
[ $robust = 1 ] && want=900
[ "$alg" = paper ] && want=120
grep -qx "generations $want" dflt/checkpoint || fail "default budget: $(grep '^generations' dflt/checkpoint), want $want"
[ "$alg" = paper ] || { echo "resume $alg: ok"; exit 0; }

# a stop before the first checkpoint (here while simulation 2 hangs, in
# the first generation) leaves the run's generation-0 state as its
# checkpoint: --resume runs it as the uninterrupted run
MICROGA_TEST_FAULT=hang:2,limit:60 "$bin" "${args[@]}" --jobs 1 --quiet --out early 2> early.err &
pid=$!
for _ in $(seq 1200); do
  [ -d early ] && break
  sleep 0.05
done
sleep 2
[ ! -e early/checkpoint ] || fail "a checkpoint before the first cycle ended"
kill -INT $pid
rc=0
wait $pid || rc=$?
[ $rc -eq 130 ] || fail "early interrupt: status $rc, want 130: $(cat early.err)"
grep -qx "optimiser start" early/checkpoint || fail "early checkpoint: $(grep optimiser early/checkpoint)"
"$bin" --resume early --jobs 1 --quiet || fail "early checkpoint does not resume"
cmp full/best.chromosome early/best.chromosome
cmp full/best.log early/best.log
python3 - full/summary.json early/summary.json <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for k in ("generations", "evaluations", "best_distance_m", "best_chromosome"):
    assert a[k] == b[k], (k, a[k], b[k])
PY

"$bin" --help | grep -q -- "--resume RUN_DIR" || fail "--help does not list --resume"
# --resume takes only --jobs, --quiet, --png and --export
"$bin" "${args[@]}" --quiet --out again 2> /dev/null &
pid=$!
for _ in $(seq 1200); do
  [ -e again/checkpoint ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid || true
cp again/checkpoint good
rc=0
"$bin" --resume again --seed 4 2> err || rc=$?
[ $rc -eq 2 ] && grep -q "resume takes only" err || fail "--resume --seed: status $rc"
rc=0
"$bin" --resume nowhere 2> err || rc=$?
[ $rc -eq 3 ] && grep -q "nowhere/checkpoint: no checkpoint" err || fail "missing: status $rc $(cat err)"
# garbled: truncated, another version, a bad number; each names file:line
head -c 2000 good > again/checkpoint
rc=0
"$bin" --resume again 2> err || rc=$?
[ $rc -eq 3 ] && grep -q "again/checkpoint:[0-9]*: truncated" err || fail "truncated: $rc $(cat err)"
sed '1s/ 1$/ 2/' good > again/checkpoint
rc=0
"$bin" --resume again 2> err || rc=$?
[ $rc -eq 3 ] && grep -q "again/checkpoint:1: checkpoint format version 2" err || fail "version: $rc $(cat err)"
# a hand edit without a matching checksum is refused at the checksum line;
# re-signed (as a careful editor would), the bad number itself is named
sed 's/^\(ga\.gic\|imp\.stall\) .*/\1 x1/' good > again/checkpoint
rc=0
"$bin" --resume again 2> err || rc=$?
[ $rc -eq 3 ] && grep -q "again/checkpoint:[0-9]*: checksum mismatch" err || fail "checksum: $rc $(cat err)"
python3 "$(dirname "$0")/resign_checkpoint.py" again/checkpoint
rc=0
"$bin" --resume again 2> err || rc=$?
[ $rc -eq 3 ] && grep -q "again/checkpoint:[0-9]*: bad value for '\(ga.gic\|imp.stall\)'" err ||
  fail "number: $rc $(cat err)"
# the world changed under the checkpoint
cp good again/checkpoint
echo "<!-- edited -->" >> w.world
rc=0
"$bin" --resume again 2> err || rc=$?
[ $rc -eq 3 ] && grep -q "world file changed" err || fail "changed world: $rc $(cat err)"
echo "resume $alg: ok"
