#!/usr/bin/env bash
# Injected child failures (MICROGA_TEST_FAULT) do not stop a run: a crash,
# a hang past the time limit, an abort and a garbage log are counted by kind
# in summary.json, the run still finishes with status 0, and no scratch file
# or directory is left behind in TMPDIR. The same via microga eval.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/scratch"
export TMPDIR=$tmp/scratch
MICROGA_TEST_FAULT="crash:3,hang:5,abort:7,garbage:9,limit:1" \
  "$bin" --world maze2.world --algorithm paper --seed 7 --generations 2 --jobs 2 --quiet --out "$tmp/run" > /dev/null
python3 - "$tmp/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["failed_evaluations"] == 4, s
assert s["failed_by_kind"] == {"crash": 2, "exit": 0, "timeout": 1, "log": 1, "nan": 0}, s
assert s["generations"] == 2 and s["best_distance_m"] < 1e6
PY
[ -z "$(ls -A "$tmp/scratch")" ] || { echo "scratch left: $(ls -A "$tmp/scratch")"; exit 1; }
# eval: the failed line says why; the others are unaffected
c=$(printf '%0144d' 0)
printf '%s\n%s\n%s\n' "$c" "$c" "$c" | MICROGA_TEST_FAULT="kill:2" \
  "$bin" eval --world maze2.world --jobs 2 > "$tmp/eval.out"
python3 - "$tmp/eval.out" <<'PY'
import json, sys
r = [json.loads(l) for l in open(sys.argv[1])]
assert len(r) == 3 and r[1]["failure"] == "crash" and r[1]["fitness"] == 1e6
assert "failure" not in r[0] and r[0] == r[2]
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
