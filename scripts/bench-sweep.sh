#!/usr/bin/env bash
# Issue 9's benchmark: the 32-run Scheme 2 sweep (resources/sweeps/
# benchmark-scheme2-32.json) with 1 and 2 workers, as threads (--jobs) and as
# MPI ranks, REPEAT times each, interleaved so that a busy minute of the VM
# hits every configuration. Prints the median wall time of the command and of
# the sweep itself (the time it prints: from the coordinator's start to the
# last stored run, i.e. without mpirun's process launch and MPI_Init), and the
# speed-ups with 2 workers.
# On one machine the MPI ranks talk through shared memory (btl self,vader, pml
# ob1): OpenMPI's default probing of network transports adds 0.2 s per launch.
# Usage: scripts/bench-sweep.sh [BUILD_DIR] [REPEAT]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
REPEAT=${2:-3}
CLI="$PWD/$BUILD/bin/jointwear-cli"
SWEEP=resources/sweeps/benchmark-scheme2-32.json
[[ -x "$CLI" ]] || { echo "bench-sweep: build $CLI first"; exit 1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
export OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader} OMPI_MCA_pml=${OMPI_MCA_pml:-ob1}
declare -A wall inner
configs=(threads1 threads2 mpi1 mpi2)
command_of() {
  case $1 in
    threads1) echo "$CLI sweep $SWEEP --project $WORK/p.jwdb --jobs 1" ;;
    threads2) echo "$CLI sweep $SWEEP --project $WORK/p.jwdb --jobs 2" ;;
    mpi1) echo "mpirun --oversubscribe -n 1 $CLI sweep $SWEEP --project $WORK/p.jwdb --mpi" ;;
    mpi2) echo "mpirun --oversubscribe -n 2 $CLI sweep $SWEEP --project $WORK/p.jwdb --mpi" ;;
  esac
}
for ((i = 0; i < REPEAT; ++i)); do
  for c in "${configs[@]}"; do
    rm -f "$WORK/p.jwdb"
    t0=$(date +%s.%N)
    out=$($(command_of "$c") 2>/dev/null | tail -1)
    t1=$(date +%s.%N)
    grep -q "32/32 done, 0 failed, 32 stored" <<<"$out" || { echo "bench-sweep: $c did not finish: $out"; exit 1; }
    wall[$c]+="$(python3 -c "print($t1 - $t0)") "
    inner[$c]+="$(sed -E 's/.*stored by this run, ([0-9.]+) s.*/\1/' <<<"$out") "
  done
done
python3 - "${wall[threads1]}" "${wall[threads2]}" "${wall[mpi1]}" "${wall[mpi2]}" \
  "${inner[threads1]}" "${inner[threads2]}" "${inner[mpi1]}" "${inner[mpi2]}" "$REPEAT" <<'PY'
import statistics, sys
w = [statistics.median(map(float, a.split())) for a in sys.argv[1:5]]
s = [statistics.median(map(float, a.split())) for a in sys.argv[5:9]]
print(f"bench-sweep: 32 Scheme 2 cycles, median of {sys.argv[9]} runs each (wall of the command | the sweep's own time)")
for name, a, b in (("threads", 0, 1), ("MPI ranks", 2, 3)):
    print(f"  {name:9s}: 1 worker {w[a]:.2f} | {s[a]:.2f} s, 2 workers {w[b]:.2f} | {s[b]:.2f} s, "
          f"speed-up {w[a] / w[b]:.2f} | {s[a] / s[b]:.2f}")
PY
