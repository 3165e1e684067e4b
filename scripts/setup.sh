#!/usr/bin/env bash
# Installs every Debian package EHS Rig needs to build, test and run.
# Idempotent: packages already present are skipped; apt is only touched when
# something is missing. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # core libraries
  libeigen3-dev libprotobuf-dev protobuf-compiler libspdlog-dev libfmt-dev zlib1g-dev
  libzstd-dev
  libcli11-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # Fast DDS 2.9 (distributed rig)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # recording reports and plots
  python3-matplotlib python3-numpy python3-protobuf
  # the official MCAP readers for the recording tests, in build/venv (PyPI)
  python3-venv
  # container base image built offline
  debootstrap
  # process tools used by the integration tests
  procps iproute2
  # DDS-Security: key material (scripts/ehs-pki, the checks' OpenSSL API) and
  # the encrypted-wire test's capture
  openssl libssl-dev tcpdump
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
