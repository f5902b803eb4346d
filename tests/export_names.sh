#!/usr/bin/env bash
# A name is data, never code: world labels, world file names and calibration
# paths with every class of separator (line breaks of C, JS and Unicode,
# control bytes, DEL, bytes that are not UTF-8, comment openers and closers,
# trigraphs, quotes, backslashes) go into every export format. The robot
# programs and plan files must be printable ASCII (a newline apart); the C
# must compile with -Wall -Wextra -Werror, the JS must pass `node --check`
# and run against the stand-in module without running the name's code; the
# JSON must read back to the very bytes given.
# usage: export_names.sh MICROGA SOURCE_DIR
set -euo pipefail
source "$2/tests/export_setup.sh"

fail() { echo "FAIL: $*" >&2; exit 1; }

payload='require("child_process").execSync("touch PWNED")'
names=(
  $'o\u2028'"$payload"          # U+2028 ends a JS line comment
  $'o\u2029'"$payload"          # U+2029 too
  $'o\n'"$payload"              # LF
  $'o\r'"$payload"              # CR
  $'o\x0b\x0c\x1b[31m\x7f'       # VT, FF, an escape sequence, DEL
  $'o\xc2\x85'"$payload"        # U+0085 (NEL)
  $'o\xff\xfe'"$payload"        # not UTF-8
  $'o */ int pwned = 1; /* x'   # ends and reopens a C block comment
  $'o /* nested'                # -Wcomment in the exported C
  $'o ??/'                      # a trigraph line splice at the end of a line
  $'o \\'                       # a backslash at the end of a line
  $'o \'"`${x}</script>'        # quotes and template syntax
  'o; turn 999 # x'             # a plan file's command separator
)

ascii_only() { # file: every byte printable ASCII or a newline
  if LC_ALL=C grep -qP '[^\x20-\x7e]' "$1"; then
    LC_ALL=C grep -nP '[^\x20-\x7e]' "$1" | cat -A | head -3 >&2
    fail "$1 holds a byte that is not printable ASCII"
  fi
}

check_programs() { # export-args...: every format written from the same label
  "$microga" export --plan "$data/sample.plan" --format text "$@" -o plan.plan
  ascii_only plan.plan
  # the plan file still reads back to the same six commands
  "$microga" export --plan plan.plan --format text -o again.plan
  diff <(grep -v '^#' plan.plan) <(grep -v '^#' again.plan) >/dev/null ||
    fail "the labelled plan file does not read back"
  "$microga" export --plan "$data/sample.plan" --format arsdk "$@" -o plan.c
  ascii_only plan.c
  "${CC:-cc}" -std=c11 -Wall -Wextra -Werror -fsyntax-only -I "$src/tests/arsdk_stub" plan.c ||
    fail "the C program with a hostile label does not compile"
  "$microga" export --plan "$data/sample.plan" --format node-sumo "$@" -o plan.js
  ascii_only plan.js
  if command -v node >/dev/null 2>&1; then
    node --check plan.js || fail "the JS program with a hostile label does not parse"
    NODE_PATH="$data/node-stub" node plan.js >/dev/null
  fi
  [[ ! -e PWNED ]] || fail "a label ran as code"
  "$microga" export --plan "$data/sample.plan" --format json "$@" -o plan.json
}

i=0
for name in "${names[@]}"; do
  i=$((i + 1))
  check_programs --world "$name"
  # the JSON keeps the label's bytes, escaped (U+2028/U+2029 as \u escapes,
  # so the file is also a safe JavaScript literal; invalid bytes as U+FFFD)
  "$py" - plan.json "$name" <<'EOF' || fail "JSON label $i"
import json, os, sys
raw = open(sys.argv[1], 'rb').read()
assert b'\xe2\x80\xa8' not in raw and b'\xe2\x80\xa9' not in raw, 'raw U+2028/U+2029'
want = os.fsencode(sys.argv[2]).decode('utf-8', errors='replace')
got = json.loads(raw)['provenance']['world']
assert got == want, (got, want)
EOF

  # the same name as a calibration path: a directory and a file named with it
  dir="c$i${name//\//_}"
  mkdir -p "$dir"
  cp "$src/worlds/calibration/tuktuk-default.cal" "$dir/x*"
  check_programs --calibration "$dir/x*"
done

# a world file named with a U+2028 payload, through a run's --export
world=$'o\u2028'"$payload"
cp "$src/worlds/obstacle1.world" "./$world.world"
for fmt in arsdk node-sumo; do
  "$microga" --world "./$world.world" --robust 0 --seed 1 --generations 1 --jobs 1 --quiet \
    --export "$fmt" --out run >/dev/null
done
ascii_only run/best.c
ascii_only run/best.js
if command -v node >/dev/null 2>&1; then
  node --check run/best.js
  NODE_PATH="$data/node-stub" node run/best.js >/dev/null
fi
[[ ! -e PWNED ]] || fail "a world file's name ran as code"
echo "export_names: all checks passed"
