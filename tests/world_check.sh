#!/usr/bin/env bash
# Worlds in which no plan can be good are refused with exit 3 and the
# offending element's file:line, by `microga world` and by the optimiser:
# a start inside an obstacle, a goal inside an obstacle, a goal tolerance
# that already holds the start (radius 1e6), a physics step of 1e-9 s and
# upward gravity. The shipped world itself passes. A robot closed in by
# walls (no way to the goal keeps its bounding radius clear) is a warning
# with the robot's file:line, not a refusal: both commands exit 0 and the
# optimiser still runs; one open side of the ring and the warning goes.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
export MICROGA_MODEL_PATH=$src/worlds/models
fail() { echo "FAIL: $*"; exit 1; }
# variant NAME FROM TO: obstacle1.world with FROM replaced by TO; prints the
# line of the first line of TO (or of ANCHOR, when given) in the new file
variant() {
  python3 - "$src/worlds/obstacle1.world" "$tmp/$1.world" "$2" "$3" "${4:-}" <<'PY'
import sys
src, dst, old, new, anchor = sys.argv[1:]
text = open(src).read()
assert old in text, old
text = text.replace(old, new, 1)
open(dst, "w").write(text)
at = text.index(anchor) if anchor else text.index(new)
print(text[:at].count("\n") + 1)
PY
}
# refused NAME LINE WORDS: both commands exit 3 with "NAME.world:LINE: ...WORDS"
refused() {
  local name=$1 line=$2 words=$3 rc
  for cmd in world run; do
    rc=0
    if [ $cmd = world ]; then
      "$bin" world --world "$tmp/$name.world" > /dev/null 2> "$tmp/$name.err" || rc=$?
    else
      "$bin" --world "$tmp/$name.world" --seed 1 --generations 1 --quiet --out "$tmp/run-$name" \
        > /dev/null 2> "$tmp/$name.err" || rc=$?
      [ ! -e "$tmp/run-$name/summary.json" ] || fail "$name: the optimiser wrote a summary"
    fi
    [ $rc -eq 3 ] || fail "$name ($cmd): status $rc, want 3: $(cat "$tmp/$name.err")"
    grep -q "$name\.world:$line: .*$words" "$tmp/$name.err" ||
      fail "$name ($cmd): want '$name.world:$line: ...$words', got: $(cat "$tmp/$name.err")"
  done
}

"$bin" world --world "$src/worlds/obstacle1.world" > /dev/null
# the robot's include, moved onto the wall at x = 0.5
line=$(variant start "<uri>model://tuktuk</uri>
      <pose>0 0 0 0 0 0</pose>" "<uri>model://tuktuk</uri>
      <pose>0.5 0 0 0 0 0</pose>")
refused start $((line - 1)) "the robot starts inside obstacle 'obstacle_1/collision'"
line=$(variant goal '<model name="goal">
      <static>true</static>
      <pose>2 0 0 0 0 0</pose>' '<model name="goal">
      <static>true</static>
      <pose>0.5 0.1 0 0 0 0</pose>')
refused goal "$line" "the goal lies inside obstacle 'obstacle_1/collision'"
line=$(variant radius "<radius>0.2</radius>" "<radius>1e6</radius>" '<model name="goal">')
refused radius "$line" "the start lies within the goal tolerance"
line=$(variant step "<max_step_size>0.003</max_step_size>" "<max_step_size>1e-9</max_step_size>")
refused step "$line" "is too fine"
line=$(variant gravity "<gravity>0 0 -9.8</gravity>" "<gravity>0 0 9.8</gravity>")
refused gravity "$line" "<gravity> must point down"
# warned NAME LINE: both commands exit 0 and warn "NAME.world:LINE: ... closed in";
# not_warned NAME: both exit 0 without the warning
check_warning() {
  local name=$1 line=$2 want=$3 rc
  for cmd in world run; do
    rc=0
    if [ $cmd = world ]; then
      "$bin" world --world "$tmp/$name.world" > /dev/null 2> "$tmp/$name.err" || rc=$?
    else
      "$bin" --world "$tmp/$name.world" --seed 1 --generations 1 --quiet --out "$tmp/run-$name" \
        > /dev/null 2> "$tmp/$name.err" || rc=$?
      [ -e "$tmp/run-$name/summary.json" ] || fail "$name: the optimiser wrote no summary"
    fi
    [ $rc -eq 0 ] || fail "$name ($cmd): status $rc, want 0: $(cat "$tmp/$name.err")"
    local n
    n=$(grep -c "^microga: warning: .*$name\.world:$line: the goal cannot be reached from the start without coming closer than the robot's bounding radius (0\.0968 m) to an obstacle: the robot may be closed in$" "$tmp/$name.err" || true)
    [ "$n" -eq "$want" ] || fail "$name ($cmd): $n warnings, want $want: $(cat "$tmp/$name.err")"
  done
}
# a ring of four walls 30 cm around the start (20 cm of floor inside after
# the inflation), in the optimiser with both algorithms
walls='<model name="ring">
      <static>true</static>
      <link name="link">
        <collision name="east"><pose>0.3 0 0.1 0 0 0</pose><geometry><box><size>0.02 0.62 0.2</size></box></geometry></collision>
        <collision name="west"><pose>-0.3 0 0.1 0 0 0</pose><geometry><box><size>0.02 0.62 0.2</size></box></geometry></collision>
        <collision name="north"><pose>0 0.3 0.1 0 0 0</pose><geometry><box><size>0.62 0.02 0.2</size></box></geometry></collision>
        SOUTH
      </link>
    </model>

    <model name="goal">'
south='<collision name="south"><pose>0 -0.3 0.1 0 0 0</pose><geometry><box><size>0.62 0.02 0.2</size></box></geometry></collision>'
line=$(variant closed '<model name="goal">' "${walls/SOUTH/$south}" "<uri>model://tuktuk</uri>")
check_warning closed $((line - 1)) 1
rc=0
"$bin" --world "$tmp/closed.world" --algorithm paper --seed 1 --generations 1 --quiet \
  --out "$tmp/run-closed-paper" > /dev/null 2> "$tmp/paper.err" || rc=$?
[ $rc -eq 0 ] || fail "closed (paper): status $rc"
grep -q "closed\.world:$((line - 1)): the goal cannot be reached" "$tmp/paper.err" ||
  fail "closed (paper): no warning: $(cat "$tmp/paper.err")"
line=$(variant open '<model name="goal">' "${walls/SOUTH/}" "<uri>model://tuktuk</uri>")
check_warning open $((line - 1)) 0
echo "world check: ok"
