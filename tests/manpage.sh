#!/usr/bin/env bash
# docs/microga.1 formats without a groff warning, documents every subcommand
# and the exit statuses 0-4, and names every option that `microga --help` and
# each subcommand's --help list. Exits 77 (skipped) where man-db is missing.
set -euo pipefail
bin=$1
src=$2
page=$src/docs/microga.1
if ! command -v man > /dev/null; then
  echo "SKIP: no man (install man-db)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

LC_ALL=C MANWIDTH=80 man --warnings -l "$page" > "$tmp/page.txt" 2> "$tmp/warnings.txt" ||
  fail "man -l exited $?"
[[ ! -s "$tmp/warnings.txt" ]] || { cat "$tmp/warnings.txt"; fail "groff warnings"; }

# the text of one section: from its heading to the next heading
section() { awk -v h="$1" '/^[A-Z]/ { on = ($0 == h) } on' "$tmp/page.txt"; }
for h in NAME SYNOPSIS DESCRIPTION "OPTIMISER OPTIONS" SUBCOMMANDS "EXIT STATUS" ENVIRONMENT; do
  grep -qxF "$h" "$tmp/page.txt" || fail "no section $h"
done
section SUBCOMMANDS > "$tmp/sub.txt"
for sub in world replay eval export render batch; do
  grep -qE "^ +$sub( |$)" "$tmp/sub.txt" || fail "subcommand $sub not described"
  grep -qE "^ +microga +$sub " "$tmp/page.txt" || fail "subcommand $sub not in the synopsis"
done
section "EXIT STATUS" > "$tmp/exit.txt"
for status in 0 1 2 3 4; do
  grep -qE "^ +$status( |$)" "$tmp/exit.txt" || fail "exit status $status not described"
done
tr -s ' \n' '  ' < "$tmp/page.txt" > "$tmp/flat.txt"  # phrases may wrap
grep -qF 'microga SUBCOMMAND --help prints' "$tmp/flat.txt" || fail "no 'microga SUBCOMMAND --help'"

# every option a usage text lists is in the page
"$bin" --help > "$tmp/usage.txt"
for sub in world replay eval export render batch; do
  "$bin" "$sub" --help >> "$tmp/usage.txt" 2> /dev/null || true
done
grep -oE '(^|[^a-z-])--?[a-z][a-z-]*' "$tmp/usage.txt" | sed 's/^[^-]*//' | sort -u > "$tmp/options.txt"
[[ $(wc -l < "$tmp/options.txt") -ge 30 ]] || fail "too few options read from --help"
while read -r opt; do
  grep -qE -- "(^|[^a-z-])$opt([^a-z-]|$)" "$tmp/page.txt" || fail "option $opt (from --help) not in the man page"
done < "$tmp/options.txt"
echo "manpage: ok ($(wc -l < "$tmp/options.txt") options)"
