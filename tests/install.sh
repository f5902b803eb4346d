#!/usr/bin/env bash
# `cmake --install` gives a microga that works with no source tree present.
# A copy of the sources is configured with a scratch prefix, built and
# installed twice: into the prefix itself (the binary finds the worlds through
# the install directory compiled into it) and into a DESTDIR staging tree
# (nothing exists at the compiled-in paths, so it finds them beside itself,
# <prefix>/bin/../share/microga/worlds). The copy and its build are deleted
# before either binary runs, so neither can fall back on the source's worlds/.
# Checks the installed files (binary, man page, worlds, the Tuk-Tuk model),
# that `microga world --world maze2.world` loads the maze from an empty
# directory, and that it exits 3 once the installed worlds are removed.
set -euo pipefail
src=$2
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
copy=$tmp/src build=$tmp/build prefix=$tmp/prefix stage=$tmp/stage

mkdir -p "$copy/bench" "$tmp/empty"
for item in CMakeLists.txt src include worlds docs cmake; do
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
run_world "$prefix/bin/microga" "$tmp/world-prefix.txt"
check_output "$tmp/world-prefix.txt" "$prefix/share/microga/worlds"
rm -rf -- "$prefix"

# 2. staged through DESTDIR: nothing at the prefix, the worlds beside the binary
root=$stage$prefix
check_tree "$root"
run_world "$root/bin/microga" "$tmp/world-stage.txt"
check_output "$tmp/world-stage.txt" "$root/bin/../share/microga/worlds"

# without its installed worlds the same binary finds no maze: exit 3
rm -rf -- "$root/share/microga/worlds"
set +e
run_world "$root/bin/microga" "$tmp/world-none.txt" 2> "$tmp/world-none.err"
rc=$?
set -e
[[ $rc -eq 3 ]] || { echo "FAIL: exit $rc without installed worlds"; cat "$tmp/world-none.err"; exit 1; }
grep -q 'maze2.world: world file not found' "$tmp/world-none.err"
echo "install: ok"
