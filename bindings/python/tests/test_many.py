# SPDX-License-Identifier: BSD-3-Clause
"""find_essential_many / reconstruct_many: each pair as its single call
seeded seed + first_index + k, the same results on 1 and 2 threads, a bad
pair returned as its error in its place."""
from __future__ import annotations

import numpy as np
import pytest

import epipolar

from test_emat import K1, K2, scene


def pairs(count=6):
    out = []
    for k in range(count):
        x1, x2, *_ = scene(n=120, outliers=0.3, sigma=0.5, seed=100 + k)
        out.append((x1, x2))
    return out


def test_essential_many_matches_single_calls_on_any_thread_count():
    ps = pairs()
    one = epipolar.find_essential_many(ps, K1, K2, threads=1, first_index=3)
    two = epipolar.find_essential_many(ps, K1, K2, threads=2, first_index=3)
    for k, (x1, x2) in enumerate(ps):
        ref = epipolar.find_essential(x1, x2, K1, K2, seed=3 + k)
        for r in (one[k], two[k]):
            assert isinstance(r, epipolar.EssentialResult)
            assert np.array_equal(r.E, ref.E) and np.array_equal(r.inlier_mask, ref.inlier_mask)


def test_a_bad_pair_is_returned_as_its_error():
    ps = pairs(3)
    ps[1] = (ps[1][0][:3], ps[1][1][:3])  # too few points
    res = epipolar.find_essential_many(ps, K1, K2, threads=2)
    assert isinstance(res[1], epipolar.EpipolarError)
    assert isinstance(res[0], epipolar.EssentialResult) and isinstance(res[2], epipolar.EssentialResult)
    with pytest.raises(ValueError):
        epipolar.find_essential_many(ps, K1, K2, threads=0)
    with pytest.raises(ValueError):
        epipolar.find_essential_many(ps)  # no cameras


def test_reconstruct_many_with_per_pair_cameras():
    ps = [(x1, x2, K1, K2) for x1, x2 in pairs(4)]
    res = epipolar.reconstruct_many(ps, threads=2, robust="lo_ransac")
    for k, (x1, x2, A, B) in enumerate(ps):
        ref = epipolar.reconstruct(x1, x2, K1=A, K2=B, robust="lo_ransac", seed=k)
        assert isinstance(res[k], epipolar.Reconstruction)
        assert np.array_equal(res[k].R, ref.R) and np.array_equal(res[k].inlier_mask, ref.inlier_mask)
