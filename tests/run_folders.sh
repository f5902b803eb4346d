#!/usr/bin/env bash
# Run folders: the default --out names what differs from the default run,
# so runs of other options never replace one another (the default run keeps
# runs/maze2-7, the README tour's folder) and summary.json records moves; a
# finished run leaves no .lock behind; a resumed run's wall_seconds is the
# run's total, the checkpoint's elapsed time included.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'kill -9 "${pid:-}" 2>/dev/null || true; rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" --world maze2.world --seed 7 --quiet
"$bin" --world maze2.world --seed 7 --algorithm paper --generations 2 --quiet
"$bin" --world maze2.world --seed 7 --moves 24 --robust 0 --generations 1 --quiet
python3 - <<'PY'
import json, os
want = {"maze2-7": ("microga", 6), "maze2-7-paper-gen2": ("paper", 6),
        "maze2-7-moves24-gen1-robust0": ("microga", 24)}
assert sorted(os.listdir("runs")) == sorted(want), os.listdir("runs")
for d, (alg, moves) in want.items():
    s = json.load(open(f"runs/{d}/summary.json"))
    assert (s["algorithm"], s["moves"]) == (alg, moves), (d, s["algorithm"], s["moves"])
    assert len(s["best_chromosome"]) == 24 * moves, d
    assert not os.path.exists(f"runs/{d}/.lock"), f"{d} kept its .lock"
PY

# a resumed run: the checkpoint's last row says 1000 s had passed
args=(--world obstacle1.world --algorithm paper --seed 31 --generations 40 --cycle 4 --moves 3 --jobs 1)
"$bin" "${args[@]}" --quiet --out part 2>part.err &
pid=$!
for _ in $(seq 1200); do [ -e part/checkpoint ] && break; sleep 0.05; done
kill -TERM $pid
rc=0; wait $pid || rc=$?
pid=
[ $rc -eq 143 ] || fail "interrupted run: status $rc: $(cat part.err)"
[ ! -e part/.lock ] || fail "the interrupted run kept its .lock"
python3 - part/checkpoint <<'PY'
import sys
p = sys.argv[1]
lines = open(p).read().split("\n")
body = [l for l in lines if not l.startswith("checksum ") and l not in ("end", "")]
conv = [i for i, l in enumerate(body) if l.startswith("conv ")]
assert conv, "no convergence rows in the checkpoint"
f = body[conv[-1]].split(" ")
f[-1] = "1000"
body[conv[-1]] = " ".join(f)
text = "\n".join(body) + "\n"
h = 0xcbf29ce484222325
for b in text.encode():
    h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
open(p, "w").write(text + "checksum %016x\nend\n" % h)
PY
"$bin" --resume part --quiet
[ ! -e part/.lock ] || fail "the resumed run kept its .lock"
python3 -c "
import json
s = json.load(open('part/summary.json'))
assert not s['interrupted'] and 1000 <= s['wall_seconds'] < 1000 + 120, s['wall_seconds']
print('resumed wall_seconds', s['wall_seconds'])
"
# a batch's folder and its runs' folders keep no .lock either
"$bin" batch --worlds obstacle1.world --seeds 1 --algorithms paper --generations 1 --moves 3 \
  --jobs 1 --quiet --out b >/dev/null
[ -z "$(find b -name .lock)" ] || fail "the batch left $(find b -name .lock)"
echo "run folders: ok"
