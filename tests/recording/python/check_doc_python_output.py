#!/usr/bin/env python3
"""What the five documented Python lines printed, against ehs-report's CSV.

    check_doc_python_output.py PRINTED.txt REQUEST.csv

Each printed line is `sample_time_s xd z1 dhat [theta_0, ..., theta_8]`, one
per valve request in file order; every value must equal the CSV's exactly
(Python prints floats with round-trip precision, the CSV has 17 digits).
"""

import ast
import csv
import sys

COLUMNS = ["stamp.sample_time_s", "xd", "z1", "dhat"] + [f"theta_{i}" for i in range(9)]


def main():
    printed = [line for line in open(sys.argv[1]).read().splitlines() if line]
    rows = list(csv.DictReader(open(sys.argv[2])))
    if not rows:
        sys.exit("FAIL: the recording has no valve requests")
    if len(printed) != len(rows):
        sys.exit(f"FAIL: {len(printed)} lines printed, {len(rows)} valve requests in the file")
    for n, (line, row) in enumerate(zip(printed, rows)):
        head, _, theta = line.partition(" [")
        values = [float(v) for v in head.split()] + ast.literal_eval("[" + theta)
        expected = [float(row[c]) for c in COLUMNS]
        if values != expected:
            sys.exit(f"FAIL: line {n + 1}: printed {values}, the file has {expected}")
    print(f"OK: {len(printed)} valve requests printed by the documented lines equal the file's")


if __name__ == "__main__":
    main()
