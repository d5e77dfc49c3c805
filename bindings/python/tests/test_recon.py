# SPDX-License-Identifier: BSD-3-Clause
"""Two-view reconstruction through the Pythonic layer: ground truth on
synthetic scenes, the building blocks against the pipeline, failures."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import epipolar
from scenes import make_scene, rotation, same_up_to_scale

PP = (320.0, 240.0)


@pytest.fixture(scope="module")
def exact():
    return make_scene(n=60, seed=41)


@pytest.fixture(scope="module")
def noisy():
    return make_scene(n=150, noise=0.5, seed=42)


def quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        return fn(*args, **kwargs)


def test_known_focal_lengths_recover_pose_and_points(exact):
    r = epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal_lengths=exact.f1)
    assert r.focal_method == "known" and r.f1 == exact.f1 and r.f2 == exact.f2
    assert r.f1_sd == 0 and r.f2_sd == 0
    assert np.max(np.abs(r.R - exact.R)) < 1e-8
    assert np.max(np.abs(r.t - exact.t)) < 1e-8 and r.scale == pytest.approx(1.0)
    assert r.points3d.shape == (60, 3) and r.points3d.flags.c_contiguous
    assert np.max(np.abs(r.points3d - exact.X)) < 1e-7  # |t| = 1 in the scene too
    assert r.in_front.dtype == bool and r.in_front.all() and r.n_in_front == 60
    assert r.errors.shape == (60,) and np.max(r.errors) < 1e-12 and r.reprojection_error < 1e-10
    assert np.max(np.abs(r.x1_corrected - exact.x1)) < 1e-6 and np.max(np.abs(r.x2_corrected - exact.x2)) < 1e-6
    assert same_up_to_scale(r.F, exact.F) < 1e-9
    assert np.allclose(r.K1, exact.K1) and np.allclose(r.K2, exact.K2)
    assert r.status == 0 and r.warnings == [] and r.n == 60


@pytest.mark.parametrize("method", ["auto", "equalised", "fixed", "free"])
def test_focal_lengths_are_recovered_from_noise_free_data(exact, method):
    r = epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal_method=method)
    assert r.f1 == pytest.approx(exact.f1, rel=1e-6) and r.f2 == pytest.approx(exact.f2, rel=1e-6)
    if method == "auto":
        assert r.focal_method in ("equalised", "fixed")
    else:
        assert r.focal_method == method
    assert np.max(np.abs(r.R - exact.R)) < 1e-6 and np.max(np.abs(r.t - exact.t)) < 1e-6


def test_different_focal_lengths_by_the_free_method():
    s = make_scene(n=60, seed=43, f1=800.0, f2=1100.0)
    r = epipolar.reconstruct(s.x1, s.x2, principal_point=PP, focal_method="free")
    assert r.f1 == pytest.approx(800.0, rel=1e-6) and r.f2 == pytest.approx(1100.0, rel=1e-6)
    f = epipolar.focal_lengths(s.F, PP, method="free")
    assert f.f1 == pytest.approx(800.0, rel=1e-8) and f.f2 == pytest.approx(1100.0, rel=1e-8)
    assert f.f1_sd is None


def test_imposed_equal_focal_lengths_rejected_by_the_data_warn():
    # in this scene a 2% difference moves the f1 = f2 estimate by 12%
    s = make_scene(n=100, noise=0.3, seed=11, f1=800.0, f2=816.0)
    with pytest.warns(epipolar.FocalModelRejectedWarning, match="imposed"):
        r = epipolar.reconstruct(s.x1, s.x2, principal_point=PP, focal_method="equalised")
    assert r.f1 == r.f2 and r.info["f1_sd"] > r.info["focal_f1_sd_noise"]
    assert r.info["focal_criterion_equal"] > r.info["focal_criterion_free"]
    # the free model measures both, and AUTO picks it without that warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", epipolar.FocalModelRejectedWarning)
        a = quiet(epipolar.reconstruct, s.x1, s.x2, principal_point=PP)
    assert a.focal_method_used == "free" and a.f2 / a.f1 == pytest.approx(1.02, rel=0.01)


def test_building_blocks_compose_to_the_pipeline(exact):
    f = epipolar.focal_lengths(exact.F, PP, method="fixed")
    assert f.f1 == f.f2 == pytest.approx(exact.f1, rel=1e-8)
    R, t = epipolar.motion_from_fundamental(exact.F, (f.f1, f.f2), PP, exact.x1, exact.x2)
    assert np.max(np.abs(R - exact.R)) < 1e-8 and np.max(np.abs(t - exact.t)) < 1e-8
    c1, c2, err, E = epipolar.triangulate_optimal(exact.F, exact.x1, exact.x2)
    assert np.max(np.abs(c1 - exact.x1)) < 1e-6 and np.max(err) < 1e-12 and E == pytest.approx(err.sum(), abs=1e-12)
    X, front = epipolar.triangulate_points(R, t, (f.f1, f.f2), [PP, PP], c1, c2)
    assert np.max(np.abs(X - exact.X)) < 1e-6 and front.all()
    F = epipolar.fundamental_from_pose(exact.R, exact.t, exact.f1, PP)
    assert np.max(np.abs(F - exact.F)) < 1e-12  # same sign rule


def test_noisy_reconstruction_reports_uncertainty(noisy):
    r = quiet(epipolar.reconstruct, noisy.x1, noisy.x2, principal_point=PP)
    assert r.f1 == pytest.approx(noisy.f1, rel=0.05)
    assert 0 < r.f1_sd < 0.1 * r.f1
    assert r.sigma == pytest.approx(0.5, rel=0.25)
    assert r.reprojection_error == pytest.approx(r.errors.sum(), rel=1e-9)
    # the corrected points satisfy exactly the epipolar constraint of the
    # reconstructed cameras (K2^-T [t]x R K1^-1, not the F step's F, which has
    # two more degrees of freedom than f1 = f2 allows)
    F_pose = epipolar.fundamental_from_pose(r.R, r.t, (r.f1, r.f2), PP)
    h1 = np.column_stack([r.x1_corrected, np.ones(r.n)])
    h2 = np.column_stack([r.x2_corrected, np.ones(r.n)])
    assert np.max(np.abs(np.einsum("ij,jk,ik->i", h2, F_pose, h1))) < 1e-9
    # the F step is the Gold Standard fit: the same F as find_fundamental, and
    # its 7-parameter model fits better than the reconstructed cameras (f1 = f2)
    fr = epipolar.find_fundamental(noisy.x1, noisy.x2, method="gold_standard")
    assert np.max(np.abs(fr.F - r.F)) < 1e-12 and r.fmat_residual == pytest.approx(fr.residual, rel=1e-12)
    assert fr.reprojection_error <= r.reprojection_error
    # the covariance of F gives the focal length's standard deviation
    f = epipolar.focal_lengths(fr.F, PP, method="equalised", covariance=fr.covariance)
    assert f.f1_sd is not None and f.f1_sd > 0 and f.f1_sd == f.f2_sd


def test_scale_and_world_frame(exact):
    r = epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal_lengths=exact.f1,
                             scale="baseline", baseline=2.5)
    assert np.linalg.norm(r.t) == pytest.approx(2.5) and r.scale == pytest.approx(2.5)
    assert np.max(np.abs(r.points3d - 2.5 * exact.X)) < 1e-6
    r = epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal_lengths=exact.f1,
                             scale="distance", point_i=3, point_j=7, distance=10.0)
    assert np.linalg.norm(r.points3d[3] - r.points3d[7]) == pytest.approx(10.0)
    Rc, tc = rotation([1.0, 0.0, 0.0], 90.0), np.array([0.0, 0.0, 1.5])
    r = epipolar.Reconstructor(PP, exact.f1, world_frame=(Rc, tc)).run(exact.x1, exact.x2)
    assert np.max(np.abs(r.points3d - (exact.X @ Rc.T + tc))) < 1e-6
    assert np.max(np.abs(r.R - exact.R)) < 1e-8  # the pose stays relative


def test_image_size_sets_the_principal_point(exact):
    rec = epipolar.Reconstructor(image_size=(641, 481), focal_lengths=exact.f1)
    pp1, pp2 = rec.principal_points
    assert tuple(pp1) == (320.0, 240.0) and tuple(pp2) == (320.0, 240.0)
    r = rec.run(exact.x1, exact.x2)
    assert np.max(np.abs(r.R - exact.R)) < 1e-8


def test_reconstructor_options_and_reuse(exact):
    rec = epipolar.Reconstructor(PP, fmat_method="efns", max_iter=50)
    assert rec.get("fmat_method") == "efns" and rec.get("max_iter") == 50 and rec.get("focal_method") == "auto"
    assert set(rec.options) >= {"focal_method", "fmat_method", "scale", "homography_test"}
    a, b = rec.run(exact.x1, exact.x2), rec.run(exact.x1, exact.x2)
    assert a.points3d.tobytes() == b.points3d.tobytes() and a.points3d is not b.points3d
    lo, hi = epipolar.Reconstructor.bounds("focal_method")
    assert (lo, hi) == (0.0, 4.0)


def test_option_kinds_come_from_the_library(exact):
    # every flag takes a bool (refine_pose was refused with TypeError while
    # the binding kept its own list of flags)
    r = epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, refine_pose=False)
    assert np.isfinite(r.points3d).all()
    rec = epipolar.Reconstructor(PP, refine_pose=False, homography_test=True, fmat_method="gold-standard")
    assert rec.get("refine_pose") is False and rec.get("homography_test") is True
    assert rec.get("fmat_method") == "gold_standard"
    assert isinstance(rec.get("max_iter"), int) and isinstance(rec.get("point_j"), int)
    assert isinstance(rec.get("baseline"), float)
    fresh = epipolar.Reconstructor(PP)
    for name, p in epipolar._recon.RECON.params.items():
        assert fresh.get(name) == p.default, name
        assert epipolar.Reconstructor.bounds(name) == (p.lo, p.hi), name
        assert (p.kind == "flag") == isinstance(p.default, bool), name
        assert (p.kind == "enum") == isinstance(p.default, str) == bool(p.choices), name
    with pytest.raises(TypeError):
        epipolar.Reconstructor(PP, max_iter=True)  # a bool is only a flag's value


def test_recon_bad_input(exact):
    with pytest.raises(epipolar.NoPrincipalPointError) as info:
        epipolar.reconstruct(exact.x1, exact.x2)
    assert isinstance(info.value, ValueError) and info.value.message
    with pytest.raises(ValueError, match="principal_point must be"):
        epipolar.reconstruct(exact.x1, exact.x2, principal_point=(1.0, 2.0, 3.0))
    with pytest.raises(ValueError, match="focal_method must be 'known'"):
        epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal_lengths=800.0, focal_method="free")
    with pytest.raises(ValueError, match="x2 must have shape"):
        epipolar.reconstruct(exact.x1, exact.x2[:, :1], principal_point=PP)
    with pytest.raises(TypeError, match="unknown option"):
        epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal=800.0)
    with pytest.raises(epipolar.NonFiniteError):
        epipolar.reconstruct(exact.x1, exact.x2, principal_point=(np.nan, 0.0))
    with pytest.raises(epipolar.InvalidArgumentError):
        epipolar.reconstruct(exact.x1, exact.x2, principal_point=PP, focal_lengths=-5.0)
    with pytest.raises(epipolar.TooFewPointsError):
        epipolar.reconstruct(exact.x1[:5], exact.x2[:5], principal_point=PP)
    with pytest.raises(epipolar.InvalidArgumentError):
        epipolar.triangulate_points(np.eye(3) * 2, exact.t, 800.0, PP, exact.x1, exact.x2)  # not a rotation


def fixating_scene(distance2: float, seed: int):
    """Camera 2 turned 20 degrees towards the point (0, 0, 6) on camera 1's
    optical axis, at ``distance2`` from it (6 = isosceles, symmetric)."""
    a = np.deg2rad(20.0)
    R = rotation([0.0, 1.0, 0.0], 20.0)
    c2 = np.array([0.0, 0.0, 6.0]) - distance2 * np.array([-np.sin(a), 0.0, np.cos(a)])
    return make_scene(n=60, seed=seed, R=R, t=-R @ c2)


def test_failure_modes_raise_their_reconstruction_errors():
    planar = make_scene(n=60, noise=0.3, seed=44, planar=True)
    with pytest.raises(epipolar.PlanarSceneError, match="planar") as info:
        epipolar.reconstruct(planar.x1, planar.x2, principal_point=PP)
    assert isinstance(info.value, epipolar.ReconstructionError)
    assert info.value.status == epipolar.lib.EPI_E_PLANAR_SCENE
    rot = make_scene(n=60, seed=45, baseline=0.0)  # no translation: pure rotation
    with pytest.raises(epipolar.PureRotationError, match="rotation"):
        epipolar.reconstruct(rot.x1, rot.x2, principal_point=PP, homography_answer=False)
    # by default answered through the rotation homography, with a warning
    with pytest.warns(epipolar.PureRotationWarning):
        r = epipolar.reconstruct(rot.x1, rot.x2, principal_point=PP)
    assert r.model == "rotation" and np.allclose(r.t, 0) and abs(r.f1 - 800.0) < 1e-3
    assert r.plane_normal is None
    # a plane with known focal lengths: the pose and the plane from the homography
    with pytest.warns(epipolar.PlanarSceneWarning):
        r = epipolar.reconstruct(planar.x1, planar.x2, principal_point=PP, focal_lengths=(800.0, 800.0))
    assert r.model == "homography" and abs(np.linalg.norm(r.plane_normal) - 1) < 1e-9
    # optical axes meeting (fixating): the free method cannot separate f1 and f2,
    # the fixed focal length method can
    fix = fixating_scene(4.0, seed=46)
    with pytest.raises(epipolar.FixatingConfigurationError) as info:
        epipolar.focal_lengths(fix.F, PP, method="free")
    assert isinstance(info.value, epipolar.FocalLengthError)
    assert epipolar.focal_lengths(fix.F, PP, method="fixed").f1 == pytest.approx(800.0, rel=1e-8)
    # and at equal distances (isosceles) not even f1 = f2 can be computed
    sym = fixating_scene(6.0, seed=47)
    with pytest.raises(epipolar.SymmetricConfigurationError):
        epipolar.focal_lengths(sym.F, PP, method="fixed")
    with pytest.raises(epipolar.FocalLengthError):
        epipolar.reconstruct(sym.x1, sym.x2, principal_point=PP)
    # known focal lengths need no focal computation: the same scene reconstructs
    r = epipolar.reconstruct(sym.x1, sym.x2, principal_point=PP, focal_lengths=800.0)
    assert np.max(np.abs(r.R - sym.R)) < 1e-8


def test_failed_reconstruction_returns_nothing_and_the_handle_recovers(exact):
    rec = epipolar.Reconstructor(PP, exact.f1)
    first = rec.run(exact.x1, exact.x2)
    bad = exact.x1.copy()
    bad[2, 1] = np.inf
    with pytest.raises(epipolar.NonFiniteError):
        rec.run(bad, exact.x2)
    again = rec.run(exact.x1, exact.x2)
    assert again.points3d.tobytes() == first.points3d.tobytes()
