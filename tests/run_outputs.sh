#!/usr/bin/env bash
# --export FORMAT and --png add best.<ext> and best.png to the run directory:
# the JSON export carries the summary's plan, the PNG is a real image.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
"$bin" --world obstacle1.world --robust 0 --seed 9 --generations 1 --export json --png --quiet --out "$tmp/run"
python3 - "$tmp/run" <<'PY'
import json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
e = json.load(open(f"{d}/best.json"))
turns = [c["degrees"] for c in e["commands"] if c["type"] == "turn"]
advances = [c["centimetres"] for c in e["commands"] if c["type"] == "advance"]
assert turns == [m["turn_deg"] for m in s["best_plan"]], (turns, s["best_plan"])
assert advances == [m["advance_cm"] for m in s["best_plan"]]
png = open(f"{d}/best.png", "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 1000
PY
"$bin" --world obstacle1.world --robust 0 --seed 9 --generations 1 --export arsdk --quiet --out "$tmp/c"
grep -q "ARCONTROLLER_Device_New" "$tmp/c/best.c"
[ ! -e "$tmp/c/best.png" ]
echo "outputs: ok"
