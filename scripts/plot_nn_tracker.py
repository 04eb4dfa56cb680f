#!/usr/bin/python3
"""Plots one run of a `kind: nn_tracker` drive like seed 003's Graphs 5-14: the network's
hits for both features, dY and its slope (frame to frame), and D* against the true
distance and the encoders' and vision's distances travelled; lost frames shaded, and the
frames where a feature was wrong (farther than 5 px from its true projection) marked.

usage: scripts/plot_nn_tracker.py RUN_DIR [EXTRACTOR [SURFACE [RUN [OUT.png]]]]

Defaults: HVMean, the first surface, run 0, RUN_DIR/nn_tracker_<extractor>_<surface>_<run>.png.
Reads RUN_DIR/frames.csv (written by `homing run` for kind: nn_tracker). Debian's
/usr/bin/python3 with python3-matplotlib. Exit 3 when the run is not in the file.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import RunInputError, load_frames, save_figure  # noqa: E402


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    run_dir = argv[1]
    try:
        rows = load_frames(run_dir)
    except RunInputError as e:
        print(f"plot_nn_tracker: {e}", file=sys.stderr)
        return 3
    extractor = argv[2] if len(argv) > 2 else "HVMean"
    surface = argv[3] if len(argv) > 3 else rows[0]["surface"]
    run = argv[4] if len(argv) > 4 else "0"
    rows = [r for r in rows if r["extractor"] == extractor and r["surface"] == surface and r["run"] == run]
    if not rows:
        print(f"plot_nn_tracker: {run_dir}/frames.csv: no run {extractor} {surface} {run}", file=sys.stderr)
        return 3
    out = argv[5] if len(argv) > 5 else os.path.join(run_dir, f"nn_tracker_{extractor}_{surface}_{run}.png")
    k = [int(r["frame"]) for r in rows]
    col = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    lost = [r["lost"] == "1" for r in rows]
    wrong = [max(float(r["error1_px"]), float(r["error2_px"])) > 5.0 for r in rows]
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for a in ax:
        for i, is_lost in enumerate(lost):
            if is_lost:
                a.axvspan(k[i] - 0.5, k[i] + 0.5, color="0.85", lw=0)
    ax[0].plot(k, col("hits1"), label="hits, left feature")
    ax[0].plot(k, col("hits2"), label="hits, right feature")
    ax[0].scatter([k[i] for i in range(len(k)) if wrong[i]], [0] * sum(wrong), color="red", marker="x",
                  label="a feature wrong (> 5 px)")
    ax[0].set_ylabel("hits")
    ax[1].plot(k, col("dy_px"), label="dY (px)")
    ax[1].plot(k, col("dy_slope_px"), label="dY slope (px / frame)")
    ax[1].plot(k, col("roll_residual_px"), label="dY - dX tan(roll)", lw=0.8)
    ax[1].set_ylabel("px")
    d_star = [(k[i], v) for i, v in enumerate(col("d_star_m")) if v > 0]
    ax[2].plot([p[0] for p in d_star], [p[1] for p in d_star], label="D* (vision)")
    ax[2].plot(k, col("true_distance_m"), label="true distance", ls="--")
    ax[2].plot(k, col("wheel_distance_m"), label="travelled, encoders")
    ax[2].plot(k, col("vision_distance_m"), label="travelled, vision")
    ax[2].plot(k, col("true_travelled_m"), label="travelled, true", ls=":")
    ax[2].set_ylabel("m")
    ax[2].set_xlabel("frame")
    for a in ax:
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    fig.suptitle(f"{extractor} on {surface}, run {run} (lost frames shaded)")
    save_figure(fig, out, 110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
