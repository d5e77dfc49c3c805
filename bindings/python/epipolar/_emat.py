# SPDX-License-Identifier: BSD-3-Clause
"""The essential matrix with known cameras: :func:`find_essential` and
:class:`EssentialEstimator` over the C ``epi_emat`` handle.

Option names, kinds, bounds and choice names are read from the library
(``epi_emat_param_info`` / ``epi_emat_param_choice``), so every parameter
of ``enum epi_emat_param`` is an option here without a list to maintain.
"""
from __future__ import annotations

import threading
from typing import Any, Dict, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

from ._arrays import c_in, c_out, matrix3, point_pair, scalar
from ._epipolar import ffi, lib
from ._errors import raise_error, warn_status

__all__ = ["EssentialEstimator", "EssentialResult", "find_essential"]

_KIND_ENUM, _KIND_FLAG, _KIND_INTEGER = 2, 3, 1


def _read_params() -> Dict[str, Tuple[int, int, Dict[str, float]]]:
    """name -> (key, kind, {choice name: value}) of every epi_emat parameter."""
    out: Dict[str, Tuple[int, int, Dict[str, float]]] = {}
    key = ffi.new("int *")
    kind = ffi.new("int *")
    name = ffi.new("const char **")
    value = ffi.new("double *")
    for i in range(lib.epi_emat_param_count()):
        lib.epi_emat_param_key(i, key)
        lib.epi_emat_param_info(key[0], name, kind, ffi.NULL, ffi.NULL, ffi.NULL, ffi.NULL)
        pname = ffi.string(name[0]).decode()
        choices: Dict[str, float] = {}
        j = 0
        while lib.epi_emat_param_choice(key[0], j, name, value, ffi.NULL) == 0:
            choices[ffi.string(name[0]).decode()] = value[0]
            j += 1
        out[pname] = (key[0], kind[0], choices)
    return out


_PARAMS = _read_params()
_INFO = {
    "residual": lib.EPI_EMAT_INFO_RESIDUAL,
    "sigma": lib.EPI_EMAT_INFO_SIGMA,
    "iterations": lib.EPI_EMAT_INFO_ITERATIONS,
    "n": lib.EPI_EMAT_INFO_N,
    "inliers": lib.EPI_EMAT_INFO_INLIERS,
    "trials": lib.EPI_EMAT_INFO_TRIALS,
    "threshold": lib.EPI_EMAT_INFO_ROBUST_THRESHOLD,
    "refined": lib.EPI_EMAT_INFO_REFINED,
    "in_front": lib.EPI_EMAT_INFO_IN_FRONT,
    "reprojection_error": lib.EPI_EMAT_INFO_REPROJECTION,
}
_INT_INFO = ("iterations", "n", "inliers", "trials", "in_front")


class EssentialResult:
    """The result of one essential-matrix estimation.

    Attributes:
        E: (3, 3), ``y2_h^T E y1_h = 0`` for ``y = K^-1 x``, unit Frobenius
            norm, the entry of largest magnitude positive.
        R, t: the pose, ``X2 = R X1 + t``, ``|t| = 1``, selected by
            cheirality; E is ``[t]x R`` up to scale and sign.
        inlier_mask: (N,) bool.
        covariance: (6, 6) covariance of (w, t): ``R_true = exp([w]x) R``
            (w in radians) and the unit 3-vector t (rank 5), or None when the
            result is not a refit (:class:`~epipolar.UnrefinedWarning`).
        residual, sigma (px), iterations, n, inliers, trials,
        threshold (the inlier threshold used, px), refined (bool),
        in_front (inliers in front of both cameras), reprojection_error
        (sum over the inliers of ``|x - x^|^2``, px^2, the points optimally
        corrected to the pose: what the Gold Standard minimises).
        status, message: the C status (0, or a warning) and its message.
    """

    E: NDArray[np.float64]
    R: NDArray[np.float64]
    t: NDArray[np.float64]
    inlier_mask: NDArray[np.bool_]
    covariance: Optional[NDArray[np.float64]]
    residual: float
    sigma: float
    iterations: int
    n: int
    inliers: int
    trials: int
    threshold: float
    refined: bool
    in_front: int
    reprojection_error: float
    status: int
    message: str

    def __init__(self, **fields: Any) -> None:
        self.__dict__.update(fields)

    def __repr__(self) -> str:
        return "EssentialResult(inliers=%d of %d, sigma=%.3g px, threshold=%.3g px, status=%d)" % (
            self.inliers, self.n, self.sigma, self.threshold, self.status)


class EssentialEstimator:
    """A reusable essential-matrix estimator (one C ``epi_emat`` handle).

    Options (sticky): ``robust`` ("none", "ransac", "msac", "lo_ransac"),
    ``robust_threshold`` (px, on the Sampson distance), ``robust_confidence``,
    ``robust_max_trials``, ``seed``, ``max_iter``, ``tol``, ``drop_behind``
    (bool); see :attr:`options`. One estimator used from several threads
    is serialised by a lock; separate estimators run in parallel.
    """

    def __init__(self, **options: Any) -> None:
        handle = lib.epi_emat_create()
        if handle == ffi.NULL:
            raise MemoryError("out of memory: cannot create the essential-matrix estimator")
        self._h = ffi.gc(handle, lib.epi_emat_free)
        self._lock = threading.Lock()
        self.set(**options)

    @property
    def options(self) -> Dict[str, Any]:
        return {name: self.get(name) for name in _PARAMS}

    def set(self, **options: Any) -> "EssentialEstimator":
        """Set options by name; returns self."""
        for name, value in options.items():
            if name not in _PARAMS:
                raise ValueError("unknown option %r (options: %s)" % (name, ", ".join(sorted(_PARAMS))))
            key, kind, choices = _PARAMS[name]
            if kind == _KIND_ENUM and isinstance(value, str):
                v = value.replace("-", "_").lower()
                if v not in choices:
                    raise ValueError("%s=%r: one of %s" % (name, value, ", ".join(choices)))
                number = choices[v]
            elif kind == _KIND_FLAG and isinstance(value, (bool, np.bool_)):
                number = 1.0 if value else 0.0
            else:
                number = scalar(value, name)
            with self._lock:
                st = lib.epi_emat_set_param(self._h, key, number)
                if st < 0:
                    raise_error(st, lib.epi_emat_last_message(self._h), "option %s" % name)
        return self

    def get(self, name: str) -> Any:
        key, kind, choices = _PARAMS[name]
        d = ffi.new("double *")
        with self._lock:
            lib.epi_emat_get_param(self._h, key, d)
        if kind == _KIND_ENUM:
            return next(c for c, v in choices.items() if v == d[0])
        if kind == _KIND_FLAG:
            return bool(d[0])
        if kind == _KIND_INTEGER:
            return int(d[0])
        return d[0]

    def estimate(self, x1: Any, x2: Any, K1: Any, K2: Any = None) -> EssentialResult:
        """E from (N, 2) pixel arrays and the camera matrices (K2 defaults to K1)."""
        return self._estimate(x1, x2, K1, K2, 3)

    def _estimate(self, x1: Any, x2: Any, K1: Any, K2: Any, stacklevel: int) -> EssentialResult:
        a, b = point_pair(x1, x2)
        k1 = matrix3(K1, "K1")
        k2 = k1 if K2 is None else matrix3(K2, "K2")
        n = a.shape[0]
        E = np.empty((3, 3))
        R = np.empty((3, 3))
        t = np.empty(3)
        mask = np.empty(n, dtype=np.bool_)
        cov_buf = np.empty((6, 6))
        cov: Optional[NDArray[np.float64]] = cov_buf
        info: Dict[str, Any] = {}
        d = ffi.new("double *")
        with self._lock:
            h = self._h
            st = lib.epi_emat_estimate(h, c_in(a), c_in(b), n, c_in(k1), c_in(k2), c_out(E))
            if st < 0:
                raise_error(st, lib.epi_emat_last_message(h))
            message = ffi.string(lib.epi_emat_last_message(h)).decode("utf-8", "replace") if st else ""
            lib.epi_emat_pose(h, c_out(R), c_out(t))
            lib.epi_emat_inliers(h, ffi.from_buffer("unsigned char[]", mask, require_writable=True), n)
            if lib.epi_emat_covariance(h, c_out(cov_buf)) != 0:
                cov = None
            for name, key in _INFO.items():
                lib.epi_emat_get_info(h, key, d)
                info[name] = int(d[0]) if name in _INT_INFO else d[0]
        info["refined"] = bool(info["refined"])
        if st > 0:
            warn_status(st, message, stacklevel + 1)
        return EssentialResult(E=E, R=R, t=t, inlier_mask=mask, covariance=cov, status=st, message=message,
                               **info)

    def __repr__(self) -> str:
        return "EssentialEstimator(%s)" % ", ".join("%s=%r" % kv for kv in self.options.items())


def find_essential(x1: Any, x2: Any, K1: Any, K2: Any = None, robust: str = "lo_ransac",
                   **options: Any) -> EssentialResult:
    """The essential matrix and pose of two calibrated views.

    Args:
        x1, x2: (N, 2) pixel coordinates, N >= 5.
        K1, K2: 3x3 camera matrices (OpenCV's cameraMatrix); K2 defaults to K1.
        robust: "none", "ransac", "msac" or "lo_ransac".
        **options: any :class:`EssentialEstimator` option (``robust_threshold``
            in px, ``seed``, ``drop_behind``, ...).

    Returns:
        :class:`EssentialResult` with ``.E, .R, .t, .inlier_mask,
        .covariance`` and the threshold used (``.threshold``).
    """
    return EssentialEstimator(robust=robust, **options)._estimate(x1, x2, K1, K2, 2)
