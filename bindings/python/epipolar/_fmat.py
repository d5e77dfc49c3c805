# SPDX-License-Identifier: BSD-3-Clause
"""Fundamental-matrix estimation (the epi_fmat handle) and its utilities.

Conventions (those of the C library):

- points are (N, 2) arrays of pixel coordinates (x right, y down), row i
  of ``x1`` corresponding to row i of ``x2``;
- F is a (3, 3) array with ``x2_h^T F x1_h = 0`` for the homogeneous pixel
  coordinates ``(x, y, 1)`` (the OpenCV / Hartley-Zisserman convention),
  unit Frobenius norm, rank 2, and a deterministic sign (its entry of
  largest magnitude is positive);
- residuals are in px^2, noise levels in px.
"""
from __future__ import annotations

import threading
from typing import Any, Dict, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

from . import _arrays
from ._epipolar import ffi, lib
from ._errors import EpipolarError, raise_error, warn_status
from ._options import FMAT, FMAT_INFO, METHOD_NAMES, METHODS, info_converter

__all__ = [
    "FundamentalResult",
    "FundamentalEstimator",
    "find_fundamental",
    "kcr_bound",
    "sampson_errors",
    "METHODS",
]

_NO_RESULT = lib.EPI_E_NO_RESULT
_HAS_INLIERS = hasattr(lib, "epi_fmat_inliers")  # robust estimation (epipolar.h 1.0 has it)
# (attribute, C key, converter) of every epi_fmat_info key, read after each estimate
_INFO_PLAN = tuple((name, key, info_converter(name)) for name, key in sorted(FMAT_INFO.items(), key=lambda kv: kv[1]))


def _read_info(h: Any) -> Dict[str, Any]:
    """Every epi_fmat_info key of the last result on handle ``h``."""
    info: Dict[str, Any] = {}
    d = ffi.new("double *")
    get_info = lib.epi_fmat_get_info
    for name, key, conv in _INFO_PLAN:
        ist = get_info(h, key, d)
        if ist == 0:
            info[name] = d[0] if conv is None else conv(d[0])
        elif ist == _NO_RESULT:
            info[name] = None  # not computed by this method
        else:
            raise_error(ist, None, "reading info")
    return info


def _read_mask(h: Any, n: int) -> Optional[NDArray[np.bool_]]:
    if not _HAS_INLIERS:
        return None
    # numpy bools are bytes holding 0 or 1: C writes the mask in place
    mask = np.empty(n, dtype=np.bool_)
    st = lib.epi_fmat_inliers(h, ffi.from_buffer("unsigned char[]", mask, require_writable=True), n)
    if st < 0:
        raise_error(st, None, "reading inlier_mask")
    return mask


def _read_covariance(h: Any) -> NDArray[np.float64]:
    cov = np.empty((9, 9))
    st = lib.epi_fmat_covariance(h, ffi.from_buffer("double[]", cov, require_writable=True))
    if st < 0:
        raise_error(st, None, "reading covariance")
    return cov


class FundamentalResult:
    """The result of one fundamental-matrix estimation.

    Attributes:
        F: (3, 3) float64, ``x2_h^T F x1_h = 0``, unit Frobenius norm, rank 2.
        residual: Sampson error sum J of eq. (14) for F, px^2.
        sigma: noise estimate sqrt(J / (N - 7)), px per coordinate.
        iterations: iterations of the main loop.
        converged: False when the iteration limit was reached (a
            :class:`~epipolar.NotConvergedWarning` was emitted).
        covariance: (9, 9) first-order covariance of the unit-norm F (eq. 12
            at the estimate with sigma^2 = ``sigma**2``), indexed like
            ``F.ravel()``; rank 7 (F itself and the normal of det F = 0 span
            its null space).
        method: the method requested (lower-case C name, e.g. ``"efns"``).
        method_used: the method that produced F (for ``"hybrid"`` the
            winner; for ``"gold_standard"`` itself or its fallback).
        reprojection_error: eq. (71) in px^2 when the library computed it
            (Gold Standard), else None.
        n: number of correspondences.
        f0: scale f0 actually used, px.
        rank_ratio: sigma3 / sigma1 of F.
        inlier_mask: (N,) bool, the correspondences within the robust
            threshold of F (all True without robust estimation); ``inliers``
            is their number.
        status: 0, or the warning status the library returned (> 0).
        message: the library's message ("" when it had nothing to say).

    Every key of ``enum epi_fmat_info`` in epipolar.h is an attribute, named
    like the C key without ``EPI_FMAT_INFO_`` in lower case; :attr:`info`
    holds them all as a dict.

    A result of :func:`find_fundamental` owns the private C handle that
    computed it and reads the secondary results (info, inlier mask,
    covariance) from it on first access, so a call that only needs F pays
    for nothing else. Results of :meth:`FundamentalEstimator.estimate`
    (whose handle is reused) hold everything from the start. Either way
    they are independent of later calls.
    """

    F: NDArray[np.float64]
    method: str
    status: int
    message: str

    def __init__(self, F: np.ndarray, method: str, status: int, message: str, n: int, handle: Any = None,
                 info: Optional[Dict[str, Any]] = None, inlier_mask: Optional[np.ndarray] = None,
                 covariance: Optional[np.ndarray] = None) -> None:
        self.F = F
        self.method = method
        self.status = status
        self.message = message
        self._n = n
        self._h = handle  # the private handle, while something is still to be read from it
        self._info = info
        self._mask = inlier_mask
        self._cov = covariance

    # ------------------------------------------- the info keys, typed attributes
    @property
    def residual(self) -> float:
        """Sampson error sum J of eq. (14) for F, px^2."""
        value: float = self.info['residual']
        return value

    @property
    def sigma(self) -> float:
        """Noise estimate sqrt(J / (N - 7)), px per coordinate."""
        value: float = self.info['sigma']
        return value

    @property
    def iterations(self) -> int:
        """Iterations of the main loop."""
        value: int = self.info['iterations']
        return value

    @property
    def converged(self) -> bool:
        """False when the iteration limit was reached."""
        value: bool = self.info['converged']
        return value

    @property
    def method_used(self) -> str:
        """The method that produced F (for hybrid the winner)."""
        value: str = self.info['method_used']
        return value

    @property
    def reprojection_error(self) -> Optional[float]:
        """Eq. (71) in px^2 when computed (Gold Standard), else None."""
        value: Optional[float] = self.info['reprojection_error']
        return value

    @property
    def n(self) -> int:
        """Number of correspondences."""
        value: int = self.info['n']
        return value

    @property
    def f0(self) -> float:
        """Scale f0 actually used, px."""
        value: float = self.info['f0']
        return value

    @property
    def rank_ratio(self) -> float:
        """Sigma3 / sigma1 of F."""
        value: float = self.info['rank_ratio']
        return value

    @property
    def homography_residual(self) -> float:
        """Residual of the homography test, px^2 (0 when not run)."""
        value: float = self.info['homography_residual']
        return value

    @property
    def homography_preferred(self) -> bool:
        """The geometric AIC prefers a homography: F is poorly determined."""
        value: bool = self.info['homography_preferred']
        return value

    @property
    def inliers(self) -> int:
        """Number of inliers (N without robust estimation)."""
        value: int = self.info['inliers']
        return value

    @property
    def trials(self) -> int:
        """Robust estimation: samples drawn (0 without)."""
        value: int = self.info['trials']
        return value

    @property
    def robust_score(self) -> Optional[float]:
        """Robust estimation: score of the best hypothesis, else None."""
        value: Optional[float] = self.info['robust_score']
        return value

    @property
    def robust_threshold(self) -> Optional[float]:
        """Robust estimation: the inlier threshold used, px, else None."""
        value: Optional[float] = self.info['robust_threshold']
        return value

    @property
    def degenerate_samples(self) -> int:
        """Robust estimation: samples rejected as degenerate."""
        value: int = self.info['degenerate_samples']
        return value

    # ---------------------------------------------------------------- lazy parts
    @property
    def info(self) -> Dict[str, Any]:
        """Every key of ``enum epi_fmat_info`` (the attributes above among them)."""
        info = self._info
        if info is None:
            info = self._info = _read_info(self._h)
            self._release()
        return info

    @property
    def inlier_mask(self) -> Optional[NDArray[np.bool_]]:
        """(N,) bool: within the robust threshold of F (all True without robust estimation)."""
        if self._mask is None and self._h is not None:
            self._mask = _read_mask(self._h, self._n)
            self._release()
        return self._mask

    @property
    def covariance(self) -> NDArray[np.float64]:
        """(9, 9) first-order covariance of the unit-norm F, indexed like ``F.ravel()``."""
        cov = self._cov
        if cov is None:
            cov = self._cov = _read_covariance(self._h)
            self._release()
        return cov

    def _release(self) -> None:
        # drop the handle once everything has been read from it
        if self._info is not None and self._cov is not None and (self._mask is not None or not _HAS_INLIERS):
            self._h = None

    def __getattr__(self, name: str) -> Any:
        # only called for names not found normally: the info keys
        if name in FMAT_INFO:
            return self.info[name]
        raise AttributeError("%r object has no attribute %r" % (type(self).__name__, name))

    def __dir__(self) -> Any:
        return sorted(set(super().__dir__()) | set(FMAT_INFO))

    def __getstate__(self) -> Dict[str, Any]:
        # pickling reads everything and leaves the handle behind
        try:
            cov: Optional[np.ndarray] = self.covariance
        except EpipolarError:
            cov = None
        state = dict(self.__dict__, _info=self.info, _mask=self.inlier_mask, _cov=cov, _h=None)
        return state

    def __repr__(self) -> str:
        info = self.info
        return "FundamentalResult(method=%r, method_used=%r, residual=%.6g, sigma=%.6g, iterations=%d, converged=%r)" % (
            self.method, info.get("method_used"), info.get("residual", float("nan")),
            info.get("sigma", float("nan")), info.get("iterations", -1), info.get("converged"))


def _run(h: Any, a: np.ndarray, b: np.ndarray, method: str, private: bool) -> FundamentalResult:
    """One estimate on handle ``h`` for points already checked by
    _arrays.point_pair. ``private``: the handle is used for nothing else, so
    the result may keep it and read the rest on demand; otherwise (a
    reused, locked handle) everything is read now. The caller emits the
    warning of a status > 0 (outside any lock: a warning filter may run
    arbitrary code)."""
    F = np.empty((3, 3))
    n = a.shape[0]
    st = lib.epi_fmat_estimate(h, ffi.from_buffer("double[]", a), ffi.from_buffer("double[]", b), n,
                               ffi.from_buffer("double[]", F, require_writable=True))
    if st < 0:
        raise_error(st, lib.epi_fmat_last_message(h))
    message = ffi.string(lib.epi_fmat_last_message(h)).decode("utf-8", "replace") if st else ""
    if private:
        result = FundamentalResult(F, method, st, message, n, handle=h)
    else:
        result = FundamentalResult(F, method, st, message, n, info=_read_info(h), inlier_mask=_read_mask(h, n),
                                   covariance=_read_covariance(h))
    return result


def _warned(result: FundamentalResult, stacklevel: int) -> FundamentalResult:
    if result.status > 0:
        warn_status(result.status, result.message, stacklevel + 1)
    return result


class FundamentalEstimator:
    """A reusable fundamental-matrix estimator (one C ``epi_fmat`` handle).

    Options are sticky: set them once (constructor or :meth:`set`) and call
    :meth:`estimate` on many problems. Option names are the C parameter
    names in lower case (see :attr:`options`): ``method`` ("ls", "taubin",
    "ml_svd", "ml_optimal", "lm7", "cfns", "efns", "hybrid",
    "gold_standard"), ``init`` ("ls", "taubin", "ml_optimal"), ``ml_solver``
    ("fns", "heiv", "pgn"), ``f0`` (px, 0 = automatic), ``max_iter``,
    ``tol``, ``centering`` ("centroid", "given"), ``center_x``/``center_y``
    (px), ``homography_check`` (bool); robust estimation: ``robust``
    ("none", "ransac", "msac", "lmeds", "lo_ransac"), ``robust_threshold``
    (px, on the Sampson distance), ``robust_confidence``,
    ``robust_max_trials``, ``robust_adaptive`` (bool), ``seed``,
    ``robust_degeneracy_check`` (bool). ``center=(cx, cy)`` is shorthand for
    ``centering="given", center_x=cx, center_y=cy``. Every parameter of
    ``enum epi_fmat_param`` in epipolar.h is an option.

    Threads: the GIL is released during every C call, so separate
    estimators run in parallel from separate threads. One estimator used
    from several threads at once is safe but serialised by a lock.
    """

    def __init__(self, method: str = "efns", **options: Any) -> None:
        handle = lib.epi_fmat_create()
        if handle == ffi.NULL:
            raise MemoryError("out of memory: cannot create the fundamental-matrix estimator")
        self._h = ffi.gc(handle, lib.epi_fmat_free)
        self._lock = threading.Lock()
        self._scratch = ffi.new("double[2]")
        self._method = "efns"
        self.set(method=method, **options)

    # ---------------------------------------------------------------- options
    def set(self, **options: Any) -> "FundamentalEstimator":
        """Set options (see the class docstring); returns self.

        Raises TypeError for an unknown name or a non-numeric value, ValueError
        (:class:`~epipolar.InvalidArgumentError`) for a value the library
        refuses; options set before the failing one stay set."""
        if "center" in options:
            cx, cy = _arrays.vector(options.pop("center"), "center", 2)
            options.update(centering="given", center_x=cx, center_y=cy)
        encoded = [(name, FMAT.encode(name, value)) for name, value in options.items()]
        with self._lock:
            for name, (key, number) in encoded:
                st = lib.epi_fmat_set_param(self._h, key, number)
                if st < 0:
                    raise_error(st, lib.epi_fmat_last_message(self._h), "option %r" % name)
                if name == "method":
                    self._method = FMAT.decode("method", number)
        return self

    def get(self, name: str) -> Any:
        """The current value of option ``name``."""
        key = FMAT.key(name)
        with self._lock:
            st = lib.epi_fmat_get_param(self._h, key, self._scratch)
            if st < 0:
                raise_error(st, None, "option %r" % name)
            return FMAT.decode(name, self._scratch[0])

    @property
    def options(self) -> Dict[str, Any]:
        """All options and their current values."""
        return {name: self.get(name) for name in sorted(FMAT.keys, key=FMAT.keys.__getitem__)}

    @property
    def method(self) -> str:
        return self._method

    @staticmethod
    def bounds(name: str) -> Tuple[float, float]:
        """Inclusive bounds (lo, hi) of the numeric value of option ``name``."""
        key = FMAT.key(name)
        lo_hi = ffi.new("double[2]")
        st = lib.epi_fmat_param_bounds(key, lo_hi, lo_hi + 1)
        if st < 0:
            raise_error(st, None, "option %r" % name)
        return float(lo_hi[0]), float(lo_hi[1])

    # ---------------------------------------------------------------- work
    def estimate(self, x1: Any, x2: Any) -> FundamentalResult:
        """Estimate F from correspondences ``x1[i] <-> x2[i]``.

        Args:
            x1: (N, 2) array-like, pixel coordinates in image 1 (N >= 8).
            x2: (N, 2) array-like, the corresponding points in image 2.

        Returns:
            a :class:`FundamentalResult` (F with ``x2_h^T F x1_h = 0``).

        Raises:
            ValueError: wrong shape or unequal lengths (before C is called);
                :class:`~epipolar.TooFewPointsError` (N < 8) and
                :class:`~epipolar.NonFiniteError` (NaN/inf) are ValueErrors too.
            TypeError: non-numeric input.
            DegenerateConfigurationError, NumericalError, ...: the library
                failed; nothing is returned.

        Warns:
            NotConvergedWarning, HomographyWarning: the result is returned.
        """
        return self._estimate(x1, x2, 2)

    def _estimate(self, x1: Any, x2: Any, stacklevel: int) -> FundamentalResult:
        a, b = _arrays.point_pair(x1, x2)
        with self._lock:
            result = _run(self._h, a, b, self._method, False)
        return _warned(result, stacklevel + 1)

    def __repr__(self) -> str:
        return "FundamentalEstimator(method=%r)" % self._method


def find_fundamental(x1: Any, x2: Any, method: str = "efns", **options: Any) -> FundamentalResult:
    """Estimate the fundamental matrix from N >= 8 correspondences.

    ``x2_h^T F x1_h = 0`` for the homogeneous pixel coordinates (the OpenCV
    convention: ``cv2.findFundamentalMat(x1, x2)`` estimates the same F up
    to scale). ``method`` is a lower-case C method name: "ls" (Hartley's
    normalised 8-point), "taubin", "ml_svd", "ml_optimal", "lm7", "cfns",
    "efns" (extended FNS, the default), "hybrid", "gold_standard". Other
    keyword options are those of :class:`FundamentalEstimator`.

    Returns a :class:`FundamentalResult`. Use a
    :class:`FundamentalEstimator` to solve many problems with one set of
    options.
    """
    a, b = _arrays.point_pair(x1, x2)  # before any C call
    if options:
        est = FundamentalEstimator(method, **options)
        return _warned(_run(est._h, a, b, est._method, True), 2)  # est is dropped: its handle is private
    # the common case without the estimator object: a private handle, owned
    # by the result (which computes the covariance from it on demand)
    key, number = FMAT.encode("method", method)
    h = lib.epi_fmat_create()
    if h == ffi.NULL:
        raise MemoryError("out of memory: cannot create the fundamental-matrix estimator")
    h = ffi.gc(h, lib.epi_fmat_free)
    st = lib.epi_fmat_set_param(h, key, number)
    if st < 0:
        raise_error(st, lib.epi_fmat_last_message(h), "option 'method'")
    return _warned(_run(h, a, b, METHOD_NAMES[int(number)], True), 2)


def kcr_bound(x1: Any, x2: Any, F: Any, sigma: float) -> np.ndarray:
    """The KCR lower bound (eq. 12) on the covariance of any unbiased
    estimator of the unit-norm F.

    Args:
        x1, x2: the TRUE correspondences, (N, 2) pixel coordinates.
        F: the TRUE fundamental matrix, (3, 3), ``x2_h^T F x1_h = 0``, any scale.
        sigma: noise standard deviation in px (per coordinate).

    Returns:
        (9, 9) float64 in the parametrisation of
        :attr:`FundamentalResult.covariance` (rank 7); ``sqrt(trace)`` is the
        D_KCR of eq. (70).
    """
    a, b = _arrays.point_pair(x1, x2)
    Fm = _arrays.matrix3(F, "F")
    s = _arrays.scalar(sigma, "sigma")
    cov = np.empty((9, 9))
    st = lib.epi_kcr_bound(_arrays.c_in(a), _arrays.c_in(b), a.shape[0], _arrays.c_in(Fm), s,
                           _arrays.c_out(cov))
    if st < 0:
        raise_error(st, None, "kcr_bound")
    return cov


def sampson_errors(F: Any, x1: Any, x2: Any) -> np.ndarray:
    """Sampson error of each correspondence for F (eq. 80), px^2, shape (N,)."""
    a, b = _arrays.point_pair(x1, x2)
    Fm = _arrays.matrix3(F, "F")
    err = np.empty(a.shape[0])
    st = lib.epi_sampson_errors(_arrays.c_in(Fm), _arrays.c_in(a), _arrays.c_in(b), a.shape[0],
                                _arrays.c_out(err))
    if st < 0:
        raise_error(st, None, "sampson_errors")
    return err
