#!/usr/bin/env bash
# CI: builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) and fuzzes each
# importer for JW_FUZZ_SECONDS (default 60) seconds, seeded with fuzz/corpus/<t>
# (the test fixtures' layouts). A crash, hang (-timeout), leak or OOM
# (-rss_limit_mb) fails the script; the input is left in build-fuzz/artifacts/.
# Turn it into a regression test: copy it to fuzz/regressions/<target>/ (replayed
# by tests/core/test_fuzz_regressions.cpp on every ctest run) and, if the input
# shows a new kind of damage, add a test naming its error (tests/core/test_io_*.cpp).
#   JW_FUZZ_SECONDS=600 scripts/ci-fuzz.sh            # longer run
#   JW_FUZZ_TARGETS="rig_csv wear" scripts/ci-fuzz.sh  # some targets only
#   JW_FUZZ_RUNS=1000000 scripts/ci-fuzz.sh           # a fixed number of executions instead
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
B=${JW_FUZZ_BUILD:-$ROOT/build-fuzz}
SECONDS_PER=${JW_FUZZ_SECONDS:-60}
TARGETS=${JW_FUZZ_TARGETS:-"rig_csv wear study_json mat"}
CXX_=$(command -v clang++ || command -v clang++-14 || true)
CC_=$(command -v clang || command -v clang-14 || true)
[ -n "$CXX_" ] || { echo "ci-fuzz: clang++ not found (scripts/install-deps.sh installs clang)"; exit 1; }

start=$(date +%s)
cmake -S fuzz -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX_" -DCMAKE_C_COMPILER="$CC_" >/dev/null
cmake --build "$B" -j2 >/dev/null
echo "ci-fuzz: built in $(( $(date +%s) - start )) s"

mkdir -p "$B/artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export JW_FUZZ_TMPDIR=${JW_FUZZ_TMPDIR:-$(mktemp -d)}
status=0
for t in $TARGETS; do
  mkdir -p "$B/corpus/$t"
  limit=(-max_total_time="$SECONDS_PER")
  [ -n "${JW_FUZZ_RUNS:-}" ] && limit=(-runs="$JW_FUZZ_RUNS")
  # The .mat target runs under the same limits as the others: the reader
  # checks every size libmatio would allocate from (core/io/mat_reader.cpp).
  mlimit=1024
  target_asan=$ASAN_OPTIONS
  log="$B/fuzz_$t.log"
  set +e
  ASAN_OPTIONS=$target_asan "$B/fuzz_$t" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=$mlimit -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$B/artifacts/${t}-" \
      "$B/corpus/$t" "fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || echo "?")
  if [ $rc -ne 0 ]; then
    echo "ci-fuzz: $t FAILED (exit $rc) after $execs executions; see $log and $B/artifacts/"
    grep -m3 -E 'ERROR|SUMMARY|undocumented' "$log" || true
    status=1
  else
    echo "ci-fuzz: $t ok, $execs executions in ${SECONDS_PER}s"
  fi
done
rm -rf "$JW_FUZZ_TMPDIR"
echo "ci-fuzz: total $(( $(date +%s) - start )) s"
exit $status
