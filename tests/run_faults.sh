#!/usr/bin/env bash
# Injected child failures (MICROGA_TEST_FAULT) do not stop a run, and a
# failed simulation runs once more in a fresh worker before it counts:
# - transient faults (a crash, a hang past the time limit, a garbage log,
#   none of them repeating on the retry) leave the run's result exactly that
#   of a run without faults, with failed_evaluations 0 and one extra
#   simulation per fault;
# - a fault that repeats on the retry is the result: counted by kind in
#   summary.json, the run still finishes with status 0;
# - no scratch file or directory is left behind in TMPDIR. The same via
#   microga eval.
# Simulation numbers: a batch's plans in input order, then its retries. The
# first batch is the 5 random chromosomes (sims 1-5); crash:3 and hang:5
# are retried as sims 6 and 7; the second batch starts at 8.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/scratch"
export TMPDIR=$tmp/scratch
run() {
  local name=$1 faults=$2
  MICROGA_TEST_FAULT="$faults" "$bin" --world maze2.world --algorithm paper --seed 7 --generations 2 \
    --jobs 2 --quiet --out "$tmp/$name" > /dev/null
  [ -z "$(ls -A "$tmp/scratch")" ] || { echo "$name: scratch left: $(ls -A "$tmp/scratch")"; exit 1; }
}
run clean ""
run transient "crash:3,hang:5,garbage:9,limit:1"
run repeated "crash:3,hang:5,crash:6,garbage:9,limit:1"
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
clean, transient, repeated = (json.load(open(f"{d}/{n}/summary.json"))
                              for n in ("clean", "transient", "repeated"))
zero = {"crash": 0, "exit": 0, "timeout": 0, "log": 0, "nan": 0}
assert clean["failed_evaluations"] == 0 and clean["simulations"] == 25, clean
# transient: retried away, the same run as without faults
assert transient["failed_evaluations"] == 0, transient
assert {k: transient["failed_by_kind"][k] for k in zero} == zero, transient
assert transient["simulations"] == clean["simulations"] + 3, transient
assert clean["failed_by_kind"]["retried"] == 0 and transient["failed_by_kind"]["retried"] == 3, transient
for k in ("best_distance_m", "best_chromosome", "evaluations", "generations"):
    assert transient[k] == clean[k], (k, transient[k], clean[k])
# repeated: sim 3's plan crashed again as sim 6 and is the failed one
assert repeated["failed_evaluations"] == 1, repeated
assert {k: repeated["failed_by_kind"][k] for k in zero} == dict(zero, crash=1), repeated
assert repeated["simulations"] == clean["simulations"] + 3, repeated
assert repeated["generations"] == 2 and repeated["best_distance_m"] < 1e6
PY
# eval: a repeated failure says why on its line; a transient one is retried
# away; the other lines are unaffected (sim 2's retry is sim 4)
c=$(printf '%0144d' 0)
printf '%s\n%s\n%s\n' "$c" "$c" "$c" | MICROGA_TEST_FAULT="kill:2,kill:4" \
  "$bin" eval --world maze2.world --jobs 2 > "$tmp/eval.out"
printf '%s\n%s\n%s\n' "$c" "$c" "$c" | MICROGA_TEST_FAULT="kill:2" \
  "$bin" eval --world maze2.world --jobs 2 > "$tmp/eval1.out"
python3 - "$tmp/eval.out" "$tmp/eval1.out" <<'PY'
import json, sys
r = [json.loads(l) for l in open(sys.argv[1])]
assert len(r) == 3 and r[1]["failure"] == "crash" and r[1]["fitness"] == 1e6, r
assert "failure" not in r[0] and r[0] == r[2]
t = [json.loads(l) for l in open(sys.argv[2])]
assert t == [r[0]] * 3, t
PY
[ -z "$(ls -A "$tmp/scratch")" ]
# a malformed fault specification is a usage error
set +e
MICROGA_TEST_FAULT="explode:1" "$bin" --world maze2.world --seed 1 --generations 1 --quiet \
  --out "$tmp/bad" > /dev/null 2> "$tmp/bad.err"
rc=$?
set -e
[ $rc -eq 2 ] && grep -q MICROGA_TEST_FAULT "$tmp/bad.err"
echo "faults: ok"
