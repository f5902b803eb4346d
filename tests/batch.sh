#!/usr/bin/env bash
# microga batch end to end (serial): usage errors exit 2 (the run's
# option layer: abbreviations and the run's out-of-range values refused
# before any directory exists); a 2 worlds x 1
# seed x 2 algorithms batch writes every run directory, batch.csv rows that
# match each run's own files, batch.md rows; a batch run equals the same run
# started by hand; a rerun keeps every run (no file rewritten); --expect
# against its own batch.csv exits 0, and after one chromosome is changed
# exits 4 naming that run; --expect-reach; a changed world file redoes its
# runs (batch_resume.sh: an interrupted batch resumed).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cp "$(dirname "$0")/../worlds/obstacle1.world" "$tmp/o1.world"
cp "$(dirname "$0")/../worlds/maze2.world" "$tmp/m2.world"
cd "$tmp"

usage() { # expected message fragment, then arguments
  local want=$1 rc=0
  shift
  "$bin" batch "$@" > /dev/null 2> usage.err || rc=$?
  [ $rc -eq 2 ] || fail "batch $*: status $rc, want 2"
  grep -q -- "$want" usage.err || fail "batch $*: '$(cat usage.err)' does not say '$want'"
}
usage "--seeds given twice" --worlds o1.world --seeds 1 --seeds 2 --out x
usage "unknown option" --worlds o1.world --seeds 1 --out x --bogus
usage "--out needs a value, not an empty string" --worlds o1.world --seeds 1 --out=
# one option layer with the run's: no abbreviation (--world is not --worlds),
# the run's ranges, all checked before any directory is made
usage "unknown option '--world' (try microga batch --help; did you mean --worlds?)" --world o1.world --seeds 1 --out x
usage "unknown option '--see'" --worlds o1.world --see 1 --out x
usage "--moves must be between 1 and 85, not 86" --worlds o1.world --seeds 1 --moves 86 --out x
usage "--tolerance must be greater than 0 metres" --worlds o1.world --seeds 1 --tolerance 0 --out x
usage "--generations must be between" --worlds o1.world --seeds 1 --generations 0 --out x
usage "--robust must be between 0 and 256" --worlds o1.world --seeds 1 --robust 257 --out x
usage "expects A-B" --worlds o1.world --seeds 3-x --out x
usage "seed 2 given twice" --worlds o1.world --seeds 1-3,2 --out x
usage "expects microga and/or paper" --worlds o1.world --seeds 1 --algorithms cmaes --out x
usage "are required" --worlds o1.world --seeds 1
usage "--expect-reach expects" --worlds o1.world --seeds 1 --out x --expect-reach 3/2
usage "--robust needs --algorithms microga" --worlds o1.world --seeds 1 --algorithms microga,paper --robust 4 --out x
[ ! -e x ] || fail "a usage error created the output directory"

# --opt=value and --opt value both work
args=(--worlds=o1.world,m2.world --seeds 1 --algorithms=microga,paper --generations 1 --moves=3 --out b)
"$bin" batch "${args[@]}" --jobs 2 > first.out 2> first.err || fail "batch: $(cat first.err)"
[ "$(grep -c '^batch: [0-9]/4 ' first.err)" -eq 4 ] || fail "want 4 progress lines: $(cat first.err)"
grep -q 'ETA' first.err || fail "progress lines carry no ETA"
python3 - <<'EOF' || fail "batch.csv does not match the run directories"
import csv, json
rows = list(csv.DictReader(open('b/batch.csv')))
assert len(rows) == 4, len(rows)
keys = [(r['algorithm'], r['world'], r['seed']) for r in rows]
# canonical order: algorithms, then worlds, then seeds, as given
assert keys == [(a, w, s) for a in ('microga', 'paper') for w in ('o1.world', 'm2.world')
                for s in ('1',)], keys
for r in rows:
    d = 'b/%s/%s-%s' % (r['algorithm'], r['world'].split('.')[0], r['seed'])
    s = json.load(open(d + '/summary.json'))
    assert open(d + '/best.chromosome').read().splitlines()[-1] == r['best_chromosome'], d
    assert float(r['best_distance_m']) == s['best_distance_m'], d
    assert int(r['evaluations']) == s['evaluations'] and s['jobs'] == 1, d
    assert r['reached_goal'] == ('true' if s['reached_goal'] else 'false'), d
    # microga runs optimise for the robot's spread by default, paper runs never
    assert int(r['robust']) == s['robust'] == (16 if r['algorithm'] == 'microga' else 0), d
    assert (r['spread_success_rate'] == '') == (r['algorithm'] == 'paper'), d
    assert r['host'] and open(d + '/batch.host').read().strip() == r['host'], d
    assert 'options --generations 1 --moves 3\n' in open(d + '/batch.run').read(), d
EOF
for w in o1 m2; do
  for a in microga paper; do
    grep -q "^| $w | $a | 1 | [0-1]/1 | " b/batch.md || fail "batch.md has no row for $w/$a: $(cat b/batch.md)"
  done
done
grep -q "Table 5" b/batch.md || fail "batch.md has no Table 5 statistics"
if command -v gnuplot > /dev/null; then
  [ "$(head -c 4 b/convergence.png | tail -c 3)" = PNG ] || fail "no convergence.png from gnuplot"
fi

# a batch run is the run a user starts by hand
"$bin" --world m2.world --seed 1 --algorithm paper --generations 1 --moves 3 --jobs 1 --quiet --out hand
cmp hand/best.chromosome b/paper/m2-1/best.chromosome || fail "batch and hand runs differ"
cmp <(cut -d, -f1-5 hand/convergence.csv) <(cut -d, -f1-5 b/paper/m2-1/convergence.csv) ||
  fail "batch and hand convergence differ"

# a rerun redoes nothing
before=$(stat -c %Y.%i b/*/*/summary.json | md5sum)
# convergence.png only where gnuplot drew it: an unmatched glob would make
# stat fail and end the test on a machine without gnuplot
drawn=(b/batch.*)
[ -f b/convergence.png ] && drawn+=(b/convergence.png)
outputs=$(stat -c %Y.%i "${drawn[@]}")
start=$(date +%s.%N)
"$bin" batch "${args[@]}" --jobs 2 --expect b/batch.csv > rerun.out 2> rerun.err ||
  fail "rerun against its own batch.csv: $(cat rerun.err)"
end=$(date +%s.%N)
grep -q "4 of 4 runs kept" rerun.err || fail "rerun did not keep the runs: $(cat rerun.err)"
[ "$(stat -c %Y.%i b/*/*/summary.json | md5sum)" = "$before" ] || fail "rerun rewrote a summary"
[ "$(stat -c %Y.%i "${drawn[@]}")" = "$outputs" ] || fail "rerun redrew the batch files"
echo "rerun of 4 kept runs: $(python3 -c "print('%.2f' % ($end - $start))") s"

# summaries are read as JSON, not by their layout: laid out anew (one line,
# keys sorted), the runs are still kept and give the same batch.csv
cp -a b relaid
rm relaid/batch.csv relaid/batch.md
python3 - <<'EOF'
import glob, json
for p in glob.glob('relaid/*/*/summary.json'):
    s = json.load(open(p))
    json.dump(s, open(p, 'w'), sort_keys=True, separators=(',', ':'))
EOF
"$bin" batch "${args[@]::${#args[@]}-2}" --out relaid > /dev/null 2> relaid.err || fail "relaid: $(cat relaid.err)"
grep -q "4 of 4 runs kept" relaid.err || fail "relaid summaries were not kept: $(cat relaid.err)"
cmp b/batch.csv relaid/batch.csv || fail "relaid summaries give another batch.csv"

# one changed chromosome: exit 4, that run named
python3 - <<'EOF'
import csv
rows = list(csv.reader(open('b/batch.csv')))
col = rows[0].index('best_chromosome')
r = rows[1 + 3]  # paper, m2.world, seed 1
r[col] = ('1' if r[col][0] == '0' else '0') + r[col][1:]
csv.writer(open('expected.csv', 'w'), lineterminator='\n').writerows(rows)
EOF
rc=0
"$bin" batch "${args[@]}" --expect expected.csv > regress.out 2> regress.err || rc=$?
[ $rc -eq 4 ] || fail "a changed chromosome: status $rc, want 4: $(cat regress.err)"
grep -q "^| paper | m2.world | 1 | .* | best_chromosome |$" regress.out ||
  fail "the regression table does not name paper/m2.world/1: $(cat regress.out)"
[ "$(grep -c '^| \(paper\|microga\) |' regress.out)" -eq 1 ] || fail "more than one run named: $(cat regress.out)"
grep -q "1 of 4 runs differ" regress.err || fail "$(cat regress.err)"

# --expect-reach: none of these short runs reaches the goal
rc=0
"$bin" batch "${args[@]}" --expect-reach 1/4 > /dev/null 2> reach.err || rc=$?
[ $rc -eq 4 ] || fail "--expect-reach 1/4 with 0 reached: status $rc, want 4"
"$bin" batch "${args[@]}" --expect-reach 0/4 > /dev/null 2>&1 || fail "--expect-reach 0/4 failed"
# a 2.5 m tolerance is reached at once; a robust run's validated success
# rate goes into batch.csv and batch.md
"$bin" batch --worlds o1.world --seeds 5 --generations 1 --moves 3 --tolerance 2.5 --robust 2 \
  --out wide --expect-reach 1/1 --quiet > /dev/null || fail "--expect-reach 1/1 with a reached run failed"
python3 -c "
import csv, json; r = list(csv.DictReader(open('wide/batch.csv')))[0]
assert r['reached_goal'] == 'true' and int(r['evaluations_to_goal']) > 0 and r['time_to_goal_s'], r
s = json.load(open('wide/microga/o1-5/summary.json'))
assert s['spread_samples'] == 200 and float(r['spread_success_rate']) == s['spread_success_rate'], r
assert r['robust'] == '2', r" || fail "a reached robust run has no evaluations_to_goal or spread rate"
grep -q "^| o1 | microga | 1 | 1/1 | .* | [01]\.[0-9]\{3\} |$" wide/batch.md ||
  fail "batch.md has no spread success median: $(cat wide/batch.md)"

# a changed world file redoes that world's runs only
echo "<!-- edited -->" >> o1.world
"$bin" batch "${args[@]}" --jobs 2 > /dev/null 2> edited.err || fail "$(cat edited.err)"
grep -q "2 of 4 runs kept" edited.err || fail "an edited world: $(cat edited.err)"
[ "$(grep -c '^batch: [0-9]/2 [a-z]* o1 ' edited.err)" -eq 2 ] || fail "o1 not redone: $(cat edited.err)"

echo "ok"
