#!/usr/bin/env bash
# CI: the test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in a
# second build directory (build-asan, -DJW_SANITIZE=ON: -O1 -g1, the checks
# listed in the top CMakeLists.txt). The GUI tests run in the same build;
# leaks are checked by LeakSanitizer (part of ASan) with tests/lsan.supp
# suppressing third-party leaks only (Mesa, fontconfig, D-Bus, the Qt plugin
# loader, X11/xcb, OpenMPI): a leak with a frame of ours still fails.
#   JW_ASAN_BUILD=dir    build directory (default build-asan)
#   JW_ASAN_CTEST_ARGS   extra ctest arguments (e.g. "-E ui_" to skip the GUI tests)
#   JW_ASAN_GUI=OFF      build without the workbench (engine, database, CLI and
#                        their tests only)
#   JW_ASAN_DISPLAY      X display of the GUI tests' Xvfb (default :88, not the
#                        Release suite's :87, so both suites can run at once)
# Measured on this machine (2 idle cores, Debian 12, 2026-12-13, fresh clone):
# build 874 s, ctest 489 s (52 tests, GUI included; the Scheme 1 and 2
# loop-closure tests, label long, are left to the Release suite).
# Instrumented code runs 10-30x slower than Release on the Eigen-heavy engine,
# hence the smaller counts below.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${JW_ASAN_BUILD:-build-asan}
start=$(date +%s)
# RelWithDebInfo: with JW_SANITIZE its flags become -O1 -g1 (top CMakeLists.txt).
# Ninja for a fresh directory; an existing one keeps the generator it has.
gen=()
[ -f "$B/CMakeCache.txt" ] || gen=(-G Ninja)
cmake -S . -B "$B" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJW_SANITIZE=ON \
  -DJW_BUILD_GUI="${JW_ASAN_GUI:-ON}" -DJW_XVFB_DISPLAY="${JW_ASAN_DISPLAY:-:88}" >/dev/null
cmake --build "$B" -j2 >"$B/build.log" 2>&1 || { tail -40 "$B/build.log"; exit 1; }
built=$(date +%s)
echo "ci-sanitizers: built in $(( built - start )) s (log: $B/build.log)"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:strict_init_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
# The engine-robustness test runs fewer studies than in Release (100 of 300,
# the same seed, a prefix of the same sequence): 90 s here instead of 270.
export JW_ROBUSTNESS_STUDIES=${JW_ROBUSTNESS_STUDIES:-100}
export QTEST_FUNCTION_TIMEOUT=${QTEST_FUNCTION_TIMEOUT:-1200000}
status=0
# The Scheme 2 loop-closure tests (label long: a minute each in Release, many
# under ASan) are not built here (tests/CMakeLists.txt); -LE long in case an
# older build directory has them.
ctest --test-dir "$B" --output-on-failure -j2 -LE long ${JW_ASAN_CTEST_ARGS:-} || status=$?
echo "ci-sanitizers: ctest in $(( $(date +%s) - built )) s, total $(( $(date +%s) - start )) s"
exit $status
