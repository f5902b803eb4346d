#!/usr/bin/env bash
# batch.csv and batch.md with hostile world names: the csv's world column
# holds the name's very bytes (summary.json's \uXXXX escapes decoded, not
# stripped to letters), quoted where it has a comma, quote or line break;
# a name that a spreadsheet would run as a formula (= + - @ first) starts
# with a defusing '; batch.md keeps one row per world and algorithm (| and
# line breaks escaped); --expect against its own batch.csv passes.
# usage: batch_names.sh MICROGA SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$tmp"
names=($'n\nl"q"\t' $'u\u2028v\u00e9' '=HYPERLINK("x")|y' '+1|2' '@SUM(A1)' '-2+3' 'p|ipe`*_')
list=
for k in "${!names[@]}"; do
  cp -- "$src/worlds/obstacle1.world" "${names[$k]}.world"
  list+="${list:+,}${names[$k]}.world"
done
"$bin" batch --worlds "$list" --seeds 1 --generations 1 --moves 3 --robust 0 --jobs 2 --quiet \
  --out b >/dev/null 2>err.txt || fail "batch: $(cat err.txt)"
python3 - "${names[@]}" <<'PY' || fail "batch.csv / batch.md"
import csv, sys
names = sys.argv[1:]
def rows(path):
    return list(csv.DictReader(open(path, newline='', encoding='utf-8')))
got = [r['world'] for r in rows('b/batch.csv')]
want = []
for n in names:
    w = n + '.world'
    want.append("'" + w if w[0] in '=+-@' else w)
assert got == want, (got, want)
for d, n in (('b', len(names)),):
    md = open(d + '/batch.md', encoding='utf-8').read().split('\n')
    table = [l for l in md if l.startswith('| ') and '| microga |' in l]
    assert len(table) == 2 * n, table  # the summary table and Table 5
    for l in table:
        # cells split at unescaped | only
        cells = l.replace('\\|', '').split('|')
        assert len(cells) in (15, 14), (len(cells), l)
PY
"$bin" batch --worlds "$list" --seeds 1 --generations 1 --moves 3 --robust 0 --jobs 2 --quiet \
  --out b --expect b/batch.csv >/dev/null 2>err.txt || fail "--expect against its own batch.csv: $(cat err.txt)"
# the progress and failure lines reach a terminal: a name's escape
# sequences (here: set the window title, then red) come out as \xNN
esc=$'t\e]0;x\a\e[31m'
cp -- "$src/worlds/obstacle1.world" "$esc.world"
"$bin" batch --worlds "$esc.world" --seeds 1 --generations 1 --moves 3 --robust 0 --jobs 1 \
  --out e >/dev/null 2>err.txt || fail "batch with an escape in a name: $(cat err.txt)"
if grep -q $'\e' err.txt; then fail "an escape byte reached stderr: $(od -c err.txt | head)"; fi
grep -qF 'batch: 1/1 microga t\x1b]0;x\x07\x1b[31m seed 1: ' err.txt ||
  fail "no escaped progress line: $(od -c err.txt | head)"
# a run that fails (its directory is a file): the failure lines, and the
# run's own message, which reaches the terminal when batch.err cannot be made
mkdir -p f/microga
: > "f/microga/$esc-1"
rc=0
"$bin" batch --worlds "$esc.world" --seeds 1 --generations 1 --moves 3 --robust 0 --jobs 1 \
  --out f >/dev/null 2>err.txt || rc=$?
[ $rc -eq 1 ] || fail "a failed run: status $rc: $(cat err.txt)"
if grep -q $'\e' err.txt; then fail "an escape byte reached stderr: $(od -c err.txt | head)"; fi
grep -qF 'run microga/t\x1b]0;x\x07\x1b[31m-1 failed (exit 1)' err.txt ||
  fail "no escaped failure line: $(cat -v err.txt)"
rc=0
"$bin" batch --worlds "$esc.world,d/$esc.world" --seeds 1 --generations 1 --out e2 \
  >/dev/null 2>err.txt || rc=$?
[ $rc -eq 2 ] || fail "two worlds of one name: status $rc"
if grep -q $'\e' err.txt; then fail "an escape byte reached stderr: $(od -c err.txt | head)"; fi
grep -qF "both named 't\x1b]0;x\x07\x1b[31m'" err.txt || fail "duplicate names: $(cat err.txt)"
echo "batch_names: all checks passed"
