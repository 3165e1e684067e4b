#!/usr/bin/env bash
# bench/recording/recorder_run.sh through a 2 s lockstep rig: the recorder's
# CPU and RSS line, a complete recording with every loop sample, and the
# timed ehs-report metrics over it (multi-process: run inside /work/isolated).
# What the recorder drops is measured by the script, not judged here.
#   recorder_run_test.sh BUILD_DIR SCRIPT DOMAIN
set -eu
build="$1"; script="$2"; domain="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bash "$script" "$build" "$tmp" 2 rig/lockstep.pbtxt "" "$domain" >"$tmp/out.txt" 2>&1 || {
  cat "$tmp/out.txt"; exit 1; }
cat "$tmp/out.txt"
fail() { echo "FAIL: $1"; exit 1; }
grep -Eq '^ehs-rig exit 0: lockstep clock, 2000 samples' "$tmp/out.txt" || fail "the rig did not run 2000 samples"
grep -Eq '^ehs-recorder: user [0-9.]+ s, sys [0-9.]+ s, elapsed [0-9.]+ s: [0-9.]+ % of one core, max RSS [0-9.]+ MB$' \
  "$tmp/out.txt" || fail "no recorder CPU/RSS line"
grep -q ', complete$' "$tmp/out.txt" || fail "the recording is not complete"
for t in sensor_sample filtered_state valve_request valve_command; do
  n=$(awk -v t="ehs/$t" '$1 == t {print $2; exit}' "$tmp/out.txt")
  # Not all 2000: a starved recorder drops best-effort samples (docs/recording.md)
  [ "${n:-0}" -ge 1000 ] || fail "ehs/$t has ${n:-no} messages of 2000 samples"
done
[ "$(grep -c '^ehs/.* distinct samples; published [0-9]*.* missing -\?[0-9]*$' "$tmp/out.txt")" -eq 4 ] ||
  fail "no published/missing line for each loop topic"
[ "$(grep -c '^ehs-report metrics: [0-9.]* s wall' "$tmp/out.txt")" -eq 3 ] || fail "metrics not timed 3 times"
grep -q 'M = .* mm, mu = ' "$tmp/out.txt" || fail "no metrics"
echo "OK"
