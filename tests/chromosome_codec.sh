#!/usr/bin/env bash
# A run's best.chromosome carries its codec in a header line, so every
# reader decodes it as written: a default (robust) run's file says "moves 6,
# turns short", and replay and export without flags decode it exactly as
# with --short-turns (the run's 8.27 s, not the 10.52 s of full turns); the
# same bits raw still need the flag; a flag that contradicts the header is
# exit 2, a malformed header exit 3. eval decodes raw bits with --moves and
# --short-turns: a 288-bit chromosome (the run's 6 moves and 6 zero moves)
# ends where the 6-move one does; eval < best.chromosome takes the header.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" --world maze2.world --seed 7 --quiet
f=runs/maze2-7/best.chromosome
[ "$(head -1 $f)" = "# microga chromosome: moves 6, turns short" ] || fail "header: $(head -1 $f)"
bits=$(tail -1 $f)
[ ${#bits} -eq 144 ] || fail "${#bits} bits"
grep -q '"moves": 6,' runs/maze2-7/summary.json || fail "summary.json has no moves"

seconds() { "$bin" replay --world maze2.world "$@" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["sim_seconds"])'; }
plain=$(seconds --chromosome $f)
short=$(seconds --chromosome $f --short-turns)
raw=$(seconds --chromosome "$bits")
rawshort=$(seconds --chromosome "$bits" --short-turns)
echo "replay: file $plain s, file --short-turns $short s, raw $raw s, raw --short-turns $rawshort s"
[ "$plain" = "$short" ] && [ "$plain" = "$rawshort" ] || fail "the file decodes unlike the run"
[ "$raw" != "$plain" ] || fail "raw bits without --short-turns decode short"
python3 -c "import json,sys; assert json.load(open('runs/maze2-7/summary.json'))['plan_duration_s'] == $plain"

# export: the file as written, the same commands as the run's best.plan
"$bin" export --chromosome $f --format text -o file.plan
"$bin" export --plan runs/maze2-7/best.plan --format text -o run.plan
cmp <(grep -v '^#' file.plan) <(grep -v '^#' run.plan) || fail "export decodes unlike best.plan"

# contradicting flags, a malformed header
rc=0; "$bin" replay --world maze2.world --chromosome $f --moves 3 2>err || rc=$?
[ $rc -eq 2 ] && grep -q "contradicts" err || fail "--moves 3 against the header: $rc $(cat err)"
printf '# microga chromosome: moves 6, turns long\n%s\n' "$bits" >long.chromosome
[ "$(seconds --chromosome long.chromosome)" = "$raw" ] || fail "turns long decodes short"
rc=0; "$bin" export --chromosome long.chromosome --short-turns --format text 2>err >/dev/null || rc=$?
[ $rc -eq 2 ] && grep -q "contradicts" err || fail "--short-turns against turns long: $rc $(cat err)"
printf '# microga chromosome: moves six\n%s\n' "$bits" >bad.chromosome
rc=0; "$bin" replay --world maze2.world --chromosome bad.chromosome 2>err || rc=$?
[ $rc -eq 3 ] && grep -q "bad.chromosome:1: a chromosome header" err || fail "bad header: $rc $(cat err)"

# eval: --short-turns and --moves for raw bits
zeros=$(printf '0%.0s' $(seq 144))
printf '%s\n' "$bits" | "$bin" eval --world maze2.world --short-turns >six.json
printf '%s\n' "$bits$zeros" | "$bin" eval --world maze2.world --moves 12 --short-turns >twelve.json
printf '%s\n' "$bits$zeros" | "$bin" eval --world maze2.world >default.json
python3 - "$plain" <<'PY'
import json, sys
six, twelve = json.load(open("six.json")), json.load(open("twelve.json"))
assert "error" not in six and "error" not in twelve, (six, twelve)
assert six["sim_seconds"] == float(sys.argv[1]), six
for k in ("final_x", "final_y", "final_yaw_deg", "distance_m"):
    assert twelve[k] == six[k], (k, twelve, six)
d = json.load(open("default.json"))
assert d["error"] == "stdin:1: 288 bits, expected 144", d
PY
# eval reads the file too: its header line is the codec of what follows
"$bin" eval --world maze2.world <$f >file.json
cmp file.json six.json || fail "eval < best.chromosome: $(cat file.json)"
rc=0; "$bin" eval --world maze2.world --moves 3 <$f >three.json || rc=$?
grep -qF '{"error":"stdin:1: --moves 3 contradicts stdin'"'"'s header (moves 6)"}' three.json ||
  fail "eval --moves 3 against the header: $(cat three.json)"
echo "chromosome codec: ok"
