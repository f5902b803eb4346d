#!/usr/bin/env bash
# microga replay end to end: JSON output, chromosome file = bits = plan file,
# the state log (atomic, valid, identical on a second run), the human
# summary, and the exit status of each bad input.
# usage: replay_cli.sh MICROGA_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mg-replay-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect STATUS PATTERN -- command...: exit status and a stderr pattern
expect() {
  local want=$1 pattern=$2
  shift 3
  local rc=0
  "$@" >out.txt 2>err.txt || rc=$?
  [[ $rc == "$want" ]] || fail "$* exited $rc, expected $want: $(cat err.txt)"
  grep -q -- "$pattern" err.txt || fail "$*: stderr lacks '$pattern': $(cat err.txt)"
  [[ $want == 0 || ! -s out.txt ]] || fail "$*: failed but wrote to stdout"
}

# a chromosome whose plan stays clear of maze2's walls: every gene 0 except
# the advances' lowest bits -> turn -360 deg, advance 50/1023 cm, six times
bits=$(python3 -c "print(('0'*14 + '1' + '0'*9) * 6)")
echo "$bits" >c.chromosome
python3 - "$bits" >c.plan <<'EOF'
import sys
b = sys.argv[1]
def gene(at, n): return sum(int(b[at + i]) << i for i in range(n))
at = 0
for m in range(6):
    t = gene(at, 14); at += 14
    a = gene(at, 10); at += 10
    print("turn %.17g" % (-360 + t * 720 / (2**14 - 1)))
    print("advance %.17g" % (a * 50 / (2**10 - 1)))
EOF

"$bin" replay --world maze2.world --chromosome c.chromosome --json >file.json
"$bin" replay --world maze2.world --chromosome "$bits" --json >bits.json
"$bin" replay --world maze2.world --plan c.plan --json >plan.json
cmp file.json bits.json || fail "chromosome file and bits differ"
cmp file.json plan.json || fail "chromosome and its plan file differ"
python3 - file.json <<'EOF' || fail "bad JSON"
import json, math, sys
text = open(sys.argv[1]).read()
assert text.count("\n") == 1, "more than one line"
o = json.loads(text)
assert sorted(o) == sorted(["final_x", "final_y", "final_yaw_deg", "distance_m", "collided", "sim_seconds"]), o
assert o["collided"] is False, o
# six -360 deg turns and 6 x 0.49 mm of advance: close to the start
assert math.hypot(o["final_x"], o["final_y"]) < 0.01, o
assert abs(math.hypot(o["final_x"] - 2, o["final_y"]) - o["distance_m"]) < 1e-12, o
assert 6 < o["sim_seconds"] < 20, o
EOF

# into inner wall 1 (x = 0.5) at y = -0.2: collided, stopped on the near side
printf 'turn -30; advance 40; turn 30\nadvance 50\nadvance 50\n' >wall.plan
"$bin" replay --world maze2.world --plan wall.plan --json >wall.json
python3 -c '
import json, sys
o = json.load(open(sys.argv[1]))
assert o["collided"] is True and 0.40 < o["final_x"] < 0.5 - 0.058 + 0.003, o
' wall.json || fail "wall replay: $(cat wall.json)"

# the log: atomic, a valid state log, the same bytes on a second run
"$bin" replay --world maze2.world --chromosome "$bits" --log a.log >summary.txt
"$bin" replay --world maze2.world --chromosome "$bits" --log b.log --json >log.json
cmp a.log b.log || fail "two runs wrote different logs"
cmp log.json file.json || fail "--log changed the result"
ls | grep -q '\.tmp\.' && fail "temporary file left behind"
head -1 a.log | grep -qx '# microga statelog 1' || fail "log header"
tail -1 a.log | grep -q '^final ' || fail "log has no final record"
grep -q '^# record_period 1$' a.log || fail "replay logs every step"
records=$(grep -c '^[0-9-]' a.log)
[[ $records -gt 1000 ]] || fail "only $records records"
for want in 'final pose x' 'distance to goal (2.000, 0.000)' 'contact none' 'simulated' 'log a.log'; do
  grep -qF "$want" summary.txt || fail "summary lacks '$want': $(cat summary.txt)"
done

# bad input files: status 3 with file:line
printf 'turn 10\nadvance ten\n' >bad.plan
expect 3 'bad.plan:2:' -- "$bin" replay --world maze2.world --plan bad.plan
expect 3 'missing.plan' -- "$bin" replay --world maze2.world --plan missing.plan
expect 3 '--chromosome:1: the chromosome has 4 bits, not a whole number of 24-bit moves (at most 85)' -- \
  "$bin" replay --world maze2.world --chromosome 0101
expect 3 '--chromosome:1: the chromosome has 144 bits; 12 moves of 14 + 10 bits need 288' -- \
  "$bin" replay --world maze2.world --chromosome "$bits" --moves 12
expect 2 '--moves must be between 1 and 85' -- \
  "$bin" replay --world maze2.world --chromosome "$bits" --moves 86
expect 2 '--moves needs --chromosome' -- "$bin" replay --world maze2.world --plan c.plan --moves 6
echo "0101x" >bad.chromosome
expect 3 'bad.chromosome:1:' -- "$bin" replay --world maze2.world --chromosome bad.chromosome
expect 3 'missing.chromosome' -- "$bin" replay --world maze2.world --chromosome missing.chromosome
expect 3 'no-such.world' -- "$bin" replay --world no-such.world --plan c.plan
# bad command lines: status 2
expect 2 'exactly one of' -- "$bin" replay --world maze2.world
expect 2 'exactly one of' -- "$bin" replay --world maze2.world --plan c.plan --chromosome "$bits"
expect 2 'required' -- "$bin" replay --plan c.plan
expect 2 'unknown option' -- "$bin" replay --world maze2.world --plan c.plan --fast
expect 2 'unknown option' -- "$bin" replay --wor maze2.world --plan c.plan
expect 2 'unexpected argument' -- "$bin" replay --world maze2.world --plan c.plan extra
expect 2 '^microga: --plan given twice$' -- "$bin" replay --world maze2.world --plan c.plan --plan=c.plan
expect 2 '^microga: --json given twice$' -- "$bin" replay --world maze2.world --plan c.plan --json --json
expect 2 'takes no value' -- "$bin" replay --world maze2.world --plan c.plan --json=yes
expect 2 'empty string' -- "$bin" replay --world '' --plan c.plan
expect 2 'empty string' -- "$bin" replay --world maze2.world --plan c.plan --log=''
expect 2 'needs a value' -- "$bin" replay --world maze2.world --plan
# an unwritable log: runtime failure, nothing left behind
expect 1 'no-dir/x.log' -- "$bin" replay --world maze2.world --plan c.plan --log no-dir/x.log
[[ ! -e no-dir ]] || fail "created the log directory"
# --png draws the replayed trajectory: a 1024x768 PNG, with or without --log,
# and no temporary log left behind
"$bin" replay --world maze2.world --plan c.plan --png a.png >/dev/null || fail "replay --png"
[[ "$(head -c 8 a.png | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] || fail "not a PNG"
[[ "$(od -An -tu1 -j16 -N8 a.png | tr -s ' ')" == " 0 0 4 0 0 0 3 0" ]] || fail "PNG is not 1024x768"
"$bin" replay --world maze2.world --plan c.plan --log b.log --png b.png >/dev/null || fail "--log --png"
cmp -s a.png b.png || fail "the picture depends on --log"
[[ -z "$(ls | grep -v -e '^a\.' -e '^b\.' -e '\.plan$' -e '\.chromosome$' -e '\.txt$' -e '\.json$' -e '\.log$' || true)" ]] ||
  fail "left behind: $(ls)"
expect 1 'no-dir/x.png' -- "$bin" replay --world maze2.world --plan c.plan --png no-dir/x.png
# --size WxH sizes the picture as render's does; it needs --png
"$bin" replay --world maze2.world --plan c.plan --png s.png --size 320x200 >/dev/null || fail "--size"
[[ "$(od -An -tu1 -j16 -N8 s.png | tr -s ' ')" == " 0 0 1 64 0 0 0 200" ]] || fail "PNG is not 320x200"
rm -f s.png
expect 2 'needs --png' -- "$bin" replay --world maze2.world --plan c.plan --size 320x200
expect 2 'expects WxH' -- "$bin" replay --world maze2.world --plan c.plan --png s.png --size 8x8
[[ ! -e s.png ]] || fail "a refused --size wrote s.png"
"$bin" replay --help >out.txt 2>err.txt || fail "--help exited $?"
grep -q 'usage: microga replay' out.txt || fail "--help: no usage on stdout"
[[ ! -s err.txt ]] || fail "--help wrote to stderr"
expect 2 'unknown option' -- "$bin" replay --help --fast
# --opt=value is --opt value
"$bin" replay --world=maze2.world --plan=c.plan --json >eq.json || fail "--opt=value"
"$bin" replay --world maze2.world --plan c.plan --json >sp.json || fail "--opt value"
cmp -s eq.json sp.json || fail "--world=maze2.world differs from --world maze2.world"

# --log (or --png) naming one of the replay's inputs is refused before
# anything is written: the input keeps its bytes
cp "$src/worlds/maze2.world" own.world
cp c.plan keep.plan
cp c.chromosome keep.chromosome
ln -s keep.plan plan.link
ln own.world world.hardlink
refuse() { # refuse WHAT FILE -- command...
  local what=$1 file=$2
  shift 3
  cp "$file" before.bak
  expect 2 "is the $what input" -- "$@"
  cmp -s before.bak "$file" || fail "$*: overwrote $file"
}
refuse --plan keep.plan -- "$bin" replay --world maze2.world --plan keep.plan --log keep.plan
refuse --plan keep.plan -- "$bin" replay --world maze2.world --plan keep.plan --log plan.link
refuse --plan keep.plan -- "$bin" replay --world maze2.world --plan ./keep.plan --log="$tmp/keep.plan"
refuse --chromosome keep.chromosome -- \
  "$bin" replay --world maze2.world --chromosome keep.chromosome --log keep.chromosome
refuse --world own.world -- "$bin" replay --world own.world --plan keep.plan --log own.world
refuse --world own.world -- "$bin" replay --world own.world --plan keep.plan --log world.hardlink
refuse --world own.world -- "$bin" replay --world own.world --plan keep.plan --png own.world
refuse --log b.log -- "$bin" replay --world maze2.world --plan keep.plan --log b.log --png b.log
# a log that is another file, existing or not, is written
cp b.log other.log
"$bin" replay --world own.world --plan keep.plan --log other.log >/dev/null || fail "--log other.log"
head -c 64 other.log | grep -q . || fail "other.log empty"
echo "replay ok"
