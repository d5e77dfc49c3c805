# SPDX-License-Identifier: BSD-3-Clause
"""PoseLib's estimate_relative_pose against epi_emat with its default
settings (the automatic threshold) on the scenes that `calibrated --save
DIR` wrote (same data as the C benchmark's table), printed side by side.

Usage: python run_poselib.py DIR [DIR/calibrated_*.bin files are read]
Needs poselib (pip install poselib); the epipolar package only when the
C benchmark's results (calibrated_*.ours beside each .bin) are absent.

epi_emat's poses and times are those that the C benchmark measured and
saved (calibrated_*.ours; the same library, called from C), or else
epipolar.EssentialEstimator() with its defaults run here. PoseLib's PINHOLE
camera has no skew, so it gets the points in normalised coordinates
y = K^-1 x with a unit camera, and the threshold of the saved scenes
(FACTOR x sigma px, as OpenCV in calibrated.c) over the mean focal length;
its RANSAC and bundle options are otherwise its defaults. Success, errors
and the bound are as in calibrated.c; times are thread CPU times.
"""
from __future__ import annotations

import glob
import os
import struct
import sys
import time

import numpy as np

import poselib


def read(path):
    with open(path, "rb") as f:
        n, trials = struct.unpack("<ii", f.read(8))
        sigma, frac, thr = struct.unpack("<ddd", f.read(24))
        rec = 9 + 9 + 9 + 3 + 2 + 4 * n
        data = np.frombuffer(f.read(), dtype="<f8").reshape(trials, rec)
    return n, sigma, frac, thr, data


def rot_deg(A, B):
    return np.degrees(np.arccos(np.clip((np.trace(A @ B.T) - 1) / 2, -1, 1)))


def t_deg(a, b):
    return np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))


def read_ours(path, trials):
    """(R, t, seconds) per trial from the .ours file beside path, or None."""
    side = path[:-4] + ".ours"
    if not os.path.exists(side):
        return None
    a = np.fromfile(side, dtype="<f8").reshape(-1, 13)
    if len(a) != trials:
        return None
    return [(None if np.isnan(r[0]) else r[0:9].reshape(3, 3), r[9:12], 1e-3 * r[12]) for r in a]


def run_ours(data, n):
    """epipolar.EssentialEstimator() with its defaults on each scene."""
    import epipolar
    est = epipolar.EssentialEstimator()
    out = []
    for row in data:
        K1, K2 = row[0:9].reshape(3, 3), row[9:18].reshape(3, 3)
        x1 = np.ascontiguousarray(row[32:32 + 2 * n].reshape(n, 2))
        x2 = np.ascontiguousarray(row[32 + 2 * n:].reshape(n, 2))
        t0 = time.thread_time()
        try:
            r = est.estimate(x1, x2, K1, K2)
            Rr, tr = r.R, r.t
        except epipolar.EpipolarError:
            Rr, tr = None, None
        out.append((Rr, tr, time.thread_time() - t0))
    return out


def normalise(K, x):
    h = np.column_stack([x, np.ones(len(x))]) @ np.linalg.inv(K).T
    return np.ascontiguousarray(h[:, :2] / h[:, 2:])


def main(d):
    print("| N | mismatches | sigma px | method | success % | rot err deg | t err deg | ms | rot / ours | t / ours |")
    print("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|")
    unit = {"model": "PINHOLE", "width": 640, "height": 480, "params": [1.0, 1.0, 0.0, 0.0]}
    for path in sorted(glob.glob(os.path.join(d, "calibrated_*.bin")), key=lambda p: (
            int(p.split("_n")[1].split("_")[0]), p)):
        n, sigma, frac, thr, data = read(path)
        ours_name = "epi_emat defaults (automatic threshold)"
        res = {ours_name: [], "poselib.estimate_relative_pose": []}
        ours_all = read_ours(path, len(data))
        if ours_all is None:
            ours_all = run_ours(data, n)
        for row, (Rr, tr, ours) in zip(data, ours_all):
            K1, K2 = row[0:9].reshape(3, 3), row[9:18].reshape(3, 3)
            R, t = row[18:27].reshape(3, 3), row[27:30]
            br, bt = row[30], row[31]
            x1 = np.ascontiguousarray(row[32:32 + 2 * n].reshape(n, 2))
            x2 = np.ascontiguousarray(row[32 + 2 * n:].reshape(n, 2))
            f = 0.25 * (K1[0, 0] + K1[1, 1] + K2[0, 0] + K2[1, 1])
            y1, y2 = normalise(K1, x1), normalise(K2, x2)
            t0 = time.thread_time()
            pose, _ = poselib.estimate_relative_pose(y1, y2, unit, unit, {"max_epipolar_error": thr / f}, {})
            theirs = time.thread_time() - t0
            for name, RR, tt, sec in ((ours_name, Rr, tr, ours),
                                      ("poselib.estimate_relative_pose", pose.R, pose.t, theirs)):
                if RR is None:
                    res[name].append((np.inf, np.inf, sec, False))
                    continue
                er, et = rot_deg(RR, R), t_deg(np.asarray(tt), t)
                ok = np.radians(er) <= 5 * br and np.radians(et) <= 5 * bt
                res[name].append((er, et, sec, ok))
        med = {k: np.median(np.array(v)[:, :3], axis=0) for k, v in res.items()}
        base = med[ours_name]
        for name, v in res.items():
            a = np.array(v)
            m = med[name]
            print("| %d | %.0f%% | %.1f | %s | %.1f | %.4f | %.4f | %.2f | %.2f | %.2f |" % (
                n, 100 * frac, sigma, name, 100 * a[:, 3].mean(), m[0], m[1], 1e3 * m[2], m[0] / base[0],
                m[1] / base[1]))
        sys.stdout.flush()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
