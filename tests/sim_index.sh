#!/usr/bin/env bash
# The static-geometry index (src/sim/sim.c) keeps every result bit-identical:
# in a world of 400 small boxes scattered around the start plus one block in
# no grid cell (more static geoms than robot geoms, so the index is used),
# seven plans give the same replay (whole plan, pushing against boxes) and
# eval (stop at first contact) bytes as the build before the index, pinned in
# tests/data/sim_index.expected. The pins are sensitive to the order of
# contacts: visiting the candidates in descending instead of ascending order
# changes four of the fourteen lines.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export MICROGA_MODEL_PATH=$src/worlds/models
python3 "$src/tests/sim_index_world.py" 400 "$tmp/rubble.world" --block
cat > "$tmp/plans" <<'PLANS'
advance 100
turn 30; advance 100
turn -45; advance 80; turn 90; advance 50
turn 170; advance 120
turn 90; advance 60; turn -120; advance 90
turn -100; advance 100; turn 45; advance 100
turn 180; advance 40; turn 20; advance 60
PLANS
{
  while read -r p; do
    echo "$p" | tr ';' '\n' > "$tmp/plan"
    "$bin" replay --world "$tmp/rubble.world" --plan "$tmp/plan" --json
  done < "$tmp/plans"
  "$bin" eval --world "$tmp/rubble.world" --format plan --jobs 1 < "$tmp/plans"
} > "$tmp/out"
if ! cmp -s "$tmp/out" "$src/tests/data/sim_index.expected"; then
  echo "FAIL: results differ from the pins:"
  diff "$src/tests/data/sim_index.expected" "$tmp/out" || true
  exit 1
fi
echo "static index keeps results: ok"
