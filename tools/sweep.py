#!/usr/bin/python3
"""Obstacle sweep over wbc_host runs: a grid of obstacle height x tilt_x x tilt_y x controller x
backend on configs/scenes/step_obstacle.xml, run in parallel on all cores, with a progress line.
A negative height is a step-down: configs/scenes/step_down.xml with the pit that deep (untilted
only; tilted negative heights are skipped).
Writes OUT/sweep.csv (one summary per run), OUT/margins.md (per controller, tilt and backend: the
largest height up to which every run succeeded) and OUT/heatmap.png (success and peak force /
weight).

    /usr/bin/python3 tools/sweep.py --heights 0,0.01,0.02,0.03,0.04,0.05 --out out/sweep
    /usr/bin/python3 tools/sweep.py --heights 0.05 --tilt-x 0,10,20 --controllers impedance
    /usr/bin/python3 tools/sweep.py --heights=-0.04,-0.03,-0.02,-0.01,0   # step-downs
    /usr/bin/python3 tools/sweep.py ... --set tasks.swing_kp=100 --set tasks.swing_kd=20

Extra --set options go to every run. Controllers: qp_only (walk_qp_only.xml), impedance
(walk_impedance.xml), touchdown (walk_touchdown.xml: impedance + late-contact guard). Backends:
mujoco, bullet (--backends mujoco,bullet).
"""
import argparse
import csv
import itertools
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GRAPHS = {"qp_only": "configs/graphs/walk_qp_only.xml", "impedance": "configs/graphs/walk_impedance.xml",
          "touchdown": "configs/graphs/walk_touchdown.xml"}


def floats(text):
    return [float(x) for x in text.split(",") if x.strip()]


def run_one(host, job, extra, tmp):
    h, tx, ty, ctrl, backend = job
    summary = os.path.join(tmp, f"{ctrl}_{backend}_{h}_{tx}_{ty}.json")
    cmd = [host, GRAPHS[ctrl], "--quiet", "--summary", summary, "--set", f"sim.backend={backend}"]
    if h < 0:
        cmd += ["--set", "sim.scene=configs/scenes/step_down.xml", "--set", f"sim.scene.ground_z={h}"]
    else:
        cmd += ["--set", "sim.scene=configs/scenes/step_obstacle.xml",
                "--set", f"sim.scene.obstacle.height={h}",
                "--set", f"sim.scene.obstacle.tilt_x_deg={tx}",
                "--set", f"sim.scene.obstacle.tilt_y_deg={ty}"]
    for s in extra:
        cmd += ["--set", s]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    row = {"height_m": h, "tilt_x_deg": tx, "tilt_y_deg": ty, "controller": ctrl, "backend": backend,
           "exit_code": p.returncode}
    if p.returncode != 0 or not os.path.exists(summary):
        row["error"] = (p.stderr.strip().splitlines() or ["?"])[-1]
        return row
    with open(summary) as f:
        s = json.load(f)
    w = s.get("robot_weight_n") or 1.0
    peak = s.get("peak_foot_force_z_n") or {}
    row.update({
        "success": s.get("success"), "fell": s.get("fell"), "fall_time_s": s.get("fall_time_s"),
        "steps_completed": s.get("steps_completed"), "steps_planned": s.get("steps_planned"),
        "max_base_tilt_deg": s.get("max_base_tilt_deg"),
        "peak_force_over_weight": max(peak.values()) / w if peak else None,
        "qp_failures": (s.get("qp") or {}).get("failures"), "realtime_factor": s.get("realtime_factor"),
        "landing_peak_over_weight_max": s.get("landing_peak_over_weight_max"),
        "landing_contact_losses_total": s.get("landing_contact_losses_total"),
        "landing_slip_max_m": s.get("landing_slip_max_m"),
    })
    return row


def margins(rows):
    """Per controller, backend and tilt: the margin (the largest height such that every height from
    0 up to it succeeded; for step-downs the deepest pit such that every depth down to it
    succeeded) and every height that succeeded."""
    out = ["| controller | backend | tilt x (deg) | tilt y (deg) | margin: all heights up to (m) | "
           "step-down margin: all depths down to (m) | succeeded at (m) | landing peak / weight, max | "
           "contact losses, max | slip (m), max |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    keys = sorted({(r["controller"], r["backend"], r["tilt_x_deg"], r["tilt_y_deg"]) for r in rows})
    for k in keys:
        runs = sorted((r["height_m"], bool(r.get("success"))) for r in rows
                      if (r["controller"], r["backend"], r["tilt_x_deg"], r["tilt_y_deg"]) == k)
        def reach(seq):
            m = None
            for h, ok in seq:
                if not ok:
                    break
                m = h
            return "none" if m is None else f"{m:g}"
        up = reach([r for r in runs if r[0] >= 0])
        down = reach([r for r in reversed(runs) if r[0] <= 0]) if any(h < 0 for h, _ in runs) else "-"
        good = ", ".join(f"{h:g}" for h, ok in runs if ok) or "none"
        group = [r for r in rows if (r["controller"], r["backend"], r["tilt_x_deg"], r["tilt_y_deg"]) == k]
        def worst(key, fmt):
            vals = [r.get(key) for r in group if r.get(key) is not None]
            return fmt.format(max(vals)) if vals else "-"
        out.append(f"| {k[0]} | {k[1]} | {k[2]:g} | {k[3]:g} | {up} | {down} | {good} | "
                   f"{worst('landing_peak_over_weight_max', '{:.2f}')} | "
                   f"{worst('landing_contact_losses_total', '{:d}')} | {worst('landing_slip_max_m', '{:.3f}')} |")
    return "\n".join(out) + "\n"


def heatmap(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = sorted({(r["controller"], r["backend"]) for r in rows})
    heights = sorted({r["height_m"] for r in rows})
    tilts = sorted({(r["tilt_x_deg"], r["tilt_y_deg"]) for r in rows})
    fig, axes = plt.subplots(2, len(groups), figsize=(4 + 3 * len(groups), 7), squeeze=False)
    for gi, g in enumerate(groups):
        for mi, metric in enumerate(("success", "peak_force_over_weight")):
            grid = [[float("nan")] * len(heights) for _ in tilts]
            for r in rows:
                if (r["controller"], r["backend"]) != g or r.get(metric) is None:
                    continue
                v = r[metric]
                grid[tilts.index((r["tilt_x_deg"], r["tilt_y_deg"]))][heights.index(r["height_m"])] = float(v)
            ax = axes[mi][gi]
            im = ax.imshow(grid, aspect="auto", origin="lower", cmap="RdYlGn" if mi == 0 else "viridis",
                           vmin=0 if mi == 0 else None, vmax=1 if mi == 0 else None)
            ax.set_xticks(range(len(heights)), [f"{h:g}" for h in heights])
            ax.set_yticks(range(len(tilts)), [f"{a:g},{b:g}" for a, b in tilts])
            ax.set_xlabel("obstacle height [m] (< 0: step-down)")
            ax.set_ylabel("tilt x,y [deg]")
            ax.set_title(f"{g[0]} / {g[1]}: {'success' if mi == 0 else 'peak force / weight'}", fontsize=9)
            fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--heights", default="0,0.01,0.02,0.03,0.04,0.05")
    ap.add_argument("--tilt-x", default="0")
    ap.add_argument("--tilt-y", default="0")
    ap.add_argument("--controllers", default="qp_only,impedance")
    ap.add_argument("--backends", default="mujoco")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--out", default="out/sweep")
    ap.add_argument("--host", default=os.path.join(ROOT, "build/bin/wbc_host"))
    ap.add_argument("--set", action="append", default=[], help="NAME.PARAM=VALUE for every run")
    a = ap.parse_args()
    ctrls = a.controllers.split(",")
    for c in ctrls:
        if c not in GRAPHS:
            sys.exit(f"--controllers: unknown controller '{c}' (known: {', '.join(GRAPHS)})")
    if not os.path.exists(a.host):
        sys.exit(f"--host: {a.host} not found (build first)")
    jobs = [j for j in itertools.product(floats(a.heights), floats(a.tilt_x), floats(a.tilt_y), ctrls,
                                         a.backends.split(",")) if j[0] >= 0 or (j[1] == 0 and j[2] == 0)]
    os.makedirs(a.out, exist_ok=True)
    rows, t0 = [], time.time()
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(a.jobs) as pool:
        futures = [pool.submit(run_one, a.host, j, a.set, tmp) for j in jobs]
        for i, f in enumerate(as_completed(futures), 1):
            rows.append(f.result())
            ok = sum(1 for r in rows if r.get("success"))
            print(f"\r[sweep] {i}/{len(jobs)} runs, {ok} succeeded, {time.time() - t0:.0f} s", end="", file=sys.stderr)
    print(file=sys.stderr)
    rows.sort(key=lambda r: (r["controller"], r["backend"], r["tilt_x_deg"], r["tilt_y_deg"], r["height_m"]))
    fields = sorted({k for r in rows for k in r}, key=lambda k: list(rows[0].keys()).index(k) if k in rows[0] else 99)
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "margins.md"), "w") as f:
        f.write(margins(rows))
    heatmap(rows, os.path.join(a.out, "heatmap.png"))
    errors = [r for r in rows if r.get("error")]
    for r in errors:
        print(f"[sweep] error: {r['controller']} {r['backend']} h={r['height_m']}: {r['error']}", file=sys.stderr)
    print(open(os.path.join(a.out, "margins.md")).read())
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
