#!/usr/bin/env bash
# A hand-edited checkpoint is refused (3) before anything in it is used.
# Each edit the hardening review made: an edited ga.best_fit, ga.fit,
# seed, ga.evaluations, convergence value, generations, tolerance and
# ga.fit -5. As written, each fails the checksum ("checkpoint:LINE:
# checksum mismatch"); re-signed, as a careful editor (or a buggy older
# build) would leave it, each breaks an invariant a correct run keeps,
# named at its line. The intact checkpoint still resumes. An edited
# included model is named as the file that changed.
set -uo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
here=$(cd "$(dirname "$0")" && pwd)
cp "$here/../worlds/obstacle1.world" "$tmp/w.world"
cd "$tmp"
fail=0
"$bin" --world w.world --algorithm paper --seed 31 --generations 12 --cycle 4 --moves 3 \
  --quiet --out run 2> /dev/null &
pid=$!
for _ in $(seq 1200); do
  [ -e run/checkpoint ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
cp run/checkpoint good

# edit KEY: the file with KEY's values changed by python expression f(v, vals)
edit() {
  python3 - good "$@" > run/checkpoint <<'PY'
import sys
path, key, expr = sys.argv[1:4]
lines = open(path).read().split("\n")
idx = [i for i, l in enumerate(lines) if l.startswith(key + " ")][-1]
vals = lines[idx].split(" ")[1:]
lines[idx] = key + " " + eval(expr, {"vals": vals})
sys.stdout.write("\n".join(lines))
PY
}
bump='"%.17g" % (float(vals[0]) * 1.01) + " " + " ".join(vals[1:])'
try() { # name, message when re-signed, then the edit's arguments
  local name=$1 msg=$2; shift 2
  edit "$@"
  "$bin" --resume run --quiet > /dev/null 2> err
  local rc=$?
  if [ $rc -ne 3 ] || ! grep -q "^microga: run/checkpoint:[0-9]*: checksum mismatch$" err; then
    echo "FAIL: $name as edited: status $rc: $(cat err)"; fail=1
  fi
  [ -n "$msg" ] || return 0
  python3 "$here/resign_checkpoint.py" run/checkpoint
  "$bin" --resume run --quiet > /dev/null 2> err
  rc=$?
  if [ $rc -ne 3 ] || ! grep -q "^microga: run/checkpoint:[0-9]*: .*$msg" err; then
    echo "FAIL: $name re-signed: status $rc: $(cat err)"; fail=1
  fi
}
try best_fit "ga.best_fit: not the fitness the cache gives its plan" ga.best_fit "$bump"
try fit "ga.fit: not the fitness the cache gives its plan" ga.fit "$bump"
try fit_negative "ga.fit: not the fitness the cache gives its plan" ga.fit '"-5 " + " ".join(vals[1:])'
try seed "seed: the plans this seed starts from are not in the cache" seed 'str(int(vals[0]) + 1)'
try evaluations "ga.evaluations: not the last convergence row's evaluations" ga.evaluations \
  'str(int(vals[0]) + 70)'
try convergence "conv: the last row's best is not the state's best" conv \
  '" ".join(vals[:2] + ["%.17g" % (float(vals[2]) * 0.5)] + vals[3:])'
try generations_in_limits "" generations '"9999999"'
try generations "generations: beyond what the command line accepts" generations '"99999999"'
try tolerance "cache entry does not score as its pose does" tolerance '"5"'
try file_line "bad file 'zz' (hash and path)" file '"zz"'
try file_nopath "bad file '0123456789abcdef' (hash and path)" file '"0123456789abcdef"'

# the intact file resumes and finishes
cp good run/checkpoint
"$bin" --resume run --quiet || { echo "FAIL: the intact checkpoint did not resume"; fail=1; }
python3 -c "import json; s = json.load(open('run/summary.json')); assert s['generations'] == 12 and s['seed'] == 31, s" || fail=1
# an included model edited after the checkpoint: the resume names that
# file (the checkpoint records every file the world's load read), not the
# seed or the cache its changed results would contradict
mkdir -p models/wall
cat > models/wall/model.config <<'XML'
<?xml version="1.0"?>
<model><name>wall</name><sdf version="1.6">model.sdf</sdf></model>
XML
wall() { # length of the wall (m)
  cat > models/wall/model.sdf <<XML
<?xml version="1.0"?>
<sdf version="1.6"><model name="wall"><static>true</static><pose>0.5 0 0.1 0 0 0</pose>
<link name="link"><collision name="collision"><geometry><box><size>0.01 $1 0.2</size></box></geometry></collision></link>
</model></sdf>
XML
}
wall 0.75
sed -e '/<model name="obstacle_1">/,/<\/model>/c\    <include><uri>model://wall</uri></include>' \
  w.world > inc.world
export MICROGA_MODEL_PATH=$tmp/models
"$bin" --world inc.world --algorithm paper --seed 31 --generations 12 --cycle 4 --moves 3 \
  --quiet --out inc 2> /dev/null &
pid=$!
for _ in $(seq 1200); do
  [ -e inc/checkpoint ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
grep -q "^file [0-9a-f]\{16\} .*models/wall/model.sdf$" inc/checkpoint ||
  { echo "FAIL: the checkpoint does not record the wall's model.sdf: $(grep ^file inc/checkpoint)"; fail=1; }
cp -a inc inc.kept
wall 1.5
"$bin" --resume inc --quiet > /dev/null 2> err
rc=$?
if [ $rc -ne 3 ] || ! grep -q "^microga: inc/checkpoint: .*models/wall/model.sdf changed since the checkpoint was written; refusing to resume$" err; then
  echo "FAIL: an edited included model: status $rc: $(cat err)"; fail=1
fi
# the same bytes again: the run resumes
wall 0.75
rm -rf inc && mv inc.kept inc
"$bin" --resume inc --quiet 2> err || { echo "FAIL: the unedited include did not resume: $(cat err)"; fail=1; }
[ $fail -eq 0 ] && echo "resume edits: ok"
exit $fail
