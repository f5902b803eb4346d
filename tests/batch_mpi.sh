#!/usr/bin/env bash
# microga batch over 3 MPI ranks (a -DMICROGA_MPI=ON build): the same
# arguments as a serial batch give byte-identical per-run files apart from
# timing (summary.json's wall_seconds, convergence.csv's elapsed_s) and
# batch.csv apart from its timing and host columns; every run ran on some
# rank (batch.host); a rerun under mpirun keeps every run. Exit 77 (skipped)
# where Open MPI's mpirun is missing.
set -euo pipefail
bin=$1
if ! command -v mpirun > /dev/null; then
  echo "SKIP: mpirun not found (install openmpi-bin: scripts/setup-deps --test)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*"; exit 1; }
cp "$(dirname "$0")/../worlds/obstacle1.world" "$tmp/o1.world"
cp "$(dirname "$0")/../worlds/maze2.world" "$tmp/m2.world"
cd "$tmp"
# root in a CI container; only for this test
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
args=(--worlds o1.world,m2.world --seeds 1-3 --algorithms microga,paper --generations 1 --moves 3 --jobs 1)

"$bin" batch "${args[@]}" --out serial > /dev/null 2> serial.err || fail "serial: $(cat serial.err)"
mpirun --oversubscribe -n 3 "$bin" batch "${args[@]}" --out mpi > mpi.out 2> mpi.err ||
  fail "mpirun -n 3: $(cat mpi.err)"
grep -q "batch: 3 ranks; 12 of 12 runs to do" mpi.err || fail "not 3 ranks: $(cat mpi.err)"
[ "$(grep -c '^batch: [0-9]*/12 ' mpi.err)" -eq 12 ] || fail "want 12 progress lines: $(cat mpi.err)"

python3 - <<'EOF2' || fail "the MPI batch differs from the serial one"
import csv, os, re
timing = {'wall_seconds', 'time_to_goal_s', 'host'}
def rows(path):
    return [{k: v for k, v in r.items() if k not in timing} for r in csv.DictReader(open(path))]
s, m = rows('serial/batch.csv'), rows('mpi/batch.csv')
assert len(s) == 12 and s == m, (s, m)
def strip(path, text):
    if path.endswith('summary.json'):
        return re.sub(r'"wall_seconds": [^,]*,', '', text)
    if path.endswith('convergence.csv'):
        return '\n'.join(l.rsplit(',', 1)[0] for l in text.splitlines())
    return text
n = 0
for d, _, files in os.walk('serial'):
    for f in files:
        p = os.path.join(d, f)
        if f in ('batch.csv', 'batch.md', 'convergence.png', 'batch.host'):
            continue
        q = 'mpi' + p[len('serial'):]
        a, b = open(p).read(), open(q).read()
        assert strip(p, a) == strip(q, b), p
        n += 1
    if 'summary.json' in files:
        assert open(os.path.join('mpi' + d[len('serial'):], 'batch.host')).read().strip(), d
# each run's batch.run, batch.err, summary, convergence, chromosome, plan,
# log (OUT/.lock, which rank 0 holds while the batch runs, is gone)
assert n == 12 * 7, n
print('identical:', n, 'files and batch.csv')
EOF2

mpirun --oversubscribe -n 3 "$bin" batch "${args[@]}" --out mpi --expect serial/batch.csv > /dev/null \
  2> again.err || fail "MPI rerun against the serial batch.csv: $(cat again.err)"
grep -q "0 of 12 runs to do (12 kept)" again.err || fail "MPI rerun redid runs: $(cat again.err)"

# OUT held by another process: rank 0 takes OUT/.lock as the serial batch
# does, so every rank stops (exit 1) before a run is touched, though these
# settings would redo runs
python3 -c '
import fcntl, os, time
fd = os.open("mpi/.lock", os.O_RDWR | os.O_CREAT)
fcntl.lockf(fd, fcntl.LOCK_EX)
open("held", "w").close()
time.sleep(60)' &
holder=$!
trap 'kill $holder 2>/dev/null || true; rm -rf "$tmp"' EXIT
for _ in $(seq 100); do [[ -e held ]] && break; sleep 0.1; done
[[ -e held ]] || fail "the lock holder did not start"
before=$(stat -c '%i %Y %s' mpi/*/*/summary.json mpi/*/*/batch.run | md5sum)
rc=0
mpirun --oversubscribe -n 3 "$bin" batch --worlds o1.world --seeds 1-3 --algorithms paper \
  --generations 2 --moves 3 --jobs 1 --out mpi > /dev/null \
  2> held.err || rc=$?
kill $holder
[ $rc -ne 0 ] || fail "an MPI batch into a held OUT succeeded: $(cat held.err)"
grep -q "in use by process $holder" held.err || fail "no lock message: $(cat held.err)"
[ "$(stat -c '%i %Y %s' mpi/*/*/summary.json mpi/*/*/batch.run | md5sum)" = "$before" ] ||
  fail "an MPI batch into a held OUT touched its runs"
echo "ok"
