#!/usr/bin/env bash
# ehs-sim through its real command line: outputs, exit codes, error messages.
set -u
sim="$1"
report="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

"$sim" --help >"$tmp/help" 2>&1
check "help lists the subcommands" "grep -q table1 '$tmp/help' && grep -q open-loop '$tmp/help'"

"$sim" table1 --json >"$tmp/t1.json"; rc=$?
check "table1 --json exits 0" "[ $rc -eq 0 ]"
check "table1 has 18 cases" "[ \$(grep -c '\"law\"' '$tmp/t1.json') -eq 18 ]"
"$sim" table1 >"$tmp/t1.txt"
check "table1 prints the paper column" "grep -q 'paper M / mu / phi' '$tmp/t1.txt'"

"$sim" run --scenario condition2_sudden_load.pbtxt --controller narc --noise --out "$tmp/a.csv" >/dev/null
"$sim" run --scenario condition2_sudden_load.pbtxt --controller narc --noise --out "$tmp/b.csv" >/dev/null
check "run writes 20000 samples + header" "[ \$(wc -l < '$tmp/a.csv') -eq 20001 ]"
check "trace header names the columns" "head -1 '$tmp/a.csv' | grep -q '^t,xd,x1,x2,p1,p2,u,'"
check "same config + seed => identical trace" "cmp -s '$tmp/a.csv' '$tmp/b.csv'"

printf 'name: "bad"\nplant {\n  load_mass_kg: -3\n}\n' >"$tmp/bad.pbtxt"
"$sim" run --scenario "$tmp/bad.pbtxt" --controller narc --out "$tmp/c.csv" 2>"$tmp/err"; rc=$?
check "out-of-range value exits 2" "[ $rc -eq 2 ]"
check "error names file:line, field and value" "grep -q 'bad.pbtxt:3' '$tmp/err' && grep -q 'plant.load_mass_kg' '$tmp/err' && grep -q -- '-3' '$tmp/err'"

printf 'plant { mass: 3 }\n' >"$tmp/typo.pbtxt"
"$sim" run --scenario "$tmp/typo.pbtxt" --out "$tmp/c.csv" 2>"$tmp/err"; rc=$?
check "unknown field exits 2 naming it" "[ $rc -eq 2 ] && grep -q 'mass' '$tmp/err' && grep -q 'typo.pbtxt:1' '$tmp/err'"

"$sim" run --controller lqr --out "$tmp/c.csv" 2>"$tmp/err"; rc=$?
check "unknown law exits 2 with the known ones" "[ $rc -eq 2 ] && grep -q 'pid, drc, narc' '$tmp/err'"

check "--controller foo names the option and creates no file" "grep -q -- '--controller' '$tmp/err' && [ ! -e '$tmp/c.csv' ]"

printf 'name: "switch"\nduration_s: 0.1\nlaw_switch {\n  time_s: 0.05\n  law: "foo"\n}\n' >"$tmp/badlaw.pbtxt"
"$sim" run --scenario "$tmp/badlaw.pbtxt" --out "$tmp/c.csv" 2>"$tmp/err"; rc=$?
check "law_switch { law: foo } exits 2 naming file:line and field" "[ $rc -eq 2 ] && grep -q 'badlaw.pbtxt:5' '$tmp/err' && grep -q 'law_switch\[0\].law' '$tmp/err' && grep -q \"unknown control law 'foo'\" '$tmp/err'"
check "a bad law leaves no output file" "[ ! -e '$tmp/c.csv' ]"

"$sim" run --scenario /nonexistent.pbtxt --out "$tmp/c.csv" 2>"$tmp/err"; rc=$?
check "missing file exits 2 naming it" "[ $rc -eq 2 ] && grep -q 'nonexistent.pbtxt' '$tmp/err'"

"$sim" run --scenario condition1_nominal.pbtxt --controller narc --override 'duration_s: 0.5' --out "$tmp/o.csv" >/dev/null
check "--override patches the scenario" "[ \$(wc -l < '$tmp/o.csv') -eq 501 ]"
"$sim" run --override 'plant { load_mass_kg: -1 }' --out "$tmp/o.csv" 2>"$tmp/err"; rc=$?
check "a bad --override is refused naming it" "[ $rc -eq 2 ] && grep -q 'override #1' '$tmp/err' && grep -q 'load_mass_kg' '$tmp/err'"

"$sim" run --help >"$tmp/help" 2>&1
check "run --help states the replace rule of --override" "grep -q 'replaces the scenario' '$tmp/help'"
printf 'duration_s: 0.3\nload { step { time_s: 0.05 force_n: 5000 } }\n' >"$tmp/step.pbtxt"
"$sim" run --scenario "$tmp/step.pbtxt" --controller pid --override 'load { step { time_s: 0.1 force_n: 2000 } }' --out "$tmp/st.csv" >/dev/null
# fL is column 24; appended, the file's step would add 5000 N from t = 0.05 s.
check "--override replaces the repeated load.step (one step of 2000 N, not two)" "[ \"\$(tail -1 '$tmp/st.csv' | cut -d, -f24)\" = 2000 ] && [ \"\$(sed -n 81p '$tmp/st.csv' | cut -d, -f24)\" = 0 ]"

printf 't,u\n0,0\n0.5,2\n1.0,-2\n' >"$tmp/u.csv"
"$sim" open-loop --input "$tmp/u.csv" --out "$tmp/ol.csv"; rc=$?
check "open-loop runs" "[ $rc -eq 0 ] && [ \$(wc -l < '$tmp/ol.csv') -gt 100 ]"
printf 't,u\n0,0\n0.5,abc\n' >"$tmp/badu.csv"
"$sim" open-loop --input "$tmp/badu.csv" --out "$tmp/ol.csv" 2>"$tmp/err"; rc=$?
check "bad valve CSV fails naming file and line" "[ $rc -ne 0 ] && grep -q 'badu.csv:3' '$tmp/err'"
printf 'u,t\n2,0\n-2,0.5\n' >"$tmp/ut.csv"
"$sim" open-loop --input "$tmp/ut.csv" --out "$tmp/olut.csv"; rc=$?
check "open-loop reads u,t by name" "[ $rc -eq 0 ] && [ \"\$(sed -n 2p '$tmp/olut.csv' | cut -d, -f2)\" = 2 ] && [ \$(wc -l < '$tmp/olut.csv') -eq 502 ]"
printf 'time,current\n0,1\n' >"$tmp/tc.csv"
rm -f "$tmp/oltc.csv"
"$sim" open-loop --input "$tmp/tc.csv" --out "$tmp/oltc.csv" 2>"$tmp/err"; rc=$?
check "open-loop refuses a header without t and u, naming the line, writing nothing" "[ $rc -ne 0 ] && grep -q 'tc.csv:1' '$tmp/err' && [ ! -e '$tmp/oltc.csv' ]"
printf 't,u\n0.0015,1\n' >"$tmp/grid.csv"
"$sim" open-loop --input "$tmp/grid.csv" --out "$tmp/olg.csv" 2>"$tmp/err"; rc=$?
check "open-loop refuses a time off the sample grid" "[ $rc -ne 0 ] && grep -q 'grid.csv:2' '$tmp/err' && grep -q 'sample grid' '$tmp/err'"
printf 't,u\n0.2,1\n' >"$tmp/late.csv"
"$sim" open-loop --input "$tmp/late.csv" --out "$tmp/oll.csv" 2>"$tmp/err"; rc=$?
check "open-loop warns of a first row after t = 0" "[ $rc -eq 0 ] && grep -q 'warning: .*late.csv:2: the first row is at t = 0.2 s' '$tmp/err'"
printf 'supervisor { current_limit_ma: 5 }\n' >"$tmp/lim.pbtxt"
printf 't,u\n0,6\n' >"$tmp/six.csv"
"$sim" open-loop --input "$tmp/six.csv" --scenario "$tmp/lim.pbtxt" --out "$tmp/ol6.csv" 2>"$tmp/err"; rc=$?
check "open-loop enforces the supervisor's hard current limit" "[ $rc -ne 0 ] && grep -q 'current limit of +-5 mA' '$tmp/err'"

"$sim" run --scenario condition2_sudden_load.pbtxt --controller drc --out "$tmp/r.csv" --record "$tmp/r.mcap" >"$tmp/run.txt"
"$report" metrics "$tmp/r.mcap" >"$tmp/rep.txt"
mu_run=$(sed -E 's/.*mu = ([0-9.]+) mm.*/\1/' "$tmp/run.txt")
mu_rec=$(head -1 "$tmp/rep.txt" | sed -E 's/.*mu = ([0-9.]+) mm.*/\1/')
check "run --record writes a recording whose metrics equal the run's" "[ -n '$mu_run' ] && [ '$mu_run' = '$mu_rec' ]"

[ $fail -eq 0 ] && echo "all ehs-sim CLI checks passed"
exit $fail
