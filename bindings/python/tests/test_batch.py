# SPDX-License-Identifier: BSD-3-Clause
"""find_fundamental_many (epi_fmat_estimate_batch): each pair is the single
call with seed + k, bit for bit, for any thread count; a bad pair is an
EpipolarError in its place; the GIL is released during the call."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import epipolar
from scenes import make_scene

pytestmark = pytest.mark.skipif(not hasattr(epipolar, "find_fundamental_many"), reason="no batch API")


def with_mismatches(seed: int, n: int, frac: float = 0.3):
    s = make_scene(n=n, noise=1.0, seed=seed)
    rng = np.random.default_rng(seed + 99)
    x2 = s.x2.copy()
    bad = rng.random(n) < frac
    x2[bad] = rng.uniform([0, 0], [640, 480], (int(bad.sum()), 2))
    return s.x1, x2


@pytest.fixture(scope="module")
def pairs():
    return [with_mismatches(100 + k, 40 + (k * 13) % 120) for k in range(60)]


def test_pairs_equal_single_calls(pairs):
    out = epipolar.find_fundamental_many(pairs, robust="lo_ransac", seed=11)
    assert len(out) == len(pairs)
    for k, ((x1, x2), r) in enumerate(zip(pairs, out)):
        assert isinstance(r, epipolar.BatchFundamentalResult), r
        assert r.seed == 11 + k
        one = epipolar.find_fundamental(x1, x2, robust="lo_ransac", seed=11 + k)
        assert one.F.tobytes() == r.F.tobytes(), k
        assert one.inlier_mask.tobytes() == r.inlier_mask.tobytes()
        assert one.residual == r.residual and one.inliers == r.inliers and one.sigma == r.sigma
        assert one.status == r.status


@pytest.mark.parametrize("threads", [0, 2, 3, 16])
def test_threads_bit_identical(pairs, threads):
    ref = epipolar.find_fundamental_many(pairs, robust="lo_ransac")
    out = epipolar.find_fundamental_many(pairs, threads=threads, robust="lo_ransac")
    for a, b in zip(ref, out):
        assert a.F.tobytes() == b.F.tobytes()
        assert a.inlier_mask.tobytes() == b.inlier_mask.tobytes()
        assert a.residual == b.residual


def test_first_index_splits_a_batch(pairs):
    whole = epipolar.find_fundamental_many(pairs, robust="lo_ransac", seed=5)
    head = epipolar.find_fundamental_many(pairs[:25], robust="lo_ransac", seed=5)
    tail = epipolar.find_fundamental_many(pairs[25:], robust="lo_ransac", seed=5, first_index=25)
    for a, b in zip(whole, head + tail):
        assert a.F.tobytes() == b.F.tobytes()


def test_bad_pairs_in_place(pairs):
    x1, x2 = pairs[0]
    nan = x1.copy()
    nan[3, 0] = np.nan
    items = [pairs[1], (x1[:5], x2[:5]), (nan, x2), "not a pair", (x1, x2[:-1]), (x1[:, :1], x2), pairs[2]]
    out = epipolar.find_fundamental_many(items, robust="lo_ransac")
    assert isinstance(out[0], epipolar.FundamentalResult)
    assert isinstance(out[1], epipolar.TooFewPointsError) and "8" in str(out[1])
    assert isinstance(out[2], epipolar.NonFiniteError) and "x1" in str(out[2])
    for k in (3, 4, 5):
        assert isinstance(out[k], epipolar.InvalidArgumentError), out[k]
    assert isinstance(out[6], epipolar.FundamentalResult)
    # the pairs around the bad ones keep their own seeds (index 0 and 6)
    ref = epipolar.find_fundamental(*pairs[2], robust="lo_ransac", seed=6)
    assert ref.F.tobytes() == out[6].F.tobytes()


def test_empty_and_options():
    assert epipolar.find_fundamental_many([]) == []
    assert epipolar.find_fundamental_many(iter([])) == []
    with pytest.raises(ValueError):
        epipolar.find_fundamental_many([], threads=-1)
    with pytest.raises(TypeError):
        epipolar.find_fundamental_many([], no_such_option=1)


def test_batch_result_has_no_covariance(pairs):
    r = epipolar.find_fundamental_many(pairs[:1])[0]
    with pytest.raises(epipolar.NoResultError):
        r.covariance
    assert r.info["residual"] == r.residual
    assert "BatchFundamentalResult" in repr(r) and "seed=0" in repr(r)


def test_gil_released_during_the_call():
    """The main thread keeps running Python while the batch runs: with the
    GIL held during the C call, it would stall for the whole call."""
    items = [with_mismatches(500 + k, 300) for k in range(1000)]  # robust fits: well above the 0.2 s below
    done = threading.Event()
    span = []

    def work():
        t0 = time.perf_counter()
        epipolar.find_fundamental_many(items, robust="lo_ransac")
        span.append(time.perf_counter() - t0)
        done.set()

    t = threading.Thread(target=work)
    last = time.perf_counter()
    t.start()
    max_gap = 0.0
    while not done.is_set():
        now = time.perf_counter()
        max_gap = max(max_gap, now - last)
        last = now
    t.join()
    assert span[0] > 0.2, "the batch is too short to tell (%.3f s)" % span[0]
    assert max_gap < span[0] / 2, (max_gap, span[0])
