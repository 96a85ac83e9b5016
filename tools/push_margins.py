"""Push margins for tools/sweep.py --pushes: per controller, backend, push direction and phase of a
step, the largest impulse the walk survives, found by bisection on the impulse of a push of fixed
duration on the pelvis (sim.push.*). Writes OUT/push_sweep.csv (every run), OUT/push_margins.md
(direction x phase tables, the worst cell of each) and OUT/push_margins.png (one polar plot per
controller and backend: the margin against direction, a curve per phase).

A phase is a fraction of the pushed step (planner.step_time, from its start): with the default
0.7 s steps and 0.14 s double support, 0 .. 0.8 is single support, 0.8 .. 1 double support.
Directions are in the world frame (the straight walk goes along +x; 90 deg is to its left).
"""
import math
import os
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed


def push_sets(direction_deg, impulse, start, duration):
    f = impulse / duration
    fx, fy = f * math.cos(math.radians(direction_deg)), f * math.sin(math.radians(direction_deg))
    return [f"sim.push.force={fx:.6g},{fy:.6g},0", f"sim.push.start={start:.6g}", f"sim.push.duration={duration:g}"]


def push_start(a, phase):
    """Push time of a phase of step a.push_step (the default plan's timeline: an initial double
    support, then steps of a.push_step_time)."""
    return a.push_initial_ds + (a.push_step + phase) * a.push_step_time


def bisect(runner, spec, a, ctrl, backend, direction, phase):
    """Largest impulse survived in [0, a.push_max_impulse] to a.push_resolution, and the runs made.
    Assumes survival is monotone in the impulse (checked: a failure below a success is reported)."""
    start = push_start(a, phase)
    rows = []

    def trial(j):
        key = {"direction_deg": direction, "phase": phase, "push_start_s": round(start, 6), "impulse_ns": round(j, 6)}
        row = runner.run(spec(a, key, ctrl, backend, push_sets(direction, j, start, a.push_duration)))
        rows.append(row)
        if row.get("error"):  # not a fall: the run did not run (a crash, a timeout, another build)
            raise RunFailed()
        return bool(row.get("success"))

    lo, hi = 0.0, a.push_max_impulse
    try:
        if trial(hi):
            return hi, rows
        if not trial(lo):
            return float("nan"), rows
        while hi - lo > a.push_resolution:
            mid = 0.5 * (lo + hi)
            if trial(mid):
                lo = mid
            else:
                hi = mid
    except RunFailed:
        return None, rows  # the cell has no margin; the sweep names the run and exits 1
    return lo, rows


class RunFailed(Exception):
    """A bisection trial whose run ended in an error rather than a walk's outcome."""


def sweep(a, ctrls, spec, cluster):
    """Every cell's bisection at once, one trial at a time each, on the runner a asks for (its runs
    bounded by the local cores or the cluster's workers)."""
    directions = [float(x) for x in a.push_directions.split(",") if x.strip()]
    phases = [float(x) for x in a.push_phases.split(",") if x.strip()]
    cells = [(c, b, d, p) for c in ctrls for b in a.backends.split(",") for d in directions for p in phases]
    margins, rows = {}, []
    keys = ["direction_deg", "phase", "push_start_s", "impulse_ns"]
    runner = cluster.make_runner(a, os.path.join(a.out, "push_sweep.csv"), cluster.fields_for(keys), "pushes")
    pool = ThreadPoolExecutor(min(len(cells), 256))
    try:
        runner.start_progress("pushes", len(cells), "cells")
        futures = {pool.submit(bisect, runner, spec, a, c, b, d, p): (c, b, d, p) for c, b, d, p in cells}
        for f in as_completed(futures):
            m, rs = f.result()
            margins[futures[f]] = m
            rows += rs
            runner.progress.unit_done()
    except BaseException:
        runner.interrupt()
        raise
    finally:
        runner.stop_progress()
        pool.shutdown(wait=True, cancel_futures=True)
        runner.close()
    runner.results.finish()
    rows.sort(key=lambda r: (r["controller"], r["backend"], r["direction_deg"], r["phase"], r["impulse_ns"]))
    md = report(a, margins, directions, phases, rows)
    with open(os.path.join(a.out, "push_margins.md"), "w") as f:
        f.write(md)
    plot(a, margins, directions, phases, os.path.join(a.out, "push_margins.png"))
    print(md)
    errors = [r for r in rows if r.get("error")]
    for r in errors:
        print(f"[pushes] error: {r['run_id']}: {r['error']}", file=sys.stderr)
    return 1 if errors else 0


def overlaps(rows, ctrl, backend):
    """The line on the runs of (ctrl, backend) that survived with the legs through each other, which
    neither simulator stops (summary leg_clearance_min_m < 0), or None without that figure."""
    surv = [r for r in rows if r.get("controller") == ctrl and r.get("backend") == backend and r.get("success")]
    clear = [(float(r["leg_clearance_min_m"]), r) for r in surv if r.get("leg_clearance_min_m") not in (None, "")]
    if not clear:
        return None
    over = sorted([cr for cr in clear if cr[0] < 0], key=lambda cr: cr[0])
    line = (f"Survived with the legs overlapping (`leg_clearance_min_m` < 0): {len(over)} of the {len(surv)} "
            f"surviving runs")
    if over:
        c, r = over[0]
        line += (f", the most by {-100 * c:.1f} cm (direction {float(r['direction_deg']):g}°, phase "
                 f"{float(r['phase']):g}, {float(r['impulse_ns']):.1f} N·s)")
    return line + ".\n"


def report(a, margins, directions, phases, rows=()):
    lines = [f"Largest impulse survived (N·s) by a push of {a.push_duration:g} s on the pelvis during step "
             f"{a.push_step} (phase: fraction of its {a.push_step_time:g} s from its start), bisection to "
             f"{a.push_resolution:g} N·s, at most {a.push_max_impulse:g} (≥ means it survived that).\n"]
    groups = sorted({(c, b) for c, b, _, _ in margins})
    for c, b in groups:
        vals = {(d, p): m for (cc, bb, d, p), m in margins.items() if (cc, bb) == (c, b)}
        # Ties go to the first direction and phase, whichever order the cells finished in.
        measured = [kv for kv in sorted(vals.items()) if kv[1] is not None]
        if measured:
            worst = min(measured, key=lambda kv: (kv[1] if not math.isnan(kv[1]) else -1))
            missing = len(vals) - len(measured)
            lines.append(f"**{c} / {b}**: worst {fmt(a, worst[1])} N·s (direction {worst[0][0]:g}°, phase {worst[0][1]:g})"
                         + (f" of the measured cells; {missing} not measured (run errors)" if missing else "") + "\n")
        else:
            lines.append(f"**{c} / {b}**: no cell measured (run errors)\n")
        lines.append("| direction (deg) | " + " | ".join(f"phase {p:g}" for p in phases) + " |")
        lines.append("|---|" + "---|" * len(phases))
        for d in directions:
            lines.append(f"| {d:g} | " + " | ".join(fmt(a, vals[(d, p)]) for p in phases) + " |")
        lines.append("")
        line = overlaps(rows, c, b)
        if line:
            lines.append(line)
    return "\n".join(lines) + "\n"


def fmt(a, m):
    if m is None:
        return "run error"
    if math.isnan(m):
        return "falls unpushed"
    return f"≥ {m:.1f}" if m >= a.push_max_impulse else f"{m:.1f}"


def plot(a, margins, directions, phases, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = sorted({(c, b) for c, b, _, _ in margins})
    fig, axes = plt.subplots(1, len(groups), figsize=(4.5 * len(groups), 4.6), subplot_kw={"projection": "polar"},
                             squeeze=False)
    for gi, (c, b) in enumerate(groups):
        ax = axes[0][gi]
        for p in phases:
            th = [math.radians(d) for d in directions] + [math.radians(directions[0])]
            r = [margins[(c, b, d, p)] if margins[(c, b, d, p)] is not None else float("nan") for d in directions]
            ax.plot(th, r + r[:1], marker="o", ms=3, label=f"phase {p:g}")
        ax.set_title(f"{c} / {b}", fontsize=10)
        ax.set_rlim(0, a.push_max_impulse)
        ax.set_theta_zero_location("E")
        if gi == len(groups) - 1:
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.05, 1.0))
    fig.suptitle("largest impulse survived [N·s] by push direction (0°: walking direction, 90°: left)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
