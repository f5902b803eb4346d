#!/usr/bin/env bash
# The standard streams and the launch environment as a careless shell
# leaves them: a closed stdout (`>&-`) is not reused by the run's lock file
# (the summary went into .lock); --help, --version and batch's last line
# to /dev/full exit 1 with a message; a build without MPI started by a
# parallel launcher (mpirun, MPICH's PMI, srun) refuses with exit 2 rather
# than run R copies of the batch, while a job script's own step (rank 0 of
# size 1) runs.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }
world=$src/worlds/obstacle1.world

"$bin" --world "$world" --robust 0 --generations 1 --seed 3 --out closed >&- 2>closed.err ||
  fail "closed stdout: status $? ($(cat closed.err))"
[ ! -s closed/.lock ] || fail "closed stdout: the summary went into .lock: $(head -c 200 closed/.lock)"
grep -q '"seed": 3' closed/summary.json || fail "closed stdout: no summary.json"
echo "closed stdout: .lock empty"

for args in "--help" "--version" "replay --help" "batch --help"; do
  rc=0
  # shellcheck disable=SC2086
  "$bin" $args >/dev/full 2>full.err || rc=$?
  [ $rc -eq 1 ] || fail "$args >/dev/full: status $rc, want 1"
  grep -q "cannot write to standard output" full.err || fail "$args >/dev/full: $(cat full.err)"
done
rc=0
"$bin" batch --worlds "$world" --seeds 1 --algorithms paper --generations 1 --robust 0 \
  --out full-batch >/dev/full 2>full.err || rc=$?
[ $rc -eq 1 ] || fail "batch >/dev/full: status $rc, want 1 ($(cat full.err))"
echo "/dev/full: status 1"

mpi_built=0
grep -q '^MICROGA_MPI:BOOL=ON' "$(dirname "$bin")/CMakeCache.txt" 2>/dev/null && mpi_built=1
if [ $mpi_built = 0 ]; then
  for var in OMPI_COMM_WORLD_SIZE=2 PMI_SIZE=4 PMI_RANK=1 PMIX_RANK=2 SLURM_PROCID=1 SLURM_STEP_NUM_TASKS=2; do
    rc=0
    env "$var" "$bin" batch --worlds "$world" --seeds 1 --algorithms paper --generations 1 \
      --robust 0 --quiet --out "mpi-${var%%=*}" >/dev/null 2>mpi.err || rc=$?
    [ $rc -eq 2 ] || fail "$var: status $rc, want 2 ($(cat mpi.err))"
    grep -q "built without MPI" mpi.err || fail "$var: $(cat mpi.err)"
  done
  env SLURM_PROCID=0 SLURM_STEP_NUM_TASKS=1 PMI_SIZE=1 "$bin" batch --worlds "$world" --seeds 1 \
    --algorithms paper --generations 1 --robust 0 --quiet --out mpi-one >/dev/null 2>mpi.err ||
    fail "rank 0 of 1: $(cat mpi.err)"
  echo "launched without MPI: status 2"
fi
echo "standard streams: ok"
