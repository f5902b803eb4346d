# valgrind's leak check on short real runs of the normal build: one replay
# (world loading, simulation, state log writing in one process) and a one-
# generation optimisation (GA, forked pool, run directory). Any definite or
# indirect leak, or any memory error, fails. Exits 77 (CTest: skipped) when
# valgrind is missing or the build is sanitized (ASan checks leaks there).
# usage: bash valgrind.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
fail() { echo "FAIL: $*" >&2; exit 1; }
if [ -n "${MICROGA_SANITIZED:-}" ]; then
  echo "SKIP: sanitizer build (valgrind cannot run ASan binaries; LeakSanitizer covers leaks)"
  exit 77
fi
if ! command -v valgrind >/dev/null 2>&1; then
  echo "SKIP: valgrind is not installed (scripts/setup-deps --test installs it)"
  exit 77
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH

vg() {
  valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect \
    --show-leak-kinds=definite,indirect --error-exitcode=99 --child-silent-after-fork=yes \
    --log-file=vg.txt "$bin" "$@"
}

printf 'turn 30\nadvance 10\n' >short.plan
vg replay --world maze2.world --plan short.plan --log short.log --json >replay.json
rc=$?
[ "$rc" -eq 99 ] && fail "replay: valgrind found errors: $(head -c 3000 vg.txt)"
[ "$rc" -eq 0 ] || fail "replay: exit $rc: $(head -c 1000 vg.txt)"
grep -q '"final_x"' replay.json || fail "replay printed no result"
tail -1 short.log | grep -q '^final ' || fail "replay wrote no final record"
echo "replay under valgrind: clean"

vg --world obstacle1.world --seed 1 --generations 1 --moves 1 --jobs 1 --out run --quiet
rc=$?
[ "$rc" -eq 99 ] && fail "run: valgrind found errors: $(head -c 3000 vg.txt)"
[ "$rc" -eq 0 ] || fail "run: exit $rc: $(head -c 1000 vg.txt)"
[ -s run/summary.json ] || fail "run wrote no summary.json"
echo "one-generation run under valgrind: clean"
