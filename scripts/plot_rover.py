#!/usr/bin/python3
"""Plots a `kind: rover` run like seed 001 Fig. 8 and 10: the percentage of targets tracked
against the step size, one line per tracker configuration (solid) and peer (dashed); the
step is the % of the target distance for a straight traverse (Fig. 8) and the heading
change in degrees for a crab arc or turns in place (Fig. 10). A second panel shows the mean
final error of the tracked targets.

usage: scripts/plot_rover.py RUN_DIR [OUT.png]

Reads RUN_DIR/summary.json (written by `homing run` for kind: rover). Runs with Debian's
/usr/bin/python3 and python3-matplotlib. Exit 3 on an unreadable or wrong-kind summary.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import save_figure  # noqa: E402


def load_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"{path}: {e}") from e
    if summary.get("kind") != "rover" or not summary.get("table"):
        raise SystemExit(f"{path}: not a kind: rover summary with a table")
    return summary


def series(table, by_deg):
    """{(name, peer): [(step, tracked %, mean error cm), ...]} in step order."""
    out = {}
    for row in table:
        step = row["step_deg"] if by_deg else row["step_pct"]
        pct = 100.0 * row["tracked"] / row["targets"] if row["targets"] else 0.0
        error = row["final_error_cm_mean"] if row["tracked"] else float("nan")  # nothing tracked: no point
        out.setdefault((row["tracker"], row["peer"]), []).append((step, pct, error))
    return {k: sorted(v) for k, v in out.items()}


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        summary = load_summary(argv[1])
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 3
    by_deg = summary.get("motion") in ("crab", "turn_in_place")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    lines = series(summary["table"], by_deg)
    colours = plt.cm.tab20.colors  # one colour per configuration (the default cycle has 10)
    for k, ((name, peer), points) in enumerate(lines.items()):
        steps = [p[0] for p in points]
        style = dict(linestyle="--" if peer else "-", marker="o", color=colours[k % len(colours)])
        top.plot(steps, [p[1] for p in points], label=name + (" (peer)" if peer else ""), **style)
        bottom.plot(steps, [p[2] for p in points], **style)
    top.set_ylabel("targets tracked (%)")
    top.set_ylim(-5, 105)
    top.grid(True, alpha=0.3)
    top.legend(fontsize=7, ncol=2)
    top.set_title(f"{summary.get('name', '')}: {summary.get('motion', '')} (seed 001 Fig. {10 if by_deg else 8})")
    bottom.set_ylabel("final error of tracked targets (cm)")
    bottom.set_xlabel("step (deg of heading)" if by_deg else "step (% of target distance)")
    bottom.grid(True, alpha=0.3)
    fig.tight_layout()
    out = argv[2] if len(argv) > 2 else os.path.join(argv[1], "tracking.png")
    save_figure(fig, out, 110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
