#!/usr/bin/env bash
# Golden pin of `--algorithm paper`. It pins the best distance, the
# evaluation and simulation counts and the best chromosome of one short run
# (obstacle1, seed 20221, 8 generations in cycles of 4). Why: the paper's
# algorithm must stay bit-identical, and any change to its RNG draw order,
# the decoder, the fitness or the simulation moves at least one of these.
# When such a change is intended, re-record with
#   microga --world obstacle1.world --algorithm paper --seed 20221 --generations 8 --cycle 4 --out DIR
# and copy best_distance_m, evaluations, simulations and best_chromosome from
# DIR/summary.json here, saying why in the commit.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
"$bin" --world obstacle1.world --algorithm paper --seed 20221 --generations 8 --cycle 4 --quiet --out "$tmp/run"
python3 - "$tmp/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
want_distance = 1.1446525552081972
want_bits = ("111000010011010100101110110101110100100111111011100101110010011111"
             "100100101111010010011101000101010010011110110101001111100100110000001001001101")
assert abs(s["best_distance_m"] - want_distance) <= 1e-9, (s["best_distance_m"], want_distance)
assert s["evaluations"] == 88, s["evaluations"]   # 5 + 8 x 10 + 3
assert s["simulations"] == 80, s["simulations"]
assert s["best_chromosome"] == want_bits, s["best_chromosome"]
assert s["collided"] is False and s["reached_goal"] is False
PY
echo "regression: ok"
