# SPDX-License-Identifier: BSD-3-Clause
"""Interoperability with OpenCV (issue item 2). These tests document the
conventions: our F is OpenCV's F (x2_h^T F x1_h = 0, x1 from the first
image passed to cv2), our pose is OpenCV's (X2 = R X1 + t), pixels and
camera axes are the same (x right, y down, z forward)."""
from __future__ import annotations

import numpy as np
import pytest

import epipolar
from scenes import make_scene, normalise_F, same_up_to_scale

cv2 = pytest.importorskip("cv2")


@pytest.fixture(scope="module")
def scene():
    return make_scene(n=50, seed=31)


@pytest.mark.parametrize("method", ["ls", "efns", "gold_standard"])
def test_F_equals_opencv_8point_up_to_scale(scene, method):
    F_cv, _ = cv2.findFundamentalMat(scene.x1, scene.x2, cv2.FM_8POINT)
    assert F_cv is not None and F_cv.shape == (3, 3)
    ours = epipolar.find_fundamental(scene.x1, scene.x2, method=method).F
    # OpenCV scales F[2, 2] = 1; ours has unit norm and a fixed sign
    assert same_up_to_scale(ours, F_cv) < 1e-6
    assert np.max(np.abs(ours - normalise_F(F_cv))) < 1e-6


def test_F_gives_opencv_epipolar_lines(scene):
    F = epipolar.find_fundamental(scene.x1, scene.x2).F
    for which, pts, other in ((1, scene.x1, scene.x2), (2, scene.x2, scene.x1)):
        lines_cv = cv2.computeCorrespondEpilines(pts.reshape(-1, 1, 2), which, F).reshape(-1, 3)
        h = np.column_stack([pts, np.ones(len(pts))])
        # image 1 points give lines F x1 in image 2; image 2 points give F^T x2 in image 1
        ours = h @ (F.T if which == 1 else F)
        ours /= np.linalg.norm(ours[:, :2], axis=1, keepdims=True)  # OpenCV's a^2 + b^2 = 1
        ours *= np.sign(np.sum(ours * lines_cv, axis=1, keepdims=True))  # a line's sign is arbitrary
        assert np.max(np.abs(ours - lines_cv)) < 1e-6
        # and the corresponding points lie on them (distance in px)
        d = np.abs(np.sum(lines_cv * np.column_stack([other, np.ones(len(other))]), axis=1))
        assert np.max(d) < 1e-6
    # the same lines as with OpenCV's own F
    F_cv, _ = cv2.findFundamentalMat(scene.x1, scene.x2, cv2.FM_8POINT)
    a = cv2.computeCorrespondEpilines(scene.x1.reshape(-1, 1, 2), 1, F_cv).reshape(-1, 3)
    b = cv2.computeCorrespondEpilines(scene.x1.reshape(-1, 1, 2), 1, F).reshape(-1, 3)
    b *= np.sign(np.sum(a * b, axis=1, keepdims=True))
    # (a, b) unit normals agree to 1e-6; c is in px, so relative to the image size
    assert np.max(np.abs(a[:, :2] - b[:, :2])) < 1e-6
    assert np.max(np.abs(a[:, 2] - b[:, 2])) < 1e-6 * 640


def test_F_and_opencv_agree_on_noisy_data_to_the_noise_level():
    s = make_scene(n=200, noise=0.3, seed=32)
    F_cv, _ = cv2.findFundamentalMat(s.x1, s.x2, cv2.FM_8POINT)
    ls = epipolar.find_fundamental(s.x1, s.x2, method="ls")
    efns = epipolar.find_fundamental(s.x1, s.x2, method="efns")
    # the same Hartley normalised 8-point algorithm: nearly the same F
    assert same_up_to_scale(ls.F, F_cv) < 1e-3
    # the statistically optimal estimate has no larger Sampson residual
    assert efns.residual <= epipolar.sampson_errors(F_cv, s.x1, s.x2).sum() * (1 + 1e-9)


def test_pose_and_points_agree_with_recoverPose_and_triangulatePoints(scene):
    K = scene.K1
    r = epipolar.reconstruct(scene.x1, scene.x2, principal_point=K[:2, 2], focal_lengths=K[0, 0])
    # the essential matrix of our F and K: E = K^T F K
    E = K.T @ r.F @ K
    n_good, R_cv, t_cv, mask = cv2.recoverPose(E, scene.x1, scene.x2, K)
    assert n_good == len(scene.x1)
    assert np.max(np.abs(r.R - R_cv)) < 1e-6
    assert np.max(np.abs(r.t - t_cv.ravel())) < 1e-6  # both |t| = 1, same direction
    # OpenCV's projection matrices P1 = K [I | 0], P2 = K [R | t]: camera-1 coordinates
    P1 = K @ np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = K @ np.hstack([r.R, r.t.reshape(3, 1)])
    Xh = cv2.triangulatePoints(P1, P2, scene.x1.T, scene.x2.T)
    X_cv = (Xh[:3] / Xh[3]).T
    assert np.max(np.abs(r.points3d - X_cv)) < 1e-6
    # and both are the ground truth
    assert np.max(np.abs(r.points3d - scene.X)) < 1e-6


def test_findEssentialMat_pose_matches_ours(scene):
    """OpenCV's own E (5-point, from the calibrated points) gives our pose."""
    K = scene.K1
    E_cv, _ = cv2.findEssentialMat(scene.x1, scene.x2, K, method=cv2.LMEDS)
    _, R_cv, t_cv, _ = cv2.recoverPose(E_cv, scene.x1, scene.x2, K)
    r = epipolar.reconstruct(scene.x1, scene.x2, principal_point=K[:2, 2], focal_lengths=K[0, 0])
    assert np.max(np.abs(r.R - R_cv)) < 1e-6 and np.max(np.abs(r.t - t_cv.ravel())) < 1e-6
    # E = [t]x R up to scale, in OpenCV's convention as in ours
    F_from_E = np.linalg.inv(K).T @ E_cv @ np.linalg.inv(K)
    assert same_up_to_scale(F_from_E, r.F) < 1e-6
