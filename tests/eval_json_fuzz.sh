#!/usr/bin/env bash
# Every line microga eval writes is valid UTF-8 JSON, whatever it reads:
# 2 MB of random bytes (fixed seed; NULs, CRs, invalid UTF-8, over-long
# sequences and surrogates among them) with some valid lines mixed in, in
# both input formats. One output line per input line, each decoded with
# strict UTF-8 and parsed by python's json module.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
python3 - "$tmp/in" <<'PY'
import random, sys
rng = random.Random(16)
out = bytearray()
while len(out) < 2 * 1024 * 1024:
    r = rng.random()
    if r < 0.01:
        out += b"turn 30; advance 10\n"
    elif r < 0.02:
        out += b"0" * 144 + b"\n"
    elif r < 0.10:
        # plausible text around a bad byte, as an edited file would hold
        out += b"advance 5" + bytes([rng.randrange(0x80, 0x100)]) + b" \xed\xa0\x80 \xc0\xaf\n"
    else:
        n = rng.randrange(0, 600)
        out += bytes(rng.randrange(256) for _ in range(n)).replace(b"\n", b"") + b"\n"
open(sys.argv[1], "wb").write(out)
print(out.count(b"\n"), file=open(sys.argv[1] + ".lines", "w"))
PY
for format in plan chromosome; do
  "$bin" eval --world obstacle1.world --format "$format" <"$tmp/in" >"$tmp/out-$format"
  python3 - "$tmp/out-$format" "$(cat "$tmp/in.lines")" "$format" <<'PY'
import json, sys
raw = open(sys.argv[1], "rb").read()
lines = raw.split(b"\n")
assert lines[-1] == b"", "output does not end with a newline"
lines = lines[:-1]
assert len(lines) == int(sys.argv[2]), (len(lines), sys.argv[2])
ok = errors = 0
for i, line in enumerate(lines, 1):
    obj = json.loads(line.decode("utf-8", errors="strict"))  # raises on any bad line
    if "error" in obj:
        assert obj["error"].startswith("stdin:%d: " % i), obj
        errors += 1
    else:
        assert obj["fitness"] >= 0, obj
        ok += 1
assert ok > 0 and errors > 0, (ok, errors)
print("%s: %d lines valid JSON (%d scored, %d errors)" % (sys.argv[3], len(lines), ok, errors))
PY
done
echo "eval json fuzz: ok"
