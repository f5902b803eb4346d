#!/usr/bin/env bash
# render -o and export -o naming their own input (also through another
# spelling of the path or a hard link) refuse with exit 2 and leave the
# input as it was, as replay's --log and --png do: `render --world w.world
# -o w.world` replaced the world with a PNG.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
cp "$src/worlds/obstacle1.world" w.world
printf '0%.0s' $(seq 144) >c.chromosome
echo >>c.chromosome
printf 'turn 10\nadvance 20\n' >p.plan
ln p.plan linked.plan
cp w.world w.orig; cp c.chromosome c.orig; cp p.plan p.orig
refuse() {
  local want=$1
  shift
  rc=0
  "$bin" "$@" >/dev/null 2>err || rc=$?
  [ $rc -eq 2 ] || fail "$*: status $rc, want 2"
  grep -q "is the $want input; refusing to overwrite it" err || fail "$*: $(cat err)"
}
refuse --world render --world w.world -o w.world
refuse --world render --world ./w.world -o "$tmp/w.world"
refuse --chromosome export --chromosome c.chromosome --format text -o c.chromosome
refuse --plan export --plan p.plan --format json -o ./p.plan
refuse --plan export --plan p.plan --format text -o linked.plan
cmp -s w.world w.orig && cmp -s c.chromosome c.orig && cmp -s p.plan p.orig ||
  fail "an input was changed"
"$bin" export --plan p.plan --format text -o out.plan || fail "export to another file"
grep -q "^advance 20$" out.plan || fail "export -o out.plan: $(cat out.plan)"
echo "outputs that are inputs: refused"
