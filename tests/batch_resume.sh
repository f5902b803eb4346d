#!/usr/bin/env bash
# microga batch, interrupted and resumed: a batch stopped with SIGINT after
# its run's first checkpoint exits 130 without batch.csv and leaves the
# checkpoint; rerunning the command resumes that run (no checkpoint left)
# to the uninterrupted batch's chromosome, convergence and batch.csv
# (apart from timing and host columns), keeping the checkpoint's rows.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cp "$(dirname "$0")/../worlds/obstacle1.world" "$tmp/o1.world"
cd "$tmp"

# interrupted after a checkpoint, then resumed: the uninterrupted result
rargs=(--worlds o1.world --seeds 7 --algorithms paper --generations 6 --cycle 2 --moves 3 --jobs 1)
"$bin" batch "${rargs[@]}" --out full --quiet > /dev/null
"$bin" batch "${rargs[@]}" --out part > /dev/null 2> part.err &
pid=$!
for _ in $(seq 1200); do
  [ -e part/paper/o1-7/checkpoint ] && break
  sleep 0.05
done
kill -INT $pid
rc=0
wait $pid || rc=$?
[ $rc -eq 130 ] || fail "interrupted batch: status $rc, want 130: $(cat part.err)"
grep -qx "microga: batch: interrupted by SIGINT; rerun the same command to finish the batch" part.err ||
  fail "stop message: $(cat part.err)"
[ -e part/paper/o1-7/checkpoint ] || fail "the interrupted run left no checkpoint"
[ ! -e part/batch.csv ] || fail "an interrupted batch wrote batch.csv"
head -3 part/paper/o1-7/convergence.csv > before.csv
"$bin" batch "${rargs[@]}" --out part > /dev/null 2> resume.err || fail "resume: $(cat resume.err)"
[ ! -e part/paper/o1-7/checkpoint ] || fail "the resumed run kept its checkpoint"
# resumed, not redone: the checkpoint's rows keep their elapsed_s to the microsecond
cmp before.csv <(head -3 part/paper/o1-7/convergence.csv) || fail "the run was redone, not resumed"
cmp full/paper/o1-7/best.chromosome part/paper/o1-7/best.chromosome || fail "resumed run differs"
cmp <(cut -d, -f1-5 full/paper/o1-7/convergence.csv) <(cut -d, -f1-5 part/paper/o1-7/convergence.csv) ||
  fail "resumed convergence differs"
cmp <(cut -d, -f1-19,23- full/batch.csv) <(cut -d, -f1-19,23- part/batch.csv) ||
  fail "resumed batch.csv differs"
echo "ok"
