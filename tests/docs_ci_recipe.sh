#!/usr/bin/env bash
# docs/batch.md's "Wiring it into any CI" recipe holds on its own reference:
# its two code blocks are taken from the page as written and run in a scratch
# git work tree with this build's microga first on the PATH. Step 1 makes the
# reference, step 2 must then exit 0 (the runs are kept, so it only reads);
# step 2 against a reference with one changed distance must exit 4; the
# page's --expect-reach floor must hold on the reference's reached count.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# the fenced blocks of the section, in order, with their list indent removed
python3 - "$src/docs/batch.md" "$tmp" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
section = text.split("### Wiring it into any CI", 1)[1].split("\n## ", 1)[0]
blocks = re.findall(r"^( *)```\n(.*?)^\1```", section, re.S | re.M)
if len(blocks) != 2:
    sys.exit(f"expected 2 code blocks in the CI recipe, found {len(blocks)}")
for k, (indent, body) in enumerate(blocks, 1):
    lines = [l[len(indent):] if l.startswith(indent) else l for l in body.splitlines()]
    open(f"{sys.argv[2]}/step{k}.sh", "w").write("\n".join(lines) + "\n")
EOF
grep -q -- '--expect-reach' "$tmp/step2.sh" || fail "step 2 has no --expect-reach"

mkdir -p "$tmp/bin" "$tmp/repo/tests"
ln -s "$(readlink -f "$bin")" "$tmp/bin/microga"
export PATH="$tmp/bin:$PATH"
cd "$tmp/repo"
git init -q . 2> /dev/null || fail "git init"

bash -e "$tmp/step1.sh" > "$tmp/step1.out" 2>&1 || { cat "$tmp/step1.out"; fail "step 1 exits $?"; }
[[ -s tests/expected-batch.csv ]] || fail "step 1 made no tests/expected-batch.csv"
git ls-files --error-unmatch tests/expected-batch.csv > /dev/null || fail "step 1 did not git add"
set +e
bash -e "$tmp/step2.sh" > "$tmp/step2.out" 2>&1
rc=$?
set -e
[[ $rc -eq 0 ]] || { cat "$tmp/step2.out"; fail "step 2 exits $rc on its own reference"; }
reached=$(python3 -c '
import csv, sys
print(sum(r["reached_goal"] == "true" for r in csv.DictReader(open(sys.argv[1]))))' \
  tests/expected-batch.csv)
runs=$(($(wc -l < tests/expected-batch.csv) - 1))

# a changed result in the reference: the check catches it (exit 4)
cp tests/expected-batch.csv "$tmp/good.csv"
python3 - tests/expected-batch.csv <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
rows[0]["best_distance_m"] = repr(float(rows[0]["best_distance_m"]) + 0.001)
w = csv.DictWriter(open(sys.argv[1], "w", newline=""), fieldnames=rows[0].keys(), lineterminator="\n")
w.writeheader()
w.writerows(rows)
EOF
set +e
bash -e "$tmp/step2.sh" > "$tmp/changed.out" 2>&1
rc=$?
set -e
[[ $rc -eq 4 ]] || { cat "$tmp/changed.out"; fail "step 2 exits $rc on a changed reference, not 4"; }
cp "$tmp/good.csv" tests/expected-batch.csv

# the page's reach floor is tight enough to mean something: one reached run
# fewer than the reference fails it
floor=$(grep -oE -- '--expect-reach [0-9]+/[0-9]+' "$tmp/step2.sh" | cut -d' ' -f2)
n=${floor%/*} m=${floor#*/}
(( reached * m >= n * runs )) || fail "the reference reaches $reached of $runs, below $floor"
(( (reached - 1) * m < n * runs )) ||
  echo "note: --expect-reach $floor passes with $((reached - 1)) of $runs reached too"
echo "docs_ci_recipe: ok (step 2 exits 0; $reached of $runs runs reach the goal; floor $floor)"
