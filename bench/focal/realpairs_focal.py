# SPDX-License-Identifier: BSD-3-Clause
"""Focal lengths unknown on real photographs: ours against PoseLib on the
identical SIFT matches of bench/realpairs (docs/reconstruction.md).

    python3 bench/focal/realpairs_focal.py --build build

Same pairs, matches, cache and virtual environment as bench/realpairs
(realpairs.py makes them). The principal points of the data are given, the
focal lengths are not. Methods:
  ours auto       robust F (LO-RANSAC), then epipolar.reconstruct on its
                  inliers with focal_method="auto" (free or f1 = f2 by
                  geometric MDL, joint ML)
  ours free       the same with focal_method="free" (modified Bougnoux)
  ours f1=f2 ML   the same with focal_method="equalised" (joint ML of the
                  f1 = f2 model from the equalised start)
  ours f1=f2 cf   the same with focal_ml=0: the equalised closed form from F
  ours shared     epipolar.reconstruct(x1, x2, robust="lo_ransac",
                  focal_method="equalised") on all matches: the robust
                  shared-focal search (6-DOF hypotheses f, R, t), then the
                  f1 = f2 joint ML on its inliers
  ours shared cf  the same search, then the equalised closed form from the
                  F of its inliers (focal_ml=0)
  ours shared auto  the same search (robust_focal="shared") with
                  focal_method="auto" on its inliers
  PoseLib shared  poselib.estimate_shared_focal_relative_pose (6-point shared
                  focal in RANSAC, refinement), each image shifted so that
                  its principal point is the origin
  PoseLib Bougnoux  poselib.estimate_fundamental, then
                  poselib.focals_from_fundamental
Focal error |f / f_true - 1| over both cameras (f_true = sqrt(fx fy)), its
median and the share within 2%; pose error as in realpairs.py, AUC@5; pairs
failed; median wall time per pair (the "ours auto/free/f1=f2 ML" rows
include their robust F search).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))
REALPAIRS = os.path.join(TOP, "bench", "realpairs")


def inner(args: argparse.Namespace) -> int:
    import numpy as np
    import poselib

    import data
    import epipolar
    from realpairs import pose_auc, pose_errors

    def ours(method, **kw):
        def run(x1, x2, p):
            m = epipolar.find_fundamental(x1, x2, robust="lo_ransac").inlier_mask
            r = epipolar.reconstruct(x1[m], x2[m], principal_point=[p.a.K[:2, 2], p.b.K[:2, 2]],
                                     focal_method=method, **kw)
            return (r.f1, r.f2), r.R, r.t
        return run

    def ours_robust(method, **kw):
        def run(x1, x2, p):
            r = epipolar.reconstruct(x1, x2, principal_point=[p.a.K[:2, 2], p.b.K[:2, 2]], focal_method=method,
                                     robust="lo_ransac", seed=args.seed, **kw)
            return (r.f1, r.f2), r.R, r.t
        return run

    def shared(x1, x2, p):
        pair, _ = poselib.estimate_shared_focal_relative_pose(x1 - p.a.K[:2, 2], x2 - p.b.K[:2, 2], np.zeros(2))
        return (pair.camera1.focal(), pair.camera2.focal()), pair.pose.R, pair.pose.t

    def bougnoux(x1, x2, p):
        F, _ = poselib.estimate_fundamental(x1, x2, {}, {})
        c1, c2 = poselib.focals_from_fundamental(F, p.a.K[:2, 2], p.b.K[:2, 2])
        return (c1.focal(), c2.focal()), None, None

    methods = {"ours auto": ours("auto"), "ours free": ours("free"), "ours f1=f2 ML": ours("equalised"),
               "ours f1=f2 cf": ours("equalised", focal_ml=0), "ours shared": ours_robust("equalised"),
               "ours shared cf": ours_robust("equalised", focal_ml=0),
               "ours shared auto": ours_robust("auto", robust_focal="shared"),
               "PoseLib shared": shared, "PoseLib Bougnoux": bougnoux}
    plist = data.pairs(args.data, args.sets.split(","), args.gap)
    matcher = data.Matcher(os.path.join(args.build, "bench-realpairs", "cache"))
    ferr = {m: [] for m in methods}
    perr = {m: [] for m in methods}
    secs = {m: [] for m in methods}
    for k, p in enumerate(plist):
        x1, x2 = matcher.match(p)
        Rg, tg = p.relative()
        ft = np.array([np.sqrt(p.a.K[0, 0] * p.a.K[1, 1]), np.sqrt(p.b.K[0, 0] * p.b.K[1, 1])])
        line = []
        for name, fn in methods.items():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t0 = time.perf_counter()
                try:
                    f, R, t = fn(x1, x2, p)
                except (epipolar.EpipolarError, ValueError, RuntimeError):
                    f, R, t = None, None, None
                secs[name].append(time.perf_counter() - t0)
            e = np.abs(np.array(f) / ft - 1.0) if f is not None and np.all(np.isfinite(f)) else np.array([9.0, 9.0])
            ferr[name].extend(e)
            if name != "PoseLib Bougnoux":
                perr[name].append(max(pose_errors(R, t, Rg, tg)) if R is not None else 180.0)
            line.append("%s %.2f%%" % (name, 100 * e.max()))
        if not args.quiet:
            print("[focal] %3d/%d %-16s %5d matches | %s" % (k + 1, len(plist), p.name, len(x1), "  ".join(line)),
                  flush=True)
    print("\nFocal lengths unknown, principal points known: %d real pairs (%s), identical SIFT matches" % (
        len(plist), args.sets))
    print("%-17s %12s %12s %9s %8s %10s" % ("method", "median f err", "within 2%", "AUC@5", "failed", "ms/pair"))
    for name in methods:
        e = np.array(ferr[name])
        auc = "%.1f" % (100 * pose_auc(perr[name])[2]) if perr[name] else "-"
        print("%-17s %11.2f%% %11.0f%% %9s %8d %10.1f" % (name, 100 * np.median(e), 100 * np.mean(e <= 0.02), auc,
                                                         int(np.sum(e == 9.0)) // 2, 1e3 * np.median(secs[name])))
    print("(ms/pair: median wall time of the call, this machine; only ratios within one run count)")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(TOP, "build"), help="the build tree (default: build)")
    ap.add_argument("--data", default=os.path.join(TOP, "..", "shared", "data"))
    ap.add_argument("--sets", default="herz_jesu,castle,merton")
    ap.add_argument("--gap", type=int, default=2, help="pairs i < j with j - i <= GAP (default 2)")
    ap.add_argument("--quiet", action="store_true", help="no line per pair")
    ap.add_argument("--seed", type=int, default=0, help="seed of the 'ours shared' rows' searches (default 0)")
    ap.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    args.build = os.path.abspath(args.build)
    args.data = os.path.abspath(args.data)
    sys.path.insert(0, REALPAIRS)
    if args.inner:
        return inner(args)
    import realpairs
    py = realpairs.ensure_venv(args.build)
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    cmd = [py, os.path.abspath(__file__), "--inner", "--build", args.build, "--data", args.data, "--sets", args.sets,
           "--gap", str(args.gap), "--seed", str(args.seed)] + (["--quiet"] if args.quiet else [])
    return subprocess.run(cmd, env=env, cwd=args.build).returncode


if __name__ == "__main__":
    sys.exit(main())
