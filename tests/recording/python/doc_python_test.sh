#!/usr/bin/env bash
# The five Python lines of docs/recording.md ("Opening a recording"), run as
# they are written, with the official packages of build/venv, in a folder
# holding a real ehs-sim recording named run.mcap; every line they print is
# compared with ehs-report's CSV of the same file (check_doc_python_output.py).
#   doc_python_test.sh VENV_PYTHON EHS_REPORT EHS_SIM CONFIG_DIR DOC
set -eu
py="$1"; report="$2"; sim="$3"; configs="$4"; doc="$5"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The fenced python block right after the marker line.
awk '/<!-- tested: doc_python_test.sh -->/ {m = 1; next}
     m == 1 && /^```python$/ {m = 2; next}
     m == 2 && /^```$/ {exit}
     m == 2 {print}' "$doc" >"$tmp/snippet.py"
lines=$(grep -c . "$tmp/snippet.py" || true)
if [ "$lines" -ne 5 ]; then
  echo "FAIL: expected the five-line python block after the marker in $doc, found $lines lines:"
  cat "$tmp/snippet.py"
  exit 1
fi
sed -e 's/^duration_s: .*/duration_s: 2/' "$configs/condition2_sudden_load.pbtxt" >"$tmp/scenario.pbtxt"
"$sim" run --scenario "$tmp/scenario.pbtxt" --controller narc --out "$tmp/t.csv" \
  --record "$tmp/run.mcap" >"$tmp/run.log"
(cd "$tmp" && "$py" snippet.py >printed.txt)
"$report" csv "$tmp/run.mcap" --topic ehs/valve_request --out "$tmp/request.csv"
"$py" "$here/check_doc_python_output.py" "$tmp/printed.txt" "$tmp/request.csv"
