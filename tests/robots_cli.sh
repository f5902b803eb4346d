# Other robots end to end: `microga world` lists a Gazebo-style robot's
# welds, caster, sensors and plugins; --robot model://NAME on world, replay,
# eval and the run puts that robot in the world's place (the same results as
# a world that includes it); a robot weighing SDF's default 1 kg warns on
# stderr; a mesh collision and an unknown model are refused with exit 3.
# usage: bash robots_cli.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
fail() { echo "FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH

# --- the shipped example world and its robot ---
"$bin" world --world obstacle1-burger.world >out.txt 2>err.txt || fail "world: $(cat err.txt)"
[ -s err.txt ] && fail "burger_class warned: $(cat err.txt)"
expect() { grep -qxF -- "$1" out.txt || fail "missing line: $1"; }
expect "robot joint caster_back_joint base_footprint -> caster_back_link ball"
expect "robot welded 3 links to their parents (fixed joints)"
expect "robot sensor lidar type ray on link base_scan (plugin libgazebo_ros_ray_sensor.so): recorded, not simulated"
expect "robot plugin burger_joint_state (libgazebo_ros_joint_state_publisher.so): recorded, not simulated"
grep -q "^robot burger_class: 4 links, 3 joints, 5 collisions, mass 1.001 kg, bounding radius 0.1237 m" out.txt ||
  fail "burger_class summary: $(grep '^robot burger' out.txt)"

# --- --robot: the same robot in obstacle1 gives the same lines and results ---
"$bin" world --world obstacle1.world --robot model://burger_class >out2.txt 2>err.txt || fail "world --robot: $(cat err.txt)"
diff <(grep '^robot' out.txt) <(grep '^robot' out2.txt) >/dev/null || fail "world --robot lists another robot"
printf 'turn 60\nadvance 40\nturn -60\nadvance 30\n' >p.plan
"$bin" replay --world obstacle1-burger.world --plan p.plan --json >a.json 2>err.txt || fail "replay: $(cat err.txt)"
"$bin" replay --world obstacle1.world --robot model://burger_class --plan p.plan --json >b.json 2>err.txt ||
  fail "replay --robot: $(cat err.txt)"
cmp -s a.json b.json || fail "replay --robot differs: $(cat a.json) vs $(cat b.json)"
"$bin" replay --world obstacle1.world --plan p.plan --json >c.json 2>err.txt || fail "replay tuktuk"
cmp -s a.json c.json && fail "replay --robot gave the Tuk-Tuk's result"
# eval stops at a contact, replay does not: a plan that touches nothing
printf 'turn 90\nadvance 30\nturn -90\nadvance 20\n' >q.plan
"$bin" replay --world obstacle1-burger.world --plan q.plan --json >a.json 2>err.txt || fail "replay q: $(cat err.txt)"
grep -q '"collided":false' a.json || fail "q.plan touches a wall: $(cat a.json)"
echo "turn 90;advance 30;turn -90;advance 20" |
  "$bin" eval --world obstacle1.world --robot model://burger_class --format plan >e.json 2>err.txt || fail "eval --robot: $(cat err.txt)"
x=$(sed 's/.*"final_x":\([^,]*\),.*/\1/' a.json)
grep -q "\"final_x\":$x," e.json || fail "eval --robot final_x differs from replay's $x: $(cat e.json)"

# the run: a short nominal search with the Pioneer-sized robot; its summary
# and best.log are the other robot's (its bounding radius is the penalty unit)
"$bin" --world obstacle1.world --robot model://pioneer_class --seed 3 --generations 4 --robust 0 \
  --jobs 2 --quiet --out run >/dev/null 2>err.txt || fail "run --robot: $(cat err.txt)"
[ -s run/summary.json ] || fail "run --robot wrote no summary"
"$bin" replay --world obstacle1.world --robot model://pioneer_class --plan run/best.plan --json >r.json 2>err.txt || fail "replay best"
d=$(sed 's/.*"distance_m":\([^,]*\),.*/\1/' r.json)
grep -q "\"best_distance_m\": *$d" run/summary.json || grep -q '"collided": *true' run/summary.json ||
  fail "the run's best ($(grep best_distance run/summary.json)) is not its replay's $d"

# --- refusals: exit 3, one file:line message ---
"$bin" replay --world obstacle1.world --robot model://nosuchbot --plan p.plan >out.txt 2>err.txt
[ $? -eq 3 ] || fail "unknown --robot: not exit 3"
grep -q "cannot find model://nosuchbot" err.txt || fail "unknown --robot: $(cat err.txt)"
mkdir -p models/meshbot
sed 's#<geometry><box><size>0.140 0.140 0.140</size></box></geometry>#<geometry><mesh><uri>model://meshbot/base.stl</uri></mesh></geometry>#' \
  "$src/worlds/models/burger_class/model.sdf" >models/meshbot/model.sdf
line=$(grep -n '<mesh><uri>model://meshbot/base.stl' models/meshbot/model.sdf | head -1 | cut -d: -f1)
MICROGA_MODEL_PATH=$PWD/models "$bin" world --world obstacle1.world --robot model://meshbot >out.txt 2>err.txt
[ $? -eq 3 ] || fail "mesh collision: not exit 3"
grep -q "models/meshbot/model.sdf:$line: collision 'base_collision': a <mesh> collision cannot be simulated" err.txt ||
  fail "mesh collision message: $(cat err.txt)"
[ -s out.txt ] && fail "mesh collision wrote to stdout"

# --- a base_footprint without <inertial>: loads, with a warning on stderr ---
mkdir -p models/heavybot
awk '/<link name="base_footprint">/{print "    <link name=\"base_footprint\"/>"; skip=1; next}
     skip && /<\/link>/{skip=0; next} !skip' "$src/worlds/models/burger_class/model.sdf" >models/heavybot/model.sdf
MICROGA_MODEL_PATH=$PWD/models "$bin" world --world obstacle1.world --robot model://heavybot >out.txt 2>err.txt ||
  fail "heavybot: $(cat err.txt)"
grep -q "^microga: warning: .*models/heavybot/model.sdf:[0-9]*: link 'base_footprint' has no <inertial>: SDF's default mass 1 kg" err.txt ||
  fail "no default-mass warning: $(cat err.txt)"
grep -q "^robot burger_class: .* mass 2 kg" out.txt || fail "heavybot mass: $(grep '^robot ' out.txt | head -1)"
echo "robots_cli: ok"
