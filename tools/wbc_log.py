"""Reading wbc_host --log CSV files: columns by name (shared by the plotting tools)."""
import csv
import os
import sys


def read_columns(path):
    """Columns of one CSV file, {name: [floats]}; exits with a message when the file is missing."""
    if not os.path.exists(path):
        sys.exit(f"{os.path.basename(sys.argv[0])}: {path} not found (run wbc_host with --log)")
    with open(path) as f:
        rows = csv.reader(f)
        names = next(rows)
        cols = {n: [] for n in names}
        for r in rows:
            for n, v in zip(names, r):
                cols[n].append(float(v))
    return cols
