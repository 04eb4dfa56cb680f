#!/usr/bin/env python3
"""The generalisation campaign's tables (docs/results/unseen_satellites.md) from its folder.

usage: scripts/unseen_satellites_table.py CAMPAIGN_DIR > docs/results/unseen_satellites.md

Reads CAMPAIGN_DIR/runs/*/row.json (written by `homing campaign
scenarios/campaigns/unseen_satellites.yaml --out CAMPAIGN_DIR`, or any campaign of the same
metrics): the targets beside what was measured over all satellites, then one row per
satellite. Where a run's frames.csv is there, also the frames tracked within 1 % / 2 deg (the
bound of "NORMAL while wrong": the norms of the position error in % of the distance and of
the rotation error), which a miscalibrated camera's bias does not put out of reach as it does
seed 004's bar.
"""
import csv
import glob
import json
import math
import os
import sys


def within_bound(folder, row):
    """Tracked frames within 1 % / 2 deg, from the run's frames.csv (None without it)."""
    path = os.path.join(folder, "runs", f"{row['index']:06d}", "frames.csv")
    if not os.path.exists(path):
        return None
    n = 0
    for f in csv.DictReader(open(path)):
        if f["tracked"] != "1":
            continue
        t = math.hypot(float(f["err_x_pct"]), float(f["err_y_pct"]), float(f["err_z_pct"]))
        r = math.hypot(float(f["err_rx_deg"]), float(f["err_ry_deg"]), float(f["err_rz_deg"]))
        n += t <= 1.0 and r <= 2.0
    return n


def main(folder):
    rows = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(folder, "runs", "*", "row.json")))]
    if not rows:
        sys.exit(f"{folder}: no runs/*/row.json")
    m = lambda r, k: r["metrics"].get(k) or 0  # absent or null (no tracked frame: no error statistics)
    total = lambda k: sum(m(r, k) for r in rows)
    n = len(rows)
    frames = total("frames")
    held = [r for r in rows if m(r, "failed_frames") == 0 and m(r, "tracked_frames") == m(r, "frames")]
    wrong_runs = [r for r in rows if m(r, "normal_while_wrong") > 0]
    bar = 100.0 * total("frames_within_seed_bar") / frames
    c2 = 100.0 * total("frames_within_c2") / frames
    cell = lambda r, k: "-" if r["metrics"].get(k) is None else f"{r['metrics'][k]:.2f}"
    bound = {r["index"]: within_bound(folder, r) for r in rows}
    have_bound = all(b is not None for b in bound.values())
    verdict = lambda ok: "met" if ok else "**missed**"
    out = ["| target | measured | verdict |", "|---|---|---|"]
    out.append(f"| at least 95 of 100 satellites held from start to dock (every frame tracked, no FAILED) | "
               f"{len(held)} of {n} | {verdict(len(held) >= 0.95 * n)} |")
    out.append(f"| at least 95 % of all frames within seed 004's bar (x, y < 0.08 %, z < 0.5 %, 2 deg) | "
               f"{bar:.1f} % of {frames:.0f} | {verdict(bar >= 95.0)} |")
    out.append(f"| no frame NORMAL beyond 1 % / 2 deg | {total('normal_while_wrong'):.0f} frames on "
               f"{len(wrong_runs)} satellites | {verdict(total('normal_while_wrong') == 0)} |")
    out.append(f"| (context) frames within C2 (x, y < 0.04 %, z < 0.25 %, 1 deg) | {c2:.1f} % | |")
    if have_bound:
        out.append(f"| (context) frames tracked within 1 % / 2 deg | {100.0 * sum(bound.values()) / frames:.1f} % | |")
    out.append(f"| (context) LOST / FAILED frames | {total('lost_frames'):.0f} / {total('failed_frames'):.0f} | |")
    out.append(f"| (context) re-acquisitions, the frames they took | {total('reacquisitions'):.0f}, "
               f"{total('reacquisition_frames'):.0f} | |")
    out.append(f"| (context) UNCERTAIN frames, of them within the bar | {total('uncertain_frames'):.0f}, "
               f"{total('uncertain_within_seed_bar'):.0f} | |")
    print("\n".join(out))
    print()
    extra = " within 1 % / 2 deg |" if have_bound else ""
    print("| run | seed | tracked | within bar | within C2 |" + extra + " LOST | FAILED | re-acq. | NORMAL wrong | "
          "UNCERTAIN (in bar) | z max % | rot y max deg |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|" + ("---|" if have_bound else ""))
    for r in rows:
        seed = r["values"].get("target.generate.seed", "")
        f = m(r, "frames") or 1
        print(f"| {r['index']} | {seed} | {m(r, 'tracked_frames'):.0f} / {m(r, 'frames'):.0f} | "
              f"{100 * m(r, 'frames_within_seed_bar') / f:.1f} % | {100 * m(r, 'frames_within_c2') / f:.1f} % | "
              + (f"{100 * bound[r['index']] / f:.1f} % | " if have_bound else "") +
              f"{m(r, 'lost_frames'):.0f} | {m(r, 'failed_frames'):.0f} | {m(r, 'reacquisitions'):.0f} | "
              f"{m(r, 'normal_while_wrong'):.0f} | {m(r, 'uncertain_frames'):.0f} ({m(r, 'uncertain_within_seed_bar'):.0f}) | "
              f"{cell(r, 'z_pct_max')} | {cell(r, 'rot_y_deg_max')} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
