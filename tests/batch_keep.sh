#!/usr/bin/env bash
# What a batch keeps: a finished run is kept only while its batch.run
# matches, and batch.run holds the build id, the hash of every file its
# world's load read (the world, each include's model.config and model.sdf)
# and the defaults the run resolves (--robust when not given). Editing an
# included model's model.sdf or model.config redoes the run, so --expect
# can no longer pass on a result the current files would not give; a run
# recorded under another build id is redone; scripts/build_id.cmake changes
# the id with any source edit and keeps it (and its file) otherwise.
# usage: batch_keep.sh MICROGA SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$tmp"

# a world whose only obstacle is an included model://wall
mkdir -p models/wall
cat >models/wall/model.config <<'XML'
<?xml version="1.0"?>
<model><name>wall</name><sdf version="1.6">model.sdf</sdf></model>
XML
wall() { # length of the wall (m)
  cat >models/wall/model.sdf <<XML
<?xml version="1.0"?>
<sdf version="1.6"><model name="wall"><static>true</static><pose>0.5 0 0.1 0 0 0</pose>
<link name="link"><collision name="collision"><geometry><box><size>0.01 $1 0.2</size></box></geometry></collision></link>
</model></sdf>
XML
}
wall 0.75
sed -e '/<model name="obstacle_1">/,/<\/model>/c\    <include><uri>model://wall</uri></include>' \
  "$src/worlds/obstacle1.world" >w.world
grep -q 'model://wall' w.world || fail "the test world has no include"
export MICROGA_MODEL_PATH=$tmp/models
batch() { "$bin" batch --worlds w.world --seeds 1 --algorithms microga,paper --generations 2 \
  --moves 3 --jobs 2 --robust 0 "$@"; }
batch --out b >/dev/null 2>err.txt || fail "batch: $(cat err.txt)"
cp b/batch.csv first.csv
settings=b/microga/w-1/batch.run
for f in w.world models/wall/model.config models/wall/model.sdf; do
  grep -q "^file [0-9a-f]\{16\} .*$f\$" "$settings" || fail "batch.run lists no hash of $f: $(cat "$settings")"
done
grep -q "^build [0-9a-f]\{16\}$" "$settings" || fail "batch.run has no build id: $(cat "$settings")"
batch --out b --expect first.csv >/dev/null 2>err.txt || fail "rerun: $(cat err.txt)"
grep -q "2 of 2 runs kept" err.txt || fail "an unchanged rerun kept nothing: $(cat err.txt)"

# the included wall, longer: both runs are redone, never kept
wall 1.5
rc=0
batch --out b --expect first.csv >/dev/null 2>err.txt || rc=$?
! grep -q "runs kept" err.txt || fail "runs kept after the included model.sdf changed: $(cat err.txt)"
[[ $rc -eq 4 ]] || fail "--expect after the model.sdf edit: exit $rc, want 4 (a longer wall changes both results): $(cat err.txt)"
# model.config alone (same model file named): redone too
sed -i 's|<name>wall</name>|<name>wall</name><description>edited</description>|' models/wall/model.config
batch --out b >/dev/null 2>err.txt || fail "rerun: $(cat err.txt)"
! grep -q "runs kept" err.txt || fail "runs kept after model.config changed: $(cat err.txt)"

# a run recorded under another build id is redone
sed -i 's/^build .*/build 0123456789abcdef/' "$settings"
batch --out b >/dev/null 2>err.txt || fail "rerun: $(cat err.txt)"
grep -q "1 of 2 runs kept" err.txt || fail "a run of another build was kept: $(cat err.txt)"
grep -q "^build 0123456789abcdef" "$settings" && fail "the other build's batch.run was kept"

# the defaults a run resolves are part of its definition
"$bin" batch --worlds w.world --seeds 1 --algorithms microga,paper --generations 1 --moves 3 \
  --jobs 2 --out d >/dev/null 2>err.txt || fail "batch without --robust: $(cat err.txt)"
grep -qx "robust 16 (default)" d/microga/w-1/batch.run ||
  fail "batch.run of a microga run without --robust: $(cat d/microga/w-1/batch.run)"
grep -qx "robust 0 (default)" d/paper/w-1/batch.run ||
  fail "batch.run of a paper run without --robust: $(cat d/paper/w-1/batch.run)"
! grep -q "^robust " "$settings" || fail "--robust given, yet a default recorded"

# the build id: any source edit changes it, and an unchanged tree keeps it
mkdir -p tree/src tree/include
cp "$src/CMakeLists.txt" tree/
cp -r "$src/src/base" tree/src/
id() { cmake -DSOURCE_DIR="$tmp/tree" -DOUT="$tmp/id.h" "-DTOOLCHAIN=$1" -P "$src/scripts/build_id.cmake"
  sed -n 's/^#define MICROGA_BUILD_ID "\(.*\)"$/\1/p' "$tmp/id.h"; }
if command -v cmake >/dev/null; then
  a=$(id gcc)
  touch -d '2000-01-01' id.h
  [[ $(id gcc) == "$a" ]] || fail "the build id changed without an edit"
  [[ $(stat -c %Y id.h) -eq $(date -d 2000-01-01 +%s) ]] || fail "an unchanged id rewrote its header"
  echo '/* edit */' >>tree/src/base/rng.c
  [[ $(id gcc) != "$a" ]] || fail "a source edit kept the build id"
  [[ $(id clang) != "$(id gcc)" ]] || fail "another toolchain kept the build id"
fi
echo "batch_keep: all checks passed"
