# SPDX-License-Identifier: BSD-3-Clause
"""Threads (issue item 4): the GIL is released during C calls, and separate
estimators in separate threads give bit-identical results to one thread.

The wall-time speed-up of the same workload is a timing measurement, so it
lives in bench/python/bench_threads.py (no timing assertions in tests)."""
from __future__ import annotations

import threading
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import epipolar
from scenes import make_scene

N_PROBLEMS = 1000
N_THREADS = 8


@pytest.fixture(scope="module")
def problems():
    out = []
    for i in range(N_PROBLEMS):
        s = make_scene(n=30 + i % 40, noise=0.2 + 0.8 * ((i * 7) % 10) / 10.0, seed=1000 + i)
        out.append((s.x1, s.x2))
    return out


def solve_all(est, items):
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        for i, (x1, x2) in items:
            r = est.estimate(x1, x2)
            out[i] = (r.F.tobytes(), r.covariance.tobytes(), r.residual, r.iterations, r.status)
    return out


@pytest.mark.parametrize(
    "method, options",
    [("efns", {}), ("hybrid", {}), ("efns", {"robust": "lo_ransac", "seed": 7})],
    ids=["efns", "hybrid", "efns+lo_ransac"],
)
def test_eight_threads_give_bit_identical_results(problems, method, options):
    if "robust" in options and "robust" not in epipolar.FundamentalEstimator().options:
        pytest.skip("this epipolar.h has no robust estimation")
    single = solve_all(epipolar.FundamentalEstimator(method, **options), enumerate(problems))
    chunks = [[(i, problems[i]) for i in range(k, N_PROBLEMS, N_THREADS)] for k in range(N_THREADS)]
    results = {}
    barrier = threading.Barrier(N_THREADS)

    def worker(chunk):
        est = epipolar.FundamentalEstimator(method, **options)  # one estimator per thread
        barrier.wait()  # all threads run at the same time
        return solve_all(est, chunk)

    with ThreadPoolExecutor(max_workers=N_THREADS) as pool:
        for part in pool.map(worker, chunks):
            results.update(part)
    assert len(results) == N_PROBLEMS
    assert results == single


def test_one_estimator_shared_by_threads_is_serialised_not_corrupted(problems):
    est = epipolar.FundamentalEstimator("efns")
    subset = list(enumerate(problems[:96]))
    single = solve_all(epipolar.FundamentalEstimator("efns"), subset)
    with ThreadPoolExecutor(max_workers=4) as pool:
        parts = list(pool.map(lambda k: solve_all(est, subset[k::4]), range(4)))
    merged = {}
    for part in parts:
        merged.update(part)
    assert merged == single


def test_find_fundamental_from_threads(problems):
    subset = problems[:64]
    ref = [epipolar.find_fundamental(x1, x2, method="ls").F.tobytes() for x1, x2 in subset]
    with ThreadPoolExecutor(max_workers=N_THREADS) as pool:
        got = list(pool.map(lambda p: epipolar.find_fundamental(p[0], p[1], method="ls").F.tobytes(), subset))
    assert got == ref


def test_the_gil_is_released_during_c_calls():
    """Without timing: with the interpreter's forced GIL switches made rare,
    another Python thread can only run while the main thread is inside C if
    the call released the GIL. Its counter must advance during such a call."""
    import sys
    import time

    s = make_scene(n=20000, noise=0.5, seed=77)  # a call of some 10 ms
    est = epipolar.FundamentalEstimator("gold_standard")
    counter = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            counter[0] += 1
            if counter[0] % 1000 == 0:
                time.sleep(0)  # give the GIL back voluntarily now and then

    old = sys.getswitchinterval()
    sys.setswitchinterval(30.0)
    thread = threading.Thread(target=spin)
    try:
        thread.start()
        advanced = []
        for _ in range(20):  # the other thread may wait for a core on a busy machine
            before = counter[0]
            est.estimate(s.x1, s.x2)  # the GIL is held from the read until cffi releases it
            advanced.append(counter[0] - before)
            if advanced[-1] > 0:
                break
    finally:
        stop.set()
        sys.setswitchinterval(old)
        thread.join()
    assert max(advanced) > 0, advanced
