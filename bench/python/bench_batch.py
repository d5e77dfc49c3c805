# SPDX-License-Identifier: BSD-3-Clause
"""Throughput of find_fundamental_many against a Python loop and OpenCV
(docs/scale.md): P pairs (default 10,000) of N = 500 correspondences, 30%
mismatches, sigma = 1 px, LO-RANSAC + EFNS, threshold 3 px, confidence
0.999, on the same data in the same run:

- a Python loop over epipolar.find_fundamental (seed k for pair k: the batch's rule),
- epipolar.find_fundamental_many on 1 thread and on 2 threads,
- a Python loop over cv2.findFundamentalMat(USAC_ACCURATE) (when cv2 is installed; cv2.setNumThreads(1)).

Pairs per second are wall-clock (the 2-thread figure needs it); the ratios
within one run count on a shared machine. It checks that the 1-thread and
2-thread results and the loop's are bit-identical (exit 1 if not).

    python bench/python/bench_batch.py [--pairs P] [--n N] [--opencv-pairs Q]
"""
from __future__ import annotations

import argparse
import pickle
import sys
import time

import warnings

import numpy as np

import epipolar

OPTIONS = dict(robust="lo_ransac", robust_threshold=3.0, robust_confidence=0.999)


def rotation_y(deg: float) -> np.ndarray:
    a = np.radians(deg)
    return np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])


def make_pairs(count: int, n: int, seed: int = 7000):
    """Two 1024 x 768 cameras (f = 1000 px) 2 m apart, turned towards a box
    of points 8..12 m away; inliers with N(0, 1) noise, 30% uniform mismatches."""
    K = np.array([[1000.0, 0, 511.5], [0, 1000.0, 383.5], [0, 0, 1]])
    R = rotation_y(-10.0)
    t = -R @ np.array([2.0, 0.0, 0.0])
    out = []
    rng = np.random.default_rng(seed)
    for _ in range(count):
        X = rng.uniform([-2, -1.5, 8], [2, 1.5, 12], (n, 3))
        p1 = X @ K.T
        p2 = (X @ R.T + t) @ K.T
        x1 = p1[:, :2] / p1[:, 2:] + rng.standard_normal((n, 2))
        x2 = p2[:, :2] / p2[:, 2:] + rng.standard_normal((n, 2))
        bad = rng.permutation(n)[: int(round(0.3 * n))]
        x1[bad] = rng.uniform([0, 0], [1024, 768], (len(bad), 2))
        x2[bad] = rng.uniform([0, 0], [1024, 768], (len(bad), 2))
        out.append((x1, x2))
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pairs", type=int, default=10000)
    p.add_argument("--n", type=int, default=500)
    p.add_argument("--opencv-pairs", type=int, default=None)
    a = p.parse_args()
    warnings.simplefilter("ignore", epipolar.EpipolarWarning)
    pairs = make_pairs(a.pairs, a.n)
    print("bench_batch.py: %d pairs, N = %d, 30%% mismatches, sigma 1 px; libepipolar %s" %
          (a.pairs, a.n, epipolar.library_version))

    t = time.perf_counter()
    loop = [epipolar.find_fundamental(x1, x2, seed=k, **OPTIONS) for k, (x1, x2) in enumerate(pairs)]
    t_loop = time.perf_counter() - t
    t = time.perf_counter()
    one = epipolar.find_fundamental_many(pairs, threads=1, **OPTIONS)
    t_one = time.perf_counter() - t
    t = time.perf_counter()
    two = epipolar.find_fundamental_many(pairs, threads=2, **OPTIONS)
    t_two = time.perf_counter() - t
    P = a.pairs
    print("  %-46s %9.1f pairs/s  (%.2f s)" % ("Python loop of find_fundamental", P / t_loop, t_loop))
    print("  %-46s %9.1f pairs/s  (%.2f s)  x%.2f vs the loop" % ("find_fundamental_many, threads=1", P / t_one, t_one,
                                                                  t_loop / t_one))
    print("  %-46s %9.1f pairs/s  (%.2f s)  x%.2f vs 1 thread" % ("find_fundamental_many, threads=2", P / t_two, t_two,
                                                                 t_one / t_two))
    try:
        import cv2
    except ImportError:
        cv2 = None
        print("  OpenCV: cv2 not installed")
    if cv2 is not None:
        cv2.setNumThreads(1)
        q = min(a.opencv_pairs or P, P)
        t = time.perf_counter()
        for x1, x2 in pairs[:q]:
            cv2.findFundamentalMat(x1, x2, cv2.USAC_ACCURATE, 3.0, 0.999, 100000)
        t_cv = time.perf_counter() - t
        print("  %-46s %9.1f pairs/s  (%.2f s, %d pairs)  find_fundamental_many threads=1 x%.2f" %
              ("Python loop of cv2 USAC_ACCURATE (1 thread)", q / t_cv, t_cv, q, (P / t_one) / (q / t_cv)))
        print("  OpenCV %s" % cv2.__version__)
    # what a pair and its result cost to ship to and from a Dask worker
    print("  payload (pickle): a pair %d bytes, its result %d bytes" %
          (len(pickle.dumps(pairs[0], protocol=5)), len(pickle.dumps(one[0], protocol=5))))
    failed = sum(isinstance(r, Exception) for r in one)
    same = all((isinstance(x, Exception) and isinstance(y, Exception)) or
               (not isinstance(x, Exception) and not isinstance(y, Exception) and x.F.tobytes() == y.F.tobytes()
                and x.inlier_mask.tobytes() == y.inlier_mask.tobytes()) for x, y in zip(one, two))
    same_loop = all(isinstance(x, Exception) or
                    (x.F.tobytes() == y.F.tobytes() and x.inlier_mask.tobytes() == y.inlier_mask.tobytes())
                    for x, y in zip(one, loop))
    print("  failed pairs: %d; threads=1 = threads=2 = loop, bit for bit: %s" % (failed, "yes" if same and same_loop
                                                                                 else "NO"))
    return 0 if same and same_loop else 1


if __name__ == "__main__":
    sys.exit(main())
