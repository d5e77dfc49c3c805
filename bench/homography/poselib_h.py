#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""PoseLib on the data bench/homography saved (homography --dump DIR).

    python3 bench/homography/poselib_h.py DIR

Prints, per cell: D / D_KCR of poselib.estimate_homography (LO-RANSAC with
its non-linear refinement, max_reproj_error 5 sigma) next to ours from the
same file, the time per call (from Python: includes the binding's
overhead), and for the pose and rotation scenes the errors of
motion_from_homography with its best solution chosen by the truth.
"""
import glob
import math
import os
import sys
import time

import numpy as np
import poselib


def read(path):
    with open(path) as f:
        lines = f.read().split("\n")
    n, trials, sigma = lines[0].split()
    n, trials, sigma = int(n), int(trials), float(sigma)
    K = np.array([float(v) for v in lines[1].split()]).reshape(3, 3)
    R = np.array([float(v) for v in lines[2].split()]).reshape(3, 3)
    t = np.array([float(v) for v in lines[3].split()])
    pts, row = [], 4
    for _ in range(trials):
        block = np.array([[float(v) for v in lines[row + i].split()] for i in range(2 * n)])
        row += 2 * n
        pts.append((block[:, 0].reshape(n, 2), block[:, 1].reshape(n, 2)))
    extra = {}
    for line in lines[row:]:
        if line.strip():
            k, *v = line.split()
            extra.setdefault(k, []).append([float(x) for x in v])
    return n, sigma, K, R, t, pts, extra


def herr2(Hs, H):
    h = Hs.reshape(9) / np.linalg.norm(Hs)
    if h @ H < 0:
        h = -h
    d = h - H
    d -= (d @ H) * H
    return d @ d


def rot_err(A, B):
    c = (np.trace(A.T @ B) - 1) / 2
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def ang(a, b):
    c = a @ b / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def fit(x1, x2, sigma):
    H, _ = poselib.estimate_homography(x1, x2, {"max_reproj_error": 5.0 * sigma})
    return H


def accuracy(d):
    print("1. D / D_KCR: PoseLib estimate_homography against ours (same data)")
    print("%-18s %9s %9s %9s %12s" % ("cell", "poselib", "optimal", "gold", "poselib us"))
    for path in sorted(glob.glob(os.path.join(d, "acc_*.txt"))):
        n, sigma, K, R, t, pts, extra = read(path)
        H = np.array([v[0] for v in extra["H"]])
        dkcr = extra["D_KCR"][0][0]
        s, t0 = 0.0, time.perf_counter()
        for x1, x2 in pts:
            s += herr2(fit(x1, x2, sigma), H)
        us = 1e6 * (time.perf_counter() - t0) / len(pts)
        print("%-18s %9.4f %9.4f %9.4f %12.1f" % (os.path.basename(path)[4:-4], math.sqrt(s / len(pts)) / dkcr,
                                                  extra["optimal"][0][0], extra["gold"][0][0], us))


def best_pose(Hn, R, t):
    poses, normals = poselib.motion_from_homography(Hn)
    best = None
    for p in poses:
        e = rot_err(p.R, R) + ang(np.asarray(p.t), t)
        if best is None or e < best[0]:
            best = (e, p)
    return best[1]


def pose(d):
    print("\n2. pose: PoseLib estimate_homography + motion_from_homography, best by the truth")
    print("%-8s %9s %9s %9s | ours first: %9s %9s %9s" % ("cell", "R deg", "t rel", "t deg", "R deg", "t rel",
                                                         "t deg"))
    for path in sorted(glob.glob(os.path.join(d, "pose_*.txt"))):
        n, sigma, K, R, t, pts, extra = read(path)
        Ki = np.linalg.inv(K)
        e = np.zeros(3)
        for x1, x2 in pts:
            H = fit(x1, x2, sigma)
            Hn = Ki @ H @ K
            Hn /= np.linalg.svd(Hn, compute_uv=False)[1]
            p = best_pose(Hn, R, t)
            tp = np.asarray(p.t)
            e += [rot_err(p.R, R), np.linalg.norm(tp - t) / np.linalg.norm(t), ang(tp, t)]
        e /= len(pts)
        o = extra["ours"][0]
        print("%-8s %9.4f %9.5f %9.4f |             %9.4f %9.5f %9.4f" % (os.path.basename(path)[5:-4], e[0], e[1],
                                                                          e[2], o[0], o[1], o[2]))
    print("\n3. pure rotation: PoseLib's R (best of motion_from_homography by the truth) against our ML rotation")
    for path in sorted(glob.glob(os.path.join(d, "rot_*.txt"))):
        n, sigma, K, R, t, pts, extra = read(path)
        Ki = np.linalg.inv(K)
        e = 0.0
        for x1, x2 in pts:
            H = fit(x1, x2, sigma)
            Hn = Ki @ H @ K
            Hn /= np.linalg.svd(Hn, compute_uv=False)[1]
            poses, _ = poselib.motion_from_homography(Hn)
            e += min(rot_err(p.R, R) for p in poses)
        print("sigma %.1f: PoseLib %.5f deg, ours %.5f deg" % (sigma, e / len(pts), extra["ours"][0][0]))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print("PoseLib", poselib.__version__)
    accuracy(sys.argv[1])
    pose(sys.argv[1])


if __name__ == "__main__":
    main()
