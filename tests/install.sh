#!/usr/bin/env bash
# `cmake --install` gives a microga that works with no source tree present.
# A copy of the sources is configured with a scratch prefix, built and
# installed twice: into the prefix itself and into a DESTDIR staging tree
# (nothing exists at the compiled-in paths). Either binary finds its data
# beside itself, <prefix>/bin/../share/microga/worlds: the prefix binary even
# while the source copy it was built from still exists (its worlds/ must not
# shadow the installed ones); then the copy and its build are deleted, so no
# binary can fall back on the source's worlds/. Checks the installed files
# (binary, man page, worlds, the Tuk-Tuk model, the calibration), that
# `microga world --world maze2.world` loads the maze from an empty directory,
# that export and `replay --spread` use the installed calibration file (not
# the built-in figures) in the relocated tree, and that world exits 3 once
# the installed worlds are removed.
set -euo pipefail
src=$2
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
copy=$tmp/src build=$tmp/build prefix=$tmp/prefix stage=$tmp/stage

mkdir -p "$copy/bench" "$tmp/empty"
for item in CMakeLists.txt src include worlds docs scripts; do
  [[ -e "$src/$item" ]] && cp -R "$src/$item" "$copy/"
done
cp "$src/bench/CMakeLists.txt" "$src"/bench/*.c "$copy/bench/"
# the test's own environment must not point the binary at the source's worlds
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH MICROGA_SOURCE_DIR

cmake -S "$copy" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DMICROGA_TESTS=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix" > "$tmp/configure.txt"
cmake --build "$build" --target microga -j2 > "$tmp/build.txt"
cmake --install "$build" > "$tmp/install.txt"
DESTDIR=$stage cmake --install "$build" > "$tmp/install-destdir.txt"
# the source copy still exists: the installed binary reads its own worlds
(cd "$tmp/empty" && "$prefix/bin/microga" world --world maze2.world > "$tmp/world-beside.txt")
rm -rf -- "$copy" "$build"

check_tree() {  # ROOT: the installed prefix, under DESTDIR or not
  local root=$1
  [[ -x "$root/bin/microga" ]] || { echo "FAIL: no $root/bin/microga"; exit 1; }
  cmp "$src/docs/microga.1" "$root/share/man/man1/microga.1"
  for w in "$src"/worlds/*.world "$src/worlds/models/tuktuk/model.sdf" \
           "$src/worlds/calibration/tuktuk-default.cal"; do
    cmp "$w" "$root/share/microga/worlds/${w#"$src/worlds/"}"
  done
}

run_world() {  # BINARY OUT: `microga world --world maze2.world` from an empty directory
  (cd "$tmp/empty" && "$1" world --world maze2.world > "$2")
}

check_output() {  # OUT DIR: the maze and the robot were loaded from the worlds in DIR
  grep -qxF "world maze2 ($2/maze2.world)" "$1" &&
    grep -qF "($2/models/tuktuk/model.sdf)" "$1" &&
    grep -qxF 'obstacles 6' "$1" && grep -qxF 'goal 2 0 tolerance 0.2 m' "$1" ||
    { echo "FAIL: maze2 not loaded from $2:"; cat "$1"; exit 1; }
}

# 1. installed into the configured prefix: the compiled-in install directory
check_tree "$prefix"
check_output "$tmp/world-beside.txt" "$prefix/bin/../share/microga/worlds"
run_world "$prefix/bin/microga" "$tmp/world-prefix.txt"
check_output "$tmp/world-prefix.txt" "$prefix/bin/../share/microga/worlds"
rm -rf -- "$prefix"

# 2. staged through DESTDIR: nothing at the prefix, the worlds beside the binary
root=$stage$prefix
check_tree "$root"
run_world "$root/bin/microga" "$tmp/world-stage.txt"
check_output "$tmp/world-stage.txt" "$root/bin/../share/microga/worlds"

# the relocated tree's calibration file, not the figures built in
cal=$root/bin/../share/microga/worlds/calibration/tuktuk-default.cal
printf 'turn 10\nadvance 20\n' > "$tmp/empty/two.plan"
(cd "$tmp/empty" && "$root/bin/microga" export --plan two.plan --format json > "$tmp/export.json")
grep -qF "\"calibration\": {\"source\": \"$cal\"" "$tmp/export.json" ||
  { echo "FAIL: export did not use $cal:"; grep calibration "$tmp/export.json"; exit 1; }
(cd "$tmp/empty" && "$root/bin/microga" replay --world maze2.world --plan two.plan --spread 2 \
   --jobs 1 > "$tmp/spread.txt")
grep -qF "spread $cal:" "$tmp/spread.txt" ||
  { echo "FAIL: replay --spread did not use $cal:"; cat "$tmp/spread.txt"; exit 1; }

# without its installed worlds the same binary finds no maze: exit 3
rm -rf -- "$root/share/microga/worlds"
set +e
run_world "$root/bin/microga" "$tmp/world-none.txt" 2> "$tmp/world-none.err"
rc=$?
set -e
[[ $rc -eq 3 ]] || { echo "FAIL: exit $rc without installed worlds"; cat "$tmp/world-none.err"; exit 1; }
grep -q 'maze2.world: world file not found' "$tmp/world-none.err"
echo "install: ok"
