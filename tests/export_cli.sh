#!/usr/bin/env bash
# `microga export` end to end: the text export reads back to the same plan,
# the JSON parses with a real JSON parser and its timings follow the
# calibration, the ARSDK program compiles against the stand-in headers,
# -o writes atomically, and every error has its exit status and message.
# usage: export_cli.sh MICROGA SOURCE_DIR
set -euo pipefail
source "$2/tests/export_setup.sh"

fail() { echo "FAIL: $*" >&2; exit 1; }

# expects exit status $1 and a stderr line matching $2 from the rest
expect_error() {
  local status=$1 pattern=$2 rc=0
  shift 2
  "$microga" export "$@" >out.txt 2>err.txt || rc=$?
  [[ $rc -eq $status ]] || fail "export $* exited $rc, expected $status: $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "export $*: stderr '$(cat err.txt)' lacks /$pattern/"
  [[ ! -s out.txt ]] || fail "export $* wrote to stdout on error"
}

bits=$(tr -d '\n' <"$data/sample.chromosome")

# --- text: a file and the same bits inline give one plan, which reads back --------
"$microga" export --chromosome "$data/sample.chromosome" --format text --world maze2.world \
  --seed 7 -o a.plan
"$microga" export --chromosome "$bits" --format text >b.plan
grep -q '^# world: maze2.world$' a.plan || fail "text export lacks the world comment"
grep -q '^# seed: 7$' a.plan || fail "text export lacks the seed comment"
grep -q "^# chromosome: $bits\$" a.plan || fail "text export lacks the chromosome"
diff <(grep -v '^#' a.plan) <(grep -v '^#' b.plan) || fail "file and inline chromosome differ"
[[ $(grep -c '^turn ' a.plan) -eq 6 && $(grep -c '^advance ' a.plan) -eq 6 ]] ||
  fail "a 144-bit chromosome should give 6 turns and 6 advances"
ls a.plan.tmp.* 2>/dev/null && fail "-o left a temporary file"
# read back through mgPlan_read (--plan) and written again: the same commands
"$microga" export --plan a.plan --format text -o c.plan
diff <(grep -v '^#' a.plan) <(grep -v '^#' c.plan) || fail "text export does not read back"
# first move of the sample: turn gene bits 0..13, advance gene bits 14..23 (LSB first)
"$py" - "$bits" a.plan <<'EOF'
import sys
bits, path = sys.argv[1], sys.argv[2]
gene = lambda first, n: sum(int(bits[first + i]) << i for i in range(n))
turn = -360 + gene(0, 14) * 720 / (2**14 - 1)
adv = gene(14, 10) * 50 / (2**10 - 1)
cmds = [l.split() for l in open(path) if l.strip() and not l.startswith('#')]
assert cmds[0][0] == 'turn' and abs(float(cmds[0][1]) - turn) < 1e-9, (cmds[0], turn)
assert cmds[1][0] == 'advance' and abs(float(cmds[1][1]) - adv) < 1e-9, (cmds[1], adv)
EOF

# --- json: parses, durations follow the calibration and add up --------------------
printf 'turn 90\nadvance 50\nturn -45.5\nadvance 0\nadvance 12.25\n' >p.plan
"$microga" export --plan p.plan --format json -o p.json
"$microga" export --plan p.plan --format json --calibration "$data/measured.cal" >m.json
"$microga" export --chromosome "$data/sample.chromosome" --format json --world 'a "quoted"\ world' \
  --seed 18446744073709551615 >s.json
"$microga" export --plan "$data/sample.plan" --format json >z.json
"$py" - p.json m.json s.json "$bits" z.json <<'EOF'
import json, sys
p, m, s = (json.load(open(f)) for f in sys.argv[1:4])
bits = sys.argv[4]
z = json.load(open(sys.argv[5]))
# the default calibration's timing: held d / v once d >= v^2 / a (the model's
# ramps, 150 cm/s^2 and 1718.87 deg/s^2), else sqrt(d / a)
AV, AT = 150.0, 1718.8733853924698
def hold(d, v, a):
    return d / v if d >= v * v / a else (d / a) ** 0.5
# zero commands take no time and get no settle margin: 4 of 6 move
assert [c['duration_s'] == 0 for c in z['commands']] == [False] * 3 + [True] * 2 + [False]
assert abs(z['script_duration_s'] - (z['total_duration_s'] + 4 * 0.6)) < 1e-12
assert abs(z['total_duration_s'] - (hold(45, 200, AT) + hold(50, 180.5, AV) + hold(200, 200, AT) +
                                    hold(12.5, 180.5, AV))) < 1e-12
def check_sum(d):
    total = sum(c['duration_s'] for c in d['commands'])
    assert abs(total - d['total_duration_s']) < 1e-12, (total, d['total_duration_s'])
    moving = sum(1 for c in d['commands'] if c['duration_s'] > 0)
    want = d['total_duration_s'] + moving * d['settle_s']
    assert abs(d['script_duration_s'] - want) < 1e-12
for d in (p, m, s):
    check_sum(d)
    assert d['format'] == 'microga-plan' and 'units' in d
# default calibration: 50 % -> 180.5 cm/s and 200 deg/s
c = p['commands']
assert [x['type'] for x in c] == ['turn', 'advance', 'turn', 'advance', 'advance']
assert c[0]['degrees'] == 90 and abs(c[0]['duration_s'] - 90 / 200) < 1e-15
assert c[1]['centimetres'] == 50 and abs(c[1]['duration_s'] - (50 / 150) ** 0.5) < 1e-15
assert c[2]['degrees'] == -45.5 and abs(c[2]['duration_s'] - 45.5 / 200) < 1e-15
assert c[3]['duration_s'] == 0
assert abs(c[4]['duration_s'] - (12.25 / 150) ** 0.5) < 1e-15
assert p['calibration']['advance_accel_cm_s2'] == AV and p['calibration']['turn_accel_deg_s2'] == AT
# the motion lasts each hold plus its ramp down
ramps = (90 / 200 + 200 / AT) + 2 * (50 / 150) ** 0.5 + (45.5 / 200 + 200 / AT) + 2 * (12.25 / 150) ** 0.5
assert abs(p['motion_duration_s'] - ramps) < 1e-12, (p['motion_duration_s'], ramps)
assert p['calibration']['advance_speed_cm_s'] == 180.5
assert p['calibration']['source'].endswith('calibration/tuktuk-default.cal')
assert p['provenance']['seed'] is None and p['provenance']['chromosome'] is None
assert p['provenance']['predicted_final_pose'] is None
assert p['provenance']['microga_version']
# measured calibration: advance at 60 % = 150 cm/s, turn at 50 % = 210 deg/s
mc = m['commands']
assert abs(mc[1]['duration_s'] - 50 / 150) < 1e-15
assert abs(mc[0]['duration_s'] - 90 / 210) < 1e-15
assert m['settle_s'] == 0.25 and m['calibration']['advance_percent'] == 60
# provenance strings escaped and kept
pv = s['provenance']
assert pv['world'] == 'a "quoted"\\ world', pv['world']
assert pv['seed'] == 18446744073709551615
assert pv['chromosome'] == bits
assert len(s['commands']) == 12
EOF

# --- arsdk: compiles against the stand-in headers (warnings as errors) ----------
"$microga" export --plan "$data/sample.plan" --format arsdk -o plan.c
"${CC:-cc}" -fsyntax-only -Wall -Werror -I "$src/tests/arsdk_stub" plan.c ||
  fail "the arsdk program does not compile"
"${CC:-cc}" -std=c11 -pedantic -fsyntax-only -Wall -Wextra -Werror -I "$src/tests/arsdk_stub" plan.c ||
  fail "the arsdk program is not strict C11"
grep -q 'command 3 of 6: turn -200 (deg)' plan.c || fail "arsdk commands lack their plan lines"

# --- speed requests --------------------------------------------------------------
"$microga" export --plan p.plan --format json --advance-speed 100 >v.json
"$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); c=d["calibration"]
assert c["advance_percent"] == 28 and abs(c["advance_speed_cm_s"] - 101.08) < 1e-9, c' v.json
"$microga" export --plan p.plan --format json --advance-percent 100 --turn-percent 25 >w.json
"$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); c=d["commands"]
assert abs(c[1]["duration_s"] - (50/150) ** 0.5) < 1e-15 and abs(c[0]["duration_s"] - 0.9) < 1e-15' w.json

# --- errors: status and message --------------------------------------------------
expect_error 2 "unknown export format 'yaml'" --plan p.plan --format yaml
expect_error 2 "needs --format" --plan p.plan
expect_error 2 "exactly one of --chromosome or --plan" --format json
expect_error 2 "exactly one of --chromosome or --plan" --plan p.plan --chromosome "$bits" --format text
expect_error 2 "unknown option '--bogus'" --plan p.plan --format text --bogus
expect_error 2 "needs a value" --plan p.plan --format
expect_error 2 "^microga: --format given twice$" --plan p.plan --format text --format=json
expect_error 2 "^microga: --seed given twice$" --plan p.plan --format text --seed 1 --seed 1
expect_error 2 "-o needs a value, not an empty string" --plan p.plan --format text -o ''
expect_error 2 "--world needs a value, not an empty string" --plan p.plan --format text --world=
expect_error 2 "unexpected argument 'p.plan'" --format text --plan p.plan p.plan
# --opt=value is --opt value
"$microga" export --plan=p.plan --format=json --seed=3 --advance-percent=100 >eq.json
"$microga" export --plan p.plan --format json --seed 3 --advance-percent 100 >sp.json
cmp -s eq.json sp.json || fail "--opt=value differs from --opt value"
grep -q '"seed": 3' eq.json || fail "--seed=3 not used"
"$microga" export --help >help.txt 2>err.txt || fail "export --help exited $?"
grep -q '^usage: microga export' help.txt || fail "export --help: no usage on stdout"
[[ ! -s err.txt ]] || fail "export --help wrote to stderr"
expect_error 2 "cannot reach 400 cm/s: the speed table tops out at 361 cm/s" \
  --plan p.plan --format json --advance-speed 400
expect_error 2 "advance percent 90 is outside the speed table \(10% to 80%\)" \
  --plan p.plan --format arsdk --calibration "$data/measured.cal" --advance-percent 90
expect_error 2 "--turn-percent must be between 1 and 100" --plan p.plan --format json --turn-percent 0
expect_error 3 "bad-order.cal:3: speed rows must be in increasing percent" \
  --plan p.plan --format json --calibration "$data/bad-order.cal"
expect_error 3 "bad-monotone.cal:4: turn table is not monotone" \
  --plan p.plan --format node-sumo --calibration "$data/bad-monotone.cal"
expect_error 3 "bad-number.cal:3: speed: '3x61' is not a finite number" \
  --plan p.plan --format arsdk --calibration "$data/bad-number.cal"
expect_error 3 "unreachable.cal:6: advance_percent 60 is outside the speed table" \
  --plan p.plan --format json --calibration "$data/unreachable.cal"
# a rate near 0 would time a command as inf seconds (invalid C, a JS ReferenceError)
printf 'speed 0 0\nspeed 100 1e-307\nturn 0 0\nturn 100 400\nadvance_percent 50\nturn_percent 50\nsettle_s 0.5\n' >slow.cal
for fmt in arsdk node-sumo json; do
  expect_error 3 "slow.cal:2: speed: a rate of 1e-307 cm/s is too slow to time" \
    --plan p.plan --format $fmt --calibration slow.cal
done
# one between two rows, interpolated at the chosen percent
printf 'speed 0 0\nspeed 100 0.01\nturn 0 0\nturn 100 400\nadvance_percent 1\nturn_percent 50\nsettle_s 0.5\n' >slow2.cal
expect_error 3 "slow2.cal:5: advance_percent 1 gives a rate of 0.0001 cm/s, too slow to time" \
  --plan p.plan --format arsdk --calibration slow2.cal
expect_error 3 "missing.cal: cannot open" --plan p.plan --format json --calibration missing.cal
expect_error 3 "missing.plan: cannot open" --plan missing.plan --format text
printf 'turn 10\nadvance -5\n' >neg.plan
expect_error 3 "neg.plan:2: advance of -5 cm is out of range" --plan neg.plan --format json
printf 'turn 10\nforward 5\n' >bad.plan
expect_error 3 "bad.plan:2: unknown command 'forward 5'" --plan bad.plan --format text
expect_error 3 "chromosome:1: the chromosome has 4 bits, not a whole number of 24-bit moves \(at most 85\)" \
  --chromosome 0101 --format text
expect_error 3 "chromosome:1: the chromosome has 4 bits; 6 moves of 14 \+ 10 bits need 144" \
  --chromosome 0101 --format text --moves 6
expect_error 2 "--moves must be between 1 and 85" --chromosome 0101 --format text --moves 86
expect_error 3 "'best.chromsome' is neither a readable file nor a string of 0/1 bits" \
  --chromosome best.chromsome --format text
printf '%s\n' "${bits:0:100}" >short.chromosome
expect_error 3 "short.chromosome:1: the chromosome has 100 bits" \
  --chromosome short.chromosome --format json
printf '0101x\n' >x.chromosome
expect_error 3 "x.chromosome:1: unexpected character 'x'" --chromosome x.chromosome --format json
# --moves changes the expected length: 100 bits is not whole moves, 96 bits is 4
expect_error 3 "has 100 bits; 4 moves of 14 \+ 10 bits need 96" \
  --chromosome short.chromosome --format json --moves 4
"$microga" export --chromosome "${bits:0:96}" --moves 4 --format text >four.plan
[[ $(grep -vc '^#' four.plan) -eq 8 ]] || fail "--moves 4 should give 8 commands"

# an error never replaces or half-writes an existing output
echo old >keep.json
expect_error 3 "bad-order.cal:3" --plan p.plan --format json --calibration "$data/bad-order.cal" \
  -o keep.json
[[ $(cat keep.json) == old ]] || fail "a failed export touched the output file"
ls keep.json.tmp.* 2>/dev/null && fail "a failed export left a temporary file"
echo "export_cli: all checks passed"
