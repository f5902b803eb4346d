#!/usr/bin/env bash
# Standard Gazebo includes and actors: model://sun and other light-only
# models load (the light is recorded, nothing is simulated), resolved
# MICROGA_MODEL_PATH -> GAZEBO_MODEL_PATH -> bundled; an <actor> is refused
# with exit 3, file:line and the converter's name.
# usage: paper_gazebo.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mg-gazebo-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH

# world EXTRA: a minimal world (ground, robot, goal, one wall) plus EXTRA
world() {
  cat <<EOF
<?xml version="1.0"?>
<sdf version="1.6">
  <world name="t">
    <include><uri>model://ground_plane</uri></include>
    $1
    <model name="wall"><static>true</static><pose>1 0 0.1 0 0 0</pose>
      <link name="link"><collision name="collision">
        <geometry><box><size>0.01 0.5 0.2</size></box></geometry></collision></link></model>
    <include><uri>model://tuktuk</uri></include>
    <model name="goal"><static>true</static><pose>2 0 0 0 0 0</pose>
      <link name="link"><visual name="visual"><geometry>
        <cylinder><radius>0.2</radius><length>0.001</length></cylinder></geometry></visual></link></model>
  </world>
</sdf>
EOF
}
# lightmodel DIR LIGHT...: a light-only model directory with these lights
lightmodel() {
  local dir=$1; shift
  mkdir -p "$dir"
  { echo '<?xml version="1.0"?>'; echo '<sdf version="1.6">'
    for l in "$@"; do
      echo "  <light type=\"directional\" name=\"$l\"><direction>0 0 -1</direction></light>"
    done
    echo '</sdf>'; } >"$dir/model.sdf"
}
ok() { # ok WORLD: loads with exit 0 and nothing on stderr
  "$bin" world --world "$1" >out.txt 2>err.txt
  local rc=$?
  [ "$rc" -eq 0 ] || fail "$1: exit $rc: $(cat err.txt)"
  [ -s err.txt ] && fail "$1 wrote to stderr: $(cat err.txt)"
  grep -qxF "obstacles 1" out.txt || fail "$1: the wall is not the one obstacle"
}

# the bundled sun: found with no model path set at all
world "<include><uri>model://sun</uri></include>" >sun.world
ok sun.world
[ "$(grep -c '^light ' out.txt)" -eq 1 ] || fail "sun.world: wanted one light line"
grep -qxF "light sun" out.txt || fail "sun.world: the sun is not recorded"

# --json: the same world as one JSON object (models -> links -> collisions)
"$bin" world --world sun.world --json >out.json 2>err.txt || fail "--json: $(cat err.txt)"
python3 - out.json <<'EOF' || fail "--json: $(cat out.json)"
import json, sys
d = json.load(open(sys.argv[1]))
m = {x["name"]: x for x in d["models"]}
assert d["lights"] == ["sun"], d["lights"]
assert sorted(m) == ["goal", "ground_plane", "tuktuk", "wall"], sorted(m)
c = m["wall"]["links"][0]["collisions"][0]
assert m["wall"]["links"][0]["name"] == "link" and c["name"] == "collision", c
assert c["shape"] == "box" and c["size"] == [0.01, 0.5, 0.2], c
assert [l["name"] for l in m["tuktuk"]["links"]] == ["chassis", "left_wheel", "right_wheel"]
assert d["goal"] == [2, 0] and d["goal_tolerance_m"] == 0.2
EOF

# an include's <name> renames the light, as it renames a model
world "<include><uri>model://sun</uri><name>daylight</name></include>" >renamed.world
ok renamed.world
grep -qxF "light daylight" out.txt || fail "renamed.world: <name> not applied"

# GAZEBO_MODEL_PATH comes before the bundled models ...
lightmodel gz/sun gazebo_sun
GAZEBO_MODEL_PATH=$tmp/gz ok sun.world
grep -qxF "light gazebo_sun" out.txt || fail "GAZEBO_MODEL_PATH's sun not used"
# ... and MICROGA_MODEL_PATH before both
lightmodel mg/sun microga_sun
MICROGA_MODEL_PATH=$tmp/mg GAZEBO_MODEL_PATH=$tmp/gz ok sun.world
grep -qxF "light microga_sun" out.txt || fail "MICROGA_MODEL_PATH's sun not used first"

# any light-only model, with several lights, and lights written in the world
lightmodel mg/lamps lamp_a lamp_b
world '<include><uri>model://lamps</uri></include><light name="inline" type="point"/>' >lamps.world
MICROGA_MODEL_PATH=$tmp/mg ok lamps.world
[ "$(grep '^light ' out.txt | tr '\n' ' ')" = "light lamp_a light lamp_b light inline " ] ||
  fail "lamps.world: lights $(grep '^light ' out.txt | tr '\n' ' ')"

# the shipped maze's own <light> is recorded too
"$bin" world --world maze2.world >out.txt 2>err.txt || fail "maze2.world: $(cat err.txt)"
grep -qxF "light sun" out.txt || fail "maze2.world: its light is not recorded"

# a file with neither model nor light is still an error
mkdir -p mg/nothing && echo '<sdf version="1.6"><world name="x"/></sdf>' >mg/nothing/model.sdf
world "<include><uri>model://nothing</uri></include>" >nothing.world
MICROGA_MODEL_PATH=$tmp/mg "$bin" world --world nothing.world >out.txt 2>err.txt
[ $? -eq 3 ] || fail "a model file without <model> or <light> must exit 3"
grep -q "no <model> in this file" err.txt || fail "nothing.world: $(cat err.txt)"

# --- actors: refused, at their line, pointing at the converter ---
world '<actor name="laberinto">
      <link name="pared1"><collision name="c"><geometry><box><size>0.01 1.5 1</size></box></geometry></collision></link>
    </actor>' >actor.world
printf "turn 0\nadvance 1\n" >p.plan
line=$(grep -n '<actor' actor.world | cut -d: -f1)
for cmd in "world --world actor.world" "replay --world actor.world --plan p.plan" \
           "--world actor.world --generations 1 --seed 1 --quiet --out run"; do
  # shellcheck disable=SC2086
  "$bin" $cmd >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 3 ] || fail "microga $cmd: exit $rc, wanted 3 ($(cat err.txt))"
  [ -s out.txt ] && fail "microga $cmd: wrote to stdout"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "microga $cmd: wanted one line: $(cat err.txt)"
  grep -qE "^microga: actor\.world:$line: <actor name='laberinto'> .*scripts/import-gazebo" err.txt ||
    fail "microga $cmd: message: $(cat err.txt)"
done
[ -e run ] && fail "a refused world left a run directory"
echo "ok"
