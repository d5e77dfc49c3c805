# SPDX-License-Identifier: BSD-3-Clause
"""The building blocks of the reconstruction (the chapter's section 4): focal
lengths from F, the motion, the optimal correction, the 3-D points and F
from a pose. Conventions, principal point and focal-length arguments as in
_recon."""
from __future__ import annotations

from typing import Any, NamedTuple, Optional, Tuple

import numpy as np

from . import _arrays, _cameras
from ._epipolar import ffi, lib
from ._errors import raise_error, warn_status

__all__ = [
    "FocalLengths",
    "focal_lengths",
    "motion_from_fundamental",
    "triangulate_optimal",
    "triangulate_points",
    "fundamental_from_pose",
]


class FocalLengths(NamedTuple):
    """Focal lengths in px and their standard deviations (None without a covariance of F)."""

    f1: float
    f2: float
    f1_sd: Optional[float]
    f2_sd: Optional[float]


def focal_lengths(F: Any, principal_point: Any, method: str = "free", covariance: Any = None) -> FocalLengths:
    """Focal lengths from a fundamental matrix (``x2_h^T F x1_h = 0``, px, any scale).

    Args:
        F: (3, 3).
        principal_point: (cx, cy) or [(cx1, cy1), (cx2, cy2)], px.
        method: "free" (modified Bougnoux formula, eqs. 4.29-4.30, f1 != f2),
            "equalised" (eqs. 4.31-4.33, f1 = f2) or "fixed" (eqs. 4.36-4.38,
            f1 = f2).
        covariance: optional (9, 9) covariance of the unit-norm F
            (:attr:`FundamentalResult.covariance`), for the standard
            deviations and the statistical degeneracy tests.

    Raises:
        FocalLengthError and its subclasses, PureTranslationError,
        AdvancingCameraError, ...: the configuration does not determine them.
    """
    Fm = _arrays.matrix3(F, "F")
    pp1, pp2 = _cameras.principal_points(principal_point)
    cov = None
    if covariance is not None:
        cov = _arrays._numeric(covariance, "covariance")
        if cov.shape not in ((9, 9), (81,)):
            raise ValueError("covariance must have shape (9, 9), got shape %s" % (cov.shape,))
    cov_p = _arrays.c_in(cov) if cov is not None else ffi.NULL
    sd = np.full(2, np.nan)
    if method == "free":
        f = np.empty(2)
        st = lib.epi_focal_free(_arrays.c_in(Fm), _arrays.c_in(pp1), _arrays.c_in(pp2), cov_p, _arrays.c_out(f),
                                _arrays.c_out(sd) if cov is not None else ffi.NULL)
        f1, f2 = float(f[0]), float(f[1])
    elif method in ("equalised", "fixed"):
        f = np.empty(1)
        fn = lib.epi_focal_equalised if method == "equalised" else lib.epi_focal_fixed
        st = fn(_arrays.c_in(Fm), _arrays.c_in(pp1), _arrays.c_in(pp2), cov_p, _arrays.c_out(f),
                _arrays.c_out(sd) if cov is not None else ffi.NULL)
        f1 = f2 = float(f[0])
        sd[1] = sd[0]
    else:
        raise ValueError("method must be 'free', 'equalised' or 'fixed', got %r" % (method,))
    if st < 0:
        raise_error(st, None, "focal_lengths(%s)" % method)
    if st > 0:
        warn_status(st, None, 2)
    if cov is None:
        return FocalLengths(f1, f2, None, None)
    return FocalLengths(f1, f2, float(sd[0]), float(sd[1]))


def motion_from_fundamental(F: Any, focal_lengths: Any, principal_point: Any, x1: Any, x2: Any
                            ) -> Tuple[np.ndarray, np.ndarray]:
    """Relative pose (R, t) from F and the focal lengths, eqs. (4.40)-(4.42):
    ``X2 = R @ X1 + t``, ``|t| = 1``; the sign of t is chosen so that the
    given correspondences (N >= 1) lie in front of the cameras (4.59)."""
    Fm = _arrays.matrix3(F, "F")
    f = _cameras.focal_pair(focal_lengths)
    pp1, pp2 = _cameras.principal_points(principal_point)
    a, b = _arrays.point_pair(x1, x2)
    R, t = np.empty((3, 3)), np.empty(3)
    c_in, c_out = _arrays.c_in, _arrays.c_out
    st = lib.epi_motion_from_fmat(c_in(Fm), c_in(f), c_in(pp1), c_in(pp2), c_in(a), c_in(b), a.shape[0],
                                  c_out(R), c_out(t))
    if st < 0:
        raise_error(st, None, "motion_from_fundamental")
    if st > 0:
        warn_status(st, None, 2)
    return R, t


def triangulate_optimal(F: Any, x1: Any, x2: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Optimal correction for a given F, eqs. (4.43)-(4.52): each
    correspondence moved by the least amount (px) that satisfies
    ``x2_h^T F x1_h = 0`` exactly.

    Returns (x1_corrected (N, 2), x2_corrected (N, 2), errors (N,) px^2 of
    eq. 4.51, total E of eq. 4.52 px^2); warns NotConvergedWarning."""
    Fm = _arrays.matrix3(F, "F")
    a, b = _arrays.point_pair(x1, x2)
    n = a.shape[0]
    c1, c2, err, E = np.empty((n, 2)), np.empty((n, 2)), np.empty(n), np.empty(1)
    c_in, c_out = _arrays.c_in, _arrays.c_out
    st = lib.epi_triangulate_optimal(c_in(Fm), c_in(a), c_in(b), n, c_out(c1), c_out(c2), c_out(err), c_out(E))
    if st < 0:
        raise_error(st, None, "triangulate_optimal")
    if st > 0:
        warn_status(st, None, 2)
    return c1, c2, err, float(E[0])


def triangulate_points(R: Any, t: Any, focal_lengths: Any, principal_point: Any, x1: Any, x2: Any
                       ) -> Tuple[np.ndarray, np.ndarray]:
    """3-D points in camera-1 coordinates from the pose (``X2 = R @ X1 + t``),
    the focal lengths and principal points, by least squares on eq. (4.58)
    (pass optimally corrected points for the optimal result).

    Returns (points3d (N, 3), in_front (N,) bool); warns
    PointsBehindWarning when some point is behind a camera."""
    Rm = _arrays.matrix3(R, "R")
    tv = _arrays.vector(t, "t", 3)
    f = _cameras.focal_pair(focal_lengths)
    pp1, pp2 = _cameras.principal_points(principal_point)
    a, b = _arrays.point_pair(x1, x2)
    n = a.shape[0]
    X = np.empty((n, 3))
    front = np.empty(n, dtype=np.bool_)
    c_in, c_out = _arrays.c_in, _arrays.c_out
    st = lib.epi_triangulate_points(c_in(Rm), c_in(tv), c_in(f), c_in(pp1), c_in(pp2), c_in(a), c_in(b), n,
                                    c_out(X), ffi.from_buffer("unsigned char[]", front, require_writable=True))
    if st < 0:
        raise_error(st, None, "triangulate_points")
    if st > 0:
        warn_status(st, None, 2)
    return X, front


def fundamental_from_pose(R: Any, t: Any, focal_lengths: Any, principal_point: Any) -> np.ndarray:
    """F = K2^-T [t]x R K1^-1 (unit norm, the library's sign rule) for the
    pose ``X2 = R @ X1 + t`` and the pinhole intrinsics."""
    Rm = _arrays.matrix3(R, "R")
    tv = _arrays.vector(t, "t", 3)
    f = _cameras.focal_pair(focal_lengths)
    pp1, pp2 = _cameras.principal_points(principal_point)
    F = np.empty((3, 3))
    c_in = _arrays.c_in
    st = lib.epi_fundamental_from_pose(c_in(Rm), c_in(tv), c_in(f), c_in(pp1), c_in(pp2), _arrays.c_out(F))
    if st < 0:
        raise_error(st, None, "fundamental_from_pose")
    return F
