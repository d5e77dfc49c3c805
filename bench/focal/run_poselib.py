# SPDX-License-Identifier: BSD-3-Clause
"""PoseLib's focal-length methods on the VGG pairs that ``focal vgg --save DIR`` wrote.

Each file holds one pair mapped to the ideal square-pixel cameras of its
ground truth: principal points, true focal lengths, our Gold Standard F and
the correspondences (bench/focal/focal.c). Methods (PoseLib 2.0.5):

- ``bougnoux``: ``focals_from_fundamental`` on our F;
- ``iterative``: ``focals_from_fundamental_iterative`` (Kocur et al. 2024,
  prior-weighted) on our F, started at f = 1.2 x the larger image side
  (the image size is twice the principal point);
- ``shared``: ``estimate_shared_focal_relative_pose`` (6-point shared focal
  in RANSAC, then refinement) on the points, each image shifted so that its
  principal point is the origin.

Prints the per-pair focal errors (%) and the median |error| per method over
both cameras of every pair where the method returned a finite positive f.

Usage: python3 bench/focal/run_poselib.py DIR
"""
import glob
import os
import sys

import numpy as np
import poselib


def load(path):
    with open(path) as fh:
        lines = [ln for ln in fh if not ln.startswith("#")]
    head = lines[0].split()
    pp1 = np.array([float(head[0]), float(head[1])])
    pp2 = np.array([float(head[2]), float(head[3])])
    ftrue = np.array([float(head[4]), float(head[5])])
    F = np.array([float(v) for v in lines[1].split()]).reshape(3, 3)
    pts = np.array([[float(v) for v in ln.split()] for ln in lines[2:]])
    return pp1, pp2, ftrue, F, pts[:, 0:2], pts[:, 2:4]


def methods(pp1, pp2, F, x1, x2):
    out = {}
    try:
        c1, c2 = poselib.focals_from_fundamental(F, pp1, pp2)
        out["bougnoux"] = (c1.focal(), c2.focal())
    except Exception:  # noqa: BLE001 - a failed method is reported as such
        out["bougnoux"] = None
    try:
        f0 = 1.2 * 2.0 * max(pp1.max(), pp2.max())
        i1 = poselib.Camera("SIMPLE_PINHOLE", [f0, pp1[0], pp1[1]], int(2 * pp1[0]), int(2 * pp1[1]))
        i2 = poselib.Camera("SIMPLE_PINHOLE", [f0, pp2[0], pp2[1]], int(2 * pp2[0]), int(2 * pp2[1]))
        c1, c2, _ = poselib.focals_from_fundamental_iterative(F, i1, i2)
        out["iterative"] = (c1.focal(), c2.focal())
    except Exception:  # noqa: BLE001
        out["iterative"] = None
    try:
        pair, _ = poselib.estimate_shared_focal_relative_pose(x1 - pp1, x2 - pp2, np.zeros(2))
        out["shared"] = (pair.camera1.focal(), pair.camera2.focal())
    except Exception:  # noqa: BLE001
        out["shared"] = None
    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    files = sorted(glob.glob(os.path.join(sys.argv[1], "*.txt")))
    errs = {"bougnoux": [], "iterative": [], "shared": []}
    per_set = {"merton": {k: [] for k in errs}, "model_house": {k: [] for k in errs}}
    for path in files:
        pp1, pp2, ftrue, F, x1, x2 = load(path)
        res = methods(pp1, pp2, F, x1, x2)
        line = [os.path.basename(path)[:-4], "n %d" % len(x1)]
        for name, f in res.items():
            if f is None or not all(np.isfinite(f)) or min(f) <= 0:
                line.append("%s fail" % name)
                continue
            e = np.array(f) / ftrue - 1.0
            errs[name].extend(np.abs(e))
            per_set["merton" if "merton" in path else "model_house"][name].extend(np.abs(e))
            line.append("%s %+.1f %+.1f" % (name, 100 * e[0], 100 * e[1]))
        print(" | ".join(line))
    print("%d pairs" % len(files))
    print("%-10s %9s %9s %9s %6s" % ("method", "median%", "Merton%", "House%", "ok"))

    def med(v):
        return 100 * np.median(v) if v else float("nan")

    for name, v in errs.items():
        print("%-10s %9.2f %9.2f %9.2f %6d" % (name, med(v), med(per_set["merton"][name]),
                                              med(per_set["model_house"][name]), len(v) // 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
