# SPDX-License-Identifier: BSD-3-Clause
"""Known-K pose on the VGG sets against what their noise allows.

For every pair of views with at least 8 common tracks in ../shared/data
(Merton College I, Model House): raw corners, the K of the ground-truth
camera matrices as given, ``epipolar.find_essential(..., robust="none")``.
It prints, per pair, the rotation and translation-direction errors against
the ground truth beside the RMS errors the estimate's own covariance
predicts (first order, at the noise level sigma the fit measures), and
(E_gt - E) / sigma^2: the reprojection error of the ground-truth pose
(points optimally corrected to its F) above the fit's, which is ~ chi^2(5)
when the ground truth is exact and the noise Gaussian (median 4.35).

    python3 bench/calibrated/vgg_limit.py [--data ../shared/data] [--mismatches 0.3 --draws 5]

With --mismatches FRACTION it also runs the robust path on every pair with
at least 20 tracks: in each of --draws draws that fraction of the
correspondences gets its image-2 point replaced by a uniform point of the
corners' bounding box, and ``epipolar.reconstruct(..., K1=, K2=,
robust="lo_ransac")`` (default threshold) is compared with the plain
reconstruction of the surviving true correspondences, pooled over all
draws: median rotation errors, their ratio, the share of true
correspondences kept in the mask and the mismatches kept.

Exit 77 when the data are absent.
"""
from __future__ import annotations

import argparse
import glob
import itertools
import os
import sys
import warnings
from typing import List, Tuple

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "realpairs"))
from data import rq  # noqa: E402

import epipolar  # noqa: E402

SETS = ("merton_college_1", "model_house")


def camera(path: str, points: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P = K [R | t] by RQ, K[2,2] = 1, the sign of P putting the set's 3-D
    points in front of the camera (P is given up to a factor of either sign)."""
    P = np.loadtxt(path)
    if np.median(P[2, :3] @ points.T + P[2, 3]) < 0:
        P = -P
    K, R = rq(P[:, :3])
    t = np.linalg.solve(K, P[:, 3])
    return K / K[2, 2], R, t


def load(folder: str):
    """Corners, tracks (-1: not seen) and cameras of a VGG folder (either layout)."""
    corners = [np.loadtxt(p) for p in sorted(glob.glob(os.path.join(folder, "2D", "*.corners")))]
    points = np.loadtxt(glob.glob(os.path.join(folder, "3D", "*p3d"))[0])
    cams = [camera(p, points) for p in sorted(glob.glob(os.path.join(folder, "*", "*.P")))]
    nview = glob.glob(os.path.join(folder, "2D", "*nview-corners"))[0]
    tracks = np.array([[-1 if v == "*" else int(v) for v in line.split()] for line in open(nview) if line.strip()])
    return corners, tracks, cams


def skew(t: np.ndarray) -> np.ndarray:
    return np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])


def angle_deg(R: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))))


def vec_deg(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1.0, 1.0))))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                                  "shared", "data"))
    p.add_argument("--mismatches", type=float, default=0.0)
    p.add_argument("--draws", type=int, default=5)
    a = p.parse_args()
    if not all(os.path.isdir(os.path.join(a.data, s)) for s in SETS):
        print("vgg_limit: %s has not the VGG sets: skipped" % a.data)
        return 77
    rows: List[Tuple[str, int, float, float, float, float, float]] = []
    print("%-18s %5s %4s | %8s %8s %6s | %8s %8s | %9s" % ("set", "pair", "n", "R err", "R pred", "ratio",
                                                           "t err", "t pred", "dE/s^2"))
    for name in SETS:
        corners, tracks, cams = load(os.path.join(a.data, name))
        for i, j in itertools.combinations(range(len(cams)), 2):
            sel = (tracks[:, i] >= 0) & (tracks[:, j] >= 0)
            n = int(sel.sum())
            if n < 8:
                continue
            x1, x2 = corners[i][tracks[sel, i]], corners[j][tracks[sel, j]]
            (K1, R1, t1), (K2, R2, t2) = cams[i], cams[j]
            R, t = R2 @ R1.T, t2 - R2 @ R1.T @ t1
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                e = epipolar.find_essential(x1, x2, K1, K2, robust="none")
                F = np.linalg.inv(K2).T @ skew(t) @ R @ np.linalg.inv(K1)
                E_gt = epipolar.triangulate_optimal(F / np.linalg.norm(F), x1, x2)[3]
                F_fit = np.linalg.inv(K2).T @ e.E @ np.linalg.inv(K1)
                E_fit = epipolar.triangulate_optimal(F_fit / np.linalg.norm(F_fit), x1, x2)[3]
            cov = np.asarray(e.covariance)
            r_err, t_err = angle_deg(e.R @ R.T), vec_deg(np.asarray(e.t), t)
            r_pred = float(np.degrees(np.sqrt(np.trace(cov[:3, :3]))))
            t_pred = float(np.degrees(np.sqrt(np.trace(cov[3:, 3:]))))
            d = (E_gt - E_fit) / (E_fit / (n - 5))
            rows.append((name, n, r_err, r_pred, t_err, t_pred, d))
            print("%-18s %2d,%-2d %4d | %8.3f %8.3f %6.2f | %8.3f %8.3f | %9.1f" % (name, i, j, n, r_err, r_pred,
                                                                                   r_err / r_pred, t_err, t_pred, d))
    for label, sub in (("all", rows), ("n >= 20", [r for r in rows if r[1] >= 20])):
        arr = np.array([r[1:] for r in sub])
        print("%s, %d pairs: median rotation error %.3f deg (predicted RMS %.3f), translation %.3f deg (predicted "
              "%.3f); RMS of error / predicted: rotation %.2f, translation %.2f; median dE/sigma^2 %.2f "
              "(chi^2(5): 4.35)" % (label, len(sub), np.median(arr[:, 1]), np.median(arr[:, 2]), np.median(arr[:, 3]),
                                    np.median(arr[:, 4]), np.sqrt(np.mean((arr[:, 1] / arr[:, 2]) ** 2)),
                                    np.sqrt(np.mean((arr[:, 3] / arr[:, 4]) ** 2)), np.median(arr[:, 5])))
    if a.mismatches > 0:
        robust(a.data, a.mismatches, a.draws)
    return 0


def robust(data: str, fraction: float, draws: int) -> None:
    sets = {name: load(os.path.join(data, name)) for name in SETS}
    plain, rob = [], []
    kept = true = false = 0
    for draw in range(draws):
        rng = np.random.default_rng(1 + draw)
        for name in SETS:
            corners, tracks, cams = sets[name]
            for i, j in itertools.combinations(range(len(cams)), 2):
                sel = (tracks[:, i] >= 0) & (tracks[:, j] >= 0)
                n = int(sel.sum())
                if n < 20:
                    continue
                x1, x2 = corners[i][tracks[sel, i]], corners[j][tracks[sel, j]]
                R = cams[j][1] @ cams[i][1].T
                bad = rng.permutation(n)[: int(fraction * n)]
                y2 = x2.copy()
                y2[bad] = rng.uniform(x2.min(0), x2.max(0), size=(len(bad), 2))
                good = np.ones(n, bool)
                good[bad] = False
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    p = epipolar.reconstruct(x1[good], x2[good], K1=cams[i][0], K2=cams[j][0])
                    r = epipolar.reconstruct(x1, y2, K1=cams[i][0], K2=cams[j][0], robust="lo_ransac")
                plain.append(angle_deg(p.R @ R.T))
                rob.append(angle_deg(r.R @ R.T))
                mask = np.asarray(r.inlier_mask)
                kept += int((mask & good).sum())
                true += int(good.sum())
                false += int((mask & ~good).sum())
    print("robust, %.0f%% mismatches, %d draws x %d pairs: median rotation error %.4f deg against %.4f deg of the "
          "plain fit on the true correspondences (ratio %.3f); true correspondences kept %.1f%%, mismatches kept %d "
          "(%.2f per fit)" % (100 * fraction, draws, len(plain) // draws, np.median(rob), np.median(plain),
                              np.median(rob) / np.median(plain), 100.0 * kept / true, false, false / len(plain)))


if __name__ == "__main__":
    sys.exit(main())
