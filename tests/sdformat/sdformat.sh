#!/usr/bin/env bash
# The official SDFormat parser (libsdformat 12) against microga: every
# shipped world, a world gen-maze writes, and the Tuk-Tuk's model.sdf load
# with 0 errors, and the parser finds the same models, links, collision
# shapes (type and size) and lights as `microga world --json` reports.
# usage: sdformat.sh MICROGA_BINARY SOURCE_DIR CHECK_SDF_BINARY
set -u
bin=$1
src=$2
check=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mg-sdformat-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH
models=("$src/worlds/models" "$src/tests/sdformat/models")

# microga's JSON in check_sdf's line format (check_sdf.cc draws it)
lines() {
  python3 -c '
import json, sys
def num(v): return "%.9g" % (v + 0.0 if v != 0 else 0.0)
d = json.load(sys.stdin)
only = sys.argv[1] if len(sys.argv) > 1 else None
for m in d["models"]:
    if only and m["name"] != only: continue
    print("model " + m["name"])
    for l in m["links"]:
        for c in l["collisions"]:
            s = c["shape"]
            v = (c["size"] if s == "box" else [c["radius"], c["length"]] if s == "cylinder"
                 else [c["radius"]] if s == "sphere" else c["normal"])
            print("collision %s/%s/%s %s %s" % (m["name"], l["name"], c["name"], s,
                                                " ".join(num(x) for x in v)))
if not only:
    for name in d["lights"]: print("light " + name)
' "$@" | LC_ALL=C sort
}

# compare FILE NAME: the parser's view of FILE equals microga's (lines in NAME.microga)
compare() {
  local file=$1 name=$2
  "$check" "$file" "${models[@]}" >"$name.sdformat.raw" 2>"$name.err" ||
    fail "$file: SDFormat: $(cat "$name.err")"
  [ -s "$name.err" ] && fail "$file: SDFormat wrote: $(cat "$name.err")"
  LC_ALL=C sort "$name.sdformat.raw" >"$name.sdformat"
  grep -q '^collision ' "$name.sdformat" || fail "$file: SDFormat found no collisions"
  diff "$name.microga" "$name.sdformat" >"$name.diff" ||
    fail "$file: microga and SDFormat disagree (< microga, > SDFormat):
$(cat "$name.diff")"
  echo "$file: $(grep -c '^model ' "$name.sdformat") models, $(grep -c '^collision ' "$name.sdformat") collisions, $(grep -c '^light ' "$name.sdformat") lights agree"
}

n=0
for w in "$src"/worlds/*.world; do
  name=$(basename "$w" .world)
  "$bin" world --world "$w" --json >"$name.json" 2>err.txt || fail "$w: microga: $(cat err.txt)"
  lines <"$name.json" >"$name.microga"
  compare "$w" "$name"
  n=$((n + 1))
done
[ "$n" -ge 6 ] || fail "only $n shipped worlds found"

# a generated stage
python3 "$src/scripts/gen-maze" --seed 11 -o stage.world || fail "gen-maze"
"$bin" world --world stage.world --json >stage.json 2>err.txt || fail "stage.world: $(cat err.txt)"
lines <stage.json >stage.microga
compare stage.world stage

# the bundled light-only model://sun, included as Gazebo worlds do
sed -e '/<light /,/<\/light>/d' -e '0,/<include>/s#<include>#<include><uri>model://sun</uri></include>\n    <include>#' \
  "$src/worlds/empty.world" >sun.world
grep -q 'model://sun' sun.world || fail "could not write sun.world"
"$bin" world --world sun.world --json >sun.json 2>err.txt || fail "sun.world: $(cat err.txt)"
lines <sun.json >sun.microga
grep -qxF "light sun" sun.microga || fail "sun.world: microga records no sun"
compare sun.world sun

# the robot model file on its own, against the robot microga includes
"$bin" world --world empty.world --json >empty.json 2>err.txt || fail "empty.world: $(cat err.txt)"
lines tuktuk <empty.json >tuktuk.microga
compare "$src/worlds/models/tuktuk/model.sdf" tuktuk

# the Pioneer-sized model of our own (SDF 1.4, welds, a ball caster) in obstacle1
sed 's#model://tuktuk#model://pioneer_class#' "$src/worlds/obstacle1.world" >pioneer.world
"$bin" world --world pioneer.world --json >pioneer.json 2>err.txt || fail "pioneer.world: $(cat err.txt)"
lines <pioneer.json >pioneer.microga
grep -q "^collision pioneer_class/sonar_ring/sonar_collision box" pioneer.microga ||
  fail "pioneer.world: the welded sonar ring lost its link"
compare pioneer.world pioneer

# export --format gazebo: the world with the plan as the robot's actor
# trajectory loads in libsdformat with 0 errors, the robot is an actor (not
# a model) ending where replay ends, and the file is ASCII
printf 'turn 60\nadvance 40\nturn -60\nadvance 30\nturn -45\nadvance 20\n' >g.plan
"$bin" export --plan g.plan --format gazebo --world obstacle1-burger.world -o g.world 2>err.txt ||
  fail "export gazebo: $(cat err.txt)"
"$check" g.world "${models[@]}" >g.sdformat 2>g.err || fail "g.world: SDFormat: $(cat g.err)"
[ -s g.err ] && fail "g.world: SDFormat wrote: $(cat g.err)"
grep -q "burger_class" g.sdformat && fail "g.world: the robot is still a model"
LC_ALL=C grep -q '[^ -~]' <(tr -d '\n\t' <g.world) && fail "g.world is not printable ASCII"
"$bin" replay --world obstacle1-burger.world --plan g.plan --json >g.json || fail "replay g.plan"
python3 - g.world g.json <<'PY' || fail "g.world: the actor's trajectory is not the replay's"
import json, sys, xml.etree.ElementTree as ET
world = ET.parse(sys.argv[1]).getroot().find('world')
actors = world.findall('actor')
assert len(actors) == 1 and actors[0].get('name') == 'burger_class_plan', actors
assert [l.get('name') for l in actors[0].findall('link')][:2] == ['base_footprint', 'base_link']
wps = actors[0].find('script/trajectory').findall('waypoint')
times = [float(w.find('time').text) for w in wps]
assert len(wps) > 100 and times == sorted(times) and times[0] == 0, (len(wps), times[:3])
end = [float(v) for v in wps[-1].find('pose').text.split()]
r = json.load(open(sys.argv[2]))
assert abs(end[0] - r['final_x']) < 1e-5 and abs(end[1] - r['final_y']) < 1e-5, (end, r)
assert abs(times[-1] - r['sim_seconds']) < 1e-5, (times[-1], r['sim_seconds'])
PY
echo ok
