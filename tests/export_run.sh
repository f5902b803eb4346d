#!/usr/bin/env bash
# `microga --world W --export FORMAT` writes best.<ext> into the run
# directory through the export API: the export must describe the run's own
# best plan, chromosome, seed and simulated result, and the robot program
# must compile against the stand-in ARSDK headers.
# usage: export_run.sh MICROGA SOURCE_DIR
set -euo pipefail
source "$2/tests/export_setup.sh"

"$microga" --world "$src/worlds/maze2.world" --robust 0 --seed 3 --generations 1 --jobs 2 --export json \
  --out run --quiet
"$microga" --world "$src/worlds/maze2.world" --robust 0 --seed 3 --generations 1 --jobs 2 --export arsdk \
  --out run-c --quiet
[[ -f run/best.json && -f run-c/best.c ]] || { echo "FAIL: no best.json / best.c"; exit 1; }
"${CC:-cc}" -fsyntax-only -Wall -Werror -I "$src/tests/arsdk_stub" run-c/best.c

"$py" - run <<'EOF'
import json, sys
d = sys.argv[1]
e = json.load(open(d + '/best.json'))
s = json.load(open(d + '/summary.json'))
bits = open(d + '/best.chromosome').read().splitlines()[-1]  # after its header line
pv = e['provenance']
assert pv['chromosome'] == bits == s['best_chromosome'], (pv['chromosome'], bits)
assert pv['seed'] == s['seed'] == 3
assert pv['world'] and 'maze2' in pv['world']
assert abs(pv['predicted_distance_m'] - s['best_distance_m']) < 1e-12
assert pv['predicted_collision'] == s['collided']
plan = [l.split() for l in open(d + '/best.plan') if l.strip() and not l.startswith('#')]
assert len(plan) == len(e['commands']) == 12
for (kind, value), c in zip(plan, e['commands']):
    assert kind == c['type']
    assert float(value) == c['degrees' if kind == 'turn' else 'centimetres'], (value, c)
EOF
echo "export_run: all checks passed"
