#!/usr/bin/python3
"""Sweep throughput, local pool against a local Dask cluster, side by side in one script: the same
sweep (default: 32 obstacle runs, both backends) run by tools/sweep.py --jobs N and through
tools/cluster/cluster_local.sh N, alternately, --repeats times each; runs per minute (median) and
Dask's overhead per run. The sweep's wall time counts everything a user waits for (Python start,
the build check, connecting to the scheduler, writing reports).

    /usr/bin/python3 bench/sweep_throughput.py                 # 2 workers, 3 repeats
    /usr/bin/python3 bench/sweep_throughput.py --workers 2 --repeats 5 --heights 0,0.01,0.02,0.03
"""
import argparse
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--workers", type=int, default=2, help="local --jobs and cluster workers")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--heights", default="0,0.01,0.02,0.03,0.035,0.04,0.045,0.05")
    ap.add_argument("--controllers", default="qp_only,impedance")
    ap.add_argument("--backends", default="mujoco,bullet")
    ap.add_argument("--host", default=os.path.join(ROOT, "build/bin/wbc_host"))
    a = ap.parse_args()
    sweep = [sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", a.host]
    grid = ["--heights", a.heights, "--controllers", a.controllers, "--backends", a.backends]
    runs = len(a.heights.split(",")) * len(a.controllers.split(",")) * len(a.backends.split(","))
    port = free_port()
    cluster = subprocess.Popen([os.path.join(ROOT, "tools/cluster/cluster_local.sh"), str(a.workers), "--port", str(port)],
                               stdout=subprocess.PIPE, text=True, start_new_session=True)
    try:
        line = cluster.stdout.readline()
        if not line.startswith("ready:"):
            sys.exit(f"cluster_local.sh did not start: {line!r}")
        # The sweep, and a one-run sweep for what a sweep costs before and after its runs.
        one = ["--heights", a.heights.split(",")[0], "--controllers", a.controllers.split(",")[0],
               "--backends", a.backends.split(",")[0]]
        times = {(m, n): [] for m in ("local", "dask") for n in ("sweep", "one")}
        with tempfile.TemporaryDirectory() as tmp:
            for i in range(a.repeats):
                for mode, extra in (("local", ["--jobs", str(a.workers)]),
                                    ("dask", ["--scheduler", f"tcp://127.0.0.1:{port}"])):
                    for name, args in (("sweep", grid), ("one", one)):
                        t0 = time.perf_counter()
                        r = subprocess.run(sweep + args + extra + ["--out", os.path.join(tmp, f"{mode}{name}{i}")],
                                           capture_output=True, text=True, cwd=ROOT)
                        dt = time.perf_counter() - t0
                        if r.returncode not in (0, 1):
                            sys.exit(f"{mode} sweep failed: {r.stderr.strip().splitlines()[-1:]}")
                        times[(mode, name)].append(dt)
                        print(f"{mode:5s} repeat {i + 1}: {runs if name == 'sweep' else 1} runs in {dt:.2f} s",
                              file=sys.stderr)
    finally:
        os.killpg(cluster.pid, signal.SIGTERM)
        cluster.wait(30)
    med = {k: statistics.median(v) for k, v in times.items()}
    loc, dsk = med[("local", "sweep")], med[("dask", "sweep")]
    loc1, dsk1 = med[("local", "one")], med[("dask", "one")]
    print(f"{runs} runs, {a.workers} workers, median of {a.repeats}:")
    print("| | wall time (s) | runs per minute | one-run sweep (s) |")
    print("|---|---|---|---|")
    print(f"| local pool (--jobs {a.workers}) | {loc:.2f} | {60 * runs / loc:.1f} | {loc1:.2f} |")
    print(f"| Dask, cluster_local.sh {a.workers} | {dsk:.2f} | {60 * runs / dsk:.1f} | {dsk1:.2f} |")
    print(f"Dask / local, whole sweep: {dsk / loc:.3f} ({100 * (dsk / loc - 1):+.1f} %)")
    print(f"Dask / local, per run (the sweep less the one-run sweep): {(dsk - dsk1) / (loc - loc1):.3f} "
          f"({100 * ((dsk - dsk1) / (loc - loc1) - 1):+.1f} %)")


if __name__ == "__main__":
    main()
