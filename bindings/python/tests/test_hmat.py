# SPDX-License-Identifier: BSD-3-Clause
"""Homography estimation and the motion from it through the Pythonic layer."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import epipolar

K = np.array([[600.0, 0, 300], [0, 600, 300], [0, 0, 1]])


def rodrigues(w):
    th = np.linalg.norm(w)
    k = w / th
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * Kx + (1 - np.cos(th)) * Kx @ Kx


def plane_scene(n=80, noise=0.0, seed=0, t=(-0.3, 0.05, 0.05), tilt=30.0):
    rng = np.random.default_rng(seed)
    R = rodrigues(np.array([0.05, -0.15, 0.02]))
    t = np.array(t, dtype=float)
    nv = np.array([0, np.sin(np.radians(tilt)), np.cos(np.radians(tilt))])
    x1 = rng.uniform(50, 550, (n, 2))
    y = np.c_[(x1 - 300) / 600, np.ones(n)]
    depth = 1 / (y @ nv) if t.any() else rng.uniform(1, 5, n)
    X2 = (y * depth[:, None]) @ R.T + t
    x2 = 600 * X2[:, :2] / X2[:, 2:] + 300
    H = K @ (R + np.outer(t, nv)) @ np.linalg.inv(K)
    H /= np.linalg.norm(H)
    H *= np.sign(H.flat[np.argmax(np.abs(H))])
    return (x1 + noise * rng.standard_normal(x1.shape), x2 + noise * rng.standard_normal(x2.shape), H, R, t, nv,
            x1, x2)


@pytest.mark.parametrize("method", ["dlt", "optimal", "gold_standard"])
def test_noise_free_data_recovers_the_true_H(method):
    x1, x2, H, *_ = plane_scene()
    r = epipolar.find_homography(x1, x2, method=method)
    assert r.H.shape == (3, 3) and np.max(np.abs(r.H - H)) < 1e-9
    assert r.inlier_mask.all() and r.covariance.shape == (9, 9)
    assert r.method_used == method and r.n == len(x1)
    if method == "gold_standard":
        assert r.reprojection_error is not None and r.reprojection_error < 1e-12
    else:
        assert r.reprojection_error is None


def test_robust_estimation_finds_the_outliers():
    x1, x2, H, *_ = plane_scene(n=200, noise=0.5, seed=2)
    x2[:50] = np.random.default_rng(5).uniform(0, 600, (50, 2))
    r = epipolar.find_homography(x1, x2, robust="lo_ransac", seed=3)
    assert (r.inlier_mask[:50] == False).sum() >= 48 and r.inlier_mask[50:].sum() >= 147  # noqa: E712
    assert r.trials >= 1 and r.robust_threshold == 3.5
    assert np.linalg.norm(r.H - H) < 1e-2
    again = epipolar.find_homography(x1, x2, robust="lo_ransac", seed=3)
    assert np.array_equal(r.H, again.H)


def test_covariance_is_near_the_kcr_bound():
    x1, x2, H, R, t, nv, t1, t2 = plane_scene(n=100, noise=1.0, seed=4)
    r = epipolar.find_homography(x1, x2)
    bound = epipolar.homography_kcr_bound(t1, t2, H, 1.0)
    assert 0.7 < np.trace(r.covariance) / np.trace(bound) < 1.4
    assert np.max(np.abs(r.covariance @ r.H.ravel())) < 1e-9 * np.trace(r.covariance)


def test_decomposition_and_rotation():
    x1, x2, H, R, t, nv, *_ = plane_scene()
    sols = epipolar.decompose_homography(H, K, K, x1, x2)
    assert 1 <= len(sols) <= 2
    assert any(np.allclose(Rs, R, atol=1e-9) and np.allclose(ts, t, atol=1e-9) and np.allclose(ns, nv, atol=1e-9)
               for Rs, ts, ns in sols)
    x1, x2, H, R, *_ = plane_scene(t=(0, 0, 0))
    assert np.allclose(epipolar.rotation_from_homography(H, K, K), R, atol=1e-9)
    assert np.allclose(epipolar.fit_rotation(x1, x2, K, K), R, atol=1e-9)
    f, sd, Rf = epipolar.rotation_focal(x1, x2, (300, 300))
    assert abs(f - 600) < 1e-6 and np.allclose(Rf, R, atol=1e-9)


def test_errors():
    x1, x2, H, *_ = plane_scene()
    with pytest.raises(epipolar.TooFewPointsError):
        epipolar.find_homography(x1[:3], x2[:3])
    with pytest.raises(ValueError):
        epipolar.find_homography(x1, x2, method="ls")
    with pytest.raises(TypeError):
        epipolar.find_homography(x1, x2, no_such_option=1)
    bad = K.copy()
    bad[0, 0] = -1
    with pytest.raises(epipolar.EpipolarError):
        epipolar.decompose_homography(H, bad, K, x1, x2)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        xn1, xn2, *_ = plane_scene(noise=2.0, seed=9)
        r = epipolar.find_homography(xn1, xn2, max_iter=1)
    assert r.status == epipolar.lib.EPI_W_NOT_CONVERGED and any(
        issubclass(x.category, epipolar.NotConvergedWarning) for x in w)


def test_select_model_prefers_H_on_a_plane_and_F_off_it():
    x1, x2, H, R, t, nv, *_ = plane_scene(n=200, noise=0.5, seed=3)
    Kinv = np.linalg.inv(K)
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    F = Kinv.T @ tx @ R @ Kinv
    Hfit = epipolar.find_homography(x1, x2)
    on = epipolar.select_model(x1, x2, F, Hfit, 0.5)
    assert on.model == "homography" and on.gric_homography < on.gric_epipolar
    # half the points lifted off the plane (depth x 1.6 along the ray of camera 1)
    y = np.c_[(x1 - 300) / 600, np.ones(len(x1))]
    depth = 1.6 / (y @ nv)
    X2 = (y * depth[:, None]) @ R.T + t
    x2b = x2.copy()
    x2b[1::2] = (600 * X2[:, :2] / X2[:, 2:] + 300)[1::2]
    off = epipolar.select_model(x1, x2b, F, epipolar.find_homography(x1, x2b), 0.5, essential=True)
    assert off.model == "essential"
    with pytest.raises(epipolar.EpipolarError):
        epipolar.select_model(x1, x2, F, H, 0.0)
