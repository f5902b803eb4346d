#!/usr/bin/env bash
# Plans of more than six moves end to end: a short --moves 12 run on
# obstacle1 writes a 288-bit best.chromosome; `replay --chromosome` (which
# decodes as many moves as the bits hold) and `replay --plan` of its text
# export end at exactly the final pose of the run's best.log; every export
# format takes the chromosome (json with 24 commands, the ARSDK program
# compiles against the stand-in library, the node-sumo program parses);
# and the run stopped with SIGTERM after its first checkpoint and resumed
# gives the same best.chromosome, best.log and convergence as the
# uninterrupted run.
# usage: moves_long.sh MICROGA SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cp "$src/worlds/obstacle1.world" "$tmp/w.world"
cd "$tmp"
# microga checkpoints every 10 generations: 16 leave 6 to resume
args=(--world w.world --seed 5 --generations 16 --moves 12 --robust 0)

"$bin" "${args[@]}" --jobs 2 --quiet --export json --out full
bits=$(grep -v '^#' full/best.chromosome | tr -d '\n')
[ ${#bits} -eq 288 ] || fail "best.chromosome has ${#bits} bits, want 288"
[ "$(grep -c '^turn ' full/best.plan)" -eq 12 ] || fail "best.plan lacks 12 turns"

# the final x, y of best.log (the run's simulation of its best plan)
read -r want_x want_y < <(awk '$1 == "final" {print $3, $4}' full/best.log)
[ -n "$want_x" ] || fail "best.log has no final record"
pose() { # replay args... -> "x y"
  "$bin" replay --world w.world "$@" --json |
    python3 -c 'import json, sys; r = json.load(sys.stdin); print("%.17g %.17g" % (r["final_x"], r["final_y"]))'
}
grep -q '"collided": false' full/summary.json || fail "the best plan collided: pick another seed"
got=$(pose --chromosome full/best.chromosome)
[ "$got" = "$want_x $want_y" ] || fail "replay --chromosome ends at $got, best.log at $want_x $want_y"
[ "$(pose --chromosome full/best.chromosome --moves 12)" = "$got" ] || fail "--moves 12 differs"

"$bin" export --chromosome full/best.chromosome --format text -o best.plan
got=$(pose --plan best.plan)
[ "$got" = "$want_x $want_y" ] || fail "replay of the text export ends at $got, best.log at $want_x $want_y"
python3 - full/best.json <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
cmds = doc["commands"]
assert len(cmds) == 24, len(cmds)
assert [c["type"] for c in cmds[:2]] == ["turn", "advance"], cmds[:2]
PY
"$bin" export --chromosome "$bits" --format arsdk -o plan.c
"${CC:-cc}" -std=c11 -Wall -Wextra -Werror -I "$src/tests/arsdk_stub" -o plan plan.c \
  "$src/tests/arsdk_stub/arsdk_stub.c"
./plan >calls.txt || fail "the ARSDK program failed"
"$bin" export --chromosome "$bits" --format node-sumo -o plan.js
if command -v node >/dev/null; then node --check plan.js || fail "node-sumo export does not parse"; fi

"$bin" "${args[@]}" --jobs 2 --quiet --out part 2>part.err &
pid=$!
for _ in $(seq 1200); do
  [ -e part/checkpoint ] && break
  sleep 0.05
done
kill -TERM $pid
rc=0
wait $pid || rc=$?
[ $rc -eq 143 ] || fail "interrupted run: status $rc, want 143: $(cat part.err)"
grep -qx "moves 12" part/checkpoint || fail "the checkpoint does not record 12 moves"
"$bin" --resume part --jobs 1 --quiet
cmp full/best.chromosome part/best.chromosome
cmp full/best.log part/best.log
cmp <(cut -d, -f1-5 full/convergence.csv) <(cut -d, -f1-5 part/convergence.csv)
echo "moves 12: replay, export and resume ok"
