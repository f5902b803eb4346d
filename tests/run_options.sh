#!/usr/bin/env bash
# The optimiser run's command line: "--flag=value" is "--flag value" (the
# same run, bit for bit); a flag given twice, an abbreviated or unknown
# flag, a stray argument and an empty file name are usage errors (2, one
# line); --moves states the limit it enforces; a summary that cannot be
# written to stdout (/dev/full) is a runtime failure (1).
set -uo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail=0
expect() { # status, message (grep -x pattern), then the arguments
  local want=$1 msg=$2; shift 2
  "$bin" "$@" > out 2> err < /dev/null
  local rc=$?
  if [ $rc -ne "$want" ] || [ "$(wc -l < err)" -ne 1 ] || ! grep -qx -- "$msg" err || [ -s out ]; then
    echo "FAIL: microga $* -> $rc (want $want, '$msg'): $(cat err)"; fail=1
  fi
}
w=(--world obstacle1.world --out "$tmp/bad")
expect 2 "microga: --seed given twice" "${w[@]}" --seed 1 --seed 1
expect 2 "microga: --seed given twice" "${w[@]}" --seed=1 --seed 2
expect 2 "microga: --quiet given twice" "${w[@]}" --quiet --quiet
expect 2 "microga: --world given twice" "${w[@]}" --world obstacle1.world
expect 2 "microga: --world needs a value, not an empty string" --world ""
expect 2 "microga: --world needs a value, not an empty string" --world=
expect 2 "microga: --out needs a value, not an empty string" --world obstacle1.world --out=
expect 2 "microga: --resume needs a value, not an empty string" --resume ""
expect 2 "microga: --moves must be between 1 and 85, not 86" "${w[@]}" --moves 86
expect 2 "microga: --moves must be between 1 and 85, not 256" "${w[@]}" --moves=256
expect 2 "microga: unknown option '--wor' (try --help; did you mean --world?)" --wor obstacle1.world
expect 2 "microga: unexpected argument 'extra' (try --help)" "${w[@]}" extra
expect 2 "microga: --png takes no value" "${w[@]}" --png=yes
expect 2 "microga: --seed needs a value" "${w[@]}" --seed
expect 2 "microga: --algorithm expects paper or microga, not 'best'" "${w[@]}" --algorithm=best
[ ! -e "$tmp/bad" ] || { echo "FAIL: a usage error left a run directory"; fail=1; }
# 85 moves pass the parser: what stops this run is the missing world (3)
"$bin" --world no-such.world --seed 1 --moves 85 > out 2> err
rc=$?
[ $rc -eq 3 ] || { echo "FAIL: --moves 85: status $rc: $(cat err)"; fail=1; }

# --flag=value and --flag value: the same run
"$bin" --world obstacle1.world --algorithm paper --seed 4 --generations 2 --cycle 1 --quiet \
  --out a || fail=1
"$bin" --world=obstacle1.world --algorithm=paper --seed=4 --generations=2 --cycle=1 --quiet \
  --out=b || fail=1
for f in best.chromosome best.plan convergence.csv; do
  if [ "$f" = convergence.csv ]; then cmp -s <(cut -d, -f1-5 a/$f) <(cut -d, -f1-5 b/$f)
  else cmp -s a/$f b/$f; fi || { echo "FAIL: --flag=value changed $f"; fail=1; }
done
grep -q '"evaluations": 28,' b/summary.json || { echo "FAIL: $(grep evaluations b/summary.json)"; fail=1; }

# the summary to a full stdout: status 1 with the reason, the run's files written
if [ -w /dev/full ]; then
  "$bin" --world obstacle1.world --seed 4 --generations 1 --out full > /dev/full 2> err
  rc=$?
  [ $rc -eq 1 ] && grep -qx "microga: cannot write the summary to standard output: No space left on device" err ||
    { echo "FAIL: summary to /dev/full: status $rc: $(cat err)"; fail=1; }
  [ -s full/summary.json ] && [ ! -e full/checkpoint ] || { echo "FAIL: /dev/full run left no summary"; fail=1; }
fi
[ $fail -eq 0 ] && echo "run options: ok"
exit $fail
