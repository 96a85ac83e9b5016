"""tools/sweep.py on a real Dask distributed cluster on loopback (dask-scheduler, dask-worker) and
locally: the same rows either way, a worker killed mid-sweep loses nothing, an interrupted sweep
resumes without running its done runs again, and builds are never mixed.

Run by CTest (tests/CMakeLists.txt), one test per case:
    /usr/bin/python3 -m unittest tests/sweep/test_sweep_cluster.py -k kill
WBC_TEST_HOST names the wbc_host under test (default build/bin/wbc_host).
"""
import csv
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HOST = os.environ.get("WBC_TEST_HOST", os.path.join(ROOT, "build/bin/wbc_host"))
SWEEP = [sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", HOST]
# 12 runs: 3 heights x 2 controllers x 2 backends; the QP-only walk falls at 5 cm, so the rows differ.
TWELVE = ["--heights", "0,0.03,0.05", "--controllers", "qp_only,impedance", "--backends", "mujoco,bullet"]
TIMING = {"realtime_factor"}  # measures the machine, not the run
DASK_CONFIG = os.path.join(ROOT, "tools/cluster/dask")  # the settings cluster_local.sh uses


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_rows_text(text):
    return list(csv.DictReader(text.splitlines()))


def without_timing(rows):
    return sorted(tuple((k, v) for k, v in r.items() if k not in TIMING) for r in rows)


def sweep(out, *args, timeout=600):
    return subprocess.run(SWEEP + TWELVE + ["--out", out] + list(args), capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def children(pid):
    """Pids of the processes whose parent is pid (from /proc)."""
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
                if int(fields[1]) == pid:
                    out.append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return out


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


class Cluster:
    """A scheduler and workers on 127.0.0.1, started here so the test knows every pid. Workers run
    without a nanny: a SIGKILLed worker stays dead."""

    def __init__(self, tmp, workers, env=None):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.tmp, self.procs = tmp, []
        log = open(os.path.join(tmp, "scheduler.log"), "w")
        self.scheduler = subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                                           "--no-dashboard"], stdout=log, stderr=subprocess.STDOUT,
                                          env=dict(os.environ, DASK_CONFIG=DASK_CONFIG))
        self.procs.append(self.scheduler)
        self.workers = [self.add_worker(i, (env or [None] * workers)[i]) for i in range(workers)]
        self.wait_for_workers(workers)

    def add_worker(self, i, env):
        log = open(os.path.join(self.tmp, f"worker-{i}.log"), "w")
        p = subprocess.Popen(["dask-worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                              "--memory-limit", "0", "--name", f"test-{i}",
                              "--local-directory", os.path.join(self.tmp, f"w{i}")],
                             stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ, DASK_CONFIG=DASK_CONFIG, **(env or {})))
        self.procs.append(p)
        return p

    def wait_for_workers(self, n):
        end = time.time() + 60
        while time.time() < end:
            with open(os.path.join(self.tmp, "scheduler.log")) as f:
                if f.read().count("Register worker") >= n:
                    return
            time.sleep(0.1)
        raise AssertionError(f"{n} workers did not join the scheduler in 60 s")

    def close(self):
        for p in reversed(self.procs):  # the workers, then the scheduler
            if p.poll() is None:
                p.terminate()
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                print(f"pid {p.pid} ({p.args[0]}) still there 20 s after SIGTERM", file=sys.stderr)
                p.kill()
                p.wait()


class SweepOnACluster(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sweep_cluster_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def local_rows(self):
        r = sweep(os.path.join(self.tmp, "local"), "--jobs", "2")
        self.assertEqual(r.returncode, 1 if "error" in r.stderr else 0, r.stderr)
        return read_rows(os.path.join(self.tmp, "local", "sweep.csv"))

    def test_the_local_cluster_script_gives_the_local_rows(self):
        # tools/cluster/cluster_local.sh 2: a scheduler and two workers; the 12 runs through them
        # equal the 12 run on the local pool, and so do margins.md.
        local = self.local_rows()
        self.assertEqual(len(local), 12)
        self.assertEqual({r["success"] for r in local}, {"True", "False"})  # the sweep has both outcomes
        port = free_port()
        cl = subprocess.Popen([os.path.join(ROOT, "tools/cluster/cluster_local.sh"), "2", "--port", str(port)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
        try:
            self.assertIn("ready: tcp://127.0.0.1:%d, 2 workers" % port, cl.stdout.readline())
            r = sweep(os.path.join(self.tmp, "dask"), "--scheduler", f"tcp://127.0.0.1:{port}")
            self.assertIn("2 workers, build ", r.stderr)
            dask = read_rows(os.path.join(self.tmp, "dask", "sweep.csv"))
            self.assertEqual(without_timing(dask), without_timing(local))
            self.assertEqual(len({row["run_id"] for row in dask}), 12)
            with open(os.path.join(self.tmp, "local", "margins.md")) as a, \
                    open(os.path.join(self.tmp, "dask", "margins.md")) as b:
                self.assertEqual(a.read(), b.read())
        finally:
            os.killpg(cl.pid, signal.SIGTERM)
            cl.wait(30)

    def test_a_push_sweep_and_a_monte_carlo_give_the_local_reports(self):
        # Bisection cells (one trial at a time each) and courses carried inside their tasks: the
        # same rows and the same reports as locally, whichever order the cells finish in (at this
        # coarse resolution directions 90 and 270 tie for the worst cell).
        push = ["--pushes", "--push-directions", "90,270", "--push-phases", "0.4", "--push-resolution", "8",
                "--controllers", "impedance"]
        mc = ["--courses", "2", "--course-steps", "8", "--controllers", "qp_only,impedance"]
        c = Cluster(self.tmp, 2)
        try:
            for name, args, csv_name, md in (("push", push, "push_sweep.csv", "push_margins.md"),
                                             ("mc", mc, "monte_carlo.csv", "monte_carlo.md")):
                out = {}
                for mode, extra in (("local", ["--jobs", "2"]), ("dask", ["--scheduler", c.address])):
                    out[mode] = os.path.join(self.tmp, name + mode)
                    r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", HOST] + args +
                                       extra + ["--out", out[mode]], capture_output=True, text=True, cwd=ROOT,
                                       timeout=600)
                    self.assertEqual(r.returncode, 0, r.stderr)
                rows = [read_rows(os.path.join(out[m], csv_name)) for m in ("local", "dask")]
                self.assertGreaterEqual(len(rows[0]), 4)
                self.assertEqual(without_timing(rows[1]), without_timing(rows[0]))
                with open(os.path.join(out["local"], md)) as a, open(os.path.join(out["dask"], md)) as b:
                    self.assertEqual(a.read(), b.read())
        finally:
            c.close()

    def test_a_worker_killed_while_it_holds_runs_loses_nothing(self):
        local = self.local_rows()
        c = Cluster(self.tmp, 2)
        try:
            out = os.path.join(self.tmp, "dask")
            p = subprocess.Popen(SWEEP + TWELVE + ["--out", out, "--scheduler", c.address],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
            victim = c.workers[0]
            end = time.time() + 120
            runs = []
            while time.time() < end and not runs:  # wait until the worker runs a wbc_host
                runs = children(victim.pid)
                time.sleep(0.02)
            self.assertTrue(runs, "the first worker never ran a run")
            time.sleep(0.3)  # well inside the run (each takes seconds)
            victim.send_signal(signal.SIGKILL)
            victim.wait(10)
            _, err = p.communicate(timeout=600)
            self.assertEqual(p.returncode, 0, err)
            rows = read_rows(os.path.join(out, "sweep.csv"))
            ids = [r["run_id"] for r in rows]
            self.assertEqual(len(ids), 12)
            self.assertEqual(len(set(ids)), 12)  # every run once, none twice
            self.assertEqual(without_timing(rows), without_timing(local))
            # The scheduler saw the worker go with runs in hand, and gave them to the other one.
            with open(os.path.join(self.tmp, "scheduler.log")) as f:
                lost = re.search(r"Remove worker <WorkerState '[^']+', name: test-0, status: \w+, memory: \d+, "
                                 r"processing: (\d+)>", f.read())
            self.assertTrue(lost and int(lost.group(1)) >= 1, "the scheduler did not lose test-0 with runs")
            # The killed worker's wbc_host died with it (PR_SET_PDEATHSIG), not left running.
            time.sleep(1.0)
            self.assertFalse([pid for pid in runs if alive(pid)])
        finally:
            c.close()

    def test_an_interrupted_sweep_resumes_without_running_its_done_runs_again(self):
        out = os.path.join(self.tmp, "resumed")
        p = subprocess.Popen(SWEEP + TWELVE + ["--out", out, "--jobs", "1"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, cwd=ROOT)
        path = os.path.join(out, "sweep.csv")
        end = time.time() + 300
        while time.time() < end and (not os.path.exists(path) or len(read_rows(path)) < 4):
            time.sleep(0.05)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
        self.assertEqual(p.returncode, 130, err)
        self.assertIn("with --resume goes on", err)
        first = read_rows(path)
        self.assertGreaterEqual(len(first), 4)
        self.assertLess(len(first), 12)
        self.assertFalse([r for r in first if r["error"]])  # the run killed by ^C left no row
        r = sweep(out, "--resume", "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"resuming: {len(first)} runs already in", r.stderr)
        rows = read_rows(path)
        self.assertEqual(len(rows), 12)
        self.assertEqual(len({row["run_id"] for row in rows}), 12)
        # Not run again: their rows are the very same, timings included (a new run's would differ).
        by_id = {row["run_id"]: row for row in rows}
        for row in first:
            self.assertEqual(by_id[row["run_id"]], row)
        self.assertEqual(without_timing(rows), without_timing(self.local_rows()))
        # A CSV of another build is not resumed: one line, exit 2, the file untouched.
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text.replace("0.1.0 (git", "0.0.9 (git"))
        r = sweep(out, "--resume")
        self.assertEqual(r.returncode, 2)
        self.assertIn("refusing to mix builds", r.stderr)
        with open(path) as f:
            self.assertEqual(f.read(), text.replace("0.1.0 (git", "0.0.9 (git"))

    def test_a_row_cut_short_by_a_killed_sweep_is_run_again(self):
        # A sweep SIGKILLed while writing a row leaves it cut short: --resume drops it and runs it again.
        out = os.path.join(self.tmp, "cut")
        grid = ["--heights", "0,0.03", "--controllers", "impedance"]
        r = subprocess.run(SWEEP + grid + ["--out", out], capture_output=True, text=True, cwd=ROOT, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        path = os.path.join(out, "sweep.csv")
        with open(path) as f:
            whole = f.read()
        for cut in (5, len(whole.splitlines()[-1]) // 2):  # inside the run id, and mid-row
            with open(path, "w") as f:
                f.write(whole[:len(whole) - 1 - cut])
            r = subprocess.run(SWEEP + grid + ["--out", out, "--resume"], capture_output=True, text=True, cwd=ROOT,
                               timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("resuming: 1 runs already in", r.stderr)
            rows = read_rows(path)
            self.assertEqual(len(rows), 2)
            self.assertEqual(without_timing(rows), without_timing(read_rows_text(whole)))

    def test_a_worker_of_another_build_is_refused(self):
        # --host is a wrapper of the build under test that reports another build on the worker
        # started with WBC_TEST_OTHER_BUILD=1, as a machine with another checkout at the same path
        # would. The sweep refuses before it runs anything or writes a CSV.
        wrapper = os.path.join(self.tmp, "wbc_host")
        with open(wrapper, "w") as f:
            f.write('#!/bin/sh\n'
                    'if [ "$1" = --version ] && [ -n "$WBC_TEST_OTHER_BUILD" ]; then echo "wbc_host 0.0.1 (git other)"; exit 0; fi\n'
                    f'exec {HOST} "$@"\n')
        os.chmod(wrapper, 0o755)
        c = Cluster(self.tmp, 2, env=[None, {"WBC_TEST_OTHER_BUILD": "1"}])
        try:
            out = os.path.join(self.tmp, "refused")
            r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", wrapper,
                                "--heights", "0", "--out", out, "--scheduler", c.address],
                               capture_output=True, text=True, cwd=ROOT, timeout=120)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("has '0.0.1 (git other)'", r.stderr)
            self.assertIn("(1 of 2 workers differ): refusing to mix builds", r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "sweep.csv")))
        finally:
            c.close()

    def test_a_run_that_hangs_or_crashes_is_a_row_with_its_error_and_stderr(self):
        # Hangs: a 0.3 s --run-timeout on runs that take seconds, on the cluster: every run is a row
        # that says so, the sweep exits 1 naming them.
        c = Cluster(self.tmp, 2)
        try:
            out = os.path.join(self.tmp, "hung")
            r = subprocess.run(SWEEP + ["--heights", "0,0.03", "--controllers", "impedance", "--out", out,
                                        "--scheduler", c.address, "--run-timeout", "0.3"],
                               capture_output=True, text=True, cwd=ROOT, timeout=120)
        finally:
            c.close()
        self.assertEqual(r.returncode, 1, r.stderr)
        rows = read_rows(os.path.join(out, "sweep.csv"))
        self.assertEqual(len(rows), 2)
        for row in rows:
            self.assertEqual(row["error"], "timeout: no end after 0.3 s")
            self.assertEqual(row["success"], "")
        self.assertEqual(r.stderr.count("timeout: no end after 0.3 s"), 2)
        # Crashes: a build whose wbc_host dies of SIGSEGV after a line on stderr.
        crashing = os.path.join(self.tmp, "wbc_host")
        with open(crashing, "w") as f:
            f.write(f'#!/bin/sh\n[ "$1" = --version ] && exec {HOST} --version\n'
                    'echo "about to crash" >&2\nkill -SEGV $$\n')
        os.chmod(crashing, 0o755)
        out = os.path.join(self.tmp, "crashed")
        r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", crashing, "--heights", "0",
                            "--controllers", "impedance", "--out", out], capture_output=True, text=True, cwd=ROOT,
                           timeout=120)
        self.assertEqual(r.returncode, 1, r.stderr)
        row, = read_rows(os.path.join(out, "sweep.csv"))
        self.assertEqual(row["error"], "crashed: SIGSEGV")
        self.assertEqual(row["stderr_tail"], "about to crash")
        self.assertIn("crashed: SIGSEGV\n    about to crash", r.stderr)


    def test_an_installed_prefix_is_a_workers_build(self):
        # tools/cluster/install_worker.sh PREFIX BUILD_DIR, as on a worker machine without the shared
        # file system: the sweep with --host PREFIX/bin/wbc_host runs there (graphs and data from
        # PREFIX/share/wbc) and gives the rows of the build tree's wbc_host.
        build = os.environ.get("WBC_TEST_BUILD_DIR", os.path.dirname(os.path.dirname(HOST)))
        prefix = os.path.join(self.tmp, "prefix")
        r = subprocess.run([os.path.join(ROOT, "tools/cluster/install_worker.sh"), prefix, build],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        installed = os.path.join(prefix, "bin", "wbc_host")
        version = subprocess.run([HOST, "--version"], capture_output=True, text=True).stdout
        self.assertEqual(r.stdout.strip().splitlines()[-1], version.strip())
        self.assertTrue(os.path.isfile(os.path.join(prefix, "share/wbc/configs/graphs/walk_impedance.xml")))
        grid = ["--heights", "0.05", "--controllers", "qp_only,impedance"]
        local = subprocess.run(SWEEP + grid + ["--out", os.path.join(self.tmp, "local"), "--logs"],
                               capture_output=True, text=True, cwd=ROOT, timeout=300)
        self.assertEqual(local.returncode, 0, local.stderr)
        c = Cluster(self.tmp, 1)
        try:
            r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", installed] + grid +
                               ["--out", os.path.join(self.tmp, "installed"), "--scheduler", c.address, "--logs"],
                               capture_output=True, text=True, cwd=self.tmp, timeout=300)
        finally:
            c.close()
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = read_rows(os.path.join(self.tmp, "installed", "sweep.csv"))
        self.assertEqual(without_timing(rows), without_timing(read_rows(os.path.join(self.tmp, "local", "sweep.csv"))))
        self.assertEqual({row["success"] for row in rows}, {"True", "False"})  # QP only falls at 5 cm
        # --logs: each run's log directory came back from the worker, the same trajectory bit for bit.
        runs = sorted(os.listdir(os.path.join(self.tmp, "installed", "logs")))
        self.assertEqual(runs, sorted(os.listdir(os.path.join(self.tmp, "local", "logs"))))
        self.assertEqual(len(runs), 2)
        for run in runs:
            with open(os.path.join(self.tmp, "installed", "logs", run, "sim.state.csv"), "rb") as a, \
                    open(os.path.join(self.tmp, "local", "logs", run, "sim.state.csv"), "rb") as b:
                self.assertEqual(a.read(), b.read())


if __name__ == "__main__":
    unittest.main()
