#!/usr/bin/env python3
"""Fit the model tracker's confidence rule on a tuning campaign's frames.

usage: scripts/fit_health.py CAMPAIGN_DIR [CAMPAIGN_DIR ...]

Reads CAMPAIGN_DIR/runs/*/frames.csv of campaigns on the tuning split (e.g. `homing campaign
scenarios/campaigns/unseen_satellites_tuning.yaml --out DIR`). A tracked frame is wrong when
its position error is over 1 % of the distance or its rotation error over 2 deg (the health
policy's bound); it is NORMAL under (k, f) when k standard deviations of its covariance are
within the bound and its edges found at least the fraction f of their observable sites
(tracker/health_policy.hpp). Prints, for a grid of k and f, the wrong frames left NORMAL, the
right frames flagged and the precision of "not NORMAL" against "wrong". The frames' estimates
do not depend on the rule (UNCERTAIN changes no open-loop estimate), so one campaign scores
every rule. Frames not NORMAL for another reason (a failed periodic check) are left out.
"""
import csv
import glob
import math
import os
import sys


def frames(folders):
    for folder in folders:
        for path in sorted(glob.glob(os.path.join(folder, "runs", "*", "frames.csv"))):
            for r in csv.DictReader(open(path)):
                if r["tracked"] != "1" or r["err_x_pct"] == "" or r["reason"] not in ("", "uncertain"):
                    continue
                t = math.hypot(*(float(r[k]) for k in ("err_x_pct", "err_y_pct", "err_z_pct")))
                a = math.hypot(*(float(r[k]) for k in ("err_rx_deg", "err_ry_deg", "err_rz_deg")))
                sp, sr = float(r["sigma_pos_pct"]), float(r["sigma_rot_deg"])
                k_max = min(1.0 / sp if sp > 0 else math.inf, 2.0 / sr if sr > 0 else math.inf)
                yield (t > 1.0 or a > 2.0), k_max, float(r["found_fraction"])


def main(folders):
    wrong, right = [], []
    for is_wrong, k_max, found in frames(folders):
        (wrong if is_wrong else right).append((k_max, found))
    if not wrong and not right:
        sys.exit("no tracked frames with ground truth under " + " ".join(folders))
    print(f"{len(wrong)} wrong and {len(right)} right tracked frames")
    print("| k (sigmas) | f (found fraction) | wrong frames NORMAL | right frames flagged | precision |")
    print("|---|---|---|---|---|")
    for k in (2.0, 2.5, 3.0, 3.5):
        for f in (0.0, 0.4, 0.5, 0.6):
            normal = lambda x: k <= x[0] and x[1] >= f
            left = sum(1 for x in wrong if normal(x))
            flagged = sum(1 for x in right if not normal(x))
            caught = len(wrong) - left
            precision = caught / (caught + flagged) if caught + flagged else float("nan")
            print(f"| {k:.1f} | {f:.2f} | {left} | {flagged} | {precision:.3f} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
