#!/usr/bin/env bash
# The whole test suite: sets up what is missing, builds with warnings as
# errors, then runs every ctest suite in three phases:
#   1. unit tests (and anything unlabelled), two at a time;
#   2. multi-process integration tests over Fast DDS, one at a time, because
#      their deadlines and liveliness leases are real time and a parallel
#      compile or test would make them measure the machine, not the rig;
#   3. containerised tests, when a Docker engine is reachable (they print
#      "SKIPPED: <why>" otherwise), one at a time.
# Phases 2 and 3 rerun a failed test once (ctest --repeat until-pass:2): they
# run real processes on the wall clock, and a rare start-up or final-report
# race on a loaded 2-core machine should not hide the rest. Both attempts are
# printed, so a flaky test stays visible in the log.
# Every phase runs even if an earlier one failed; the exit code is non-zero if
# any failed. Extra arguments go to every ctest call (e.g. -R NAME).
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EHS_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh" || exit 1
bash "$root/scripts/build.sh" -DEHS_WERROR=ON || exit 1
cd "$build" || exit 1

status=0
phase() {
  echo "== $1"
  shift
  ctest --output-on-failure --timeout 2400 "$@" || status=1
}
phase "unit tests" -LE "integration|container" -j "${EHS_TEST_JOBS:-2}" "$@"
phase "multi-process integration tests" -L integration --repeat until-pass:2 "$@"
phase "containerised tests" -L container --repeat until-pass:2 "$@"
exit $status
