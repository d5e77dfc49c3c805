# SPDX-License-Identifier: BSD-3-Clause
"""One line per configuration from the tables of bench/calibrated/calibrated
and run_poselib.py (any number of their output files, in any order):
epi_emat's defaults (success, median errors, time), then each peer's
median errors over ours and its time, and whether ours is at most
PoseLib's (both errors) and at most 0.7 x OpenCV's (both errors, RANSAC
and USAC_MAGSAC). A second table: the refit against the KCR bound.

Usage: python3 summary.py FILE...   (bench/calibrated/grid.sh calls it)
"""
from __future__ import annotations

import re
import sys

OURS = "epi_emat defaults (automatic threshold)"
PEERS = (("PoseLib", "poselib.estimate_relative_pose"),
         ("OpenCV RANSAC", "OpenCV findEssentialMat RANSAC + recoverPose"),
         ("OpenCV MAGSAC", "OpenCV findEssentialMat USAC_MAGSAC + recoverPose"))


def cells(paths):
    rows, bound, trials = {}, {}, {}
    for path in paths:
        n_trials = None
        last = None
        for line in open(path):
            if line.startswith("# bench/calibrated:"):
                n_trials = int(line.split(":")[1].split()[0])
            if not line.startswith("| "):
                continue
            c = [x.strip() for x in line.strip().strip("|").split("|")]
            if c[0].isdigit():
                key = (int(c[0]), int(c[1].rstrip("%")), float(c[2]))
                rows.setdefault(key, {})[c[3]] = c
                last = key
                if c[3] == OURS and n_trials is not None:
                    trials[key] = n_trials
            elif "KCR bound" in line and last is not None:
                m = re.search(r"(\d+) trials: RMS error / KCR bound ([\d.]+ \+- [\d.]+), covariance-predicted / "
                              r"Monte Carlo error ([\d.]+ \+- [\d.]+)", c[3])
                if m:
                    bound[(last[0], last[2])] = m.groups()
    return rows, bound, trials


def main(paths):
    rows, bound, trials = cells(paths)
    print("| N | mismatches | sigma px | trials | ours success % | ours rot deg | ours t deg | ours ms "
          "| PoseLib rot / t over ours | PoseLib ms | OpenCV RANSAC rot / t over ours | RANSAC ms "
          "| OpenCV MAGSAC rot / t over ours | MAGSAC ms | ours <= PoseLib | ours <= 0.7 x OpenCV |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
    for key in sorted(rows):
        r = rows[key]
        if OURS not in r:
            continue
        o = r[OURS]
        orr, ot = float(o[5]), float(o[6])
        out = [str(key[0]), "%d%%" % key[1], "%.1f" % key[2], str(trials.get(key, "")), o[4], o[5], o[6], o[7]]
        ratio = {}
        for label, name in PEERS:
            if name in r:
                ratio[label] = (float(r[name][5]) / orr, float(r[name][6]) / ot)
                out += ["%.2f / %.2f" % ratio[label], r[name][7]]
            else:
                out += ["", ""]
        pl = ratio.get("PoseLib")
        out.append("" if pl is None else ("yes" if min(pl) >= 1.0 else "no"))
        cv = [v for k, v in ratio.items() if k != "PoseLib"]
        out.append("" if len(cv) < 2 else ("yes" if min(min(v) for v in cv) >= 1.0 / 0.7 else "no"))
        print("| " + " | ".join(out) + " |")
    if bound:
        print()
        print("| N | sigma px | trials | RMS pose error / KCR bound | covariance-predicted / Monte Carlo error |")
        print("|---:|---:|---:|---:|---:|")
        for (n, s) in sorted(bound):
            print("| %d | %.1f | %s | %s | %s |" % ((n, s) + bound[(n, s)]))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
