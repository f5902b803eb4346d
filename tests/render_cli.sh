#!/usr/bin/env bash
# `microga render` end to end on worlds/maze2.world and the fixture log
# tests/data/render/maze2-path.log, with no display: PNG signature and size,
# usage errors (2), bad inputs and foreign logs (3), unwritable output (1),
# and never a partial or temporary file left behind.
set -euo pipefail
bin=$1
src=$2
data="$src/tests/data/render"
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
render() { env -u DISPLAY "$bin" render "$@"; }

# width and height from the IHDR chunk, after checking the signature
png_size() {
  [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] || fail "$1 is not a PNG"
  local w h
  w=$(od -An -tu4 --endian=big -j 16 -N 4 "$1" | tr -d ' ')
  h=$(od -An -tu4 --endian=big -j 20 -N 4 "$1" | tr -d ' ')
  echo "${w}x${h}"
}

cd "$tmp"
render --world maze2.world --log "$data/maze2-path.log" -o top.png
[[ $(png_size top.png) == 1024x768 ]] || fail "top.png is $(png_size top.png)"
(( $(stat -c %s top.png) > 5000 )) || fail "top.png is too small"
render --world maze2.world -o persp.png --view perspective --size 320x200
[[ $(png_size persp.png) == 320x200 ]] || fail "persp.png is $(png_size persp.png)"
render --world maze2.world -o small.png --size 16x16
[[ $(png_size small.png) == 16x16 ]] || fail "small.png is $(png_size small.png)"
"$bin" render --help | grep -q -- "--view" || fail "render --help"
# the same scene gives the same bytes; another goal gives another picture
render --world maze2.world -o small2.png --size 16x16
cmp -s small.png small2.png || fail "two renders of one scene differ"
render --world maze2.world -o goal.png --size 16x16 --goal 1.5,0.5 --tolerance 0.5
! cmp -s small.png goal.png || fail "--goal did not move the goal"
rm small2.png goal.png
# --opt=value and an attached -oFILE give the same picture as --opt value
render --world=maze2.world --output=small3.png --size=16x16
render --world maze2.world -osmall4.png --size 16x16
cmp -s small.png small3.png || fail "--opt=value gave another picture"
cmp -s small.png small4.png || fail "-oFILE gave another picture"
rm small3.png small4.png

expect() { # status message-fragment args...
  local want=$1 msg=$2; shift 2
  local got=0
  render "$@" >out.txt 2>err.txt || got=$?
  [[ $got == "$want" ]] || fail "render $* exited $got, not $want: $(cat err.txt)"
  grep -q -- "$msg" err.txt || fail "render $*: message '$(cat err.txt)' lacks '$msg'"
  [[ ! -e bad.png ]] || fail "render $* left bad.png"
  [[ -z "$(ls -A | grep -v -x -e top.png -e persp.png -e small.png -e out.txt -e err.txt -e adir -e '.*\.log')" ]] ||
    fail "render $* left files: $(ls -A)"
}
expect 2 "size" --world maze2.world -o bad.png --size 15x600
expect 2 "size" --world maze2.world -o bad.png --size 800x
expect 2 "view" --world maze2.world -o bad.png --view side
expect 2 "goal" --world maze2.world -o bad.png --goal 1.5
expect 2 "tolerance" --world maze2.world -o bad.png --tolerance 0
expect 2 "unknown" --world maze2.world -o bad.png --frobnicate
expect 2 "needs" --world maze2.world
expect 2 "needs" -o bad.png
expect 2 "needs a value" --world maze2.world -o
expect 2 "empty string" --world maze2.world -o ''
expect 2 "empty string" --world '' -o bad.png
expect 2 "^microga: -o given twice$" --world maze2.world -o bad.png -o bad.png
expect 2 "^microga: --output given twice$" --world maze2.world -o bad.png --output=bad.png
expect 2 "^microga: --view given twice$" --world maze2.world -o bad.png --view top --view=top
expect 2 "unknown option '--siz'" --world maze2.world -o bad.png --siz 16x16
expect 3 "no-such.world" --world no-such.world -o bad.png
expect 3 "missing.log" --world maze2.world --log missing.log -o bad.png

# garbled: the final record cut off
head -n 20 "$data/maze2-path.log" >cut.log
expect 3 "cut.log" --world maze2.world --log cut.log -o bad.png
# a log recorded in another world
sed 's|^# world .*|# world worlds/obstacle1.world|' "$data/maze2-path.log" >other.log
expect 3 "obstacle1.world" --world maze2.world --log other.log -o bad.png
# a trajectory far outside the maze: not this world's log, whatever its header says
awk '!/^#/ && !/^final/ { $2 = $2 + 20 } { print }' OFS=' ' "$data/maze2-path.log" >far.log
expect 3 "far.log" --world maze2.world --log far.log -o bad.png
# unwritable: a missing directory, and a directory in the way of the output
expect 1 "bad.png" --world maze2.world -o missing-dir/bad.png
mkdir adir
expect 1 "adir" --world maze2.world -o adir
rmdir adir
echo "render cli: all checks passed"
