#!/usr/bin/env bash
# batch's checks come first and hold at the limits: --expect-reach with N
# and M near LONG_MAX compares exactly (and refuses numbers beyond it); an
# unreadable --expect fails (exit 3) before any run or directory; a second
# batch into an OUT that another holds stops (exit 1) before it touches a
# run; a UTF-8 byte order mark at the start of an --expect CSV, a plan or a
# chromosome is accepted.
# usage: batch_checks.sh MICROGA SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
holder=
trap '[[ -n $holder ]] && kill $holder 2>/dev/null; rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$tmp"
cp "$src/worlds/obstacle1.world" o1.world
batch() { "$bin" batch --worlds o1.world --seeds 1-2 --generations 1 --moves 3 --robust 0 --jobs 2 \
  --quiet "$@"; }
status() { local rc=0; "$@" >out.txt 2>err.txt || rc=$?; echo $rc; }

batch --out b >/dev/null 2>err.txt || fail "batch: $(cat err.txt)"
grep -q ',false,' b/batch.csv || fail "the test expects runs that miss the goal"
[[ $(grep -c ',true,[a-z]*,[01]*,' b/batch.csv || true) -eq 0 ]] || fail "a run reached the goal"

# 0 of 2 reached: every N/M = 1 fails, however large (N x 2 overflowed 64 bits)
big=4611686018427387904
[[ $(status batch --out b --expect-reach $big/$big) -eq 4 ]] ||
  fail "--expect-reach $big/$big passed with no run at the goal: $(cat err.txt)"
[[ $(status batch --out b --expect-reach 0/$big) -eq 0 ]] || fail "--expect-reach 0/$big: $(cat err.txt)"
[[ $(status batch --out b --expect-reach 1/99999999999999999999) -eq 2 ]] ||
  fail "an --expect-reach beyond LONG_MAX was not refused: $(cat err.txt)"

# an unreadable --expect: exit 3 at once, nothing created
[[ $(status batch --out fresh --expect missing.csv) -eq 3 ]] || fail "missing --expect: $(cat err.txt)"
grep -q "missing.csv" err.txt || fail "the message does not name the file: $(cat err.txt)"
[[ ! -e fresh ]] || fail "runs started before the --expect file was found missing"

# a UTF-8 BOM in the --expect CSV (a spreadsheet's export)
printf '\xef\xbb\xbf' | cat - b/batch.csv >bom.csv
[[ $(status batch --out b --expect bom.csv) -eq 0 ]] || fail "--expect with a BOM: $(cat err.txt)"
# ... in a plan and a chromosome
printf '\xef\xbb\xbfturn 10\nadvance 20\n' >bom.plan
[[ $(status "$bin" export --plan bom.plan --format text) -eq 0 ]] || fail "a plan with a BOM: $(cat err.txt)"
grep -qx "turn 10" out.txt || fail "a plan with a BOM lost its first command: $(cat out.txt)"
bits=$(cut -d, -f16 b/batch.csv | sed -n 2p)
printf '\xef\xbb\xbf%s\n' "$bits" >bom.chromosome
[[ $(status "$bin" export --chromosome bom.chromosome --format text) -eq 0 ]] ||
  fail "a chromosome with a BOM: $(cat err.txt)"

# OUT held by another process (as a running batch holds it): a batch with
# other settings would redo both runs, yet stops before touching them
python3 -c '
import fcntl, os, sys, time
fd = os.open("b/.lock", os.O_RDWR | os.O_CREAT)
fcntl.lockf(fd, fcntl.LOCK_EX)
open("held", "w").close()
time.sleep(60)' &
holder=$!
for _ in $(seq 100); do [[ -e held ]] && break; sleep 0.1; done
[[ -e held ]] || fail "the lock holder did not start"
before=$(stat -c '%i %Y %s' b/microga/*/summary.json b/microga/*/batch.err b/microga/*/batch.run | md5sum)
[[ $(status "$bin" batch --worlds o1.world --seeds 1-2 --generations 2 --moves 3 --robust 0 \
  --jobs 2 --quiet --out b) -eq 1 ]] || fail "a second batch into a held OUT: $(cat err.txt)"
grep -q "in use by process $holder" err.txt || fail "the message does not name the holder: $(cat err.txt)"
[[ $(stat -c '%i %Y %s' b/microga/*/summary.json b/microga/*/batch.err b/microga/*/batch.run |
  md5sum) == "$before" ]] || fail "the second batch touched the first's runs"
echo "batch_checks: all checks passed"
