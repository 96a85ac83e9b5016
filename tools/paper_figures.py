#!/usr/bin/python3
"""Figures like the paper's 4-6 and its energy / impact table, from two wbc_host --log
directories of the same scenario: one of walk_qp_only.xml, one of walk_impedance.xml.

    /usr/bin/python3 tools/paper_figures.py QP_ONLY_LOG IMPEDANCE_LOG [--foot right] [-o OUT]
        [--summaries QP_ONLY.json IMPEDANCE.json]

Compare where both succeed (the paper: the 4 cm box). Writes OUT/fig4_contact_force.png (the foot's
F/T z with and without impedance, the robot's weight as a line, the foot's stance phases shaded and
double support labelled), OUT/fig5_swing_z.png (swing-sole z position, velocity, acceleration:
actual, planned, modified), OUT/fig6_foot_roll.png (sole roll angle, rate, acceleration: both runs,
and the impedance run's planned and modified roll) and OUT/table.md (energy sum |tau . qd| dt over
the run and peak F/T z force per controller; with --summaries, the runs' landing metrics too).
"""
import json
import math
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbc_log import read_columns as read  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def derivative(t, x):
    d = [0.0] * len(x)
    for i in range(1, len(x) - 1):
        d[i] = (x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1])
    if len(x) > 1:
        d[0], d[-1] = d[1], d[-2]
    return d


def energy(sim):
    n = sum(1 for k in sim if k.startswith("tau"))
    t = sim["time"]
    e = 0.0
    for i in range(1, len(t)):
        dt = t[i] - t[i - 1]
        e += dt * sum(abs(sim[f"tau{j}"][i] * sim[f"qd{j}"][i]) for j in range(n))
    return e


def support_spans(sup, foot):
    """(start, end, double) intervals where `foot` is in support in planner.support."""
    spans, start, dbl = [], None, False
    t = sup["time"]
    for i in range(len(t)):
        on = sup[foot + "_support"][i] > 0.5
        both = sup["left_support"][i] > 0.5 and sup["right_support"][i] > 0.5
        if on and start is None:
            start, dbl = t[i], both
        elif start is not None and (not on or both != dbl):
            spans.append((start, t[i], dbl))
            start, dbl = (t[i], both) if on else (None, False)
    if start is not None:
        spans.append((start, t[-1], dbl))
    return spans


def roll_of(qw, qx, qy, qz):
    return [math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)) for w, x, y, z in zip(qw, qx, qy, qz)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("qp_only_log")
    ap.add_argument("impedance_log")
    ap.add_argument("--foot", default="right", choices=["left", "right"])
    ap.add_argument("-o", "--out", default="out/figures")
    ap.add_argument("--summaries", nargs=2, metavar=("QP_ONLY_JSON", "IMPEDANCE_JSON"),
                    help="the runs' --summary files: their landing metrics go into table.md")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    f = a.foot
    runs = {"QP only": a.qp_only_log, "with impedance": a.impedance_log}
    st = {k: read(os.path.join(v, "tasks.status.csv")) for k, v in runs.items()}
    sim = {k: read(os.path.join(v, "sim.state.csv")) for k, v in runs.items()}

    # Fig. 4: contact force of the foot, its stance phases (the plan's) shaded, the weight as a line.
    fig, ax = plt.subplots(figsize=(9, 4))
    sup = read(os.path.join(a.impedance_log, "planner.support.csv"))
    for t0, t1, dbl in support_spans(sup, f):
        ax.axvspan(t0, t1, color="0.75" if dbl else "0.9", lw=0)
        if dbl:
            ax.text(0.5 * (t0 + t1), 0.97, "DS", transform=ax.get_xaxis_transform(), ha="center", va="top", fontsize=7)
    summaries = [json.load(open(p)) for p in a.summaries] if a.summaries else []
    weight = next((x["robot_weight_n"] for x in summaries if "robot_weight_n" in x), None)
    if weight:
        ax.axhline(weight, color="k", ls=":", lw=1, label=f"weight {weight:.0f} N")
    for k, s in st.items():
        ax.plot(s["time"], s[f + "_fz"], label=k)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{f} F/T z [N]")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(f"contact force ({f} foot's stance shaded, DS: double support)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig4_contact_force.png"), dpi=90)

    # Fig. 5 and 6: the impedance run's swing foot, actual vs planned vs modified.
    imp = runs["with impedance"]
    s = st["with impedance"]
    plan = read(os.path.join(imp, "planner.swing_ref.csv"))
    mod = read(os.path.join(imp, "impedance.swing_ref.csv"))
    t = s["time"]
    foot_id = 0 if f == "left" else 1
    mask = [p == foot_id for p in plan["foot"]]

    def masked(v):
        return [x if m else float("nan") for x, m in zip(v, mask)]

    z, vz = s[f + "_z"], s[f + "_vz"]
    series = [
        ("z [m]", z, plan["z"], mod["z"]),
        ("vz [m/s]", vz, plan["vz"], mod["vz"]),
        ("az [m/s²]", derivative(t, vz), plan["az"], mod["az"]),
    ]
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for axis, (label, actual, planned, modified) in zip(ax, series):
        axis.plot(t, actual, "k", label="actual")
        axis.plot(plan["time"], masked(planned), "b--", label="planned")
        axis.plot(mod["time"], masked(modified), "r", lw=0.8, label="modified")
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8)
    ax[0].set_title(f"{f} swing sole, with impedance")
    ax[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig5_swing_z.png"), dpi=90)

    roll = s[f + "_roll"]
    rate = derivative(t, roll)
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for axis, (label, v) in zip(ax, [("roll [rad]", roll), ("roll rate [rad/s]", rate),
                                     ("roll acceleration [rad/s²]", derivative(t, rate))]):
        for k, sk in st.items():
            tr = sk[f + "_roll"]
            if label.startswith("roll rate"):
                tr = derivative(sk["time"], tr)
            elif label.startswith("roll acc"):
                tr = derivative(sk["time"], derivative(sk["time"], tr))
            axis.plot(sk["time"], tr, label=k)
        if label.startswith("roll [rad]"):
            axis.plot(plan["time"], masked(roll_of(plan["qw"], plan["qx"], plan["qy"], plan["qz"])), "b--", lw=0.8,
                      label="planned")
            axis.plot(mod["time"], masked(roll_of(mod["qw"], mod["qx"], mod["qy"], mod["qz"])), "r", lw=0.8,
                      label="modified")
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8)
    ax[0].set_title(f"{f} sole roll")
    ax[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig6_foot_roll.png"), dpi=90)

    with open(os.path.join(a.out, "table.md"), "w") as out:
        out.write("| controller | energy sum |tau . qd| dt [J] | peak F/T z, " + f + " foot [N] | duration [s] |\n")
        out.write("|---|---|---|---|\n")
        for k in runs:
            out.write(f"| {k} | {energy(sim[k]):.1f} | {max(st[k][f + '_fz']):.0f} | {sim[k]['time'][-1]:.2f} |\n")
        if summaries:
            out.write("\n| controller | success | landing peak / weight, max | contact losses | slip, max [mm] |\n")
            out.write("|---|---|---|---|---|\n")
            for k, x in zip(runs, summaries):
                out.write(f"| {k} | {x.get('success')} | {x.get('landing_peak_over_weight_max', float('nan')):.2f} | "
                          f"{x.get('landing_contact_losses_total')} | {1000 * x.get('landing_slip_max_m', float('nan')):.1f} |\n")
    print(open(os.path.join(a.out, "table.md")).read())


if __name__ == "__main__":
    main()
