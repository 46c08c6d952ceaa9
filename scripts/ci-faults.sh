#!/usr/bin/env bash
# CI: the long fault runs on the main build: the SIGKILL test of the database
# (tests/db/test_crash_write.cpp) with 200 kills, the database fault tests
# (full disk, foreign files) and the 1000 random studies. Each prints its
# trials and failures; a failure stops the script (exit status non-zero).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${JW_BUILD:-build}
start=$(date +%s)
export QTEST_FUNCTION_TIMEOUT=${QTEST_FUNCTION_TIMEOUT:-1800000}  # 200 kills take minutes, not QtTest's 5
# JW_FAULTS_BUILD=0: the targets are already built (e.g. under a shared build lock).
if [ "${JW_FAULTS_BUILD:-1}" != 0 ]; then
  cmake --build "$B" -j2 --target db_test_crash_write core_test_engine_robustness db_test_faults_project >/dev/null
fi
(cd "$B/tests" && JW_CRASH_ROUNDS=${JW_CRASH_ROUNDS:-200} ./db_test_crash_write) | grep -E "kills|PASS|FAIL|Totals"
(cd "$B/tests" && ./db_test_faults_project) | grep -E "trials|refused|PASS|FAIL|Totals"
(cd "$B/tests" && JW_ROBUSTNESS_STUDIES=${JW_ROBUSTNESS_STUDIES:-1000} ./core_test_engine_robustness) |
  grep -E "random studies|PASS|FAIL|Totals"
echo "ci-faults: total $(( $(date +%s) - start )) s"
