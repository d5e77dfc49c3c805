# SPDX-License-Identifier: BSD-3-Clause
"""Robust reconstruction: reconstruct(..., robust=...) with an inlier mask,
NaN rows for outliers, and the choice between E/F and a homography."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import epipolar

from scenes import observe_with_mismatches, rot_deg, rotation

K1 = np.array([[820.0, 2.5, 310.0], [0.0, 790.0, 245.0], [0.0, 0.0, 1.0]])
K2 = np.array([[700.0, -1.5, 330.0], [0.0, 735.0, 228.0], [0.0, 0.0, 1.0]])


def scene(n=300, outliers=0.3, sigma=0.5, seed=0, planar=False):
    rng = np.random.default_rng(seed)
    R = rotation([0.2, 1.0, -0.1], 12.0)
    t = np.array([-0.9, 0.1, 0.25])
    t /= np.linalg.norm(t)
    z = np.full(n, 6.0) if planar else rng.uniform(4, 9, n)
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-1.5, 1.5, n), z])
    x1, x2, bad = observe_with_mismatches(rng, X, K1, K2, R, t, sigma, outliers)
    return x1, x2, R, t, bad


@pytest.mark.parametrize("robust", ["ransac", "msac", "lo_ransac"])
def test_known_cameras_reject_mismatches(robust):
    x1, x2, R, t, bad = scene(seed=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        r = epipolar.reconstruct(x1, x2, K1=K1, K2=K2, robust=robust, threshold=2.0, seed=1)
        plain = epipolar.reconstruct(x1, x2, K1=K1, K2=K2)
    m = r.inlier_mask
    assert m.dtype == np.bool_ and m.shape == (300,)
    assert (m & bad).sum() <= 3 and (m & ~bad).sum() >= 0.95 * (~bad).sum()
    assert r.model == "essential" and r.inliers == m.sum() and r.robust_threshold == 2.0
    assert np.isnan(r.points3d[~m]).all() and np.isfinite(r.points3d[m]).all()
    assert np.isnan(r.errors[~m]).all() and not r.in_front[~m].any()
    assert rot_deg(r.R, R) < 0.2 and np.degrees(np.arccos(min(1.0, abs(r.t @ t)))) < 1.0
    assert rot_deg(plain.R, R) > 5 * rot_deg(r.R, R)  # the mismatches spoil the plain fit
    assert plain.inlier_mask.all()


def test_unknown_focal_lengths_use_the_seven_point_search():
    x1, x2, _, _, bad = scene(seed=4, outliers=0.2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        r = epipolar.reconstruct(x1, x2, principal_point=(K1[:2, 2], K2[:2, 2]), focal_method="fixed",
                                 robust="lo_ransac", threshold=2.0, robust_focal="fundamental")
    assert r.model == "fundamental" and r.trials > 0
    assert (r.inlier_mask & bad).sum() <= 5 and (r.inlier_mask & ~bad).sum() >= 0.9 * (~bad).sum()


def test_a_plane_is_answered_through_the_homography():
    x1, x2, R, _, _ = scene(seed=5, planar=True, outliers=0.3)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        r = epipolar.reconstruct(x1, x2, K1=K1, K2=K2, robust="lo_ransac", threshold=2.0)
        off = epipolar.reconstruct(x1, x2, K1=K1, K2=K2, robust="lo_ransac", threshold=2.0,
                                   model_selection="off")
    assert r.model_selected == "homography" and r.model == "homography"
    assert r.gric_homography < r.gric_epipolar and r.h_inliers == r.inlier_mask.sum()
    n = r.plane_normal
    assert n is not None and abs(abs(n[2]) - 1) < 0.01  # the plane Z = 6 of camera 1
    assert rot_deg(r.R, R) < 0.5
    # without the selection the pipeline's own diagnosis still finds the plane among E's inliers
    assert off.model_selected is None and off.gric_homography == 0 and off.h_inliers == 0
    assert off.inliers == off.epipolar_inliers


def test_threshold_aliases_and_bad_values():
    x1, x2, _, _, _ = scene(seed=6)
    with pytest.raises(ValueError):
        epipolar.reconstruct(x1, x2, K1=K1, K2=K2, robust="lo_ransac", threshold=1.0, robust_threshold=1.0)
    with pytest.raises(epipolar.EpipolarError):
        epipolar.reconstruct(x1, x2, K1=K1, K2=K2, robust="lo_ransac", threshold=-1.0)
    with pytest.raises(ValueError):
        epipolar.reconstruct(x1, x2, K1=K1, K2=K2, robust="lmeds")
