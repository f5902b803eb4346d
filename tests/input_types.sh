#!/usr/bin/env bash
# Input files that are not regular files: a FIFO nobody writes to (opening
# it for reading would wait forever) and /dev/zero (never ends), given as
# the world, a state log (render --log), a plan, a chromosome file and a
# run's checkpoint (--resume). Each is refused with exit 3 and the file's
# name, at once. Outputs: an existing FIFO or device is not replaced.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
mkfifo fifo
mkdir -p ck-fifo ck-zero
mkfifo ck-fifo/checkpoint
ln -s /dev/zero ck-zero/checkpoint
printf 'turn 10\nadvance 5\n' >p.plan
"$bin" replay --world obstacle1.world --plan p.plan --log ok.log >/dev/null

# expect_refused WHAT NAME ARGS...: exit 3 within the timeout, NAME in the message
expect_refused() {
  local what=$1 name=$2 rc=0
  shift 2
  timeout 20 "$bin" "$@" </dev/null >out.txt 2>err.txt || rc=$?
  [ "$rc" -ne 124 ] || fail "$what ($name): still waiting after 20 s"
  [ "$rc" -eq 3 ] || fail "$what ($name): exit $rc, expected 3: $(cat err.txt)"
  grep -qF "$name: not a regular file" err.txt || fail "$what ($name): message: $(cat err.txt)"
  [ ! -s out.txt ] || fail "$what ($name): wrote to stdout"
}
for f in fifo /dev/zero; do
  expect_refused world "$f" world --world "$f"
  expect_refused world "$f" replay --world "$f" --plan p.plan
  expect_refused log "$f" render --world obstacle1.world --log "$f" -o x.png
  expect_refused plan "$f" replay --world obstacle1.world --plan "$f"
  expect_refused plan "$f" export --plan "$f" --format text
  expect_refused chromosome "$f" replay --world obstacle1.world --chromosome "$f"
  expect_refused chromosome "$f" export --chromosome "$f" --format text
done
expect_refused checkpoint ck-fifo/checkpoint --resume ck-fifo
expect_refused checkpoint ck-zero/checkpoint --resume ck-zero
[ ! -e x.png ] || fail "a refused render wrote its picture"

# a FIFO as an output is refused too, not replaced by a file
rc=0
timeout 20 "$bin" replay --world obstacle1.world --plan p.plan --log fifo >/dev/null 2>err.txt || rc=$?
[ "$rc" -eq 1 ] && grep -qF "fifo: cannot write: not a regular file" err.txt ||
  fail "replay --log FIFO: exit $rc: $(cat err.txt)"
[ -p fifo ] || fail "the FIFO was replaced"
echo "input types: ok"
