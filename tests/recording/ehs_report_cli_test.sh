#!/usr/bin/env bash
# ehs-report through its real command line: outputs, PNG files, exit codes and
# messages for bad files.   ehs_report_cli_test.sh EHS_REPORT MAKE_SIM_RECORDING
set -u
report="$1"
make_rec="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

# PNG signature, then the IHDR chunk: width and height, big-endian, at bytes 16..23.
png_size() {
  local sig
  sig=$(od -An -tx1 -N8 "$1" | tr -d ' \n')
  [ "$sig" = "89504e470d0a1a0a" ] || { echo "not-a-png"; return; }
  [ "$(od -An -c -j12 -N4 "$1" | tr -d ' \n')" = "IHDR" ] || { echo "no-ihdr"; return; }
  local b
  b=($(od -An -tu1 -j16 -N8 "$1"))
  echo "$(( (b[0]<<24) + (b[1]<<16) + (b[2]<<8) + b[3] ))x$(( (b[4]<<24) + (b[5]<<16) + (b[6]<<8) + b[7] ))"
}

"$make_rec" condition2_sudden_load.pbtxt narc 2 "$tmp/narc.mcap" noise >"$tmp/narc.mu" || fail=1
"$make_rec" condition2_sudden_load.pbtxt pid 2 "$tmp/pid.mcap" >/dev/null || fail=1
"$make_rec" condition1_nominal.pbtxt narc 1 "$tmp/rig.mcap" noise rig >/dev/null || fail=1

"$report" --help >"$tmp/help" 2>&1
check "help lists the subcommands" "grep -q metrics '$tmp/help' && grep -q compare '$tmp/help'"

"$report" metrics "$tmp/narc.mcap" >"$tmp/m.txt"; rc=$?
check "metrics exits 0" "[ $rc -eq 0 ]"
check "metrics prints M, mu, phi" "grep -q 'M = .* mm, mu = .* mm, phi = .* deg' '$tmp/m.txt'"
check "metrics says where x1 came from" "grep -q '2000 samples; x1 from the ground truth; u applied' '$tmp/m.txt'"
"$report" metrics --json "$tmp/narc.mcap" >"$tmp/m.json"
mu_run=$(cat "$tmp/narc.mu")
mu_rec=$(sed -n 's/.*"mean_error_mm": \([^,]*\),.*/\1/p' "$tmp/m.json")
check "metrics --json mu equals the in-run mu ($mu_run)" "[ '$mu_run' = '$mu_rec' ]"

"$report" timing "$tmp/narc.mcap" >"$tmp/t.txt"; rc=$?
check "timing of a sim recording says there is none" "[ $rc -eq 0 ] && grep -q 'no timing data' '$tmp/t.txt'"
"$report" events "$tmp/narc.mcap" >"$tmp/e.txt"; rc=$?
check "events of a sim recording says there are none" "[ $rc -eq 0 ] && grep -q 'no supervisor or service events' '$tmp/e.txt'"

"$report" csv "$tmp/narc.mcap" --topic valve_request --out "$tmp/req.csv" 2>"$tmp/err"; rc=$?
check "csv exits 0 and counts the rows" "[ $rc -eq 0 ] && grep -q '2000 .valve_request. messages written' '$tmp/err'"
check "csv has a header and 2000 rows" "[ \$(wc -l < '$tmp/req.csv') -eq 2001 ] && head -1 '$tmp/req.csv' | grep -q '^log_time_ns,publish_time_ns,stamp.seq,stamp.sample_time_s,stamp.origin_time_ns,stamp.publish_time_ns,stamp.run_id,law,u_ma,'"
"$report" csv "$tmp/narc.mcap" --topic ehs/ground_truth --out - >"$tmp/truth.csv" 2>/dev/null
check "csv to stdout" "[ \$(wc -l < '$tmp/truth.csv') -eq 2001 ]"
"$report" csv "$tmp/narc.mcap" --topic bogus --out "$tmp/x.csv" 2>"$tmp/err"; rc=$?
check "unknown topic exits 2 listing the known ones" "[ $rc -eq 2 ] && grep -q \"unknown topic 'bogus'; the recording has ehs/sensor_sample, ehs/filtered_state\" '$tmp/err'"
"$report" json "$tmp/narc.mcap" --out "$tmp/all.jsonl" 2>"$tmp/err"; rc=$?
check "json writes every message (5 per sample)" "[ $rc -eq 0 ] && [ \$(wc -l < '$tmp/all.jsonl') -eq 10000 ]"

"$report" plot "$tmp/narc.mcap" --out-dir "$tmp/plots" --width 640 --height 480 >"$tmp/p.txt" 2>"$tmp/err"; rc=$?
check "plot exits 0" "[ $rc -eq 0 ]"
for f in tracking estimates disturbance; do
  check "plot $f.png is a 640x480 PNG" "[ \"\$(png_size '$tmp/plots/$f.png')\" = 640x480 ]"
done
check "plot says why there is no latency histogram" "[ ! -e '$tmp/plots/latency.png' ] && grep -q 'skipped latency.png' '$tmp/err'"
check "plot lists the files it wrote" "grep -q 'tracking.png' '$tmp/p.txt'"

"$report" compare "$tmp/pid.mcap" "$tmp/narc.mcap" --out "$tmp/cmp/compare.png" --width 1000 --height 700 >/dev/null; rc=$?
check "compare writes a 1000x700 PNG" "[ $rc -eq 0 ] && [ \"\$(png_size '$tmp/cmp/compare.png')\" = 1000x700 ]"
"$report" compare "$tmp/pid.mcap" "$tmp/narc.mcap" --label one --out "$tmp/c2.png" 2>"$tmp/err"; rc=$?
check "compare with a wrong label count exits 2" "[ $rc -eq 2 ] && grep -q '1 labels for 2 files' '$tmp/err'"

"$report" plot "$tmp/narc.mcap" --out-dir "$tmp/p2" --python /nonexistent/python3 2>"$tmp/err"; rc=$?
check "a missing python is named" "[ $rc -eq 1 ] && grep -q '/nonexistent/python3 is not executable' '$tmp/err'"

# A rig-like recording: measured x1, stamps, timing statistics, a status.
"$report" metrics "$tmp/rig.mcap" >"$tmp/m3.txt"; rc=$?
check "rig metrics use the sensor" "[ $rc -eq 0 ] && grep -q '1000 samples; x1 from the sensor (measured); u applied' '$tmp/m3.txt'"
"$report" timing "$tmp/rig.mcap" >"$tmp/t3.txt"; rc=$?
check "rig timing lists the services' counts" "[ $rc -eq 0 ] && grep -q '^ehs-controller   ehs/loop  *1000  *1000 ' '$tmp/t3.txt'"
check "rig timing gives the loop latency percentiles" "grep -q '^ehs/valve_command  *1000  *476.0  *796.0  *868.0  *876.0  *876.0' '$tmp/t3.txt'"
"$report" events "$tmp/rig.mcap" >"$tmp/e3.txt"; rc=$?
check "rig events show the supervisor state" "[ $rc -eq 0 ] && grep -q 'supervisor: mode RUNNING, law narc' '$tmp/e3.txt'"
"$report" plot "$tmp/rig.mcap" --out-dir "$tmp/rigplots" --width 800 --height 600 >/dev/null 2>&1; rc=$?
check "rig plot draws the latency histogram, 800x600" "[ $rc -eq 0 ] && [ \"\$(png_size '$tmp/rigplots/latency.png')\" = 800x600 ]"

# Bad files.
printf 't,x1\n0,0\n' >"$tmp/not.mcap"
"$report" metrics "$tmp/not.mcap" 2>"$tmp/err"; rc=$?
check "a foreign file exits 1: not MCAP" "[ $rc -eq 1 ] && grep -q 'not.mcap: offset 0: not an MCAP file' '$tmp/err'"
mkfifo "$tmp/pipe.mcap"
timeout 10 "$report" metrics "$tmp/pipe.mcap" 2>"$tmp/err"; rc=$?
check "a named pipe is refused at once, not read (issue 11)" "[ $rc -eq 1 ] && grep -q 'not a regular file (a named pipe)' '$tmp/err'"
"$report" metrics "$tmp/missing.mcap" 2>"$tmp/err"; rc=$?
check "a missing file exits 1 naming it" "[ $rc -eq 1 ] && grep -q 'missing.mcap: offset 0: cannot open: No such file' '$tmp/err'"
: >"$tmp/empty.mcap"
"$report" events "$tmp/empty.mcap" 2>"$tmp/err"; rc=$?
check "an empty file exits 1" "[ $rc -eq 1 ] && grep -q 'empty file (0 bytes)' '$tmp/err'"
size=$(stat -c %s "$tmp/narc.mcap")
head -c $((size - 7)) "$tmp/narc.mcap" >"$tmp/cut.mcap"
"$report" metrics "$tmp/cut.mcap" >"$tmp/m2.txt" 2>"$tmp/err"; rc=$?
check "a truncated file still reports, with a warning" "[ $rc -eq 0 ] && grep -q 'warning: .*cut.mcap: incomplete recording' '$tmp/err' && grep -q 'M = ' '$tmp/m2.txt'"
cp "$tmp/narc.mcap" "$tmp/bad.mcap"
printf '\xff' | dd of="$tmp/bad.mcap" bs=1 seek=$((size / 2)) conv=notrunc status=none
"$report" metrics "$tmp/bad.mcap" 2>"$tmp/err"; rc=$?
check "a damaged byte exits 1 naming the offset" "[ $rc -eq 1 ] && grep -q 'bad.mcap: offset [0-9]*: .*\\(corrupt\\|CRC mismatch\\)' '$tmp/err'"
"$report" metrics 2>"$tmp/err"; rc=$?
check "a missing argument exits 2" "[ $rc -ne 0 ] && [ $rc -ne 1 ]"

exit $fail
