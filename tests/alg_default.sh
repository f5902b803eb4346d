#!/usr/bin/env bash
# The improved micro-GA is the default algorithm: a run without --algorithm
# names it in summary.json, spends its budget of 10 evaluations a generation
# (the first generation's 15 always run), and --help says which is the
# default; --algorithm paper still selects the paper's micro-GA.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
"$bin" --world obstacle1.world --seed 3 --generations 1 --jobs 2 --spread-samples 0 --quiet --out "$tmp/default"
"$bin" --world obstacle1.world --seed 3 --generations 3 --jobs 2 --robust 0 --quiet --out "$tmp/three"
"$bin" --world obstacle1.world --seed 3 --generations 1 --jobs 2 --algorithm paper --quiet --out "$tmp/paper"
python3 - "$tmp" <<'PY'
import json, sys
s = {k: json.load(open(f"{sys.argv[1]}/{k}/summary.json")) for k in ("default", "three", "paper")}
assert s["default"]["algorithm"] == "microga", s["default"]["algorithm"]
assert s["default"]["evaluations"] == 15 and s["default"]["generations"] == 1, s["default"]
# 30 evaluations: the first generation's 15, then one of 10 (a second would pass 30)
assert s["three"]["evaluations"] == 25 and s["three"]["generations"] == 2, s["three"]
assert s["paper"]["algorithm"] == "paper" and s["paper"]["evaluations"] == 15, s["paper"]
PY
"$bin" --help | grep -q "default: microga"
echo "alg default: ok"
