#!/usr/bin/env bash
# The determinism pin across machines: the SHA-256 of best.log's bytes from
# alg_maze2's pinned run (maze2, seed 11, --robust 0, --stop-at-goal). Every
# step of the best plan's simulation is in that log, printed with %.17g, so
# any difference in the floating-point results of ODE or of libm shows
# here. The pins (this one, run_regression, alg_maze2 ...) hold for the
# platform they were recorded on: libode 0.16.2 (Debian's, double
# precision) and glibc's libm on x86-64. On a failure the test prints the
# platform (ODE version and library, libc, compiler) so a report says
# which combination gives other bits. To re-record after an intended change
# of the results, run the command below and copy best.log's sha256sum here.
# usage: platform_hash.sh MICROGA SOURCE_DIR [COMPILER...]
set -euo pipefail
bin=$1
src=$2
shift 2
compiler="$*"
want=09f1cfa7cdf1ed5a457ec1661275ffa6f8ddf3d3a046dc36d1233815c72e28f7
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
cp "$src/worlds/maze2.world" "$tmp/m2.world" # best.log's header names the world as given
cd "$tmp"
"$bin" --world m2.world --seed 11 --robust 0 --stop-at-goal --jobs 2 --quiet --out run
got=$(sha256sum run/best.log | cut -d' ' -f1)
if [ "$got" != "$want" ]; then
  ode_lib=$(ldd "$bin" | awk '/libode/ {print $3}')
  echo "FAIL: best.log of maze2 seed 11 has sha256 $got, want $want"
  echo "platform: ODE $(pkg-config --modversion ode 2>/dev/null || echo '?') ($(readlink -f "$ode_lib" 2>/dev/null || echo "$ode_lib"))," \
    "libc $(getconf GNU_LIBC_VERSION 2>/dev/null || ldd --version 2>&1 | head -1), compiler ${compiler:-?}," \
    "$(uname -m)"
  echo "the pins were recorded with libode 0.16.2 and glibc's libm (x86-64): docs/simulation.md"
  exit 1
fi
echo "platform hash: ok ($got)"
