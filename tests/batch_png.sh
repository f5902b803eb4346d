#!/usr/bin/env bash
# batch's convergence.png draws a run that stopped in its first generation
# (one convergence row, nothing for a line to join): a marker of its
# algorithm's colour (gnuplot's first, #9400d3) in the plot, below the key
# (whose sample line is the only colour-1 mark without it). Skipped without
# gnuplot or python3.
set -euo pipefail
command -v gnuplot >/dev/null 2>&1 && command -v python3 >/dev/null 2>&1 ||
  { echo "SKIP: gnuplot or python3 missing" >&2; exit 77; }
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cd "$tmp"
"$bin" batch --worlds maze2.world --seeds 7 --algorithms microga --jobs 1 --quiet --out b >/dev/null
[ "$(wc -l <b/microga/maze2-7/convergence.csv)" -eq 2 ] || { echo "FAIL: the run did not stop in generation 1"; exit 1; }
python3 - b/convergence.png <<'PY'
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n"
pos, idat = 8, b""
while pos < len(d):
    n, t = struct.unpack(">I4s", d[pos:pos + 8])
    c = d[pos + 8:pos + 8 + n]
    if t == b"IHDR":
        w, h, depth, ctype = struct.unpack(">IIBB", c[:10])
        assert depth == 8 and ctype in (2, 6), (depth, ctype)
        bpp = 3 if ctype == 2 else 4
    elif t == b"IDAT":
        idat += c
    pos += 12 + n
raw, stride = zlib.decompress(idat), w * bpp
prev, i, marks = bytearray(stride), 0, 0
for y in range(h):
    f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
    i += 1 + stride
    for x in range(stride):  # the PNG filters (RFC 2083, 6)
        a = line[x - bpp] if x >= bpp else 0
        b, c = prev[x], (prev[x - bpp] if x >= bpp else 0)
        if f == 1: line[x] = (line[x] + a) & 255
        elif f == 2: line[x] = (line[x] + b) & 255
        elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    prev = line
    if y > 0.3 * h:  # below the key at the top right
        marks += sum(1 for x in range(w) if line[x * bpp:x * bpp + 3] == b"\x94\x00\xd3")
assert marks >= 20, f"no marker for the one-generation run ({marks} pixels)"
print("convergence.png: the one-generation run's marker,", marks, "pixels")
PY
