#!/usr/bin/env bash
# The whole test suite: sets up what is missing, builds with warnings as
# errors, runs every ctest suite (unit, multi-process integration, and the
# containerised tests when a Docker engine is reachable; they print why when
# they skip).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EHS_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" -DEHS_WERROR=ON
cd "$build"
ctest --output-on-failure -j "${EHS_TEST_JOBS:-2}" --timeout 900 "$@"
