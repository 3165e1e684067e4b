#!/usr/bin/env bash
# The recorder's cost over a rig run (issue 12 target: under 10 % of one core,
# RSS under 30 MB, nothing dropped over 10 minutes at 1 kHz), and the time of
# `ehs-report metrics` over the recording it wrote (target: under 5 s).
#
#   bench/recording/recorder_run.sh BUILD_DIR OUT_DIR SECONDS [RIG_FILE] [SCENARIO] [DOMAIN]
#
# Runs `ehs-rig run` (RIG_FILE, default rig/realtime.pbtxt; SCENARIO, default
# condition1_nominal, with duration_s set to SECONDS) and beside it an
# ehs-recorder started by hand under /usr/bin/time, so the figures are the
# recorder's alone: CPU = (user + sys) / elapsed, RSS = maximum resident set.
# Then ehs-report info and timing, recorder_drops.py (what the recorder has
# of what was published, by the services' own counts) and ehs-report metrics
# timed three times. Run it inside
# /work/isolated (or any network namespace of its own) when other rigs run.
set -eu
build="$1"; out="$2"; seconds="$3"
rig="${4:-rig/realtime.pbtxt}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
scenario="${5:-$root/configs/condition1_nominal.pbtxt}"
domain="${6:-77}"
mkdir -p "$out"
sed "s/^duration_s: .*/duration_s: $seconds/" "$scenario" >"$out/scenario.pbtxt"
echo "load before: $(uptime)"
/usr/bin/time -v "$build/services/ehs-recorder" --out "$out/run.mcap" --domain "$domain" \
  --scenario "$out/scenario.pbtxt" --rig "$rig" >"$out/recorder.log" 2>"$out/recorder.time" &
timer=$!
sleep 3  # the recorder joins the domain before the rig starts its plant
rig_rc=0
"$build/services/ehs-rig" run "$out/scenario.pbtxt" --rig "$rig" --domain "$domain" \
  >"$out/rig.log" 2>&1 || rig_rc=$?
echo "load after:  $(uptime)"
sleep 1
recorder=$(pgrep -P "$timer")  # /usr/bin/time ignores SIGINT; its child gets it
kill -INT "$recorder"
wait "$timer"
echo "ehs-rig exit $rig_rc: $(grep -E 'samples in .* wall time' "$out/rig.log" || true)"
grep -E 'latched fault' "$out/rig.log" || true
awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} /Elapsed/ {e = $2}
  /Maximum resident/ {r = $2}
  END {n = split(e, p, ":"); w = 0; for (i = 1; i <= n; ++i) w = w * 60 + p[i];
       printf "ehs-recorder: user %.2f s, sys %.2f s, elapsed %.1f s: %.1f %% of one core, max RSS %.1f MB\n",
              u, s, w, 100 * (u + s) / w, r / 1024}' "$out/recorder.time"
"$build/recording/report/ehs-report" info "$out/run.mcap"
"$build/recording/report/ehs-report" timing "$out/run.mcap" | head -8
"$build/venv/bin/python3" "$root/bench/recording/recorder_drops.py" "$out/run.mcap"
ls -l "$out/run.mcap"
for i in 1 2 3; do
  /usr/bin/time -f "ehs-report metrics: %e s wall, %U s user, %S s sys, max RSS %M kB" \
    "$build/recording/report/ehs-report" metrics "$out/run.mcap" >"$out/metrics.txt"
done
cat "$out/metrics.txt"
