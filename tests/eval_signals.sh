#!/usr/bin/env bash
# microga eval stopped by a signal leaves no scratch directory
# ($TMPDIR/microga-XXXXXX) and exits 128 + signal: SIGINT, SIGTERM, SIGHUP
# and SIGPIPE sent while it waits on stdin, a Ctrl-C sent to its whole
# process group (as a terminal does) while it waits and while a batch runs,
# and `| head -1`, whose exit makes the next write fail.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
zero=$(printf '%0144d' 0)
# runs a command with SIGINT at its default action (a script's background
# jobs start with it ignored, unlike programs started from a terminal);
# with --setsid in a new session and process group of its own. An array,
# not a function, so that $! is the command's own pid
dfl=(python3 -c 'import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_DFL)
args = sys.argv[1:]
if args[0] == "--setsid":
    os.setsid()
    args = args[1:]
os.execvp(args[0], args)')

# waits (at most 60 s) until the scratch directory under $1 exists
scratchMade() {
  for _ in $(seq 600); do
    compgen -G "$1/microga-*" >/dev/null && return 0
    sleep 0.1
  done
  fail "no scratch directory appeared in $1"
}
noScratch() {
  ! compgen -G "$1/microga-*" >/dev/null || fail "$2: left $(ls "$1")"
}

# a signal to eval alone while it waits on stdin (a FIFO that this script
# holds open for writing and never writes to)
mkfifo in
exec 3<>in
for sig in INT TERM HUP PIPE; do
  mkdir "t-$sig"
  TMPDIR=$tmp/t-$sig "${dfl[@]}" "$bin" eval --world maze2.world <in >"out-$sig" &
  pid=$!
  scratchMade "t-$sig"
  kill -"$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  want=$((128 + $(kill -l "$sig")))
  [ "$rc" -eq "$want" ] || fail "SIG$sig while waiting: exit $rc, expected $want"
  noScratch "t-$sig" "SIG$sig while waiting"
done
exec 3>&-

# Ctrl-C at a terminal: SIGINT to the whole process group, once while eval
# waits for its next line and once while a batch of 2,000 lines runs
for when in waiting batch; do
  mkdir "g-$when"
  if [ "$when" = waiting ]; then feed="echo $zero; sleep 300"; else feed="yes $zero | head -2000; sleep 300"; fi
  TMPDIR=$tmp/g-$when "${dfl[@]}" --setsid bash -c 'trap : INT
    ('"$feed"') | "$0" eval --world maze2.world >out; echo "${PIPESTATUS[1]}" >rc' "$bin" &
  leader=$!
  scratchMade "g-$when"
  # waiting: after the first answer; batch: while the first batch runs
  if [ "$when" = waiting ]; then
    for _ in $(seq 600); do [ -s out ] && break; sleep 0.1; done
    [ -s out ] || fail "no answer to the first line"
  fi
  kill -INT -- "-$leader"
  wait "$leader" || true
  [ "$(cat rc)" -eq 130 ] || fail "process-group SIGINT ($when): exit $(cat rc), expected 130"
  noScratch "g-$when" "process-group SIGINT ($when)"
  rm -f rc out
done

# | head -1: the first batch's answers fill head's input, head exits after
# one line, and the next batch's answers find no reader
mkdir h
set +o pipefail
yes "$zero" | head -200 | TMPDIR=$tmp/h "$bin" eval --world maze2.world | head -1 >first
rc=${PIPESTATUS[2]}
set -o pipefail
[ "$rc" -eq 141 ] || fail "| head -1: exit $rc, expected 141"
python3 -c "import json,sys; assert 'fitness' in json.load(open(sys.argv[1]))" first
noScratch h "| head -1"
echo "eval signals: ok"
