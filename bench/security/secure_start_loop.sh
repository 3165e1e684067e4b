#!/usr/bin/env bash
# How often a secure rig fails to start, and how often it needed a second
# start (docs/security.md, "Known limits"): N runs of a 0.5 s lockstep
# condition-1 scenario through `ehs-rig run --secure`, with `record` through
# `ehs-rig run --secure --record` (the recorder is one more participant).
#
#   bench/security/secure_start_loop.sh N RIG_FILE [none|sign|encrypt] [record]
#
# Run it alone on its domain (or in a private network namespace): another rig
# on the same domain would be heard. Prints one line per failed or restarted
# run, and per run whose ehs-rig never said it heard all four services
# active (its own handshake with one never finished: that service's reports
# are missing from the result), and a summary "failed F, restarted R,
# unheard U of N".
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${EHS_BUILD_DIR:-$root/build}"
usage="usage: secure_start_loop.sh N RIG_FILE [none|sign|encrypt] [record]"
n="${1:?$usage}"
rig="${2:?$usage}"
protection="${3:-encrypt}"
record="${4:-}"
case "$protection" in none|sign|encrypt) ;; *) echo "protection must be none, sign or encrypt, not '$protection'" >&2; exit 2 ;; esac
case "$record" in ""|record) ;; *) echo "the fourth argument must be 'record' or nothing, not '$record'" >&2; exit 2 ;; esac
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "N must be a positive whole number, not '$n'" >&2; exit 2; }
[[ -f "$rig" ]] || { echo "$rig: no such rig file" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
sed 's/^duration_s: .*/duration_s: 0.5/' "$root/configs/condition1_nominal.pbtxt" > "$work/scenario.pbtxt"
failed=0 restarted=0 unheard=0
for i in $(seq 1 "$n"); do
  out="$work/run$i.txt"
  rec=()
  [[ -n "$record" ]] && rec=(--record "$work/run$i.mcap")
  if ! timeout 120 "$build/services/ehs-rig" run "$work/scenario.pbtxt" --rig "$rig" \
      --secure --protection "$protection" "${rec[@]}" > "$out" 2>&1; then
    failed=$((failed + 1))
    echo "run $i failed: $(grep -m1 'run failed\|latched fault' "$out")"
  fi
  if grep -q "secure start-up" "$out"; then
    restarted=$((restarted + 1))
    echo "run $i restarted: $(grep -m1 'DDS-Security handshake with' "$out" | sed 's/^ *//')"
  fi
  rm -f "$work/run$i.mcap"
  if ! grep -q "all four services active" "$out"; then
    unheard=$((unheard + 1))
    echo "run $i: ehs-rig never heard all four services active"
  fi
done
echo "failed $failed, restarted $restarted, unheard $unheard of $n"
