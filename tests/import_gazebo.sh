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
# each hostile input: exit 3 with file:line (the line given), no traceback
bad() { # LINE PATTERN FILE ARGS...: exit 3, "FILE:LINE: ...PATTERN..."
  local line=$1 pattern=$2 file=$3
  shift 3
  status 3 "$file" "$@" -o x.out
  grep -q "^import-gazebo: $file:$line: .*$pattern" err.txt || fail "$file: $(cat err.txt)"
  grep -q Traceback err.txt && fail "$file: a traceback: $(cat err.txt)"
  return 0
}
variant() { # NAME SED-EXPRESSION: authors.world edited
  sed -e "$2" authors.world >"$1"
}
line_of() { grep -n -m1 -- "$1" "$2" | cut -d: -f1; }
variant radius.world 's|<radius>0.15</radius>|<radius>wide</radius>|'
bad "$(line_of wide radius.world)" "is not a positive number" radius.world
variant nan.world 's|<radius>0.15</radius>|<radius>nan</radius>|'
bad "$(line_of '>nan<' nan.world)" "is not a positive number" nan.world
variant neg.world 's|<radius>0.15</radius>|<radius>-0.15</radius>|'
bad "$(line_of '>-0.15<' neg.world)" "is not a positive number" neg.world
variant noname.world 's|<link name="inner">|<link>|'
bad "$(grep -n -m1 '<link><collision' noname.world | cut -d: -f1)" "a <link> of actor 'laberinto' has no name" noname.world
for t in inf nan -inf 1e999; do
  variant time.world "s|<time>0.75</time>|<time>$t</time>|"
  bad "$(line_of "<time>$t<" time.world)" "is not a finite number" time.world --trajectory
done
variant nopose.world 's|<waypoint><time>0.75</time><pose>[^<]*</pose>|<waypoint><time>0.75</time>|'
bad "$(line_of '<time>0.75</time></waypoint>' nopose.world)" "has no <pose>" nopose.world --trajectory
# 5,000 levels of nesting: refused at level 257, as microga's loader does
python3 - <<'PY'
open("deep.world", "w").write('<sdf version="1.6"><world name="d">\n' + "<a>" * 5000 + "</a>" * 5000
                              + "</world></sdf>\n")
PY
bad 2 "elements nest too deeply (limit 256 levels)" deep.world
# an internal DTD with entities, expanded by Python's parser but refused by microga's
printf '<?xml version="1.0"?>\n<!DOCTYPE sdf [<!ENTITY w "laberinto">]>\n<sdf version="1.6"><world name="e"/></sdf>\n' >dtd.world
bad 2 "<!DOCTYPE> is not allowed" dtd.world
# a FIFO: refused at once, never read (it would block)
mkfifo fifo.world
timeout 10 python3 "$imp" fifo.world -o x.out >/dev/null 2>err.txt
[ $? -eq 3 ] && grep -q "fifo.world: not a regular file" err.txt || fail "FIFO: $(cat err.txt)"
# more than microga's 16 MiB
{ printf '<sdf version="1.6"><world name="big">'; head -c $((16 << 20)) /dev/zero | tr '\0' ' '; printf '</world></sdf>'; } >big.world
status 3 big.world -o x.out
grep -q "big.world: too large" err.txt || fail "a file over 16 MiB: $(cat err.txt)"
# an actor named with "---": the converted world's comment holds no "--"
actorworld 'a---b' meta inicio Tuktuk >dash.world
python3 "$imp" dash.world --actor 'a---b' -o dash.out.world 2>err.txt || fail "a---b: $(cat err.txt)"
python3 -c 'import re, sys; t = open(sys.argv[1]).read(); c = re.findall(r"<!--(.*?)-->", t, re.S)
sys.exit(0 if c and all("--" not in x and not x.endswith("-") for x in c) else 1)' dash.out.world ||
  fail "a '--' in the converted world's comment: $(head -5 dash.out.world)"
"$bin" world --world dash.out.world >/dev/null 2>err.txt || fail "the a---b world: $(cat err.txt)"
status 2 authors.world -o x.out -o y.out
grep -q "given twice" err.txt || fail "$(cat err.txt)"
status 2 authors.world -o ""
status 2 authors.world
status 2 authors.world --goal 1 -o x.out
status 2 authors.world --tolerance -1 -o x.out
echo ok
