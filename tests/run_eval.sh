#!/usr/bin/env bash
# microga eval: one JSON line per input line, in input order, the same with
# 1 and 2 jobs; malformed lines become error objects and evaluation goes on;
# plan format; a chromosome scores like the equivalent plan; streaming works.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
zero=$(printf '%0144d' 0)
ones=$(printf '1%.0s' $(seq 144))
mixed=$(printf '01%.0s' $(seq 72))
printf '%s\n%s\nnot a chromosome\n%s\n\n0101\n%s\n' "$zero" "$ones" "$mixed" "$zero" > "$tmp/in"
"$bin" eval --world maze2.world --jobs 2 < "$tmp/in" > "$tmp/j2"
"$bin" eval --world maze2.world --jobs 1 < "$tmp/in" > "$tmp/j1"
cmp "$tmp/j1" "$tmp/j2"
# the zero chromosome decodes to "turn -360; advance 0" six times
plan=$(for i in 1 2 3 4 5 6; do printf 'turn -360; advance 0; '; done)
printf '%s\nturn 0; advance 50\nturn 45; advance 20; turn -45; advance 10\njump 1\n' "$plan" |
  "$bin" eval --world maze2.world --format plan > "$tmp/plan"
python3 - "$tmp/j2" "$tmp/plan" <<'PY'
import json, sys
r = [json.loads(l) for l in open(sys.argv[1])]
assert len(r) == 7, len(r)
fields = ["fitness", "distance_m", "collided", "final_x", "final_y", "final_yaw_deg", "sim_seconds", "reached"]
for i in (0, 1, 3, 6):
    assert list(r[i].keys()) == fields, r[i]
    assert r[i]["fitness"] >= r[i]["distance_m"] - 1e-12 if not r[i]["collided"] else True
assert r[0] == r[6]                     # same input, same answer, in its place
assert r[0] != r[1] and r[1] != r[3]
assert r[2]["error"].startswith("stdin:3: ")
assert r[4]["error"].startswith("stdin:5: ")
assert r[5]["error"] == "stdin:6: 4 bits, expected 144"
# the zero chromosome only turns: it stays at the start, 2 m from (2, 0)
assert abs(r[0]["final_x"]) < 0.02 and abs(r[0]["final_y"]) < 0.02 and not r[0]["collided"]
p = [json.loads(l) for l in open(sys.argv[2])]
assert len(p) == 4
assert abs(p[0]["final_x"] - r[0]["final_x"]) < 1e-9 and abs(p[0]["distance_m"] - r[0]["distance_m"]) < 1e-9
# straight 50 cm from (0, 0) facing +x in maze2 hits the inner wall at x = 0.5
assert p[1]["collided"] is True and p[1]["fitness"] > p[1]["distance_m"]
assert 0.25 < p[1]["final_x"] < 0.5, p[1]
assert p[2]["collided"] is False and p[2]["final_x"] > 0.2
assert p[3]["error"].startswith("stdin:4: unknown command")
PY
# streaming: the answer to the first line arrives before input ends
coproc EVAL { "$bin" eval --world maze2.world; }
eval_pid=$EVAL_PID # bash unsets EVAL_PID once the coprocess has ended
echo "$zero" >&"${EVAL[1]}"
read -r -t 60 line <&"${EVAL[0]}"
echo "$line" | python3 -c "import json,sys; assert 'fitness' in json.load(sys.stdin)"
exec {EVAL[1]}>&-
wait "$eval_pid"
echo "eval: ok"
