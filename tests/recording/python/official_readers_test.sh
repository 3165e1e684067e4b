#!/usr/bin/env bash
# A recording of a real run, read with the official Python readers and
# compared field for field with ehs-report's C++ dump of the same file.
#   official_readers_test.sh VENV_PYTHON EHS_REPORT sim EHS_SIM CONFIG_DIR
#   official_readers_test.sh VENV_PYTHON EHS_REPORT rig EHS_RIG CONFIG_DIR DOMAIN
set -eu
py="$1"; report="$2"; mode="$3"; bin="$4"; configs="$5"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Condition 2 (the load step at 10 s moved to 1 s), 2 s.
sed -e 's/^duration_s: .*/duration_s: 2/' -e 's/time_s: 10/time_s: 1/' \
  "$configs/condition2_sudden_load.pbtxt" >"$tmp/scenario.pbtxt"
loop="ehs/sensor_sample ehs/filtered_state ehs/valve_request ehs/valve_command"
if [ "$mode" = sim ]; then
  "$bin" run --scenario "$tmp/scenario.pbtxt" --controller narc --noise --out "$tmp/t.csv" \
    --record "$tmp/run.mcap" >"$tmp/run.log"
  topics="$loop ehs/ground_truth"
else
  "$bin" run "$tmp/scenario.pbtxt" --controller narc --domain "$6" --record "$tmp/run.mcap" \
    >"$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; exit 1; }
  topics="$loop ehs/supervisor_status ehs/timing_stats ehs/service_state"
fi
"$report" json "$tmp/run.mcap" --out "$tmp/dump.jsonl"
args=()
for t in $topics; do args+=(--expect-topic "$t"); done
"$py" "$here/compare_with_official_readers.py" "$tmp/run.mcap" "$tmp/dump.jsonl" "${args[@]}"
