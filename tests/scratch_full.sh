#!/usr/bin/env bash
# Scratch and output space run out. With TMPDIR on a full tmpfs (a private
# mount namespace: root only, else that part is skipped) every simulation's
# log fails to write: the run, and replay --spread, stop with exit 1 and
# "No space left on device" instead of scoring every plan as failed and
# reporting success; nothing stays in TMPDIR. Under `ulimit -f` a write
# past the limit fails with EFBIG (SIGXFSZ ignored): exit 1, "File too
# large", no best.log.tmp.* (the signal's default killed the process with
# status 153 before its clean-up). TMPDIR naming a file: exit 1.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
world=$src/worlds/obstacle1.world
run=(--world "$world" --robust 0 --generations 2 --seed 1 --quiet)
printf 'turn 0\nadvance 20\n' >p.plan

mkdir full
if unshare -m true 2>/dev/null && unshare -m mount -t tmpfs -o size=64k tmpfs full 2>/dev/null; then
  cat >full.sh <<SH
set -u
mount -t tmpfs -o size=64k tmpfs full || exit 99
head -c 200000 /dev/zero >full/fill 2>/dev/null
TMPDIR=\$PWD/full "$bin" ${run[*]} --out fullrun >run.out 2>run.err; echo \$? >run.rc
TMPDIR=\$PWD/full "$bin" replay --world "$world" --plan p.plan --spread 5 >spread.out 2>spread.err
echo \$? >spread.rc
ls full >left
SH
  unshare -m bash full.sh || fail "the full tmpfs could not be set up"
  [ "$(cat run.rc)" = 1 ] || fail "full TMPDIR: run status $(cat run.rc), want 1 ($(cat run.err))"
  grep -q "cannot write the simulations' logs: No space left on device" run.err ||
    fail "full TMPDIR: run: $(cat run.err)"
  [ "$(cat spread.rc)" = 1 ] || fail "full TMPDIR: replay --spread status $(cat spread.rc), want 1"
  grep -q "No space left on device" spread.err || fail "full TMPDIR: replay: $(cat spread.err)"
  [ "$(cat left)" = fill ] || fail "full TMPDIR: left behind: $(cat left)"
  [ ! -e fullrun/summary.json ] || fail "full TMPDIR: a summary was written"
  echo "full TMPDIR: status 1"
else
  echo "full TMPDIR: skipped (no private mount namespace)"
fi

rc=0
(ulimit -f 100 && exec "$bin" "${run[@]}" --out limited) >limit.out 2>limit.err || rc=$?
[ $rc -eq 1 ] || fail "ulimit -f: status $rc, want 1 ($(cat limit.err))"
grep -q "File too large" limit.err || fail "ulimit -f: $(cat limit.err)"
ls limited | grep -q 'tmp' && fail "ulimit -f: left $(ls limited)"
echo "ulimit -f: status 1"

touch afile
rc=0
TMPDIR=$tmp/afile "$bin" "${run[@]}" --out filetmp >/dev/null 2>file.err || rc=$?
[ $rc -eq 1 ] || fail "TMPDIR a file: status $rc, want 1"
echo "scratch full: ok"
