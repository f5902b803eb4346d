#!/usr/bin/env bash
# Output integrity: an --out that cannot be made (its parent is a regular
# file; permission bits do not stop root) and a full disk (ulimit -f with
# SIGXFSZ ignored, so writes fail with EFBIG) each give one clear message
# and status 1; a previous run's files in that --out stay byte-identical and
# no temporary file is left beside them.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cd "$tmp"
"$bin" --world obstacle1.world --robust 0 --seed 1 --generations 2 --quiet --out prev
sha256sum prev/* > before

echo "a file" > plain
rc=0
"$bin" --world obstacle1.world --robust 0 --seed 2 --generations 2 --quiet --out plain/run 2> err || rc=$?
[ $rc -eq 1 ] || fail "parent is a file: status $rc"
[ "$(wc -l < err)" -eq 1 ] && grep -q "^microga: plain/run: cannot create directory: Not a directory$" err ||
  fail "parent is a file: $(cat err)"
[ "$(cat plain)" = "a file" ]

# a full disk at every size from a few bytes to past the checkpoint: the
# first write that does not fit fails (whichever file it is)
for blocks in 1 4 64; do
  rc=0
  (trap '' XFSZ; ulimit -f $blocks; exec "$bin" --world obstacle1.world --robust 0 --seed 2 --generations 2 \
    --quiet --out prev) 2> err || rc=$?
  [ $rc -eq 1 ] || fail "ulimit -f $blocks: status $rc: $(cat err)"
  [ "$(wc -l < err)" -eq 1 ] && grep -q "^microga: prev/.*: File too large$" err ||
    fail "ulimit -f $blocks: $(cat err)"
  sha256sum -c --quiet before || fail "ulimit -f $blocks: a previous file changed"
  ls prev | grep -q '\.tmp\.' && fail "ulimit -f $blocks: temporary file left: $(ls prev)"
  ls prev | grep -qv -E '^(best\.(chromosome|log|plan)|convergence\.csv|summary\.json|checkpoint)$' &&
    fail "unexpected file: $(ls prev)"
  echo "ulimit -f $blocks: $(cat err)"
done
[ -z "$(ls -d microga-* 2>/dev/null)" ] || fail "scratch left"
echo "outfull: ok"
