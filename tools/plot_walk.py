#!/usr/bin/python3
"""Walking overview from a wbc_host --log directory: CoM and ZMP (reference and measured), foot
heights (desired and actual), vertical foot forces, with the support phases shaded. With --map,
the footprints from above instead: the plan's (outlines, from the log's summary.json) against the
walked ones (filled: each sole 0.15 s after its touchdown, from tasks.status), with the CoM path.

    /usr/bin/python3 tools/plot_walk.py LOG_DIR [-o walk.png] [--map]
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbc_log import read_columns as read  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def find(log, suffix):
    for name in sorted(os.listdir(log)):
        if name.endswith(suffix):
            return os.path.join(log, name)
    sys.exit(f"plot_walk: no *{suffix} in {log} (run wbc_host with --log {log})")


SOLE = (0.20, 0.10)  # the sole's footprint (x, y), m: configs/robots/humanoid28.xml's contact points
COLOURS = {"left": "tab:blue", "right": "tab:red"}


def footprint(ax, x, y, yaw, foot, planned):
    from matplotlib.patches import Polygon

    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(x + c * dx - s * dy, y + s * dx + c * dy)
               for dx, dy in ((SOLE[0] / 2, SOLE[1] / 2), (-SOLE[0] / 2, SOLE[1] / 2), (-SOLE[0] / 2, -SOLE[1] / 2),
                              (SOLE[0] / 2, -SOLE[1] / 2))]
    if planned:
        ax.add_patch(Polygon(corners, closed=True, fill=False, ls="--", lw=1.0, ec=COLOURS[foot]))
    else:
        ax.add_patch(Polygon(corners, closed=True, fc=COLOURS[foot], alpha=0.35, ec="none"))


def footprint_map(log, out):
    path = os.path.join(log, "summary.json")
    if not os.path.exists(path):
        sys.exit(f"plot_walk: no summary.json in {log} (run wbc_host with --log {log})")
    summary = json.load(open(path))
    st = read(find(log, "tasks.status.csv"))
    t = st["time"]
    fig, ax = plt.subplots(figsize=(9, 8))
    for f in summary.get("planned_footsteps", []):
        footprint(ax, f["x"], f["y"], math.radians(f.get("yaw_deg", 0.0)), f["foot"], True)
    for land in summary.get("landings", []):
        if land.get("contact_time_s") is None:
            continue
        i = min(range(len(t)), key=lambda k: abs(t[k] - (land["contact_time_s"] + 0.15)))
        foot = land["foot"]
        footprint(ax, st[foot + "_x"][i], st[foot + "_y"][i], st[foot + "_yaw"][i], foot, False)
    ax.plot(st["com_x"], st["com_y"], "k", lw=0.8, label="CoM")
    ax.plot([], [], "--", color="gray", label="planned footprints")
    ax.plot([], [], "s", color="gray", alpha=0.4, label="walked (0.15 s after touchdown)")
    err = summary.get("footstep_error", {})
    title = f"footprints from above: {os.path.basename(os.path.abspath(log))}"
    if err:
        title += (f"\nfootstep error max {1000 * err['position_max_m']:.1f} mm, {err['yaw_max_deg']:.2f}°"
                  f" ({err.get('steps', 0)} steps); {summary.get('backend', '')}")
    ax.set_title(title)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("-o", "--output", default=None,
                    help="PNG file (default LOG/walk_overview.png, with --map LOG/footprints.png)")
    ap.add_argument("--map", action="store_true", help="the footprints from above, planned and walked")
    a = ap.parse_args()
    if a.map:
        footprint_map(a.log, a.output or os.path.join(a.log, "footprints.png"))
        return
    ref = read(find(a.log, ".com_ref.csv"))
    sup = read(find(a.log, ".support.csv"))
    st = read(find(a.log, "tasks.status.csv"))
    t = st["time"]

    fig, ax = plt.subplots(5, 1, figsize=(11, 13), sharex=True)
    for axis in ax:  # single support shaded: blue left support, orange right support
        start, phase = None, 0
        for ti, ph in zip(sup["time"] + [sup["time"][-1]], sup["phase"] + [0]):
            if ph != phase:
                if phase:
                    axis.axvspan(start, ti, color="tab:blue" if phase == 1 else "tab:orange", alpha=0.08)
                start, phase = ti, ph
    ax[0].plot(ref["time"], ref["com_x"], "k--", label="CoM x ref")
    ax[0].plot(t, st["com_x"], "k", label="CoM x")
    ax[0].plot(ref["time"], ref["zmp_x"], "r--", label="ZMP x ref")
    ax[0].plot(t, st["zmp_x"], "r", lw=0.6, label="ZMP x measured")
    ax[0].set_ylabel("x [m]")
    ax[1].plot(ref["time"], ref["com_y"], "k--", label="CoM y ref")
    ax[1].plot(t, st["com_y"], "k", label="CoM y")
    ax[1].plot(ref["time"], ref["zmp_y"], "r--", label="ZMP y ref")
    ax[1].plot(t, st["zmp_y"], "r", lw=0.6, label="ZMP y measured")
    ax[1].set_ylabel("y [m]")
    for foot, c in (("left", "tab:blue"), ("right", "tab:orange")):
        ax[2].plot(t, st[foot + "_des_z"], "--", color=c, label=foot + " sole z desired")
        ax[2].plot(t, st[foot + "_z"], color=c, label=foot + " sole z")
        ax[3].plot(t, st[foot + "_vz"], color=c, label=foot + " sole vz")
        ax[3].plot(t, st[foot + "_des_vz"], "--", color=c, label=foot + " sole vz desired")
        ax[4].plot(t, st[foot + "_fz"], color=c, label=foot + " F/T z")
    ax[2].set_ylabel("z [m]")
    ax[3].set_ylabel("vz [m/s]")
    ax[4].set_ylabel("force [N]")
    ax[4].set_xlabel("time [s]")
    for axis in ax:
        axis.grid(alpha=0.3)
        axis.legend(loc="upper left", fontsize=7, ncol=4)
    fig.suptitle("walking overview: " + os.path.abspath(a.log))
    fig.tight_layout()
    out = a.output or os.path.join(a.log, "walk_overview.png")
    fig.savefig(out, dpi=90)
    print(out)


if __name__ == "__main__":
    main()
