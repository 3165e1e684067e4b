#!/usr/bin/env bash
# Runs a command in a private network and /dev/shm namespace (root): its DDS
# participants hear no other rig on this host and no other host, and its
# shared-memory segments go with it. Loopback only, multicast routed on it.
#
#   scripts/isolated.sh COMMAND [ARGS...]
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: scripts/isolated.sh COMMAND [ARGS...]" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "scripts/isolated.sh: needs root (unshare --net, mount of /dev/shm)" >&2; exit 2; }
exec unshare --net --mount --fork --propagation private bash -c \
  'ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo; mount -t tmpfs tmpfs /dev/shm; exec "$@"' \
  bash "$@"
