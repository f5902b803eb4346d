#!/usr/bin/env bash
# Every atomic writer of the command line (the run directory, render -o,
# replay --log, export -o) against planted symlinks: one at the target
# itself and one at each temporary name an older build would have used
# ("<name>.tmp.<pid>" for the next few hundred process ids), all pointing at
# a file outside the output directory. That file must keep its bytes, and
# every output must end up a regular file.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
mkdir out
printf 'precious\n' >victim
span=200

# symlinks to ../victim at out/NAME and at out/NAME.tmp.<pid> for the pids
# that the next processes will most likely get (made by one process, so
# planting uses up no pids itself)
plant() {
  python3 - "$span" "$@" <<'PY'
import os, sys
span, names = int(sys.argv[1]), sys.argv[2:]
for name in names:
    for p in [None] + list(range(os.getpid() + 1, os.getpid() + span)):
        link = "out/" + name + ("" if p is None else ".tmp.%d" % p)
        if os.path.lexists(link):
            os.unlink(link)
        os.symlink(os.path.relpath("victim", os.path.dirname(link)), link)
PY
}
check() {
  cmp -s victim <(printf 'precious\n') || fail "$1 wrote through a symlink into the victim"
  [[ -f "out/$2" && ! -L "out/$2" ]] || fail "$1: out/$2 is not a regular file"
  [[ -s "out/$2" ]] || fail "$1: out/$2 is empty"
  find out -name "$2.tmp.*" ! -type l | grep -q . && fail "$1 left a temporary file"
  find out -name "$2.tmp.*" -type l -delete
}

printf 'turn 30\nadvance 20\n' >p.plan
plant plan.txt
"$bin" export --plan p.plan --format text -o out/plan.txt
check "export -o" plan.txt
grep -qx 'advance 20' out/plan.txt || fail "export -o: wrong contents"

plant run.log
"$bin" replay --world obstacle1.world --plan p.plan --log out/run.log >/dev/null
check "replay --log" run.log

plant pic.png
"$bin" render --world obstacle1.world --log out/run.log -o out/pic.png
check "render -o" pic.png
head -c 8 out/pic.png | od -An -c | grep -q 'P   N   G' || fail "render -o: not a PNG"

mkdir out/run
plant run/summary.json run/convergence.csv run/best.chromosome run/best.plan run/best.log
"$bin" --world obstacle1.world --seed 1 --generations 1 --algorithm paper --out out/run --quiet >/dev/null
for f in summary.json convergence.csv best.chromosome best.plan best.log; do check "run directory" "run/$f"; done
python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['seed'] == 1" out/run/summary.json
echo "atomic cli: ok"
