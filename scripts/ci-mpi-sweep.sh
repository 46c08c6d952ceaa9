#!/usr/bin/env bash
# CI: the example sweep under MPI with 2 ranks on this machine (rank 0: the
# coordinator, the database writer and one run thread; rank 1: a worker), its
# results table as CSV, then the same command again, which must resume with
# nothing left to run. About 10 s. Usage: scripts/ci-mpi-sweep.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
CLI="$BUILD/bin/jointwear-cli"
[[ -x "$CLI" ]] || cmake --build "$BUILD" -j2 --target jointwear-cli
SWEEP=resources/sweeps/clearance-speed-contact.json
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
MPIRUN=(mpirun --oversubscribe -n 2)

runs=$(python3 -c "import json,sys,math; d=json.load(open('$SWEEP')); print(math.prod(len(p['values']) if 'values' in p else p['range']['count'] for p in d['parameters']))")
echo "ci-mpi-sweep: $SWEEP ($runs runs) on 2 MPI ranks"
timeout 300 "${MPIRUN[@]}" "$CLI" sweep "$SWEEP" --project "$WORK/p.jwdb" --mpi --csv "$WORK/table.csv" | tee "$WORK/out1.txt"
grep -q "$runs/$runs done, 0 failed, $runs stored by this run" "$WORK/out1.txt" || { echo "ci-mpi-sweep: not every run stored"; exit 1; }
lines=$(($(wc -l < "$WORK/table.csv") - 1))
[[ $lines -eq $runs ]] || { echo "ci-mpi-sweep: the results table has $lines rows, expected $runs"; exit 1; }
if grep -q ',failed,\|,pending,\|,running,' "$WORK/table.csv"; then echo "ci-mpi-sweep: a run is not done"; exit 1; fi
if command -v sqlite3 >/dev/null; then
  n1=$(sqlite3 "$WORK/p.jwdb" "SELECT count(*) FROM sweep_runs WHERE worker = 'rank 1'")
  echo "ci-mpi-sweep: $n1 of $runs runs on the worker rank"
  [[ $n1 -ge 1 ]] || { echo "ci-mpi-sweep: the worker rank ran nothing"; exit 1; }
fi
# Resume: the same command again stores nothing new.
timeout 120 "${MPIRUN[@]}" "$CLI" sweep "$SWEEP" --project "$WORK/p.jwdb" --mpi --quiet | tee "$WORK/out2.txt"
grep -q "$runs/$runs done, 0 failed, 0 stored by this run" "$WORK/out2.txt" || { echo "ci-mpi-sweep: resume repeated runs"; exit 1; }
echo "ci-mpi-sweep: OK"
