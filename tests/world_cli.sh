# `microga world` end to end: the shipped maze from another directory, the
# command's usage errors, and hostile or broken files, each of which must
# exit 3 at once with one "file:line: message" (or "file: message" for
# whole-file problems) on stderr and nothing on stdout.
# usage: bash world_cli.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
fail() { echo "FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH

# --- the shipped maze, found from an unrelated directory ---
"$bin" world --world maze2.world >out.txt 2>err.txt
rc=$?
[ "$rc" -eq 0 ] || fail "maze2.world: exit $rc: $(cat err.txt)"
[ -s err.txt ] && fail "maze2.world wrote to stderr: $(cat err.txt)"
expect() { grep -qxF -- "$1" out.txt || fail "missing line: $1"; }
expect "obstacles 6"
expect "obstacle wall_north/collision box size 3.01 0.01 0.2 at 1 0.75 0.1 rpy 0 0 0"
expect "obstacle wall_south/collision box size 3.01 0.01 0.2 at 1 -0.75 0.1 rpy 0 0 0"
expect "obstacle wall_west/collision box size 0.01 1.5 0.2 at -0.5 0 0.1 rpy 0 0 0"
expect "obstacle wall_east/collision box size 0.01 1.5 0.2 at 2.5 0 0.1 rpy 0 0 0"
expect "obstacle inner_wall_1/collision box size 0.01 0.75 0.2 at 0.5 -0.375 0.1 rpy 0 0 0"
expect "obstacle inner_wall_2/collision box size 0.01 0.75 0.2 at 1 0.375 0.1 rpy 0 0 0"
expect "start 0 0 0 rpy 0 0 0"
expect "goal 2 0 tolerance 0.2 m"
expect "physics step 0.003 s, solver world, iters 50, gravity 0 0 -9.8 m/s^2"
expect "ground ground_plane/collision plane normal 0 0 1 at 0 0 0 rpy 0 0 0"
grep -q "^robot tuktuk: " out.txt || fail "no robot summary line"
[ "$(grep -c '^obstacle ' out.txt)" -eq 6 ] || fail "not exactly six obstacle lines"

# the other shipped worlds load and have their obstacles
for w in obstacle1:1 obstacle2:2 empty:0; do
  name=${w%%:*} n=${w##*:}
  "$bin" world --world "$name.world" >out.txt 2>err.txt || fail "$name.world: $(cat err.txt)"
  grep -qxF "obstacles $n" out.txt || fail "$name.world: expected $n obstacles"
  grep -qxF "goal 2 0 tolerance 0.2 m" out.txt || fail "$name.world: goal"
done

# MICROGA_WORLD_PATH finds a world by name
MICROGA_WORLD_PATH="$tmp/nowhere:$src/tests/data/world" MICROGA_MODEL_PATH="$src/tests/data/world/models" \
  "$bin" world --world tiny.world >out.txt 2>err.txt || fail "tiny.world via MICROGA_WORLD_PATH: $(cat err.txt)"
grep -q "^world tiny " out.txt || fail "tiny.world: wrong world"

# --- the command line ---
"$bin" world --help >out.txt 2>&1 || fail "--help: exit $?"
grep -q "usage: microga world --world FILE" out.txt || fail "--help text"
"$bin" world --bogus >/dev/null 2>err.txt
[ $? -eq 2 ] || fail "an unknown flag must exit 2"
"$bin" world >/dev/null 2>err.txt
[ $? -eq 2 ] || fail "a missing --world must exit 2"
"$bin" world --world >/dev/null 2>err.txt
[ $? -eq 2 ] || fail "--world without a value must exit 2"
"$bin" world --world '' >out.txt 2>err.txt
[ $? -eq 2 ] || fail "--world '' must exit 2"
grep -qx "microga: --world needs a value, not an empty string" err.txt || fail "--world '': $(cat err.txt)"
"$bin" world --world maze2.world --world=maze2.world >out.txt 2>err.txt
[ $? -eq 2 ] || fail "--world given twice must exit 2"
grep -qx "microga: --world given twice" err.txt || fail "--world twice: $(cat err.txt)"
[ -s out.txt ] && fail "a usage error wrote to stdout"
"$bin" world --world=maze2.world >out.txt 2>err.txt || fail "--world=maze2.world: $(cat err.txt)"
grep -qxF "obstacles 6" out.txt || fail "--world=maze2.world did not load maze2"
"$bin" world --help >out.txt 2>err.txt || fail "--help exit $?"
[ -s err.txt ] && fail "--help wrote to stderr"

# --- bad files: exit 3, "microga: FILE:LINE: ..." or "microga: FILE: ..." ---
# bad NAME PATTERN: runs on NAME (bounded by a timeout: the hostile files
# must fail at once, not after minutes), checks status, stdout and message
bad() {
  local name=$1 pattern=$2
  timeout 20 "$bin" world --world "$name" >out.txt 2>err.txt
  local rc=$?
  [ "$rc" -eq 3 ] || fail "$name: exit $rc, wanted 3 ($(head -c 300 err.txt))"
  [ -s out.txt ] && fail "$name: wrote to stdout"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "$name: wanted one line on stderr: $(head -c 300 err.txt)"
  grep -qE "^microga: $pattern" err.txt || fail "$name: message '$(cat err.txt)' does not match '$pattern'"
}

bad missing.world "missing\.world: world file not found \(looked in "
mkdir dir.world
bad dir.world "dir\.world: is a directory"
bad /dev/zero "/dev/zero: not a regular file"
: >empty.world
bad empty.world "empty\.world:1: file is empty"
echo "this is not XML" >notxml.world
bad notxml.world "notxml\.world:1: invalid XML"
printf '<?xml version="1.0"?>\n<sdf version="1.6">\n  <world name="cut">\n    <model name="a">' >truncated.world
bad truncated.world "truncated\.world:4: invalid XML"
printf '<sdf version="1.6">\n<world name="w">\n<model name="m"><static>true</static><link name="l">\n<collision name="c"><geometry><mesh><uri>m.dae</uri></mesh></geometry></collision>\n</link></model>\n</world></sdf>\n' >mesh.world
bad mesh.world "mesh\.world:4: unsupported geometry <mesh>"
printf '<sdf version="1.6">\n<world name="w">\n<include><uri>model://tuktuk</uri>\n<pose>0 0 0 0 0</pose></include>\n</world></sdf>\n' >pose5.world
bad pose5.world "pose5\.world:4: <pose> needs 6 values, found 5"

# entity expansion (billion laughs) and a 100 MB file are refused in
# tests/fuzz/hostile.sh, which also bounds their time and memory

# an external entity pointing at a local file: rejected, never read
echo "SECRET-$$-CONTENT" >secret.txt
printf '<?xml version="1.0"?>\n<!DOCTYPE sdf [ <!ENTITY xxe SYSTEM "file://%s/secret.txt"> ]>\n<sdf version="1.6"><world name="&xxe;"><model name="&xxe;"/></world></sdf>\n' "$tmp" >xxe.world
bad xxe.world "xxe\.world:2: invalid XML: <!DOCTYPE> is not allowed"
grep -q "SECRET-$$-CONTENT" out.txt err.txt && fail "xxe.world: the local file's content leaked"

# an unreadable file (meaningless as root, who can read anything)
if [ "$(id -u)" -ne 0 ]; then
  echo '<sdf version="1.6"/>' >locked.world
  chmod 000 locked.world
  bad locked.world "locked\.world: cannot open: "
fi

# --json: every collision with its world pose [x y z roll pitch yaw]: an
# obstacle's model, link and collision poses composed; the robot's
# collisions where it starts (start * link * collision)
cat >posed.world <<'EOF'
<?xml version="1.0"?>
<sdf version="1.6">
  <world name="posed">
    <include><uri>model://ground_plane</uri></include>
    <model name="turned"><static>true</static><pose>1 0 0.1 0 0 1.5707963267948966</pose>
      <link name="link"><pose>0.2 0 0 0 0 0</pose><collision name="c"><pose>0 0.05 0 0 0 0</pose>
        <geometry><box><size>0.3 0.01 0.2</size></box></geometry></collision></link></model>
    <include><uri>model://tuktuk</uri><pose>0.5 -0.25 0 0 0 1.5707963267948966</pose></include>
    <model name="goal"><static>true</static><pose>2 0 0 0 0 0</pose>
      <link name="link"><visual name="visual"><geometry>
        <cylinder><radius>0.2</radius><length>0.001</length></cylinder></geometry></visual></link></model>
  </world>
</sdf>
EOF
"$bin" world --world posed.world --json >posed.json 2>err.txt || fail "posed.world --json: $(cat err.txt)"
"$bin" world --world maze2.world --json >maze2.json 2>err.txt || fail "maze2 --json: $(cat err.txt)"
python3 - posed.json maze2.json <<'EOF' || fail "--json poses: $(cat posed.json)"
import json, math, sys
d = json.load(open(sys.argv[1]))
m = {x["name"]: x for x in d["models"]}
def near(got, want):
    assert len(got) == 6 and all(abs(g - w) <= 1e-12 for g, w in zip(got, want)), (got, want)
# model (1, 0, 0.1) turned 90 deg; link 0.2 along the model's x, collision 0.05 along its y
near(m["turned"]["links"][0]["collisions"][0]["pose"], [0.95, 0.2, 0.1, 0, 0, math.pi / 2])
links = {l["name"]: l["collisions"] for l in m["tuktuk"]["links"]}
# the chassis link 0.058 up, its tail skid (-0.075, 0, -0.048) in it: behind
# the robot, which the start turns to face +y
near(links["chassis"][1]["pose"], [0.5, -0.325, 0.01, 0, 0, math.pi / 2])
# the left wheel 0.0625 to the robot's left (-x once turned), its rim rolled 90 deg
near(links["left_wheel"][1]["pose"], [0.5 - 0.0625, -0.25, 0.058, math.pi / 2, 0, math.pi / 2])
assert all("pose" in c for x in d["models"] for l in x["links"] for c in l["collisions"])
w = {x["name"]: x for x in json.load(open(sys.argv[2]))["models"]}
assert w["wall_north"]["links"][0]["collisions"][0]["pose"] == [1, 0.75, 0.1, 0, 0, 0]
EOF

echo "world_cli: ok"
