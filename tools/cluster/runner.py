"""Where a sweep's runs go: the local cores (a pool of threads, one wbc_host each) or a Dask
distributed cluster (`--scheduler tcp://HOST:PORT`), behind one interface:

    runner.run(spec) -> row       one run, blocking (a bisection asks one trial at a time)
    runner.map(specs) -> rows     many runs, in any order

Both write every result to the sweep's Results (an append-only CSV, one row per run id) the moment
it arrives, skip the run ids a resumed CSV already holds, and show done / running / failed and the
ETA on stderr. Either way the rows are the same: the runs are deterministic and the worker's code
(tools/cluster/run.py) is the same function.
"""
import csv
import hashlib
import json
import os
import re
import signal
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

from . import run as run_mod


class SweepError(Exception):
    """A sweep that cannot start or go on (a worker of another build, a CSV of another sweep): one line."""


ID_END = re.compile(r"#[0-9a-f]{8}$")


def run_id(controller, backend, key, graph, sets, extra_sets, files):
    """A run's stable id: its coordinates, readable, and a hash of everything else that defines it
    (graph, --sets, generated files), so a resumed sweep never takes a row of a different run."""
    coords = ",".join(f"{k}={v:.10g}" if isinstance(v, float) else f"{k}={v}" for k, v in key.items())
    digest = hashlib.sha1(json.dumps([graph, sets, extra_sets, sorted(files.items())]).encode()).hexdigest()[:8]
    return f"{controller}/{backend}/{coords}#{digest}"


def _parse(value):
    """A CSV cell back to the value it was written from (None, bool, int, float or text)."""
    if value == "":
        return None
    if value in ("True", "False"):
        return value == "True"
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    return value


class Results:
    """OUT/NAME.csv: a header, then one row per run id, appended and flushed as each result arrives
    (nothing done is lost to a crash or ^C). With resume, the rows already there are kept and their
    ids are not run again; without, the file starts afresh. finish() rewrites it sorted by run id."""

    def __init__(self, path, fields, resume, version):
        self.path, self.fields, self.lock = path, fields, threading.Lock()
        self.rows = {}
        self.resumed = 0
        if resume and os.path.exists(path):
            with open(path, newline="") as f:
                reader = csv.DictReader(f)
                if reader.fieldnames != fields:
                    raise SweepError(f"--resume: {path} holds another sweep's columns; run without --resume to start afresh")
                for r in reader:
                    if None in r or any(v is None for v in r.values()) or not ID_END.search(r["run_id"]):
                        continue  # a row cut short by a kill of the sweep mid-write: run again
                    row = {k: _parse(v) for k, v in r.items()}
                    if row.get("version") and row["version"] != version:
                        raise SweepError(f"--resume: {path} has rows of build '{row['version']}', this build is "
                                         f"'{version}': refusing to mix builds (run without --resume to start afresh)")
                    self.rows[row["run_id"]] = row
            self.resumed = len(self.rows)
        self._rewrite(list(self.rows.values()))  # the header and the rows kept, then appended to
        self.f = open(path, "a", newline="")
        self.writer = csv.DictWriter(self.f, fieldnames=fields, extrasaction="raise")

    def get(self, rid):
        with self.lock:
            return self.rows.get(rid)

    def add(self, row):
        """Appends a row (once per id) and returns it as it reads back from the CSV, so a fresh and a
        resumed sweep report from the same values."""
        cells = {k: ("" if row.get(k) is None else row.get(k)) for k in self.fields}
        with self.lock:
            if row["run_id"] in self.rows:
                return self.rows[row["run_id"]]
            self.writer.writerow(cells)
            self.f.flush()
            back = {k: _parse(str(v)) for k, v in cells.items()}
            self.rows[row["run_id"]] = back
            return back

    def finish(self):
        """Closes the CSV, rewritten sorted by run id (atomically: a crash leaves the unsorted one)."""
        self.f.close()
        self._rewrite([self.rows[rid] for rid in sorted(self.rows)])

    def _rewrite(self, rows):
        tmp = self.path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=self.fields)
            w.writeheader()
            for row in rows:
                w.writerow({k: ("" if v is None else v) for k, v in row.items()})
        os.replace(tmp, self.path)


class Progress:
    """One line on stderr, redrawn every second: units done of the total (runs, or bisection cells),
    runs done / running / failed, and the ETA from this session's rate."""

    def __init__(self, what, total, unit, running):
        self.what, self.total, self.unit, self.running = what, total, unit, running
        self.units = self.runs = self.failed = self.skipped = 0
        self.t0, self.lock, self.stop = time.time(), threading.Lock(), threading.Event()
        self.units_at_start = 0
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def ran(self, row, skipped):
        with self.lock:
            if skipped:
                self.skipped += 1
            else:
                self.runs += 1
                self.failed += 1 if row.get("error") else 0

    def unit_done(self, resumed=False):
        with self.lock:
            self.units += 1
            self.units_at_start += 1 if resumed else 0

    def line(self):
        with self.lock:
            el = time.time() - self.t0
            fresh = self.units - self.units_at_start
            left = self.total - self.units
            eta = f"{_duration(el / fresh * left)}" if fresh and left else ("-" if left else "0 s")
            skipped = f", {self.skipped} already in the CSV" if self.skipped else ""
            unit = f"{self.units}/{self.total} {self.unit}, " if self.unit != "runs" else ""
            runs = f"{self.units}/{self.total} runs" if self.unit == "runs" else f"{self.runs} runs"
            filled = int(20 * self.units / self.total) if self.total else 20
            bar = "#" * filled + "-" * (20 - filled)
            return (f"[{self.what}] [{bar}] {unit}{runs} done, {self.running()} running, {self.failed} failed{skipped}, "
                    f"{_duration(el)} elapsed, ETA {eta}")

    def _loop(self):
        while not self.stop.wait(1.0):
            print("\r" + self.line() + "   ", end="", file=sys.stderr, flush=True)

    def close(self):
        self.stop.set()
        self.thread.join()
        print("\r" + self.line() + "   ", file=sys.stderr, flush=True)


def _duration(s):
    s = int(round(s))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else (f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s} s")


class Runner:
    """What both runners share: the cache of done ids, the CSV, the logs, the progress."""

    def __init__(self, cfg, logs_dir):
        self.cfg, self.logs_dir = cfg, logs_dir
        self.results = None  # set by make_runner once the runner can run
        self.progress = None

    def start_progress(self, what, total, unit="runs"):
        self.progress = Progress(what, total, unit, self.running)

    def stop_progress(self):
        if self.progress:
            self.progress.close()
            self.progress = None

    def _record(self, out):
        row = self.results.add(out["row"])
        if out.get("logs") and self.logs_dir:
            import io
            import zipfile
            d = os.path.join(self.logs_dir, row["run_id"].replace("/", "_").replace("#", "_"))
            os.makedirs(d, exist_ok=True)
            zipfile.ZipFile(io.BytesIO(out["logs"])).extractall(d)
        if self.progress:
            self.progress.ran(row, skipped=False)
        return row

    def _cached(self, spec):
        row = self.results.get(spec["id"])
        if row is not None and self.progress:
            self.progress.ran(row, skipped=True)
        return row

    def map(self, specs):
        """All specs' rows, in the order given; the progress counts one unit per run."""
        rows = {}
        todo = []
        for s in specs:
            row = self._cached(s)
            if row is None:
                todo.append(s)
            else:
                rows[s["id"]] = row
                if self.progress:
                    self.progress.unit_done(resumed=True)
        for row in self._map(todo):
            rows[row["run_id"]] = row
            if self.progress:
                self.progress.unit_done()
        return [rows[s["id"]] for s in specs]


class LocalRunner(Runner):
    """The runs on this machine's cores: `jobs` wbc_host processes at a time."""

    def __init__(self, cfg, logs_dir, jobs):
        super().__init__(cfg, logs_dir)
        self.jobs, self.slots = jobs, threading.Semaphore(jobs)
        self.procs, self.lock, self.interrupted = set(), threading.Lock(), False

    def running(self):
        with self.lock:
            return len(self.procs)

    def _execute(self, spec):
        def started(p):
            with self.lock:
                self.procs.add(p)
                if self.interrupted:
                    p.kill()
        with self.slots:
            if self.interrupted:
                raise KeyboardInterrupt
            out = run_mod.execute(spec, self.cfg, started)
        with self.lock:
            self.procs = {p for p in self.procs if p.poll() is None}
        if self.interrupted:
            raise KeyboardInterrupt  # a run killed by the interrupt is no result
        return out

    def run(self, spec):
        row = self._cached(spec)
        return row if row is not None else self._record(self._execute(spec))

    def _map(self, specs):
        pool = ThreadPoolExecutor(self.jobs)
        futures = [pool.submit(self._execute, s) for s in specs]
        try:
            for f in as_completed(futures):
                yield self._record(f.result())
        except BaseException:
            self.interrupt()  # ^C in the waiting main thread: the runs in flight end now
            raise
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

    def interrupt(self):
        """Kills the runs in flight; nothing more starts."""
        with self.lock:
            self.interrupted = True
            for p in self.procs:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass

    def close(self):
        pass


class DaskRunner(Runner):
    """The runs as tasks of a Dask distributed cluster. A worker lost mid-run has its tasks
    rescheduled by the scheduler on another worker; a result is recorded once, when its future ends.
    Every worker's wbc_host must report this machine's build (checked at the start, and by every
    run against its summary's `version`)."""

    def __init__(self, cfg, logs_dir, scheduler, connect_timeout_s=30):
        super().__init__(cfg, logs_dir)
        try:
            import cloudpickle
            import distributed
        except ImportError:
            raise SweepError("--scheduler: Dask distributed is not installed (Debian: apt-get install python3-distributed)")
        # The worker's code travels with the task: workers need the build, not this checkout's tools/.
        cloudpickle.register_pickle_by_value(run_mod)
        self.distributed = distributed
        try:
            self.client = distributed.Client(scheduler, timeout=connect_timeout_s, set_as_default=False)
        except (OSError, TimeoutError) as e:
            raise SweepError(f"--scheduler {scheduler}: cannot connect: {e}")
        try:
            self.workers = self._check_builds(scheduler)
        except BaseException:
            self.client.close()
            raise
        self.futures, self.lock, self.interrupted = set(), threading.Lock(), False
        self.no_workers_since, self.warned = None, False

    def _check_builds(self, scheduler):
        """The number of workers, each with this machine's build at cfg["host"] (else SweepError)."""
        workers = self.client.run(run_mod.host_version, self.cfg["host"])
        if not workers:
            raise SweepError(f"--scheduler {scheduler}: the cluster has no workers")
        bad = {w: v for w, v in workers.items() if v != self.cfg["version"]}
        if bad:
            w, v = sorted(bad.items())[0]
            raise SweepError(f"--scheduler {scheduler}: worker {w} has '{v}' at {self.cfg['host']}, this machine "
                             f"'{self.cfg['version']}' ({len(bad)} of {len(workers)} workers differ): refusing to mix builds")
        return len(workers)

    def running(self):
        """Runs on workers now (for the progress line, each second); says so once when the cluster
        has had no worker for 30 s (the sweep waits for workers to come back)."""
        try:
            processing = self.client.processing()
        except Exception:  # the progress line must never stop a sweep
            return 0
        if processing:
            self.no_workers_since = None
        elif self.no_workers_since is None:
            self.no_workers_since = time.time()
        elif time.time() - self.no_workers_since > 30 and not self.warned:
            self.warned = True
            print("\n[sweep] the cluster has had no workers for 30 s: waiting for some (or ^C, and --resume later)",
                  file=sys.stderr)
        return sum(len(v) for v in processing.values())

    def _submit(self, spec):
        with self.lock:
            if self.interrupted:
                raise KeyboardInterrupt
            f = self.client.submit(run_mod.execute, spec, self.cfg, pure=False)
            self.futures.add(f)
        return f

    def _result(self, f, spec):
        try:
            out = f.result()
        except self.distributed.client.FutureCancelledError:
            raise KeyboardInterrupt
        except Exception as e:  # a task the cluster gave up on (e.g. KilledWorker): recorded, not lost
            row = dict(spec["key"], controller=spec["controller"], backend=spec["backend"], run_id=spec["id"],
                       error=f"lost on the cluster: {type(e).__name__}: {e}".splitlines()[0])
            out = {"row": row, "logs": None}
        finally:
            with self.lock:
                self.futures.discard(f)
        return self._record(out)

    def run(self, spec):
        row = self._cached(spec)
        return row if row is not None else self._result(self._submit(spec), spec)

    def _map(self, specs):
        futures = {self._submit(s): s for s in specs}
        try:
            for f in self.distributed.as_completed(list(futures), loop=self.client.loop):
                yield self._result(f, futures[f])
        except BaseException:
            self.interrupt()
            raise

    def interrupt(self):
        """Cancels every task not yet done; nothing more is submitted."""
        with self.lock:
            self.interrupted = True
            futures = list(self.futures)
        self.client.cancel(futures)

    def close(self):
        self.client.close()


def make_runner(a, results_path, fields, what):
    """The runner a sweep's options ask for (a.scheduler, a.jobs, a.host, a.set, a.run_timeout,
    a.logs, a.resume), with its Results at results_path."""
    version = run_mod.host_version(a.host)
    if not version[:1].isdigit():
        raise SweepError(f"--host: {version}")
    cfg = {"host": os.path.abspath(a.host), "extra_sets": list(a.set), "timeout_s": a.run_timeout,
           "version": version, "logs": bool(a.logs)}
    logs_dir = os.path.join(a.out, "logs") if a.logs else None
    # The cluster is checked before the CSV is touched: a refused sweep writes nothing.
    r = DaskRunner(cfg, logs_dir, a.scheduler) if a.scheduler else LocalRunner(cfg, logs_dir, a.jobs)
    try:
        r.results = Results(results_path, fields, a.resume, version)
    except BaseException:
        r.close()
        raise
    if a.scheduler:
        print(f"[{what}] on {a.scheduler}: {r.workers} workers, build {version}", file=sys.stderr)
    if r.results.resumed:
        print(f"[{what}] resuming: {r.results.resumed} runs already in {results_path}", file=sys.stderr)
    return r


def fields_for(key_fields):
    """A sweep's CSV columns: the run's coordinates, controller and backend, the figures, the
    status, the run id."""
    return list(key_fields) + ["controller", "backend"] + run_mod.FIGURES + run_mod.STATUS + ["run_id"]
