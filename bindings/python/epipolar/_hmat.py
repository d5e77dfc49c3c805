# SPDX-License-Identifier: BSD-3-Clause
"""Homography estimation (the epi_hmat handle) and the motion from a homography.

Conventions (those of the C library):

- points are (N, 2) arrays of pixel coordinates, row i of ``x1``
  corresponding to row i of ``x2``;
- H is a (3, 3) array with ``x2_h ~ H x1_h`` (image 1 to image 2, the
  OpenCV convention: ``cv2.findHomography(x1, x2)`` estimates the same H up
  to scale), unit Frobenius norm, its entry of largest magnitude positive;
- camera matrices K are (3, 3) (OpenCV's cameraMatrix); poses are
  ``X2 = R X1 + t``; for a plane ``n . X1 = d`` the decomposition returns
  t / d and the unit normal n.
"""
from __future__ import annotations

from typing import Any, Dict, List, NamedTuple, Optional, Tuple

import numpy as np

from . import _arrays
from ._epipolar import ffi, lib
from ._errors import raise_error, warn_status
from ._options import ParamSpace, enum_names

__all__ = [
    "HomographyResult",
    "find_homography",
    "homography_kcr_bound",
    "decompose_homography",
    "rotation_from_homography",
    "fit_rotation",
    "rotation_focal",
    "ModelChoice",
    "select_model",
]

HMAT = ParamSpace("hmat")
HMAT_INFO: Dict[str, int] = enum_names("epi_hmat_info", "EPI_HMAT_INFO_")
_INT_INFO = frozenset({"iterations", "n", "inliers", "trials"})


class HomographyResult:
    """The result of :func:`find_homography`.

    Attributes:
        H: (3, 3) float64, ``x2_h ~ H x1_h``, unit Frobenius norm.
        inlier_mask: (N,) bool (all True without robust estimation).
        covariance: (9, 9) first-order covariance of the unit-norm H,
            indexed like ``H.ravel()``, rank 8 (H spans its null space).
        residual: Sampson error sum of H, px^2; sigma: sqrt(J / (2N - 8)), px;
        reprojection_error: minimum reprojection error (Gold Standard), else None;
        iterations, converged, method_used, n, f0, inliers, trials,
        robust_score, robust_threshold: as ``enum epi_hmat_info`` (None where
            the library computed nothing);
        status: 0 or the warning status; message: the library's message.
    """

    def __init__(self, H: np.ndarray, mask: np.ndarray, cov: np.ndarray, info: Dict[str, Any], status: int,
                 message: str) -> None:
        self.H = H
        self.inlier_mask = mask
        self.covariance = cov
        self.info = info
        self.status = status
        self.message = message

    def __getattr__(self, name: str) -> Any:
        if name != "info" and name in self.__dict__.get("info", {}):
            return self.info[name]
        raise AttributeError("%r object has no attribute %r" % (type(self).__name__, name))

    def __repr__(self) -> str:
        return "HomographyResult(method_used=%r, residual=%.6g, inliers=%r)" % (
            self.info.get("method_used"), self.info.get("residual", float("nan")), self.info.get("inliers"))


def _read_info(h: Any) -> Dict[str, Any]:
    info: Dict[str, Any] = {}
    d = ffi.new("double *")
    for name, key in sorted(HMAT_INFO.items(), key=lambda kv: kv[1]):
        st = lib.epi_hmat_get_info(h, key, d)
        if st == 0:
            v: Any = d[0]
            if name in _INT_INFO:
                v = int(v)
            elif name == "converged":
                v = bool(v)
            elif name == "method_used":
                v = HMAT.decode("method", v)
            info[name] = v
        elif st == lib.EPI_E_NO_RESULT:
            info[name] = None
        else:
            raise_error(st, None, "reading a homography result")
    return info


def find_homography(x1: Any, x2: Any, method: str = "optimal", robust: str = "none",
                    **options: Any) -> HomographyResult:
    """Estimate the homography ``x2_h ~ H x1_h`` from N >= 4 correspondences.

    ``method``: "dlt" (normalised DLT), "optimal" (FNS on the Sampson error,
    the default) or "gold_standard" (minimum reprojection error).
    ``robust``: "none", "ransac", "msac" or "lo_ransac" (4-point samples,
    then ``method`` on the inliers). Other options: ``max_iter``, ``tol``,
    ``f0``, ``robust_threshold`` (px, on the Sampson distance, default 3.5),
    ``robust_confidence``, ``robust_max_trials``, ``robust_adaptive``,
    ``seed``.

    Raises EpipolarError subclasses on failure; warns (NotConvergedWarning)
    with the result returned.
    """
    a, b = _arrays.point_pair(x1, x2)
    h = lib.epi_hmat_create()
    if h == ffi.NULL:
        raise MemoryError("cannot create a homography estimator: out of memory")
    h = ffi.gc(h, lib.epi_hmat_free)
    options = dict(options, method=method, robust=robust)
    for name, value in options.items():
        key, number = HMAT.encode(name, value)
        st = lib.epi_hmat_set_param(h, key, number)
        if st < 0:
            raise_error(st, lib.epi_hmat_last_message(h), "option %r" % name)
    n = a.shape[0]
    H = np.empty((3, 3))
    st = lib.epi_hmat_estimate(h, _arrays.c_in(a), _arrays.c_in(b), n, _arrays.c_out(H))
    if st < 0:
        raise_error(st, lib.epi_hmat_last_message(h))
    message = ffi.string(lib.epi_hmat_last_message(h)).decode("utf-8", "replace") if st else ""
    mask = np.empty(n, dtype=np.bool_)
    cov = np.empty((9, 9))
    for s in (lib.epi_hmat_inliers(h, ffi.from_buffer("unsigned char[]", mask, require_writable=True), n),
              lib.epi_hmat_covariance(h, _arrays.c_out(cov))):
        if s < 0:
            raise_error(s, None, "find_homography")
    result = HomographyResult(H, mask, cov, _read_info(h), st, message)
    if st > 0:
        warn_status(st, message, 2)
    return result


def homography_kcr_bound(x1: Any, x2: Any, H: Any, sigma: float) -> np.ndarray:
    """The KCR lower bound on the covariance of the unit-norm H (the
    parametrisation of :attr:`HomographyResult.covariance`) at the TRUE
    points and H for noise sigma px; ``sqrt(trace)`` is D_KCR."""
    a, b = _arrays.point_pair(x1, x2)
    Hm = _arrays.matrix3(H, "H")
    cov = np.empty((9, 9))
    st = lib.epi_hmat_kcr_bound(_arrays.c_in(a), _arrays.c_in(b), a.shape[0], _arrays.c_in(Hm),
                                _arrays.scalar(sigma, "sigma"), _arrays.c_out(cov))
    if st < 0:
        raise_error(st, None, "homography_kcr_bound")
    return cov


def decompose_homography(H: Any, K1: Any, K2: Any, x1: Any, x2: Any) -> List[Tuple[np.ndarray, np.ndarray,
                                                                                   np.ndarray]]:
    """The physically valid (R, t / d, n) of a plane-induced H with known
    cameras: one solution, or two when the correspondences cannot resolve
    the two-fold ambiguity (the first is the one whose normal is closer to
    camera 1's axis). ``X2 = R X1 + t``, plane ``n . X1 = d``."""
    Hm, A, B = _arrays.matrix3(H, "H"), _arrays.matrix3(K1, "K1"), _arrays.matrix3(K2, "K2")
    a, b = _arrays.point_pair(x1, x2)
    R = np.empty((2, 3, 3))
    t = np.empty((2, 3))
    nv = np.empty((2, 3))
    count = ffi.new("int *")
    st = lib.epi_hmat_decompose(_arrays.c_in(Hm), _arrays.c_in(A), _arrays.c_in(B), _arrays.c_in(a),
                                _arrays.c_in(b), a.shape[0], _arrays.c_out(R), _arrays.c_out(t), _arrays.c_out(nv),
                                count)
    if st < 0:
        raise_error(st, None, "decompose_homography")
    return [(R[k].copy(), t[k].copy(), nv[k].copy()) for k in range(count[0])]


def rotation_from_homography(H: Any, K1: Any, K2: Any) -> np.ndarray:
    """The rotation nearest to K2^-1 H K1 (H of a pure rotation)."""
    Hm, A, B = _arrays.matrix3(H, "H"), _arrays.matrix3(K1, "K1"), _arrays.matrix3(K2, "K2")
    R = np.empty((3, 3))
    st = lib.epi_hmat_rotation(_arrays.c_in(Hm), _arrays.c_in(A), _arrays.c_in(B), _arrays.c_out(R))
    if st < 0:
        raise_error(st, None, "rotation_from_homography")
    return R


def fit_rotation(x1: Any, x2: Any, K1: Any, K2: Any) -> np.ndarray:
    """The ML rotation of a pure rotation with known cameras (H = K2 R K1^-1)."""
    a, b = _arrays.point_pair(x1, x2)
    A, B = _arrays.matrix3(K1, "K1"), _arrays.matrix3(K2, "K2")
    R = np.empty((3, 3))
    st = lib.epi_hmat_fit_rotation(_arrays.c_in(a), _arrays.c_in(b), a.shape[0], _arrays.c_in(A), _arrays.c_in(B),
                                   _arrays.c_out(R))
    if st < 0:
        raise_error(st, None, "fit_rotation")
    if st > 0:
        warn_status(st, "", 2)
    return R


def rotation_focal(x1: Any, x2: Any, pp: Any) -> Tuple[float, float, np.ndarray]:
    """(f, sd of f, R) of a pure rotation with square pixels, f1 = f2 and the
    principal point ``pp`` known."""
    a, b = _arrays.point_pair(x1, x2)
    p = _arrays.vector(pp, "pp", 2)
    out = ffi.new("double[2]")
    R = np.empty((3, 3))
    st = lib.epi_hmat_rotation_focal(_arrays.c_in(a), _arrays.c_in(b), a.shape[0], _arrays.c_in(p), out, out + 1,
                                     _arrays.c_out(R))
    if st < 0:
        raise_error(st, None, "rotation_focal")
    if st > 0:
        warn_status(st, "", 2)
    return float(out[0]), float(out[1]), R


_MODEL_NAMES: Dict[int, str] = {v: k for k, v in enum_names("enum epi_recon_model", "EPI_RECON_MODEL_").items()}


class ModelChoice(NamedTuple):
    """The result of :func:`select_model`: ``model`` is "fundamental",
    "essential" or "homography"; the GRIC values, smaller wins."""

    model: str
    gric_epipolar: float
    gric_homography: float


def select_model(x1: Any, x2: Any, F: Any, H: Any, sigma: float, *, essential: bool = False) -> ModelChoice:
    """F (or E, ``essential=True``: pass F = K2^-T E K1^-1) or the homography
    H for the same correspondences, by Torr's GRIC from the Sampson errors at
    the noise level ``sigma`` (px): H wins on a plane or a pure rotation and
    loses once enough points are off the plane. ``H`` may be a result of
    :func:`find_homography`, ``F`` one of :func:`find_fundamental`."""
    a, b = _arrays.point_pair(x1, x2)
    Fm = _arrays.matrix3(getattr(F, "F", F), "F")
    Hm = _arrays.matrix3(getattr(H, "H", H), "H")
    model = ffi.new("int *")
    g = ffi.new("double[2]")
    st = lib.epi_model_select(_arrays.c_in(a), _arrays.c_in(b), a.shape[0], _arrays.c_in(Fm), 5 if essential else 7,
                              _arrays.c_in(Hm), float(sigma), model, g)
    if st < 0:
        raise_error(st, None, "select_model")
    return ModelChoice(_MODEL_NAMES[int(model[0])], float(g[0]), float(g[1]))
