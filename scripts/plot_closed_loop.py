#!/usr/bin/python3
"""Plots a closed-loop run: the servo error and the distance to the phase's goal against time,
the joints within their limits, and the camera's path in the mock-up's frame (3D), phases
coloured.

usage: scripts/plot_closed_loop.py RUN_DIR [OUT.png]

Reads RUN_DIR/frames.csv and RUN_DIR/summary.json (written by `homing run` for kind:
closed_loop). Runs with Debian's /usr/bin/python3 and python3-matplotlib.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import RunInputError, load_frames, save_figure  # noqa: E402


def rot(tu):
    """Rotation matrix of a theta-u vector (Rodrigues)."""
    th = math.sqrt(sum(x * x for x in tu))
    if th < 1e-12:
        return [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    k = [x / th for x in tu]
    c, s, v = math.cos(th), math.sin(th), 1 - math.cos(th)
    return [[c + k[0] * k[0] * v, k[0] * k[1] * v - k[2] * s, k[0] * k[2] * v + k[1] * s],
            [k[1] * k[0] * v + k[2] * s, c + k[1] * k[1] * v, k[1] * k[2] * v - k[0] * s],
            [k[2] * k[0] * v - k[1] * s, k[2] * k[1] * v + k[0] * s, c + k[2] * k[2] * v]]


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run_dir = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run_dir, "closed_loop.png")
    try:
        rows = load_frames(run_dir)
    except RunInputError as e:
        print(e, file=sys.stderr)
        return 3
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            limits = json.load(f).get("joint_limits", [])
    except (OSError, ValueError):
        limits = []
    t = [float(r["t_s"]) for r in rows]
    fig = plt.figure(figsize=(12, 9))
    ax1 = fig.add_subplot(2, 2, 1)
    ax1.semilogy(t, [max(1e-9, float(r["servo_error"])) for r in rows], lw=0.8)
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("|s - s*|")
    ax1.set_title("servo error")
    ax1.grid(True, alpha=0.3)
    ax2 = fig.add_subplot(2, 2, 2)
    ax2.semilogy(t, [max(1e-7, float(r["goal_err_t_m"])) for r in rows], lw=0.8, label="translation (m)")
    ax2.semilogy(t, [max(1e-5, float(r["goal_err_r_deg"])) for r in rows], lw=0.8, label="rotation (deg)")
    ax2.set_xlabel("time (s)")
    ax2.set_title("true error to the phase's goal")
    ax2.legend(fontsize=8)
    ax2.grid(True, alpha=0.3)
    ax4 = fig.add_subplot(2, 2, 3)
    # Each joint as a fraction of its range: 0 and 1 are its limits.
    names = ["rail"] + [f"q{i}" for i in range(1, len(limits))]
    for i, (lo, hi) in enumerate(limits):
        ax4.plot(t, [(float(r[f"q{i + 1}"]) - lo) / (hi - lo) for r in rows], lw=0.9, label=names[i])
    ax4.axhline(0.0, color="k", lw=0.8)
    ax4.axhline(1.0, color="k", lw=0.8)
    ax4.set_ylim(-0.05, 1.05)
    ax4.set_xlabel("time (s)")
    ax4.set_ylabel("position in the joint's range")
    ax4.set_title("joints (0, 1: limits)" if limits else "joints (no summary.json: limits unknown)")
    ax4.legend(fontsize=7, ncol=4)
    ax4.grid(True, alpha=0.3)
    ax3 = fig.add_subplot(2, 2, 4, projection="3d")
    colours = {"first_translation": "tab:blue", "fly_around": "tab:orange", "final_translation": "tab:green"}
    for phase, colour in colours.items():
        xs, ys, zs = [], [], []
        for r in rows:
            if r["phase"] != phase:
                continue
            # Camera centre in the object frame: -R^T t of cMo.
            R = rot([float(r["gt_tux"]), float(r["gt_tuy"]), float(r["gt_tuz"])])
            tt = [float(r["gt_tx"]), float(r["gt_ty"]), float(r["gt_tz"])]
            p = [-(R[0][i] * tt[0] + R[1][i] * tt[1] + R[2][i] * tt[2]) for i in range(3)]
            xs.append(p[0]), ys.append(p[1]), zs.append(p[2])
        if xs:
            ax3.plot(xs, zs, ys, color=colour, lw=1.2, label=phase)
    ax3.scatter([0], [0], [0], color="k", s=20, label="mock-up centre")
    ax3.set_zlim(-0.2, 0.2)  # the path stays in the y_o = 0 plane; keep the axis readable
    ax3.set_xlabel("x_o (m)")
    ax3.set_ylabel("z_o (m, docking axis)")
    ax3.set_zlabel("y_o (m)")
    ax3.set_title("camera path")
    ax3.legend(fontsize=7)
    fig.suptitle(f"{os.path.basename(os.path.normpath(run_dir))}: closed-loop rendezvous")
    fig.tight_layout()
    save_figure(fig, out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
