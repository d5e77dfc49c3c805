# SPDX-License-Identifier: BSD-3-Clause
"""Every point-array form users have: (N, 2), OpenCV's (N, 1, 2) and
(1, N, 2), homogeneous (N, 3), any real dtype, lists; and the arrays that
OpenCV's own functions return."""
from __future__ import annotations

import os

import numpy as np
import pytest

import epipolar
from scenes import make_scene

HERE = os.path.dirname(os.path.abspath(__file__))
MERTON = os.path.join(HERE, "..", "..", "..", "..", "shared", "data", "merton_college_1", "images")


@pytest.fixture(scope="module")
def scene():
    return make_scene(n=40, noise=0.5, seed=5)


def _F(x1, x2, **kw):
    return epipolar.find_fundamental(x1, x2, **kw).F


def test_opencv_shapes_give_the_same_F(scene):
    ref = _F(scene.x1, scene.x2)
    n = len(scene.x1)
    assert np.array_equal(_F(scene.x1.reshape(n, 1, 2), scene.x2.reshape(n, 1, 2)), ref)
    assert np.array_equal(_F(scene.x1.reshape(1, n, 2), scene.x2.reshape(1, n, 2)), ref)
    assert np.array_equal(_F(scene.x1.tolist(), scene.x2.tolist()), ref)


def test_homogeneous_rows_are_divided_by_w(scene):
    ref = _F(scene.x1, scene.x2)
    w = np.linspace(0.5, 3.0, len(scene.x1))
    h1 = np.column_stack([scene.x1 * w[:, None], w])
    h2 = np.column_stack([scene.x2, np.ones(len(scene.x2))])
    assert np.max(np.abs(_F(h1, h2) - ref)) < 1e-12


def test_homogeneous_row_at_infinity_is_refused(scene):
    h1 = np.column_stack([scene.x1, np.ones(len(scene.x1))])
    h1[7, 2] = 0.0
    with pytest.raises(ValueError, match=r"x1 has homogeneous rows with w = 0.*row 7"):
        epipolar.find_fundamental(h1, scene.x2)


@pytest.mark.parametrize("dtype", [np.float32, np.float16, np.int32, np.int64, np.uint16])
def test_any_real_dtype(scene, dtype):
    x1 = (scene.x1 + 1000).astype(dtype)
    x2 = (scene.x2 + 1000).astype(dtype)
    ref = _F(x1.astype(np.float64), x2.astype(np.float64))
    assert np.array_equal(_F(x1, x2), ref)


def test_outputs_keep_the_n_by_2_convention(scene):
    n = len(scene.x1)
    rec = epipolar.reconstruct(scene.x1.reshape(n, 1, 2), scene.x2.reshape(n, 1, 2),
                               principal_point=(300.0, 300.0))
    assert rec.x1_corrected.shape == (n, 2) and rec.points3d.shape == (n, 3)


cv2 = pytest.importorskip("cv2")


def test_keypoint_convert_arrays(scene):
    kp1 = [cv2.KeyPoint(float(x), float(y), 1.0) for x, y in scene.x1]
    kp2 = [cv2.KeyPoint(float(x), float(y), 1.0) for x, y in scene.x2]
    a1, a2 = cv2.KeyPoint_convert(kp1), cv2.KeyPoint_convert(kp2)
    assert a1.dtype == np.float32
    ref = _F(np.asarray(a1, np.float64).reshape(-1, 2), np.asarray(a2, np.float64).reshape(-1, 2))
    assert np.array_equal(_F(a1, a2), ref)
    # the (N, 1, 2) float32 form of the same points
    assert np.array_equal(_F(a1.reshape(-1, 1, 2), a2.reshape(-1, 1, 2)), ref)


def test_good_features_and_optical_flow_arrays():
    path0, path1 = (os.path.join(MERTON, name) for name in ("001.jpg", "002.jpg"))
    if not (os.path.exists(path0) and os.path.exists(path1)):
        pytest.skip("Merton College I images not found")
    im0 = cv2.imread(path0, cv2.IMREAD_GRAYSCALE)
    im1 = cv2.imread(path1, cv2.IMREAD_GRAYSCALE)
    p0 = cv2.goodFeaturesToTrack(im0, maxCorners=400, qualityLevel=0.01, minDistance=8)
    p1, status, _ = cv2.calcOpticalFlowPyrLK(im0, im1, p0, None, winSize=(21, 21), maxLevel=4)
    assert p0.shape[1:] == (1, 2) and p0.dtype == np.float32 and p1.shape == p0.shape
    ok = status.ravel() == 1
    q0, q1 = p0[ok], p1[ok]
    r = epipolar.find_fundamental(q0, q1, robust="lo_ransac", robust_threshold=1.0)
    ref = epipolar.find_fundamental(q0.reshape(-1, 2).astype(np.float64), q1.reshape(-1, 2).astype(np.float64),
                                    robust="lo_ransac", robust_threshold=1.0)
    assert np.array_equal(r.F, ref.F) and np.array_equal(r.inlier_mask, ref.inlier_mask)
    assert r.inlier_mask.shape == (len(q0),) and r.inlier_mask.sum() >= 0.5 * len(q0)
