#!/usr/bin/env bash
# The main job: sets up what is missing, builds, and reproduces the paper's
# Table 1 (3 controllers x 3 conditions, noise-free and with sensor noise).
# Arguments are passed to the Table 1 command (e.g. --json, --gains paper).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EHS_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
if [ -x "$build/services/ehs-rig" ] && [ "${EHS_MAIN_JOB:-rig}" = rig ]; then
  exec "$build/services/ehs-rig" table1 "$@"
fi
exec "$build/sim/ehs-sim" table1 "$@"
