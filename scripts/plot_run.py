#!/usr/bin/python3
"""Plots a run of the kinds that have no figure script of their own: vo_images (the VO path
beside the odometry file's), rover_slopes (each trial's drift, wheels vs the estimator),
rover_drive (each drive's final target error by tracker), point_approach (final target error
with and without tracking, seed 001 Table I), translation_sweep (each limit beside seed 004
Table II's) and rover_images (each tracker's target in the image over the pairs).

usage: scripts/plot_run.py RUN_DIR [OUT.png]

Reads RUN_DIR/summary.json for the kind and the kind's CSV; writes RUN_DIR/<kind>.png.
Debian's /usr/bin/python3 with python3-matplotlib. Exit 3 on an unreadable run, 2 on usage.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import RunInputError, save_figure  # noqa: E402


def rows(run_dir, name):
    path = os.path.join(run_dir, name)
    try:
        with open(path, newline="") as f:
            return [r for r in csv.DictReader(f)]
    except OSError as e:
        raise RunInputError(f"{path}: {e.strerror}") from e


def num(r, key):
    try:
        return float(r[key])
    except (KeyError, TypeError, ValueError):
        return float("nan")


def vo_images(run_dir, summary, ax):
    t = rows(run_dir, "trajectory.csv")
    ax.plot([num(r, "x_m") for r in t], [num(r, "y_m") for r in t], "-o", ms=2, label="homing VO")
    tum = os.path.join(run_dir, "odometry.tum")
    if os.path.exists(tum):
        with open(tum) as f:
            pts = [line.split() for line in f if line.strip() and not line.startswith("#")]
        ax.plot([float(p[1]) for p in pts], [float(p[2]) for p in pts], "--", label="odometry file")
    vo = summary.get("vo", {})
    ax.set_title(f"VO path: {vo.get('converged', 0)}/{vo.get('steps', 0)} steps converged")
    ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.axis("equal"), ax.legend()


def rover_slopes(run_dir, summary, ax):
    t = [r for r in rows(run_dir, "trials.csv") if r.get("wheel_drift_pct")]
    seen, wheel, est, labels = set(), [], [], []
    for r in t:
        key = (r["terrain"], r["trial"])
        if key in seen:
            continue
        seen.add(key)
        wheel.append(num(r, "wheel_drift_pct")), est.append(num(r, "estimate_drift_pct"))
        labels.append(f"{r['terrain']} {r['trial']}")
    x = range(len(labels))
    ax.bar([i - 0.2 for i in x], wheel, 0.4, label="wheels (+IMU)")
    ax.bar([i + 0.2 for i in x], est, 0.4, label=f"pose estimator: {summary.get('pose_estimator', '?')}")
    ax.axhline(1.0, color="k", ls=":", label="1 % target (VO)")
    ax.set_xticks(list(x)), ax.set_xticklabels(labels, rotation=60, fontsize=7)
    ax.set_ylabel("drift (% of distance)"), ax.set_title("drift per trial"), ax.legend()


def by_group(table, group, value):
    out = {}
    for r in table:
        out.setdefault(r[group], []).append(num(r, value))
    return out


def boxes(ax, groups, ylabel, title):
    names = list(groups)
    ax.boxplot([groups[n] for n in names], labels=names)
    for i, n in enumerate(names):
        ax.plot([i + 1] * len(groups[n]), groups[n], "k.", alpha=0.5)
    ax.set_ylabel(ylabel), ax.set_title(title)


def rover_drive(run_dir, summary, ax):
    groups = by_group(rows(run_dir, "runs.csv"), "tracker", "final_target_error_cm")
    boxes(ax, groups, "final target error (cm)", "final error per drive, by tracker (none: dead reckoning)")


def point_approach(run_dir, summary, ax):
    groups = by_group(rows(run_dir, "runs.csv"), "tracking", "final_target_error_m")
    groups = {("tracking" if k == "1" else "no tracking"): [v * 100 for v in vs] for k, vs in groups.items()}
    boxes(ax, groups, "final target error (cm)", "seed 001 Table I: with and without tracking")


def translation_sweep(run_dir, summary, ax):
    limits = summary.get("limits", [])
    labels = [f"{e['configuration']} {e['distance_m']:g} m {e['axis']}" for e in limits]
    x = range(len(limits))
    ax.bar([i - 0.2 for i in x], [e["limit_px_per_frame"] for e in limits], 0.4, label="homing")
    ax.bar([i + 0.2 for i in x], [e.get("seed_px_per_frame", 0) for e in limits], 0.4, label="seed 004 Table II")
    ax.set_xticks(list(x)), ax.set_xticklabels(labels, rotation=60, fontsize=7)
    ax.set_ylabel("limit (px / frame)"), ax.set_title("largest image speed followed"), ax.legend()


def rover_images(run_dir, summary, ax):
    t = rows(run_dir, "stops.csv")
    for name in dict.fromkeys(r["tracker"] for r in t):
        mine = [r for r in t if r["tracker"] == name]
        ax.plot([num(r, "left_px_x") for r in mine], [num(r, "left_px_y") for r in mine], "-o", ms=2, label=name)
    ax.invert_yaxis(), ax.set_xlabel("u (px)"), ax.set_ylabel("v (px)")
    ax.set_title("the target in the left image over the pairs"), ax.legend()


PLOTS = {
    "vo_images": vo_images,
    "rover_slopes": rover_slopes,
    "rover_drive": rover_drive,
    "point_approach": point_approach,
    "translation_sweep": translation_sweep,
    "rover_images": rover_images,
}


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    run_dir = argv[1]
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
        kind = summary.get("kind")
        if kind not in PLOTS:
            raise RunInputError(f"{run_dir}/summary.json: kind '{kind}' has its own script or no plot")
        fig, ax = plt.subplots(figsize=(9, 5.5))
        PLOTS[kind](run_dir, summary, ax)
    except (OSError, ValueError, KeyError, RunInputError) as e:
        print(f"plot_run.py: {e}", file=sys.stderr)
        return 3
    fig.suptitle(f"{kind}: {summary.get('name', '')}")
    fig.tight_layout()
    save_figure(fig, argv[2] if len(argv) > 2 else os.path.join(run_dir, f"{kind}.png"), 110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
