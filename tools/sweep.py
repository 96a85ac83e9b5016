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

Monte Carlo over random uneven courses (tools/uneven_course.py, seeds 1..N, each run
--course-steps footsteps on OUT/courses/seed_S.xml): success rate and landing metrics per
controller and backend in OUT/monte_carlo.csv, OUT/monte_carlo.md and OUT/monte_carlo.png.

    /usr/bin/python3 tools/sweep.py --courses 100 --course-max-height 0.04 --course-max-tilt 10 \
        --controllers qp_only,impedance --backends mujoco,bullet --out out/mc

Push margins (tools/push_margins.py): per push direction x phase of a step, the largest impulse
survived (bisection), in OUT/push_margins.md, OUT/push_margins.png and OUT/push_sweep.csv.

    /usr/bin/python3 tools/sweep.py --pushes --controllers impedance,stabilized --out out/push

On a Dask distributed cluster (--scheduler tcp://HOST:PORT; tools/cluster/cluster_local.sh N
starts one here) each run is a task; the rows are those of the local run (timings aside). Every
result is appended to the CSV as it arrives; --resume skips the run ids the CSV already holds.
A run that crashes or outlives --run-timeout is a row with its error and stderr tail. See the
README, "Running sweeps on a cluster".

    /usr/bin/python3 tools/sweep.py --heights 0,0.02,0.04 --scheduler tcp://127.0.0.1:8786 --out out/sweep
    /usr/bin/python3 tools/sweep.py --heights 0,0.02,0.04 --resume --out out/sweep   # after a ^C

Extra --set options go to every run. Controllers: qp_only (walk_qp_only.xml), impedance
(walk_impedance.xml), touchdown (walk_touchdown.xml: impedance + the planner waiting for a late foot),
stabilized (walk_stabilized.xml: impedance + the DCM stabiliser with step adjustment). Backends:
mujoco, bullet (--backends mujoco,bullet).
"""
import argparse
import itertools
import math
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import push_margins  # noqa: E402
import uneven_course  # noqa: E402
from cluster import runner as cluster  # noqa: E402
GRAPHS = {"qp_only": "configs/graphs/walk_qp_only.xml", "impedance": "configs/graphs/walk_impedance.xml",
          "touchdown": "configs/graphs/walk_touchdown.xml", "stabilized": "configs/graphs/walk_stabilized.xml"}


def floats(text):
    return [float(x) for x in text.split(",") if x.strip()]


def obstacle_sets(h, tx, ty):
    """The --set options of one obstacle (h >= 0) or step-down (h < 0) run."""
    if h < 0:
        return ["sim.scene=configs/scenes/step_down.xml", f"sim.scene.ground_z={h}"]
    return ["sim.scene=configs/scenes/step_obstacle.xml", f"sim.scene.obstacle.height={h}",
            f"sim.scene.obstacle.tilt_x_deg={tx}", f"sim.scene.obstacle.tilt_y_deg={ty}"]


def spec(a, key, ctrl, backend, sets, files=None):
    """One run of a sweep, as a plain value a worker can take (tools/cluster/run.py)."""
    files = files or {}
    return {"id": cluster.run_id(ctrl, backend, key, GRAPHS[ctrl], sets, a.set, files), "key": key,
            "controller": ctrl, "graph": GRAPHS[ctrl], "backend": backend, "sets": sets, "files": files}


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


def run_all(a, specs, key_fields, csv_name, what):
    """Runs the specs where a asks (local cores or a Dask cluster); rows in OUT/csv_name."""
    r = cluster.make_runner(a, os.path.join(a.out, csv_name), cluster.fields_for(key_fields), what)
    try:
        r.start_progress(what, len(specs))
        rows = r.map(specs)
    finally:
        r.stop_progress()
        r.close()
    r.results.finish()
    return rows


def report_errors(rows, what):
    errors = [r for r in rows if r.get("error")]
    for r in errors:
        print(f"[{what}] error: {r['run_id']}: {r['error']}", file=sys.stderr)
        for line in (r.get("stderr_tail") or "").splitlines():
            print(f"    {line}", file=sys.stderr)
    return 1 if errors else 0


def monte_carlo(a, ctrls):
    """Random courses, seeds 1..a.courses: every controller and backend on each."""
    cdir = os.path.join(a.out, "courses")
    os.makedirs(cdir, exist_ok=True)
    specs = []
    for seed in range(1, a.courses + 1):
        boxes = uneven_course.course(seed, a.course_steps, boxes=a.course_boxes, max_height=a.course_max_height,
                                     min_height=min(0.01, a.course_max_height), max_tilt=a.course_max_tilt,
                                     span=a.course_span)
        text = uneven_course.scene_xml(boxes, f"tools/sweep.py --courses: seed {seed}")
        with open(os.path.join(cdir, f"seed_{seed}.xml"), "w") as f:  # to look at; each run carries its own
            f.write(text)
        for c, b in itertools.product(ctrls, a.backends.split(",")):
            specs.append(spec(a, {"seed": seed}, c, b, ["sim.scene={dir}/course.xml", f"planner.steps={a.course_steps}"],
                              {"course.xml": text}))
    rows = run_all(a, specs, ["seed"], "monte_carlo.csv", "courses")
    rows.sort(key=lambda r: (r["controller"], r["backend"], r["seed"]))
    groups = sorted({(r["controller"], r["backend"]) for r in rows})
    med = lambda v: sorted(v)[len(v) // 2] if v else float("nan")  # noqa: E731
    lines = [f"{a.courses} random courses (tools/uneven_course.py: {a.course_boxes} boxes, heights 0.01-"
             f"{a.course_max_height:g} m, tilts up to {a.course_max_tilt:g} deg, {a.course_steps} steps)\n",
             "| controller | backend | success rate | steps completed, median | landing peak / weight, median (max) "
             "| contact losses, median | slip (mm), median |", "|---|---|---|---|---|---|---|"]
    for g in groups:
        rs = [r for r in rows if (r["controller"], r["backend"]) == g]
        ok = sum(1 for r in rs if r.get("success"))
        peaks = [r["landing_peak_over_weight_max"] for r in rs if r.get("landing_peak_over_weight_max") is not None]
        losses = [r["landing_contact_losses_total"] for r in rs if r.get("landing_contact_losses_total") is not None]
        slips = [1000 * r["landing_slip_max_m"] for r in rs if r.get("landing_slip_max_m") is not None]
        steps = [r["steps_completed"] for r in rs if r.get("steps_completed") is not None]
        lines.append(f"| {g[0]} | {g[1]} | {ok}/{len(rs)} ({100.0 * ok / len(rs):.0f} %) | {med(steps)} | "
                     f"{med(peaks):.2f} ({max(peaks, default=float('nan')):.2f}) | {med(losses)} | {med(slips):.0f} |")
    with open(os.path.join(a.out, "monte_carlo.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    names = [f"{c}\n{b}" for c, b in groups]
    rates = [100.0 * sum(1 for r in rows if (r["controller"], r["backend"]) == g and r.get("success")) /
             max(1, sum(1 for r in rows if (r["controller"], r["backend"]) == g)) for g in groups]
    ax[0].bar(names, rates, color=["tab:blue" if g[0] == "qp_only" else "tab:orange" for g in groups])
    ax[0].set_ylabel("success rate [%]")
    ax[0].set_ylim(0, 100)
    ax[0].set_title(f"{a.courses} random courses")
    for g in groups:
        rs = [r for r in rows if (r["controller"], r["backend"]) == g]
        ax[1].plot([r["seed"] for r in rs], [r.get("landing_peak_over_weight_max") or float("nan") for r in rs],
                   "o", ms=3, label=f"{g[0]} / {g[1]}")
    ax[1].set_xlabel("course seed")
    ax[1].set_ylabel("landing peak / weight, max over the walk")
    ax[1].legend(fontsize=7)
    ax[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "monte_carlo.png"), dpi=90)
    print(open(os.path.join(a.out, "monte_carlo.md")).read())
    return report_errors(rows, "courses")


def join_negative_lists(argv):
    """`--tilt-x -20,0,20` as `--tilt-x=-20,0,20`: argparse takes a value that starts with a minus and
    is not one plain number for an option ("expected one argument"). No option of this tool's is
    named like a number, so a token that starts with a minus and a digit is always a value."""
    out, i = [], 0
    while i < len(argv):
        if argv[i].startswith("--") and "=" not in argv[i] and i + 1 < len(argv) and re.match(r"-\.?\d", argv[i + 1]):
            out.append(argv[i] + "=" + argv[i + 1])
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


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
    ap.add_argument("--scheduler", help="tcp://HOST:PORT of a Dask distributed scheduler: run there, not locally")
    ap.add_argument("--resume", action="store_true", help="keep the rows already in OUT's CSV, run only the rest")
    ap.add_argument("--run-timeout", type=float, default=900.0, help="s of wall time before a run is killed")
    ap.add_argument("--logs", action="store_true", help="keep every run's --log directory in OUT/logs/RUN_ID")
    ap.add_argument("--courses", type=int, default=0, help="Monte Carlo: this many random courses (seeds 1..N)")
    ap.add_argument("--course-max-height", type=float, default=0.04, help="m")
    ap.add_argument("--course-max-tilt", type=float, default=10.0, help="deg")
    ap.add_argument("--course-boxes", type=int, default=10)
    ap.add_argument("--course-steps", type=int, default=16)
    ap.add_argument("--course-span", type=float, default=0.3, help="probability of a box under two footprints")
    ap.add_argument("--pushes", action="store_true", help="push margins instead of obstacles")
    ap.add_argument("--push-directions", default="0,45,90,135,180,225,270,315", help="deg, world frame")
    ap.add_argument("--push-phases", default="0.05,0.2,0.4,0.6,0.75,0.9", help="fractions of the pushed step")
    ap.add_argument("--push-step", type=int, default=2, help="the pushed footstep (from 0)")
    ap.add_argument("--push-step-time", type=float, default=0.7, help="s: planner.step_time of the runs")
    ap.add_argument("--push-initial-ds", type=float, default=1.0, help="s: planner.initial_double_support")
    ap.add_argument("--push-duration", type=float, default=0.1, help="s")
    ap.add_argument("--push-max-impulse", type=float, default=60.0, help="N·s: the bisection's upper end")
    ap.add_argument("--push-resolution", type=float, default=0.5, help="N·s")
    a = ap.parse_args(join_negative_lists(sys.argv[1:]))
    for opt in ("heights", "tilt_x", "tilt_y", "push_directions", "push_phases"):
        text = getattr(a, opt)
        try:
            values = floats(text)
        except ValueError:
            values = []
        if not values or not all(math.isfinite(v) for v in values):
            sys.exit(f"--{opt.replace('_', '-')}: expects numbers separated by commas, got '{text}'")
    for b in a.backends.split(","):
        if b not in ("mujoco", "bullet"):
            sys.exit(f"--backends: unknown backend '{b}' (known: mujoco, bullet)")
    ctrls = a.controllers.split(",")
    for c in ctrls:
        if c not in GRAPHS:
            sys.exit(f"--controllers: unknown controller '{c}' (known: {', '.join(GRAPHS)})")
    if not os.path.exists(a.host):
        sys.exit(f"--host: {a.host} not found (build first)")
    if a.run_timeout <= 0:
        sys.exit("--run-timeout: expects a positive number of seconds")
    os.makedirs(a.out, exist_ok=True)
    try:
        if a.courses:
            return monte_carlo(a, ctrls)
        if a.pushes:
            return push_margins.sweep(a, ctrls, spec, cluster)
        return obstacles(a, ctrls)
    except cluster.SweepError as e:
        print(f"sweep.py: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\nsweep.py: interrupted; the runs done are in {a.out}; the same command with --resume goes on",
              file=sys.stderr)
        return 130


def obstacles(a, ctrls):
    specs = [spec(a, {"height_m": h, "tilt_x_deg": tx, "tilt_y_deg": ty}, c, b, obstacle_sets(h, tx, ty))
             for h, tx, ty, c, b in itertools.product(floats(a.heights), floats(a.tilt_x), floats(a.tilt_y), ctrls,
                                                      a.backends.split(",")) if h >= 0 or (tx == 0 and ty == 0)]
    rows = run_all(a, specs, ["height_m", "tilt_x_deg", "tilt_y_deg"], "sweep.csv", "sweep")
    rows.sort(key=lambda r: (r["controller"], r["backend"], r["tilt_x_deg"], r["tilt_y_deg"], r["height_m"]))
    with open(os.path.join(a.out, "margins.md"), "w") as f:
        f.write(margins(rows))
    heatmap(rows, os.path.join(a.out, "heatmap.png"))
    print(open(os.path.join(a.out, "margins.md")).read())
    return report_errors(rows, "sweep")


if __name__ == "__main__":
    sys.exit(main())
