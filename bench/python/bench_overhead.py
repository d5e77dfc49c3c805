# SPDX-License-Identifier: BSD-3-Clause
"""Call overhead of the Python binding: find_fundamental vs the C call.

Issue 4, item 5: a Python call of epipolar.find_fundamental at N = 100 must
cost at most 15 us more than the C call.

The C side is timed in C (clock_gettime around a loop, no Python in
between), on the same points and method:

- ``c_estimate``: epi_fmat_estimate alone on a reused handle: "the C call".
- ``c_find``: what find_fundamental asks of the library per call:
  epi_fmat_create, set the method, epi_fmat_estimate, epi_fmat_free (its
  result reads the info keys, inlier mask and covariance from its private
  handle only when they are used).
- ``c_estimator``: what FundamentalEstimator.estimate asks per call on its
  reused handle: epi_fmat_estimate, every info key, epi_fmat_inliers,
  epi_fmat_covariance.

The checked number is ``find_fundamental - c_estimate`` (everything the
binding adds, including the extra library calls it makes); the other
differences are printed to show where the time goes. Both sides are timed
with the calling thread's CPU clock (CLOCK_THREAD_CPUTIME_ID, which
``time.thread_time`` reads), so other processes on a shared machine do not
count; each timing is the minimum over rounds of the mean over a batch, and
C and Python batches are interleaved so both see the same cache pressure.

Run with the binding's test environment, against the same library the
package was built with (pkg-config finds it as for the build, see
docs/python.md):

    PKG_CONFIG_PATH=build/bindings/python/pkgconfig \\
        build/bindings/python/venv/bin/python bench/python/bench_overhead.py

Exit status 1 if the overhead exceeds the budget (--budget-us, default 15).
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
import time

import numpy as np

import epipolar

C_SOURCE = r"""
#include <time.h>
#include <epipolar.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* seconds per call of epi_fmat_estimate on a reused handle; < 0 on failure */
static double bench_estimate(const double *x1, const double *x2, size_t n, int method, int reps)
{
    epi_fmat *est = epi_fmat_create();
    double F[9], t0;
    int r;
    if (est == NULL || epi_fmat_set_param(est, EPI_FMAT_METHOD, method) != EPI_OK) {
        epi_fmat_free(est);
        return -1.0;
    }
    t0 = now_s();
    for (r = 0; r < reps; r++)
        if (epi_fmat_estimate(est, x1, x2, n, F) < 0) {
            epi_fmat_free(est);
            return -1.0;
        }
    t0 = (now_s() - t0) / reps;
    epi_fmat_free(est);
    return t0;
}

/* seconds per call of the library work of find_fundamental (with_cov = 0:
 * a fresh handle per call, nothing read back) or FundamentalEstimator.estimate
 * (with_cov = 1: a reused handle, every info key, the inliers, the covariance) */
static double bench_equivalent(const double *x1, const double *x2, size_t n, int method, int reps,
                               const int *keys, int nkeys, int with_cov)
{
    double F[9], cov[81], v, t0;
    unsigned char mask[4096];
    epi_fmat *shared = with_cov ? epi_fmat_create() : NULL;
    int r, k, failed = 0;
    if (with_cov && (shared == NULL || epi_fmat_set_param(shared, EPI_FMAT_METHOD, method) != EPI_OK)) {
        epi_fmat_free(shared);
        return -1.0;
    }
    t0 = now_s();
    for (r = 0; r < reps && !failed; r++) {
        epi_fmat *est = shared;
        if (!with_cov) {
            est = epi_fmat_create();
            failed = est == NULL || epi_fmat_set_param(est, EPI_FMAT_METHOD, method) != EPI_OK;
        }
        failed = failed || n > sizeof mask || epi_fmat_estimate(est, x1, x2, n, F) < 0;
        if (with_cov && !failed) {
            for (k = 0; k < nkeys; k++)
                (void)epi_fmat_get_info(est, (epi_fmat_info)keys[k], &v);
            failed = epi_fmat_inliers(est, mask, n) < 0 || epi_fmat_covariance(est, cov) < 0;
        }
        if (!with_cov)
            epi_fmat_free(est);
    }
    t0 = (now_s() - t0) / reps;
    epi_fmat_free(shared);
    return failed ? -1.0 : t0;
}
"""

C_CDEF = """
double bench_estimate(const double *x1, const double *x2, size_t n, int method, int reps);
double bench_equivalent(const double *x1, const double *x2, size_t n, int method, int reps,
                        const int *keys, int nkeys, int with_cov);
"""


def build_c_module(tmp: str):
    """Compile the C timing loops against the library pkg-config finds."""
    from cffi import FFI

    ffi = FFI()
    ffi.cdef(C_CDEF)
    ffi.set_source_pkgconfig("_epi_bench_c", ["libepipolar"], C_SOURCE, extra_compile_args=["-O2"])
    ffi.compile(tmpdir=tmp, verbose=False)
    sys.path.insert(0, tmp)
    return importlib.import_module("_epi_bench_c")


def scene(n: int, seed: int = 0, noise: float = 0.5):
    """Random points in front of two cameras (800 px focal length), with noise."""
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


def time_py(fn, reps: int) -> float:
    t0 = time.thread_time()  # the same clock as the C loops: CLOCK_THREAD_CPUTIME_ID
    for _ in range(reps):
        fn()
    return (time.thread_time() - t0) / reps


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--n", type=int, default=100)
    p.add_argument("--method", default="efns")
    p.add_argument("--reps", type=int, default=100, help="calls per batch")
    p.add_argument("--rounds", type=int, default=40, help="batches; the minimum is kept")
    p.add_argument("--budget-us", type=float, default=15.0)
    args = p.parse_args(argv)

    x1, x2 = scene(args.n)
    lib = epipolar.lib
    method = epipolar.METHODS[args.method]
    keys = sorted(v for k, v in epipolar.ffi.typeof("epi_fmat_info").relements.items())
    with tempfile.TemporaryDirectory() as tmp:
        cmod = build_c_module(tmp)
        cffi_ffi = cmod.ffi
        cx1 = cffi_ffi.from_buffer("double[]", x1)
        cx2 = cffi_ffi.from_buffer("double[]", x2)
        ckeys = cffi_ffi.new("int[]", keys)

        est = epipolar.FundamentalEstimator(args.method)
        clib = cmod.lib
        names = ("c_estimate", "c_find", "c_estimator", "find_fundamental", "estimate")
        results = {k: [] for k in names}
        # warm-up (page faults, caches, the branch predictor)
        epipolar.find_fundamental(x1, x2, method=args.method)
        clib.bench_equivalent(cx1, cx2, args.n, method, 20, ckeys, len(keys), 0)
        for _ in range(args.rounds):
            results["c_estimate"].append(clib.bench_estimate(cx1, cx2, args.n, method, args.reps))
            results["find_fundamental"].append(
                time_py(lambda: epipolar.find_fundamental(x1, x2, method=args.method), args.reps))
            results["c_find"].append(
                clib.bench_equivalent(cx1, cx2, args.n, method, args.reps, ckeys, len(keys), 0))
            results["c_estimator"].append(
                clib.bench_equivalent(cx1, cx2, args.n, method, args.reps, ckeys, len(keys), 1))
            results["estimate"].append(time_py(lambda: est.estimate(x1, x2), args.reps))
        if min(min(results[k]) for k in ("c_estimate", "c_find", "c_estimator")) < 0:
            print("the C loop failed", file=sys.stderr)
            return 2
    best = {k: min(v) * 1e6 for k, v in results.items()}
    overhead = best["find_fundamental"] - best["c_estimate"]
    print("libepipolar %s, method %s, N = %d, best of %d x %d calls (us per call):"
          % (epipolar.library_version, args.method, args.n, args.rounds, args.reps))
    for k in names:
        print("  %-18s %8.2f" % (k, best[k]))
    print("overhead find_fundamental - c_estimate:  %6.2f us (budget %.1f us)" % (overhead, args.budget_us))
    print("  of which Python (find_fundamental - c_find):  %6.2f us" % (best["find_fundamental"] - best["c_find"]))
    print("FundamentalEstimator.estimate - c_estimator: %6.2f us (Python only; estimate also computes the covariance)"
          % (best["estimate"] - best["c_estimator"]))
    ok = overhead <= args.budget_us
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
