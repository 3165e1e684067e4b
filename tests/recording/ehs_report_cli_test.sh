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

"$make_rec" condition2_sudden_load.pbtxt narc 2 "$tmp/narc.ehsrec" noise >"$tmp/narc.mu" || fail=1
"$make_rec" condition2_sudden_load.pbtxt pid 2 "$tmp/pid.ehsrec" >/dev/null || fail=1
"$make_rec" condition1_nominal.pbtxt narc 1 "$tmp/rig.ehsrec" noise rig >/dev/null || fail=1

"$report" --help >"$tmp/help" 2>&1
check "help lists the subcommands" "grep -q metrics '$tmp/help' && grep -q compare '$tmp/help'"

"$report" metrics "$tmp/narc.ehsrec" >"$tmp/m.txt"; rc=$?
check "metrics exits 0" "[ $rc -eq 0 ]"
check "metrics prints M, mu, phi" "grep -q 'M = .* mm, mu = .* mm, phi = .* deg' '$tmp/m.txt'"
check "metrics says where x1 came from" "grep -q '2000 samples; x1 from the ground truth; u applied' '$tmp/m.txt'"
"$report" metrics --json "$tmp/narc.ehsrec" >"$tmp/m.json"
mu_run=$(cat "$tmp/narc.mu")
mu_rec=$(sed -n 's/.*"mean_error_mm": \([^,]*\),.*/\1/p' "$tmp/m.json")
check "metrics --json mu equals the in-run mu ($mu_run)" "[ '$mu_run' = '$mu_rec' ]"

"$report" timing "$tmp/narc.ehsrec" >"$tmp/t.txt"; rc=$?
check "timing of a sim recording says there is none" "[ $rc -eq 0 ] && grep -q 'no timing data' '$tmp/t.txt'"
"$report" events "$tmp/narc.ehsrec" >"$tmp/e.txt"; rc=$?
check "events of a sim recording says there are none" "[ $rc -eq 0 ] && grep -q 'no supervisor or service events' '$tmp/e.txt'"

"$report" csv "$tmp/narc.ehsrec" --topic request --out "$tmp/req.csv" 2>"$tmp/err"; rc=$?
check "csv exits 0 and counts the rows" "[ $rc -eq 0 ] && grep -q '2000 .request. records written' '$tmp/err'"
check "csv has a header and 2000 rows" "[ \$(wc -l < '$tmp/req.csv') -eq 2001 ] && head -1 '$tmp/req.csv' | grep -q '^seq,t,origin_time_ns,publish_time_ns,law,u_ma,'"
"$report" csv "$tmp/narc.ehsrec" --topic truth --out - >"$tmp/truth.csv" 2>/dev/null
check "csv to stdout" "[ \$(wc -l < '$tmp/truth.csv') -eq 2001 ]"
"$report" csv "$tmp/narc.ehsrec" --topic bogus --out "$tmp/x.csv" 2>"$tmp/err"; rc=$?
check "unknown topic exits 2 listing the known ones" "[ $rc -eq 2 ] && grep -q \"unknown topic 'bogus'; known topics: sensor, filtered, request\" '$tmp/err'"

"$report" plot "$tmp/narc.ehsrec" --out-dir "$tmp/plots" --width 640 --height 480 >"$tmp/p.txt" 2>"$tmp/err"; rc=$?
check "plot exits 0" "[ $rc -eq 0 ]"
for f in tracking estimates disturbance; do
  check "plot $f.png is a 640x480 PNG" "[ \"\$(png_size '$tmp/plots/$f.png')\" = 640x480 ]"
done
check "plot says why there is no latency histogram" "[ ! -e '$tmp/plots/latency.png' ] && grep -q 'skipped latency.png' '$tmp/err'"
check "plot lists the files it wrote" "grep -q 'tracking.png' '$tmp/p.txt'"

"$report" compare "$tmp/pid.ehsrec" "$tmp/narc.ehsrec" --out "$tmp/cmp/compare.png" --width 1000 --height 700 >/dev/null; rc=$?
check "compare writes a 1000x700 PNG" "[ $rc -eq 0 ] && [ \"\$(png_size '$tmp/cmp/compare.png')\" = 1000x700 ]"
"$report" compare "$tmp/pid.ehsrec" "$tmp/narc.ehsrec" --label one --out "$tmp/c2.png" 2>"$tmp/err"; rc=$?
check "compare with a wrong label count exits 2" "[ $rc -eq 2 ] && grep -q '1 labels for 2 files' '$tmp/err'"

"$report" plot "$tmp/narc.ehsrec" --out-dir "$tmp/p2" --python /nonexistent/python3 2>"$tmp/err"; rc=$?
check "a missing python is named" "[ $rc -eq 1 ] && grep -q '/nonexistent/python3 is not executable' '$tmp/err'"

# A rig-like recording: measured x1, stamps, timing statistics, a status.
"$report" metrics "$tmp/rig.ehsrec" >"$tmp/m3.txt"; rc=$?
check "rig metrics use the sensor" "[ $rc -eq 0 ] && grep -q '1000 samples; x1 from the sensor (measured); u applied' '$tmp/m3.txt'"
"$report" timing "$tmp/rig.ehsrec" >"$tmp/t3.txt"; rc=$?
check "rig timing lists the services' counts" "[ $rc -eq 0 ] && grep -q '^ehs-controller   ehs/loop  *1000  *1000 ' '$tmp/t3.txt'"
check "rig timing gives the loop latency percentiles" "grep -q '^command  *1000  *476.0  *796.0  *868.0  *876.0  *876.0' '$tmp/t3.txt'"
"$report" events "$tmp/rig.ehsrec" >"$tmp/e3.txt"; rc=$?
check "rig events show the supervisor state" "[ $rc -eq 0 ] && grep -q 'supervisor: mode RUNNING, law narc' '$tmp/e3.txt'"
"$report" plot "$tmp/rig.ehsrec" --out-dir "$tmp/rigplots" --width 800 --height 600 >/dev/null 2>&1; rc=$?
check "rig plot draws the latency histogram, 800x600" "[ $rc -eq 0 ] && [ \"\$(png_size '$tmp/rigplots/latency.png')\" = 800x600 ]"

# Bad files.
printf 't,x1\n0,0\n' >"$tmp/not.ehsrec"
"$report" metrics "$tmp/not.ehsrec" 2>"$tmp/err"; rc=$?
check "a foreign file exits 1: not an EHS recording" "[ $rc -eq 1 ] && grep -q 'not.ehsrec: offset 0: not an EHS recording' '$tmp/err'"
"$report" metrics "$tmp/missing.ehsrec" 2>"$tmp/err"; rc=$?
check "a missing file exits 1 naming it" "[ $rc -eq 1 ] && grep -q 'missing.ehsrec: offset 0: cannot open: No such file' '$tmp/err'"
: >"$tmp/empty.ehsrec"
"$report" events "$tmp/empty.ehsrec" 2>"$tmp/err"; rc=$?
check "an empty file exits 1" "[ $rc -eq 1 ] && grep -q 'empty file (0 bytes)' '$tmp/err'"
size=$(stat -c %s "$tmp/narc.ehsrec")
head -c $((size - 7)) "$tmp/narc.ehsrec" >"$tmp/cut.ehsrec"
"$report" metrics "$tmp/cut.ehsrec" >"$tmp/m2.txt" 2>"$tmp/err"; rc=$?
check "a truncated file still reports, with a warning" "[ $rc -eq 0 ] && grep -q 'warning: .*cut.ehsrec: truncated tail' '$tmp/err' && grep -q 'M = ' '$tmp/m2.txt'"
cp "$tmp/narc.ehsrec" "$tmp/bad.ehsrec"
printf '\xff' | dd of="$tmp/bad.ehsrec" bs=1 seek=$((size / 2)) conv=notrunc status=none
"$report" metrics "$tmp/bad.ehsrec" 2>"$tmp/err"; rc=$?
check "a damaged byte exits 1 naming the offset" "[ $rc -eq 1 ] && grep -q 'bad.ehsrec: offset [0-9]*: corrupt' '$tmp/err'"
"$report" metrics 2>"$tmp/err"; rc=$?
check "a missing argument exits 2" "[ $rc -ne 0 ] && [ $rc -ne 1 ]"

exit $fail
