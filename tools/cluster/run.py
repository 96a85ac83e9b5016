"""One sweep run: a wbc_host process with its --set options, its summary turned into a CSV row.

This is the part that runs on a worker (a local thread or a Dask worker), so it needs nothing but
the standard library and the built wbc_host named in the config. A run is a plain dict (a "spec"):

    {"id": "impedance/mujoco/height_m=0.02,tilt_x_deg=0,tilt_y_deg=0#1f2e3d4c",
     "key": {"height_m": 0.02, ...}, "controller": "impedance", "graph": "configs/graphs/...",
     "backend": "mujoco", "sets": ["NAME.PARAM=VALUE", ...], "files": {"course.xml": "<scene>..."}}

`files` are written into the run's own temporary directory first, and "{dir}" in a --set value
names that directory, so a run carries its generated inputs (a random course) to a machine that
does not share the submitter's file system. The config (same for every run of a sweep):

    {"host": ".../wbc_host", "extra_sets": [...], "timeout_s": 600, "version": "0.1.0 (git ...)",
     "logs": False}

The run's cwd is its temporary directory: graph and data paths relative to the project resolve
through wbc_host's data path (the source tree of a build, or PREFIX/share/wbc of an install).
"""
import ctypes
import functools
import io
import json
import os
import signal
import subprocess
import tempfile
import zipfile

# The summary's figures a row carries, in CSV column order after the run's coordinates.
FIGURES = ["success", "fell", "fall_time_s", "steps_completed", "steps_planned", "max_base_tilt_deg",
           "peak_force_over_weight", "qp_failures", "qp_relaxed", "landing_peak_over_weight_max",
           "landing_contact_losses_total", "landing_slip_max_m", "landing_swing_contacts_total", "realtime_factor",
           "leg_clearance_min_m"]
# What says how the run went when it did not end in a summary, and which build ran it.
STATUS = ["exit_code", "error", "stderr_tail", "version"]
STDERR_TAIL_LINES = 5


def _prctl():
    """libc's prctl, looked up in the parent (not in the forked child), or None."""
    try:
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


def _die_with_parent(prctl):
    """In the child before exec: SIGKILL it when the thread that started it dies (a worker killed
    mid-run must not leave its wbc_host running on)."""
    if prctl is not None:
        prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    os.setpgrp()  # its own group, so a timeout kills wbc_host and anything it started


def _tail(text):
    return "\n".join(text.strip().splitlines()[-STDERR_TAIL_LINES:])


def execute(spec, cfg, started=None):
    """Runs one spec; returns {"row": the CSV row, "logs": zip bytes of its --log dir or None}.
    `started(popen)`, if given, is called with the wbc_host process once it runs (a local runner
    keeps it to kill on an interrupt)."""
    row = dict(spec["key"], controller=spec["controller"], backend=spec["backend"], run_id=spec["id"])
    with tempfile.TemporaryDirectory(prefix="wbc_run_") as tmp:
        for name, text in spec.get("files", {}).items():
            with open(os.path.join(tmp, name), "w") as f:
                f.write(text)
        summary = os.path.join(tmp, "summary.json")
        cmd = [cfg["host"], spec["graph"], "--quiet", "--summary", summary, "--set", f"sim.backend={spec['backend']}"]
        for s in spec["sets"] + cfg.get("extra_sets", []):
            cmd += ["--set", s.replace("{dir}", tmp)]
        if cfg.get("logs"):
            cmd += ["--log", os.path.join(tmp, "log")]
        try:
            p = subprocess.Popen(cmd, cwd=tmp, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                 preexec_fn=functools.partial(_die_with_parent, _prctl()))
        except OSError as e:
            row.update(exit_code=None, error=f"cannot start {cfg['host']}: {e}", version=None)
            return {"row": row, "logs": None}
        if started:
            started(p)
        try:
            _, err = p.communicate(timeout=cfg.get("timeout_s"))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            _, err = p.communicate()
            row.update(exit_code=None, error=f"timeout: no end after {cfg['timeout_s']:g} s", stderr_tail=_tail(err))
            return {"row": row, "logs": None}
        row["exit_code"] = p.returncode
        if p.returncode < 0:
            row.update(error=f"crashed: {signal.Signals(-p.returncode).name}", stderr_tail=_tail(err))
            return {"row": row, "logs": None}
        if p.returncode != 0 or not os.path.exists(summary):
            row.update(error=(err.strip().splitlines() or ["exit %d, no summary" % p.returncode])[-1],
                       stderr_tail=_tail(err))
            return {"row": row, "logs": None}
        with open(summary) as f:
            s = json.load(f)
        row.update(figures(s))
        row["version"] = s.get("version")
        if cfg.get("version") and s.get("version") != cfg["version"]:
            row["error"] = f"built differently: this worker's wbc_host is '{s.get('version')}', the sweep's '{cfg['version']}'"
        return {"row": row, "logs": _zip(os.path.join(tmp, "log")) if cfg.get("logs") else None}


def figures(s):
    w = s.get("robot_weight_n") or 1.0
    peak = s.get("peak_foot_force_z_n") or {}
    return {
        "success": s.get("success"), "fell": s.get("fell"), "fall_time_s": s.get("fall_time_s"),
        "steps_completed": s.get("steps_completed"), "steps_planned": s.get("steps_planned"),
        "max_base_tilt_deg": s.get("max_base_tilt_deg"),
        "peak_force_over_weight": max(peak.values()) / w if peak else None,
        "qp_failures": (s.get("qp") or {}).get("failures"),
        "qp_relaxed": (s.get("qp") or {}).get("relaxed"),
        "landing_peak_over_weight_max": s.get("landing_peak_over_weight_max"),
        "landing_contact_losses_total": s.get("landing_contact_losses_total"),
        "landing_slip_max_m": s.get("landing_slip_max_m"),
        "landing_swing_contacts_total": s.get("landing_swing_contacts_total"),
        "realtime_factor": s.get("realtime_factor"),
        "leg_clearance_min_m": s.get("leg_clearance_min_m"),
    }


def _zip(path):
    if not os.path.isdir(path):
        return None
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(os.listdir(path)):
            z.write(os.path.join(path, name), name)
    return buf.getvalue()


def host_version(host):
    """`host --version`'s build identity ("0.1.0 (git ...)"), or a one-line reason it has none."""
    try:
        p = subprocess.run([host, "--version"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"cannot run {host}: {e}"
    out = p.stdout.strip()
    if p.returncode != 0 or not out.startswith("wbc_host "):
        return f"{host} --version: exit {p.returncode}: {(p.stderr.strip().splitlines() or [out])[-1]}"
    return out[len("wbc_host "):]
