#!/usr/bin/python3
"""Cross-validation of the simulator backends: runs one graph with sim.backend=mujoco and with
sim.backend=bullet (same parameters otherwise), and writes OUT/report.md and OUT/crossval.png:
per signal the RMS and largest difference between the two runs (CoM when the graph has a task
set, base position and orientation, vertical foot forces, joint torques), the time the runs
diverge (base 1 cm or 2 degrees apart, or one falls), and both summaries' key figures.

    /usr/bin/python3 tools/wbc_crossval.py configs/graphs/stand.xml --out out/crossval_stand
    /usr/bin/python3 tools/wbc_crossval.py configs/graphs/walk_impedance.xml \\
        --set sim.scene=configs/scenes/step_obstacle.xml --out out/crossval_obstacle

Exit status 0 when both runs finished (whatever they did), 1 when a run failed, 2 on bad usage.
"""
import argparse
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wbc_log import read_columns  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BACKENDS = ("mujoco", "bullet")
DIVERGE_POS_M, DIVERGE_ANGLE_DEG = 0.01, 2.0


def run(host, graph, backend, sets, out):
    log = os.path.join(out, backend)
    cmd = [host, graph, "--quiet", "--log", log, "--summary", os.path.join(out, backend + ".json"),
           "--set", f"sim.backend={backend}"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    return backend, p.returncode, p.stderr.strip()


def rpy(qw, qx, qy, qz):
    roll = math.atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (qw * qy - qz * qx))))
    yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    return [math.degrees(a) for a in (roll, pitch, yaw)]


def signals(log):
    st = read_columns(os.path.join(log, "sim.state.csv"))
    out = {"time": st["time"]}
    for k in ("base_x", "base_y", "base_z"):
        out[k + " [m]"] = st[k]
    angles = [rpy(*q) for q in zip(st["base_qw"], st["base_qx"], st["base_qy"], st["base_qz"])]
    for i, n in enumerate(("roll", "pitch", "yaw")):
        out[f"base {n} [deg]"] = [a[i] for a in angles]
    out["left foot F/T z [N]"] = st["left_fz"]
    out["right foot F/T z [N]"] = st["right_fz"]
    for name in st:
        if name.startswith("tau"):
            out[f"torque {name[3:]} [N m]"] = st[name]
    status = os.path.join(log, "tasks.status.csv")
    if os.path.exists(status):
        ts = read_columns(status)
        for k in ("com_x", "com_y", "com_z"):
            out[f"CoM {k[-1]} [m]"] = ts[k]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("graph")
    ap.add_argument("--set", action="append", default=[], help="NAME.PARAM=VALUE for both runs")
    ap.add_argument("--out", default="out/crossval")
    ap.add_argument("--host", default=os.path.join(ROOT, "build/bin/wbc_host"))
    a = ap.parse_args()
    if not os.path.exists(a.host):
        print(f"--host: {a.host} not found (build first)", file=sys.stderr)
        return 2
    if any(s.startswith("sim.backend=") for s in a.set):
        print("--set sim.backend: the tool runs both backends itself", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda b: run(a.host, a.graph, b, a.set, a.out), BACKENDS))
    for backend, code, err in results:
        if code != 0:
            print(f"wbc_crossval: the {backend} run failed (exit {code}): {err.splitlines()[-1] if err else ''}",
                  file=sys.stderr)
            return 1
    sig = {b: signals(os.path.join(a.out, b)) for b in BACKENDS}
    summ = {b: json.load(open(os.path.join(a.out, b + ".json"))) for b in BACKENDS}
    n = min(len(sig[b]["time"]) for b in BACKENDS)
    t = sig["mujoco"]["time"][:n]

    rows, diverge = [], None
    for name in sig["mujoco"]:
        if name == "time" or name not in sig["bullet"]:
            continue
        d = [x - y for x, y in zip(sig["mujoco"][name][:n], sig["bullet"][name][:n])]
        if "yaw" in name or "roll" in name or "pitch" in name:
            d = [(x + 180) % 360 - 180 for x in d]
        rms = math.sqrt(sum(x * x for x in d) / max(1, len(d)))
        i = max(range(len(d)), key=lambda k: abs(d[k])) if d else 0
        rows.append((name, rms, abs(d[i]) if d else 0.0, t[i] if d else 0.0))
    for k in range(n):
        dp = math.dist([sig["mujoco"][c][k] for c in ("base_x [m]", "base_y [m]", "base_z [m]")],
                       [sig["bullet"][c][k] for c in ("base_x [m]", "base_y [m]", "base_z [m]")])
        da = max(abs((sig["mujoco"][c][k] - sig["bullet"][c][k] + 180) % 360 - 180)
                 for c in ("base roll [deg]", "base pitch [deg]", "base yaw [deg]"))
        if dp > DIVERGE_POS_M or da > DIVERGE_ANGLE_DEG:
            diverge = (t[k], dp, da)
            break

    keys = ("success", "fell", "fall_time_s", "steps_completed", "max_base_tilt_deg", "realtime_factor")
    md = [f"# Cross-validation: {a.graph}", "", "Parameters: " + (" ".join(a.set) or "defaults"), "",
          "| key | mujoco | bullet |", "|---|---|---|"]
    for k in keys:
        md.append(f"| {k} | {summ['mujoco'].get(k)} | {summ['bullet'].get(k)} |")
    w = summ["mujoco"].get("robot_weight_n") or 1
    for b in BACKENDS:
        pk = summ[b].get("peak_foot_force_z_n") or {}
        summ[b]["_peak"] = max(pk.values()) / w if pk else None
    md.append(f"| peak F/T z / weight | {summ['mujoco']['_peak']:.2f} | {summ['bullet']['_peak']:.2f} |")
    md += ["", f"Divergence (base {DIVERGE_POS_M * 100:g} cm or {DIVERGE_ANGLE_DEG:g} deg apart): " +
           ("none over the run" if diverge is None else
            f"at t = {diverge[0]:.3f} s ({diverge[1] * 100:.2f} cm, {diverge[2]:.2f} deg)"), "",
           "| signal | RMS difference | largest difference | at t (s) |", "|---|---|---|---|"]
    for name, rms, mx, at in rows:
        md.append(f"| {name} | {rms:.4g} | {mx:.4g} | {at:.3f} |")
    report = "\n".join(md) + "\n"
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write(report)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [("base_z [m]",), ("base roll [deg]", "base pitch [deg]"), ("left foot F/T z [N]", "right foot F/T z [N]")]
    if "CoM x [m]" in sig["mujoco"]:
        panels.insert(0, ("CoM x [m]", "CoM y [m]"))
    fig, ax = plt.subplots(len(panels), 1, figsize=(11, 3 * len(panels)), sharex=True, squeeze=False)
    for axis, names in zip(ax[:, 0], panels):
        for name in names:
            for b, style in zip(BACKENDS, ("-", "--")):
                axis.plot(t, sig[b][name][:n], style, lw=1, label=f"{name} {b}")
        if diverge:
            axis.axvline(diverge[0], color="r", lw=0.8)
        axis.legend(fontsize=7, loc="upper right")
        axis.grid(alpha=0.3)
    ax[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{os.path.basename(a.graph)}: MuJoCo (solid) vs Bullet (dashed)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "crossval.png"), dpi=90)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
