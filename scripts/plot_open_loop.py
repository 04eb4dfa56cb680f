#!/usr/bin/python3
"""Plots an open-loop run's pose errors in the style of seed 004 Fig. 10-12.

usage: scripts/plot_open_loop.py RUN_DIR [OUT.png]

Reads RUN_DIR/frames.csv (written by `homing run` for kind: open_loop) and writes one panel per
error component (x, y, z in % of the camera-target distance; rotation about x, y, z in degrees)
against time, with the mean and standard deviation in each legend, and the phases shaded.
Runs with Debian's /usr/bin/python3 and python3-matplotlib.
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import RunInputError, load_frames, save_figure  # noqa: E402


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run_dir = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run_dir, "errors.png")
    try:
        rows = load_frames(run_dir)
    except RunInputError as e:
        print(e, file=sys.stderr)
        return 3
    t = [float(r["t_s"]) for r in rows]
    panels = [("err_x_pct", "x (% of distance)"), ("err_y_pct", "y (% of distance)"),
              ("err_z_pct", "z (% of distance)"), ("err_rx_deg", "rotation x (deg)"),
              ("err_ry_deg", "rotation y (deg)"), ("err_rz_deg", "rotation z (deg)")]
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for ax, (key, label) in zip(axes.T.flatten(), panels):
        v = [float(r[key]) for r in rows]
        mean = sum(v) / len(v)
        sd = math.sqrt(sum((x - mean) ** 2 for x in v) / len(v))
        ax.plot(t, v, lw=0.8, label=f"$\\mu$ = {mean:.4f}, $\\sigma$ = {sd:.4f}")
        lost = [ti for ti, r in zip(t, rows) if r["tracked"] != "1"]
        if lost:
            ax.axvspan(min(lost), max(lost), color="red", alpha=0.1, label="not tracked")
        start = 0
        for i in range(1, len(rows) + 1):  # shade alternate phases
            if i == len(rows) or rows[i]["phase"] != rows[start]["phase"]:
                if rows[start]["phase"] == "fly_around":
                    ax.axvspan(t[start], t[i - 1], color="grey", alpha=0.12)
                start = i
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{os.path.basename(os.path.abspath(run_dir))}: pose errors (fly-around shaded)")
    fig.tight_layout()
    save_figure(fig, out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
