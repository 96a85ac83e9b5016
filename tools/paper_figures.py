#!/usr/bin/python3
"""Figures like the paper's 4-6 and its energy / impact table, from two wbc_host --log
directories of the same scenario: one of walk_qp_only.xml, one of walk_impedance.xml.

    /usr/bin/python3 tools/paper_figures.py QP_ONLY_LOG IMPEDANCE_LOG [--foot right] [-o OUT]

Writes OUT/fig4_contact_force.png (the foot's F/T z with and without impedance),
OUT/fig5_swing_z.png (swing-sole z position, velocity, acceleration: actual, planned, modified),
OUT/fig6_foot_roll.png (sole roll angle, rate, acceleration) and OUT/table.md (energy
sum |tau . qd| dt over the run and peak F/T z force per controller).
"""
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("qp_only_log")
    ap.add_argument("impedance_log")
    ap.add_argument("--foot", default="right", choices=["left", "right"])
    ap.add_argument("-o", "--out", default="out/figures")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    f = a.foot
    runs = {"QP only": a.qp_only_log, "with impedance": a.impedance_log}
    st = {k: read(os.path.join(v, "tasks.status.csv")) for k, v in runs.items()}
    sim = {k: read(os.path.join(v, "sim.state.csv")) for k, v in runs.items()}

    # Fig. 4: contact force of the foot.
    fig, ax = plt.subplots(figsize=(9, 4))
    for k, s in st.items():
        ax.plot(s["time"], s[f + "_fz"], label=k)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{f} F/T z [N]")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("contact force")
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
    print(open(os.path.join(a.out, "table.md")).read())


if __name__ == "__main__":
    main()
