# SPDX-License-Identifier: BSD-3-Clause
"""find_essential / EssentialEstimator: exact pose, robustness to
mismatches, the threshold reported, covariance against the KCR bound,
bad input, warnings, options."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import epipolar
from epipolar import lib, ffi

from scenes import rotation, skew

K1 = np.array([[820.0, 2.5, 310.0], [0.0, 790.0, 245.0], [0.0, 0.0, 1.0]])
K2 = np.array([[700.0, -1.5, 330.0], [0.0, 735.0, 228.0], [0.0, 0.0, 1.0]])


def scene(n=200, outliers=0.0, sigma=0.0, seed=0):
    rng = np.random.default_rng(seed)
    R = rotation([0.2, 1.0, -0.1], 12.0)
    t = np.array([-0.9, 0.1, 0.25])
    t /= np.linalg.norm(t)
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-1.5, 1.5, n), rng.uniform(4, 9, n)])
    X2 = X @ R.T + t
    p1 = X @ K1.T
    p2 = X2 @ K2.T
    x1 = p1[:, :2] / p1[:, 2:]
    x2 = p2[:, :2] / p2[:, 2:]
    t1, t2 = x1.copy(), x2.copy()
    x1 = x1 + sigma * rng.standard_normal(x1.shape)
    x2 = x2 + sigma * rng.standard_normal(x2.shape)
    bad = rng.random(n) < outliers
    x2[bad] = rng.uniform([0, 0], [640, 480], (int(bad.sum()), 2))
    return x1, x2, R, t, bad, t1, t2


def rot_err(A, B):
    return float(np.arccos(np.clip((np.trace(A.T @ B) - 1) / 2, -1, 1)))


def test_exact_pose_and_e():
    x1, x2, R, t, _, _, _ = scene(60)
    r = epipolar.find_essential(x1, x2, K1, K2, robust="none")
    assert np.linalg.norm(r.R - R) < 1e-9
    assert np.linalg.norm(r.t - t) < 1e-9
    E = skew(t) @ R
    E = E / np.linalg.norm(E)
    E = -E if E.flat[np.argmax(np.abs(E))] < 0 else E
    assert np.max(np.abs(r.E - E)) < 1e-9
    assert r.inlier_mask.all() and r.refined


@pytest.mark.parametrize("robust", ["ransac", "msac", "lo_ransac"])
def test_mismatches_are_rejected(robust):
    x1, x2, R, t, bad, _, _ = scene(300, outliers=0.5, sigma=0.5, seed=3)
    r = epipolar.find_essential(x1, x2, K1, K2, robust=robust, robust_threshold=2.0, seed=1)
    # 0.5 px on a narrow field of view with a sideways translation: errors of
    # about 0.2 degrees (rotation and translation are coupled here)
    assert np.degrees(rot_err(r.R, R)) < 0.6
    assert np.degrees(np.arccos(np.clip(r.t @ t, -1, 1))) < 0.6
    assert (r.inlier_mask[bad]).sum() <= 3
    assert r.inlier_mask[~bad].mean() > 0.95
    assert r.threshold == 2.0
    assert r.covariance.shape == (6, 6)


@pytest.mark.parametrize("sigma", [0.4, 1.0, 2.5])
def test_automatic_threshold(sigma):
    # the default threshold is 3 x the noise level estimated from the data
    x1, x2, R, t, bad, _, _ = scene(400, outliers=0.3, sigma=sigma, seed=11)
    r = epipolar.find_essential(x1, x2, K1, K2)
    assert abs(r.threshold / (3.0 * sigma) - 1.0) < 0.15, r.threshold
    assert r.inlier_mask[~bad].mean() > 0.95
    assert np.degrees(rot_err(r.R, R)) < 0.5 * sigma
    assert epipolar.EssentialEstimator().get("robust_threshold") == 0.0


def test_covariance_matches_kcr_bound():
    x1, x2, R, t, _, t1, t2 = scene(200, sigma=1.0, seed=5)
    r = epipolar.find_essential(x1, x2, K1, K2, robust="none")
    bound = np.empty((6, 6))
    st = lib.epi_emat_kcr_bound(ffi.from_buffer("double[]", t1), ffi.from_buffer("double[]", t2), 200,
                                ffi.from_buffer("double[]", K1), ffi.from_buffer("double[]", K2),
                                ffi.from_buffer("double[]", np.ascontiguousarray(R)),
                                ffi.from_buffer("double[]", t), 1.0,
                                ffi.from_buffer("double[]", bound, require_writable=True))
    assert st == 0
    ratio = np.trace(r.covariance) / np.trace(bound)
    assert 0.7 < ratio < 1.4
    assert 0.8 < r.sigma < 1.2
    # the Gold Standard's reprojection error is that of the optimal correction to the returned pose
    F = np.linalg.inv(K2).T @ r.E @ np.linalg.inv(K1)
    E_opt = epipolar.triangulate_optimal(F / np.linalg.norm(F), x1, x2)[3]
    assert abs(r.reprojection_error - E_opt) <= 1e-6 * E_opt
    assert 0.6 * 195 < r.reprojection_error < 1.4 * 195


def test_same_seed_same_result_and_options():
    x1, x2, *_ = scene(200, outliers=0.4, sigma=1.0, seed=9)
    est = epipolar.EssentialEstimator(seed=7, robust="msac")
    a = est.estimate(x1, x2, K1, K2)
    b = epipolar.EssentialEstimator(seed=7, robust="msac").estimate(x1, x2, K1, K2)
    assert np.array_equal(a.E, b.E)
    assert est.get("robust") == "msac" and est.get("seed") == 7
    assert set(est.options) >= {"robust", "robust_threshold", "seed", "drop_behind", "max_iter", "tol"}
    with pytest.raises(ValueError):
        est.set(robust="lmeds")
    with pytest.raises(ValueError):
        est.set(nonsense=1)
    with pytest.raises(epipolar.InvalidArgumentError):
        est.set(robust_threshold=-1.0)


def test_bad_input():
    x1, x2, *_ = scene(20)
    Kb = K1.copy()
    Kb[2, 2] = 2.0
    with pytest.raises(epipolar.InvalidCameraError):
        epipolar.find_essential(x1, x2, Kb, K2)
    with pytest.raises(epipolar.TooFewPointsError):
        epipolar.find_essential(x1[:4], x2[:4], K1, K2)
    x1[3, 0] = np.nan
    with pytest.raises(epipolar.NonFiniteError):
        epipolar.find_essential(x1, x2, K1, K2)
    with pytest.raises(ValueError):
        epipolar.find_essential(x1, x2[:5], K1, K2)
    with pytest.raises(ValueError):
        epipolar.find_essential(x1, x2, np.eye(2), K2)


def test_default_k2_is_k1():
    x1, x2, R, t, _, _, _ = scene(50)
    p = np.column_stack([x2, np.ones(50)]) @ np.linalg.inv(K2).T @ K1.T
    r = epipolar.find_essential(x1, p[:, :2], K1, robust="none")
    assert np.linalg.norm(r.R - R) < 1e-9
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        epipolar.find_essential(x1, p[:, :2], K1)
