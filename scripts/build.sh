#!/usr/bin/env bash
# Configures and builds EHS Rig into ${EHS_BUILD_DIR:-build} (Release, Ninja).
# Extra arguments go to cmake's configure step (e.g. -DEHS_WERROR=ON).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EHS_BUILD_DIR:-$root/build}"
jobs="${EHS_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$jobs"
