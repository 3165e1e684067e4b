#!/usr/bin/env bash
# rig_bench through its real command line: one short lockstep pair of the rig
# and its floor (floor_ring) runs, and one of the secure rig and the insecure
# one, and one of the secure rig and the floor under the same security; each
# steps every sample, and the pair table and the per-run figures are
# printed; bad arguments are refused. Figures are
# not judged here (benchmarks, docs/benchmarks.md): only that they exist.
set -u
bench="$1"
domain=221
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

"$bench" --mode lockstep --seconds 1 --vs-floor 1 --domain $domain >"$tmp/out" 2>&1; rc=$?
cat "$tmp/out"
check "--vs-floor 1 exits 0" "[ $rc -eq 0 ]"
check "the rig stepped every sample" "grep -A1 '^rig, pair 1:' '$tmp/out' | grep -q 'stepped 1000 samples'"
check "the floor stepped every sample" "grep -A1 '^floor, pair 1:' '$tmp/out' | grep -q 'stepped 1000 samples'"
check "the floor's plant judged its commands, none lost" "grep -A2 '^floor, pair 1:' '$tmp/out' | grep -Eq '@ ehs-plant: [0-9]+ received, .* 0 lost'"
check "context switches per step for both" "[ \$(grep -c 'context switches per step (4 processes): [0-9]' '$tmp/out') -eq 2 ]"
check "the pair table has the ratio and a median row" "grep -q 'rig/floor' '$tmp/out' && grep -Eq '^ +med +[0-9]' '$tmp/out'"
check "each floor process is listed" "[ \$(grep -A8 '^floor, pair 1:' '$tmp/out' | grep -cE '^  ehs-(plant|filter|controller|supervisor) ') -eq 4 ]"

# 20 s, not 1: the discovery time is ehs-rig's own reader hearing all four
# services ACTIVE; a stalled handshake of ehs-rig's with a service starts the
# rig again only security.handshake_timeout_s (3 s) after discovery
# (services/launcher/rig_startup.h), and a run that ends before that has no
# discovery time. Lockstep seconds are plant time: 4 s (4000 steps) took
# 1.3 s of wall time at 3000 steps/s, and a fresh-clone CI failed so.
"$bench" --mode lockstep --seconds 20 --secure sign --vs-insecure 1 --domain $domain >"$tmp/sec" 2>&1; rc=$?
cat "$tmp/sec"
check "--secure sign --vs-insecure 1 exits 0" "[ $rc -eq 0 ]"
check "the secure rig stepped every sample" "grep -A1 '^secure rig (sign), pair 1:' '$tmp/sec' | grep -q 'stepped 20000 samples'"
check "the insecure rig stepped every sample" "grep -A1 '^insecure rig, pair 1:' '$tmp/sec' | grep -q 'stepped 20000 samples'"
check "both rigs' discovery times" "[ \$(grep -cE 'all four services active [0-9]+[.][0-9]+ s after ehs-rig started' '$tmp/sec') -eq 2 ]"
check "the secure pair table" "grep -q 'sec/insec' '$tmp/sec' && grep -Eq '^ +med +[0-9]' '$tmp/sec'"
"$bench" --mode lockstep --seconds 1 --secure none --vs-floor 1 --domain $domain --keep "$tmp/keep" >"$tmp/sfloor" 2>&1; rc=$?
cat "$tmp/sfloor"
check "--secure none --vs-floor 1 exits 0" "[ $rc -eq 0 ]"
check "the secure rig stepped every sample" "grep -A1 '^rig, pair 1:' '$tmp/sfloor' | grep -q 'stepped 1000 samples'"
check "the secure floor stepped every sample" "grep -A1 '^floor, pair 1:' '$tmp/sfloor' | grep -q 'stepped 1000 samples'"
check "every floor process ran under DDS-Security" "[ \$(grep -l 'DDS-Security on, protection NONE' '$tmp'/keep/floor-1/ehs-*.log | wc -l) -eq 4 ]"
check "the floor's keystore is not kept" "[ ! -e '$tmp/keep/keystore' ]"
"$bench" --mode lockstep --seconds 1 --vs-insecure 1 >"$tmp/nosec" 2>&1; rc=$?
check "--vs-insecure without --secure is refused" "[ $rc -eq 2 ] && grep -q 'needs --secure' '$tmp/nosec'"

"$bench" --mode lockstep --seconds 1 --floor --vs-floor 1 >"$tmp/both" 2>&1; rc=$?
check "--floor with --vs-floor is refused" "[ $rc -ne 0 ] && grep -q 'excludes' '$tmp/both'"
"$bench" --mode fast >"$tmp/mode" 2>&1; rc=$?
check "an unknown mode is refused" "[ $rc -ne 0 ] && grep -q 'fast' '$tmp/mode'"
"$bench" --mode realtime --rig rig/lockstep.pbtxt --seconds 1 >"$tmp/clock" 2>&1; rc=$?
check "a rig file whose clock is not the mode is refused" "[ $rc -eq 2 ] && grep -q 'clock' '$tmp/clock'"
exit $fail
