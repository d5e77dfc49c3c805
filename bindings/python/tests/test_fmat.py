# SPDX-License-Identifier: BSD-3-Clause
"""Fundamental-matrix estimation through the Pythonic layer."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import epipolar
from scenes import epipolar_residuals, make_scene, normalise_F, same_up_to_scale

ALL_METHODS = ["ls", "taubin", "ml_svd", "ml_optimal", "lm7", "cfns", "efns", "hybrid", "gold_standard"]


@pytest.fixture(scope="module")
def exact():
    return make_scene(n=40, seed=3)


@pytest.fixture(scope="module")
def noisy():
    return make_scene(n=200, noise=0.5, seed=4)


@pytest.mark.parametrize("method", ALL_METHODS)
def test_noise_free_data_recovers_the_true_F(exact, method):
    r = epipolar.find_fundamental(exact.x1, exact.x2, method=method)
    assert r.F.shape == (3, 3) and r.F.dtype == np.float64 and r.F.flags.c_contiguous
    assert np.max(np.abs(r.F - exact.F)) < 1e-8  # same sign rule: no "up to sign" needed
    assert abs(np.linalg.norm(r.F) - 1.0) < 1e-12
    assert abs(np.linalg.det(r.F)) < 1e-12
    assert np.max(np.abs(epipolar_residuals(r.F, exact.x1, exact.x2))) < 1e-9
    assert r.residual < 1e-12 and r.converged
    assert r.method == method and r.n == len(exact.x1)
    if method == "hybrid":
        assert r.method_used in ("lm7", "efns")
    else:
        assert r.method_used == method


def test_result_fields_on_noisy_data(noisy):
    r = epipolar.find_fundamental(noisy.x1, noisy.x2)
    assert r.method == "efns" and r.method_used == "efns" and r.status == 0 and r.message == ""
    assert isinstance(r.iterations, int) and r.iterations >= 1
    assert isinstance(r.converged, bool) and r.converged
    # sigma = sqrt(J / (N - 7)) estimates the noise level (0.5 px)
    assert r.sigma == pytest.approx(np.sqrt(r.residual / (r.n - 7)), rel=1e-12)
    assert 0.4 < r.sigma < 0.6
    # the residual is the sum of the per-point Sampson errors
    assert r.residual == pytest.approx(epipolar.sampson_errors(r.F, noisy.x1, noisy.x2).sum(), rel=1e-9)
    assert r.reprojection_error is None  # only Gold Standard computes it
    assert set(r.info) == set(epipolar._options.FMAT_INFO)
    for name, value in r.info.items():
        assert getattr(r, name) == value


def cofactor(F: np.ndarray) -> np.ndarray:
    """Gradient of det F with respect to the entries of F."""
    return np.array([[np.linalg.det(np.delete(np.delete(F, i, 0), j, 1)) * (-1) ** (i + j)
                      for j in range(3)] for i in range(3)])


def assert_rank7_covariance(V: np.ndarray, F: np.ndarray) -> None:
    """Symmetric, positive semi-definite, null space spanned by F and the
    normal of det F = 0, positive definite on the 7-dimensional rest. (F's
    entries differ by orders of magnitude in pixels, so the rank is checked
    on that complement, not by a global eigenvalue threshold.)"""
    assert V.shape == (9, 9)
    scale = np.abs(V).max()
    assert np.allclose(V, V.T, rtol=0, atol=1e-12 * scale)
    f = F.ravel() / np.linalg.norm(F)
    g = cofactor(F).ravel()
    assert np.linalg.norm(V @ f) < 1e-8 * scale
    assert np.linalg.norm(V @ g) < 1e-6 * scale * np.linalg.norm(g)
    Q = np.linalg.svd(np.column_stack([f, g]), full_matrices=True)[0][:, 2:]  # orthonormal complement
    w = np.linalg.eigvalsh(Q.T @ V @ Q)
    assert w[0] > 0 and w[-1] / w[0] < 1e14


def test_covariance_is_rank_7_with_F_in_its_null_space(noisy):
    for r in (epipolar.find_fundamental(noisy.x1, noisy.x2),  # computed on demand
              epipolar.FundamentalEstimator().estimate(noisy.x1, noisy.x2)):  # computed at once
        V = r.covariance
        assert V is r.covariance and V.flags.c_contiguous
        assert_rank7_covariance(V, r.F)


def test_covariance_predicts_the_spread_of_the_estimates():
    """Monte Carlo: the reported covariance and the KCR bound (eq. 12) both
    describe the actual scatter of EFNS estimates over noise draws."""
    base = make_scene(n=100, seed=5)
    sigma = 0.3
    rng = np.random.default_rng(11)
    est = epipolar.FundamentalEstimator("efns")
    Fs, covs = [], []
    for _ in range(200):
        x1 = base.x1_true + sigma * rng.standard_normal(base.x1_true.shape)
        x2 = base.x2_true + sigma * rng.standard_normal(base.x2_true.shape)
        r = est.estimate(x1, x2)
        Fs.append(r.F.ravel())
        covs.append(r.covariance)
    D = np.array(Fs) - base.F.ravel()
    empirical = np.sqrt(np.mean(np.sum(D * D, axis=1)))
    kcr = np.sqrt(np.trace(epipolar.kcr_bound(base.x1_true, base.x2_true, base.F, sigma)))
    reported = np.sqrt(np.mean([np.trace(c) for c in covs]))
    assert 0.8 < empirical / kcr < 1.25, (empirical, kcr)
    assert 0.7 < reported / kcr < 1.4, (reported, kcr)


def test_estimator_reuse_gives_bit_identical_results(noisy):
    est = epipolar.FundamentalEstimator("efns", max_iter=50)
    a = est.estimate(noisy.x1, noisy.x2)
    b = est.estimate(noisy.x1, noisy.x2)
    c = epipolar.find_fundamental(noisy.x1, noisy.x2, method="efns", max_iter=50)
    assert a.F.tobytes() == b.F.tobytes() == c.F.tobytes()
    assert a.covariance.tobytes() == c.covariance.tobytes()
    assert a.F is not b.F  # each result owns its arrays


def test_any_numeric_array_like_is_accepted(noisy):
    ref = epipolar.find_fundamental(noisy.x1, noisy.x2).F
    x1, x2 = noisy.x1, noisy.x2
    variants = [
        (x1.tolist(), x2.tolist()),
        ([tuple(p) for p in x1], [tuple(p) for p in x2]),
        (np.asfortranarray(x1), np.asfortranarray(x2)),
        (np.hstack([x1, x1])[:, :2], np.hstack([x2, x2])[:, :2]),  # non-contiguous views
        (x1.astype(np.longdouble), x2.astype(np.longdouble)),
    ]
    for a, b in variants:
        assert epipolar.find_fundamental(a, b).F.tobytes() == ref.tobytes()
    # integer pixels and float32 convert too (different values, same shape of result)
    r = epipolar.find_fundamental(np.rint(x1).astype(np.int32), np.rint(x2).astype(np.int64))
    assert same_up_to_scale(r.F, ref) < 1e-2
    r = epipolar.find_fundamental(x1.astype(np.float32), x2.astype(np.float32))
    assert same_up_to_scale(r.F, ref) < 1e-4


def test_inputs_are_not_modified(noisy):
    x1, x2 = noisy.x1.copy(), noisy.x2.copy()
    x1.flags.writeable = False  # read-only input is fine: C only reads it
    epipolar.find_fundamental(x1, x2, method="gold_standard")
    assert np.array_equal(x1, noisy.x1) and np.array_equal(x2, noisy.x2)


def test_renumbering_and_swapping_images(noisy):
    r = epipolar.find_fundamental(noisy.x1, noisy.x2)
    p = np.random.default_rng(1).permutation(len(noisy.x1))
    rp = epipolar.find_fundamental(noisy.x1[p], noisy.x2[p])
    assert np.max(np.abs(rp.F - r.F)) < 1e-9
    # x1^T F^T x2 = 0: swapping the images transposes F
    rs = epipolar.find_fundamental(noisy.x2, noisy.x1)
    assert same_up_to_scale(rs.F, r.F.T) < 1e-6


def test_gold_standard_reports_reprojection_error(noisy):
    r = epipolar.find_fundamental(noisy.x1, noisy.x2, method="gold_standard")
    assert r.reprojection_error is not None and r.reprojection_error > 0
    # the Sampson residual J is the first-order approximation of eq. (71)
    assert r.reprojection_error == pytest.approx(r.residual, rel=0.05)


def test_options_set_get_and_bounds():
    est = epipolar.FundamentalEstimator()
    opts = est.options
    assert opts["method"] == "efns" and opts["init"] == "taubin" and opts["ml_solver"] == "fns"
    assert opts["centering"] == "centroid" and opts["homography_check"] is True
    assert opts["max_iter"] == 100 and isinstance(opts["max_iter"], int)
    est.set(method="LM7", init="ml_optimal", max_iter=7, tol=1e-8, homography_check=False, f0=600)
    assert est.get("method") == "lm7" and est.method == "lm7"
    assert est.get("init") == "ml_optimal" and est.get("max_iter") == 7
    assert est.get("tol") == 1e-8 and est.get("homography_check") is False and est.get("f0") == 600.0
    est.set(center=(320, 240))
    assert est.get("centering") == "given" and est.get("center_x") == 320 and est.get("center_y") == 240
    lo, hi = epipolar.FundamentalEstimator.bounds("max_iter")
    assert lo >= 1 and hi > lo
    assert epipolar.FundamentalEstimator.bounds("method") == (0.0, 8.0)
    # choice names: '-' and '_' alike, any case
    est.set(method="gold-standard", robust="LO-RANSAC")
    assert est.get("method") == "gold_standard" and est.get("robust") == "lo_ransac"
    for name, p in epipolar._options.FMAT.params.items():
        assert epipolar.FundamentalEstimator.bounds(name) == (p.lo, p.hi), name
        assert (p.kind in ("integer", "enum", "flag")) == (not isinstance(p.default, float)), name


def test_option_errors_keep_the_old_value():
    est = epipolar.FundamentalEstimator(max_iter=20)
    with pytest.raises(TypeError, match="unknown option 'max_iterations'"):
        est.set(max_iterations=5)
    with pytest.raises(TypeError):
        epipolar.find_fundamental(np.zeros((8, 2)), np.zeros((8, 2)), bogus=1)
    with pytest.raises(ValueError, match="method must be one of"):
        est.set(method="ransac")
    with pytest.raises(epipolar.InvalidArgumentError, match="max_iter") as info:
        est.set(max_iter=0)
    assert isinstance(info.value, ValueError) and info.value.status == epipolar.lib.EPI_E_INVALID_ARG
    with pytest.raises(epipolar.InvalidArgumentError):
        est.set(max_iter=2.5)  # integer parameter
    with pytest.raises(epipolar.InvalidArgumentError):
        est.set(tol=float("nan"))
    with pytest.raises(TypeError):
        est.set(tol="small")
    with pytest.raises(TypeError):
        est.set(max_iter=True)  # a bool is only accepted for flags
    assert est.get("max_iter") == 20 and est.get("method") == "efns"


def test_not_converged_is_a_warning_with_the_result():
    s = make_scene(n=100, noise=1.0, seed=8)
    with pytest.warns(epipolar.NotConvergedWarning, match="did not converge") as rec:
        r = epipolar.find_fundamental(s.x1, s.x2, method="efns", max_iter=1)
    assert rec[0].message.status == epipolar.lib.EPI_W_NOT_CONVERGED
    assert r.converged is False and r.status == epipolar.lib.EPI_W_NOT_CONVERGED and r.message
    assert r.F.shape == (3, 3) and np.all(np.isfinite(r.F))
    # the warning points at the caller's line, not at the package
    assert rec[0].filename == __file__
    # warnings are ordinary Python warnings: they can be turned into errors
    with warnings.catch_warnings():
        warnings.simplefilter("error", epipolar.EpipolarWarning)
        with pytest.raises(epipolar.NotConvergedWarning):
            epipolar.FundamentalEstimator("efns", max_iter=1).estimate(s.x1, s.x2)


def test_planar_scene_warns_about_a_homography():
    # (the test is made by the methods that minimise J, EFNS among them)
    s = make_scene(n=60, noise=0.5, seed=9, planar=True)
    with pytest.warns(epipolar.HomographyWarning, match="homography") as rec:
        r = epipolar.find_fundamental(s.x1, s.x2, method="efns")
    assert r.homography_preferred is True and r.status == epipolar.lib.EPI_W_HOMOGRAPHY
    assert rec[0].message.message == r.message
    # the check can be switched off (a planar scene may still not converge)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.NotConvergedWarning)
        warnings.simplefilter("error", epipolar.HomographyWarning)
        r = epipolar.find_fundamental(s.x1, s.x2, method="efns", homography_check=False)
    assert r.status != epipolar.lib.EPI_W_HOMOGRAPHY and r.homography_preferred is False
    # noise-free points on a plane do not determine F at all
    s = make_scene(n=60, seed=9, planar=True)
    with pytest.raises(epipolar.DegenerateConfigurationError, match="homography"):
        epipolar.find_fundamental(s.x1, s.x2)


def test_sampson_errors_and_kcr_bound(exact, noisy):
    e = epipolar.sampson_errors(exact.F, exact.x1, exact.x2)
    assert e.shape == (len(exact.x1),) and np.max(e) < 1e-18
    e = epipolar.sampson_errors(noisy.F * -7.0, noisy.x1, noisy.x2)  # any scale and sign
    assert np.all(e > 0) and np.mean(e) == pytest.approx(0.5**2, rel=0.3)  # E[J_i] = sigma^2
    K = epipolar.kcr_bound(exact.x1, exact.x2, exact.F.ravel(), 1.0)
    assert K.shape == (9, 9) and np.allclose(K, K.T)
    assert_rank7_covariance(K, exact.F)
    K2 = epipolar.kcr_bound(exact.x1, exact.x2, exact.F, 2.0)
    assert np.allclose(K2, 4.0 * K)  # sigma^2 scaling


def test_robust_estimation_finds_the_outliers():
    s = make_scene(n=120, noise=0.3, seed=12)
    rng = np.random.default_rng(5)
    bad = rng.choice(120, 30, replace=False)
    x2 = s.x2.copy()
    x2[bad] += rng.uniform(20, 80, (30, 2)) * rng.choice([-1, 1], (30, 2))
    plain = epipolar.find_fundamental(s.x1, x2)
    assert plain.inliers == 120 and plain.inlier_mask.all()  # without robust: every point
    r = epipolar.find_fundamental(s.x1, x2, robust="lo_ransac", robust_threshold=2.0, seed=3)
    truth = np.ones(120, dtype=bool)
    truth[bad] = False
    assert r.inlier_mask.dtype == bool and r.inlier_mask.shape == (120,)
    assert np.array_equal(r.inlier_mask, truth)
    assert r.inliers == 90 and r.trials > 0
    assert same_up_to_scale(r.F, s.F) < 0.05 * same_up_to_scale(plain.F, s.F)
    # the same seed and data give the same result; the seed is part of the options
    again = epipolar.FundamentalEstimator(robust="lo_ransac", robust_threshold=2.0, seed=3).estimate(s.x1, x2)
    assert again.F.tobytes() == r.F.tobytes()
    assert epipolar.FundamentalEstimator(robust="ransac").get("robust") == "ransac"
