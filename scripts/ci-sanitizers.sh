#!/usr/bin/env bash
# CI: the test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in a
# second build directory (build-asan, -DJW_SANITIZE=ON). The GUI tests run in
# the same build; leaks are checked by LeakSanitizer (part of ASan) with
# tests/lsan.supp suppressing third-party leaks only (Mesa, fontconfig, the Qt
# plugin loader, X11/xcb): a leak with a frame of ours still fails.
#   JW_ASAN_BUILD=dir    build directory (default build-asan)
#   JW_ASAN_CTEST_ARGS   extra ctest arguments (e.g. "-E ui_" to skip the GUI tests)
#   JW_ASAN_GUI=OFF      build without the workbench (engine, database, CLI and
#                        their tests only: what .ci/run does, to keep CI short)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${JW_ASAN_BUILD:-build-asan}
start=$(date +%s)
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJW_SANITIZE=ON -DJW_BUILD_GUI="${JW_ASAN_GUI:-ON}" >/dev/null
cmake --build "$B" -j2 >"$B/build.log" 2>&1 || { tail -40 "$B/build.log"; exit 1; }
built=$(date +%s)
echo "ci-sanitizers: built in $(( built - start )) s (log: $B/build.log)"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:strict_init_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
# The engine-robustness test runs fewer studies under ASan (same seed, a
# prefix); instrumented code runs 3-5x slower, past QtTest's 5 min per function.
export JW_ROBUSTNESS_STUDIES=${JW_ROBUSTNESS_STUDIES:-100}
export QTEST_FUNCTION_TIMEOUT=${QTEST_FUNCTION_TIMEOUT:-1200000}
status=0
ctest --test-dir "$B" --output-on-failure -j2 ${JW_ASAN_CTEST_ARGS:-} || status=$?
echo "ci-sanitizers: ctest in $(( $(date +%s) - built )) s, total $(( $(date +%s) - start )) s"
exit $status
