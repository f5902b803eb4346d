#!/usr/bin/env bash
# scripts/import-gazebo on small actor-built worlds written here: the maze
# actor's links become static walls at their composed poses, the goal link
# the goal, the robot actor model://tuktuk at the start; --trajectory turns
# the waypoints into the turn/advance plan (reverse stretches included) that
# replays to the last waypoint; the names are options; bad input exits 3,
# bad usage 2, and nothing is written then.
# usage: import_gazebo.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
imp="$src/scripts/import-gazebo"
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v python3 >/dev/null || { echo "SKIP: no python3"; exit 77; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mg-import-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH
export PYTHONDONTWRITEBYTECODE=1

# box LINK X Y SX SY: a wall link, geometry placed by its collision's pose
box() {
  echo "<link name=\"$1\"><collision name=\"c_$1\"><pose>$2 $3 0 0 0 0</pose><geometry><box><size>$4 $5 0.2</size></box></geometry></collision>
        <visual name=\"v_$1\"><pose>$2 $3 0 0 0 0</pose><geometry><box><size>$4 $5 0.2</size></box></geometry></visual></link>"
}
disc() { # disc LINK X Y R: a flat cylinder, as the authors mark goal and start
  echo "<link name=\"$1\"><visual name=\"v_$1\"><pose>$2 $3 0 0 0 0</pose><geometry><cylinder><radius>$4</radius><length>0.007</length></cylinder></geometry></visual>
        <collision name=\"c_$1\"><pose>$2 $3 0 0 0 0</pose><geometry><cylinder><radius>$4</radius><length>0.007</length></cylinder></geometry></collision></link>"
}
wp() { echo "<waypoint><time>$1</time><pose>$2 $3 0 0 0 $4</pose></waypoint>"; }
# actorworld MAZE GOAL START ROBOT: a 2 x 1 m box with one inner wall; the
# maze actor sits at x + 0.1 (its pose composes), the robot drives
# (0.1,0) -> 0.3 m at +45 deg -> 0.4 m in reverse facing -x -> (1.1, ~0.21)
actorworld() {
  cat <<EOF
<?xml version="1.0"?>
<sdf version="1.6">
  <world name="little">
    <include><uri>model://ground_plane</uri></include>
    <include><uri>model://sun</uri></include>
    <actor name="$1">
      <pose>0.1 0 0 0 0 0</pose>
      $(box north 0.5 0.5 2 0.01) $(box south 0.5 -0.5 2 0.01)
      $(box west -0.5 0 0.01 1) $(box east 1.5 0 0.01 1) $(box inner 0.5 -0.3 0.05 0.4)
      $(disc "$2" 1.0 0.2 0.15) $(disc "$3" 0 0 0.15)
    </actor>
    <actor name="$4">
      <link name="body"><collision name="c"><geometry><sphere><radius>0.05</radius></sphere></geometry></collision></link>
      <script><loop>false</loop><trajectory id="0" type="x">
        $(wp 0 0.1 0 0) $(wp 0.75 0.1 0 0.785398) $(wp 1.5 0.312132 0.212132 0.785398)
        $(wp 2.25 0.312132 0.212132 3.141593) $(wp 3.0 0.712132 0.212132 3.141593)
      </trajectory></script>
    </actor>
  </world>
</sdf>
EOF
}
actorworld laberinto meta inicio Tuktuk >authors.world

# --- the world ---
python3 "$imp" authors.world -o out.world 2>err.txt || fail "import: $(cat err.txt)"
"$bin" world --world out.world >w.txt 2>err.txt || fail "the converted world does not load: $(cat err.txt)"
expect() { grep -qxF -- "$1" w.txt || fail "missing line: $1 (got: $(grep -E '^(obstacle|start|goal|light)' w.txt))"; }
expect "obstacles 5"
expect "obstacle north/c_north box size 2 0.01 0.2 at 0.6 0.5 0 rpy 0 0 0"
expect "obstacle inner/c_inner box size 0.05 0.4 0.2 at 0.6 -0.3 0 rpy 0 0 0"
expect "obstacle east/c_east box size 0.01 1 0.2 at 1.6 0 0 rpy 0 0 0"
expect "start 0.1 0 0 rpy 0 0 0"
expect "goal 1.1 0.2 tolerance 0.15 m"
expect "light sun"
grep -q "meta\|inicio" w.txt && fail "goal or start disc became an obstacle"
# and the original is refused by microga, pointing here
"$bin" world --world authors.world >/dev/null 2>err.txt
[ $? -eq 3 ] && grep -q "scripts/import-gazebo" err.txt || fail "microga accepted an actor world"

# --- the trajectory ---
python3 "$imp" authors.world --trajectory -o out.plan 2>err.txt || fail "--trajectory: $(cat err.txt)"
grep -q "1 of 2 stretches move against the actor's yaw" err.txt || fail "reverse stretch not reported: $(cat err.txt)"
[ "$(grep -v '^#' out.plan)" = "$(printf 'turn 45.000\nadvance 30.000\nturn -45.000\nadvance 40.000')" ] ||
  fail "plan: $(cat out.plan)"
"$bin" replay --world out.world --plan out.plan --json >r.json 2>err.txt || fail "replay: $(cat err.txt)"
python3 - r.json <<'EOF' || fail "the plan does not end at the last waypoint: $(cat r.json)"
import json, math, sys
r = json.load(open(sys.argv[1]))
off = math.hypot(r["final_x"] - 0.712132, r["final_y"] - 0.212132)
print("replay ends %.1f mm from the last waypoint" % (off * 1000))
sys.exit(0 if off < 0.01 and not r["collided"] else 1)
EOF

# --- other names, chosen walls, an explicit goal ---
actorworld walls target home bot >named.world
python3 "$imp" named.world -o n.world 2>err.txt && fail "the authors' names must not match other actors"
grep -q "no <actor name='laberinto'>" err.txt || fail "missing actor message: $(cat err.txt)"
python3 "$imp" named.world --actor walls --goal-link target --start-link home --robot-actor bot \
  --wall-links north,south,inner -o n.world 2>err.txt || fail "named: $(cat err.txt)"
"$bin" world --world n.world >w.txt 2>err.txt || fail "named world: $(cat err.txt)"
expect "obstacles 3"
expect "goal 1.1 0.2 tolerance 0.15 m"
grep -q "^obstacle east/" w.txt && fail "--wall-links did not leave out east"
python3 "$imp" named.world --actor walls --goal-link target --robot-actor bot --goal 1.2,-0.1 \
  --tolerance 0.3 -o g.world 2>err.txt || fail "--goal: $(cat err.txt)"
"$bin" world --world g.world >w.txt 2>err.txt || fail "--goal world: $(cat err.txt)"
expect "goal 1.2 -0.1 tolerance 0.3 m"

# --- errors: exit 3 for input, 2 for usage, no output file either way ---
status() { # status WANT ARGS...
  local want=$1; shift
  rm -f x.out
  python3 "$imp" "$@" >/dev/null 2>err.txt
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "import-gazebo $*: exit $rc, wanted $want: $(cat err.txt)"
  [ -e x.out ] && fail "import-gazebo $*: wrote output on failure"
  return 0
}
status 3 named.world --actor walls --robot-actor bot -o x.out       # no goal link 'meta'
grep -q "no goal link 'meta'" err.txt || fail "$(cat err.txt)"
status 3 missing.world -o x.out
echo "<sdf><world name='w'><actor name='laberinto'/>" >broken.world
status 3 broken.world -o x.out
grep -qE "broken.world:[0-9]+: invalid XML" err.txt || fail "$(cat err.txt)"
status 3 authors.world --robot-actor laberinto --trajectory -o x.out  # no waypoints
status 3 authors.world --wall-links north,nosuch -o x.out
status 2 authors.world -o x.out -o y.out
grep -q "given twice" err.txt || fail "$(cat err.txt)"
status 2 authors.world -o ""
status 2 authors.world
status 2 authors.world --goal 1 -o x.out
status 2 authors.world --tolerance -1 -o x.out
echo ok
