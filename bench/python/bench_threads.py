# SPDX-License-Identifier: BSD-3-Clause
"""Threads: 8 estimators in 8 threads vs one thread, same 1000 problems.

Issue 4, item 4: the 8-thread run gives bit-identical results to the
single-thread run (bindings/python/tests/test_threads.py checks that as a
test) and takes less wall time than the single thread on 2 cores (a timing
measurement, so it is here and not in the test suite).

The GIL is released during every C call (cffi does it in API mode), so the
C work of different estimators overlaps; the Python work around each call
still runs one thread at a time. The problems are sized so the C part
dominates (CPU-bound work). Each configuration runs several rounds,
interleaved, and the best wall time of each is compared, which keeps the
result meaningful on a machine shared with other jobs. The speed-up is
bounded by the number of cores (``os.cpu_count()``; 2 here).

    build/bindings/python/venv/bin/python bench/python/bench_threads.py

Exit status 1 if the results differ or 8 threads are not faster. Besides
the wall times it prints the cores actually used (CPU time / wall time),
which tells a real speed-up from other jobs taking the single thread's core.
"""
from __future__ import annotations

import argparse
import os
import sys
import threading
import time
import warnings

import numpy as np

import epipolar


def scene(n: int, seed: int, noise: float):
    rng = np.random.default_rng(seed)
    X = rng.uniform([-1.5, -1.5, 4.0], [1.5, 1.5, 8.0], (n, 3))
    a = np.deg2rad(12.0)
    ax = np.array([0.2, 1.0, 0.1]) / np.linalg.norm([0.2, 1.0, 0.1])
    S = np.array([[0, -ax[2], ax[1]], [ax[2], 0, -ax[0]], [-ax[1], ax[0], 0]])
    R = np.eye(3) + np.sin(a) * S + (1 - np.cos(a)) * S @ S
    t = np.array([-1.0, 0.1, 0.2])
    K = np.array([[800.0, 0, 320], [0, 800.0, 240], [0, 0, 1]])
    p1 = X @ K.T
    p2 = (X @ R.T + t) @ K.T
    x1 = p1[:, :2] / p1[:, 2:] + noise * rng.standard_normal((n, 2))
    x2 = p2[:, :2] / p2[:, 2:] + noise * rng.standard_normal((n, 2))
    return np.ascontiguousarray(x1), np.ascontiguousarray(x2)


def solve(est, items, out):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        for i, (x1, x2) in items:
            r = est.estimate(x1, x2)
            out[i] = r.F.tobytes() + r.covariance.tobytes()


def run_single(method, problems):
    out = {}
    c0, t0 = time.process_time(), time.perf_counter()
    solve(epipolar.FundamentalEstimator(method), list(enumerate(problems)), out)
    return time.perf_counter() - t0, time.process_time() - c0, out


def run_threads(method, problems, n_threads):
    out = {}
    ests = [epipolar.FundamentalEstimator(method) for _ in range(n_threads)]
    chunks = [[(i, problems[i]) for i in range(k, len(problems), n_threads)] for k in range(n_threads)]
    threads = [threading.Thread(target=solve, args=(ests[k], chunks[k], out)) for k in range(n_threads)]
    c0, t0 = time.process_time(), time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    return time.perf_counter() - t0, time.process_time() - c0, out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--problems", type=int, default=1000)
    p.add_argument("--threads", type=int, default=8)
    p.add_argument("--n", type=int, default=100, help="correspondences per problem")
    p.add_argument("--method", default="efns")
    p.add_argument("--rounds", type=int, default=5)
    args = p.parse_args(argv)

    problems = [scene(args.n, 5000 + i, 0.2 + 0.8 * ((i * 7) % 10) / 10.0) for i in range(args.problems)]
    singles, multis = [], []
    ref = None
    identical = True
    for k in range(args.rounds):
        # alternate the order so that neither configuration always runs second
        if k % 2 == 0:
            s1, s8 = run_single(args.method, problems), run_threads(args.method, problems, args.threads)
        else:
            s8, s1 = run_threads(args.method, problems, args.threads), run_single(args.method, problems)
        singles.append(s1[:2])
        multis.append(s8[:2])
        ref = s1[2] if ref is None else ref
        identical = identical and s1[2] == ref and s8[2] == ref
    (best1, cpu1), (best8, cpu8) = min(singles), min(multis)
    print("libepipolar %s, method %s, %d problems of N = %d, %d cores, best of %d rounds:"
          % (epipolar.library_version, args.method, args.problems, args.n, os.cpu_count() or 0, args.rounds))
    print("  1 thread:   %7.3f s wall, %7.3f s CPU  (%.1f us per problem)"
          % (best1, cpu1, best1 / args.problems * 1e6))
    print("  %d threads:  %7.3f s wall, %7.3f s CPU  (%.1f us per problem)"
          % (args.threads, best8, cpu8, best8 / args.problems * 1e6))
    print("  speed-up %.2fx (wall); cores in use: %.2f (1 thread), %.2f (%d threads)"
          % (best1 / best8, cpu1 / best1, cpu8 / best8, args.threads))
    print("  (on a machine shared with other jobs a single thread may get less than one core;"
          " the 'cores in use' line shows it)")
    print("  results bit-identical (F and covariance): %s" % identical)
    ok = identical and best8 < best1
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
