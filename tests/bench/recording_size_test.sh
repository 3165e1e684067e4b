#!/usr/bin/env bash
# bench/recording/recording_size.py on a real 2 s ehs-sim recording: its
# re-encoding of the file's messages (the writer's chunking and zstd level)
# must come within 1 % of the file's own chunk and message index bytes, or
# the breakdown in docs/benchmarks.md would not describe the writer; and the
# parts it prints must add up.
#   recording_size_test.sh VENV_PYTHON EHS_SIM CONFIG_DIR SCRIPT
set -eu
py="$1"; sim="$2"; configs="$3"; script="$4"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed -e 's/^duration_s: .*/duration_s: 2/' "$configs/condition2_sudden_load.pbtxt" >"$tmp/s.pbtxt"
"$sim" run --scenario "$tmp/s.pbtxt" --controller narc --out "$tmp/t.csv" --record "$tmp/run.mcap" >/dev/null
"$py" "$script" "$tmp/run.mcap" >"$tmp/out.txt"
cat "$tmp/out.txt"
"$py" - "$tmp/out.txt" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
on_disk = int(re.search(r"chunks and message indexes (\d+) bytes", text).group(1))
whole = int(re.search(r"re-encoded: (\d+) bytes", text).group(1))
index, framing, payloads = map(int, re.search(
    r"message indexes (\d+), record framing .*? (\d+), payloads (\d+)", text).groups())
assert abs(whole - on_disk) <= 0.01 * on_disk, f"re-encoded {whole} against {on_disk} on disk"
assert index + framing + payloads == whole, (index, framing, payloads, whole)
assert index > 16 * 10000 and (index - 16 * 10000) % 15 == 0, index  # entries + records
rows = re.findall(r"^ehs/\S+\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(-?\d+)", text, re.M)
assert len(rows) == 5 and all(int(r[0]) == 2000 for r in rows), rows
print("OK: re-encoded", whole, "bytes against", on_disk, "on disk")
PY
