#!/usr/bin/env python3
"""Where a run's tick time goes, and how much of its tail is the code's.

    wbc_host GRAPH.xml --log RUN1 --log-tick-times      # the same graph, two or more times
    wbc_host GRAPH.xml --log RUN2 --log-tick-times
    python3 tools/tick_tail.py RUN1 RUN2 [RUN3 ...] [--plant sim]

Reads each RUN/executor.tick_times.csv (every component's update time per tick, in µs; nan where
its divider skipped the tick) and prints a markdown table per component (over the ticks it ran)
and for the controller tick (every component but the plant): median, p99 and max over the ticks
of the first run, and, from two runs on, of the per-tick minimum over the runs. The runs of one graph are bit-identical, so a tick slow in one run and not
in another was slowed by the machine (interrupts, the hypervisor, another process); the minimum
keeps what the computation itself costs. Percentiles are nearest-rank, as in bench_qp.
"""
import argparse
import csv
import math
import os
import sys

FILE = "executor.tick_times.csv"


def fail(msg):
    print(f"tick_tail.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_run(run):
    path = os.path.join(run, FILE)
    if not os.path.isfile(path):
        fail(f"{path}: not found (run wbc_host with --log {run} --log-tick-times)")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or rows[0][0] != "time" or not all(c.endswith("_us") for c in rows[0][1:]):
        fail(f"{path}:1: not a tick-times file (expected a header time,NAME_us,...)")
    names = [c[:-3] for c in rows[0][1:]]
    cols = [[] for _ in names]
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(names) + 1:
            fail(f"{path}:{line}: {len(row)} columns, the header has {len(names) + 1}")
        try:
            for c, v in zip(cols, row[1:]):
                c.append(float(v))
        except ValueError:
            fail(f"{path}:{line}: not a number")
    return names, cols


def tail(values):
    v = sorted(x for x in values if not math.isnan(x))
    if not v:
        return math.nan, math.nan, math.nan
    return v[len(v) // 2], v[min(len(v) - 1, int(0.99 * len(v)))], v[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="log directories of runs of the same graph")
    ap.add_argument("--plant", default="sim", help="the plant's instance, left out of the controller tick (default sim)")
    a = ap.parse_args()
    runs = [read_run(r) for r in a.runs]
    names, first = runs[0]
    for r, (n, cols) in zip(a.runs[1:], runs[1:]):
        if n != names or len(cols[0]) != len(first[0]):
            fail(f"{r}: not a run of the same graph as {a.runs[0]} (components or tick count differ)")
    if a.plant not in names:
        fail(f"--plant {a.plant}: no such component (the runs have {', '.join(names)})")
    ticks = len(first[0])
    series = {n: [cols[i] for _, cols in runs] for i, n in enumerate(names)}
    series["controller tick"] = [[sum(cols[i][t] for i, n in enumerate(names) if n != a.plant and not math.isnan(cols[i][t]))
                                  for t in range(ticks)] for _, cols in runs]
    several = len(runs) > 1
    head = "| component | median | p99 | max |" + (" min over runs: median | p99 | max (tick) |" if several else "")
    print(f"{len(runs)} run(s), {ticks} ticks; µs\n")
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for name, per_run in series.items():
        med, p99, mx = tail(per_run[0])
        line = f"| {name} | {med:.2f} | {p99:.2f} | {mx:.0f} |"
        if several:
            mins = [min(v) for v in zip(*per_run)]  # nan on a skipped tick: skipped in every run
            mmed, mp99, mmx = tail(mins)
            line += f" {mmed:.2f} | {mp99:.2f} | {mmx:.0f} ({mins.index(mmx)}) |"
        print(line)


if __name__ == "__main__":
    main()
