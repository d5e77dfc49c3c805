# SPDX-License-Identifier: BSD-3-Clause
"""Many independent problems in one call (``epi_fmat_estimate_batch``).

The C call takes flat arrays with offsets: pair k is the correspondences
``offsets[k]:offsets[k + 1]``. It runs with the GIL released, on the calling
thread or on ``threads`` threads inside the library, and pair k's result
does not depend on the thread count: it is the result of
:func:`~epipolar.find_fundamental` on that pair with ``seed = (seed + k) mod
2**53`` (``seed`` the option, default 0), bit for bit.

Essential matrices and reconstructions get the same entry point once their
C batch calls exist (docs/scale.md).
"""
from __future__ import annotations

import math
from typing import Any, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _arrays
from ._epipolar import ffi, lib
from ._errors import EpipolarError, InvalidArgumentError, error_class, raise_error, status_message
from ._fmat import FundamentalEstimator, FundamentalResult
from ._options import FMAT_INFO

__all__ = ["find_fundamental_many", "BatchFundamentalResult"]

_SEED_MOD = 2 ** 53
_MAX_THREADS = int(lib.EPI_BATCH_MAX_THREADS)


class BatchFundamentalResult(FundamentalResult):
    """A :class:`~epipolar.FundamentalResult` from a batch call.

    It holds F, ``residual``, ``sigma``, ``n``, ``inliers``, ``inlier_mask``
    and ``status``; the other info keys are None and :attr:`covariance`
    raises :class:`~epipolar.NoResultError` (a batch keeps no handle per
    pair): call :func:`~epipolar.find_fundamental` with ``seed=result.seed``
    on the pair for them, which gives the same F bit for bit.

    Attributes:
        seed: the seed this pair was estimated with.
    """

    seed: int

    @property
    def covariance(self) -> np.ndarray:
        raise_error(lib.EPI_E_NO_RESULT, "a batch result has no covariance: re-run find_fundamental on the pair "
                    "with seed=%d" % self.seed, "covariance")
        raise AssertionError("unreachable")

    def __repr__(self) -> str:
        return "BatchFundamentalResult(method=%r, residual=%.6g, inliers=%d, n=%d, status=%d, seed=%d)" % (
            self.method, self.residual, self.inliers, self.n, self.status, self.seed)


def _as_pair(item: Any) -> Tuple[np.ndarray, np.ndarray]:
    try:
        x1, x2 = item
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError("a pair must be (x1, x2): %s" % exc, lib.EPI_E_INVALID_ARG) from None
    try:
        return _arrays.point_pair(x1, x2)
    except EpipolarError:
        raise
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(str(exc), lib.EPI_E_INVALID_ARG) from None


def _threads(threads: Optional[int]) -> int:
    if threads is None:
        return 1
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)):
        raise TypeError("threads must be an int or None, got %r" % (threads,))
    if not 0 <= threads <= _MAX_THREADS:
        raise ValueError("threads = %d is outside [0, %d]" % (threads, _MAX_THREADS))
    return int(threads)


def _failure(est: FundamentalEstimator, a: np.ndarray, b: np.ndarray, seed: int, st: int) -> EpipolarError:
    """The exception of a failed pair, with the message of the single call
    that reproduces it (same seed: same status)."""
    h = est._h
    lib.epi_fmat_set_param(h, lib.EPI_FMAT_SEED, float(seed))
    F = np.empty(9)
    st1 = lib.epi_fmat_estimate(h, _arrays.c_in(a), _arrays.c_in(b), a.shape[0], _arrays.c_out(F))
    text = ffi.string(lib.epi_fmat_last_message(h)).decode("utf-8", "replace") if st1 == st else ""
    return error_class(st)(text or status_message(st), st)


def _run_batch(est: FundamentalEstimator, arrays: Sequence[Tuple[np.ndarray, np.ndarray]], first: int,
               threads: int, base_seed: int) -> List[Union[BatchFundamentalResult, EpipolarError]]:
    """One C batch over ``arrays``, seeded as pairs first, first + 1, ... of
    a larger batch. Called with est._lock held."""
    npairs = len(arrays)
    counts = np.fromiter((a.shape[0] for a, _ in arrays), dtype=np.uintp, count=npairs)
    offsets = np.zeros(npairs + 1, dtype=np.uintp)
    np.cumsum(counts, out=offsets[1:])
    total = int(offsets[-1])
    x1 = np.concatenate([a for a, _ in arrays]) if total else np.empty((0, 2))
    x2 = np.concatenate([b for _, b in arrays]) if total else np.empty((0, 2))
    x1 = np.ascontiguousarray(x1, dtype=np.float64)
    x2 = np.ascontiguousarray(x2, dtype=np.float64)
    F = np.empty((npairs, 3, 3))
    status = np.zeros(npairs, dtype=np.intc)
    mask = np.zeros(total, dtype=np.bool_)
    residual = np.empty(npairs)
    seed0 = (base_seed + first) % _SEED_MOD
    h = est._h
    lib.epi_fmat_set_param(h, lib.EPI_FMAT_SEED, float(seed0))
    try:
        st = lib.epi_fmat_estimate_batch(
            h, ffi.from_buffer("double[]", x1) if total else ffi.NULL,
            ffi.from_buffer("double[]", x2) if total else ffi.NULL,
            ffi.from_buffer("size_t[]", offsets), npairs, threads,
            ffi.from_buffer("double[]", F, require_writable=True),
            ffi.from_buffer("epi_status[]", status, require_writable=True),
            ffi.from_buffer("unsigned char[]", mask, require_writable=True) if total else ffi.NULL,
            ffi.from_buffer("double[]", residual, require_writable=True))
        if st < 0:
            raise_error(st, lib.epi_fmat_last_message(h), "find_fundamental_many")
        out: List[Union[BatchFundamentalResult, EpipolarError]] = []
        method = est._method
        for k in range(npairs):
            s = int(status[k])
            seed = (seed0 + k) % _SEED_MOD
            a, b = arrays[k]
            if s < 0:
                out.append(_failure(est, a, b, seed, s))
                continue
            lo, hi = int(offsets[k]), int(offsets[k + 1])
            m = mask[lo:hi].copy()
            n_in = int(np.count_nonzero(m))
            info = dict.fromkeys(FMAT_INFO)
            J = float(residual[k])
            info.update(residual=J, n=hi - lo, inliers=n_in, sigma=math.sqrt(J / (n_in - 7)) if n_in > 7 else None)
            r = BatchFundamentalResult(F[k], method, s, status_message(s) if s else "", hi - lo, info=info,
                                       inlier_mask=m)
            r.seed = seed
            out.append(r)
        return out
    finally:
        lib.epi_fmat_set_param(h, lib.EPI_FMAT_SEED, float(base_seed))


def find_fundamental_many(pairs: Iterable[Any], *, threads: Optional[int] = None, method: str = "efns",
                          first_index: int = 0, **options: Any) -> List[Union[FundamentalResult, EpipolarError]]:
    """Estimate F for many independent pairs of correspondences in one C call.

    Args:
        pairs: an iterable of ``(x1, x2)``, each an (N, 2) array-like pair
            as for :func:`~epipolar.find_fundamental`.
        threads: None or 1: the work runs on the calling thread (with the GIL
            released); k > 1: on up to k threads inside the library; 0: the
            same as 1. Results are bit-identical for every value.
        method, options: those of :func:`~epipolar.find_fundamental`, one
            set for all pairs (e.g. ``robust="lo_ransac"``).
        first_index: pair i of this call is seeded as pair ``first_index +
            i`` of a larger batch (``seed + first_index + i``), so that a
            batch split into chunks (epipolar.dask) gives the results of the
            whole.

    Returns:
        one entry per pair, in order: a :class:`BatchFundamentalResult`
        (``status`` > 0 for a warning; no warning is emitted), or, for a pair
        that failed (bad shape, N < 8, NaN, degenerate, ...), the
        :class:`~epipolar.EpipolarError` it would have raised. It never
        raises for one bad pair; it raises for bad options or ``threads``.
    """
    nthreads = _threads(threads)
    if isinstance(first_index, bool) or not isinstance(first_index, (int, np.integer)) or first_index < 0:
        raise ValueError("first_index must be a non-negative int, got %r" % (first_index,))
    est = FundamentalEstimator(method, **options)
    base_seed = int(est.get("seed"))
    slots: List[Any] = []
    good: List[Tuple[np.ndarray, np.ndarray]] = []
    where: List[int] = []
    for i, item in enumerate(pairs):
        try:
            ab = _as_pair(item)
        except EpipolarError as exc:
            slots.append(exc)
            continue
        slots.append(None)
        good.append(ab)
        where.append(i)
    # a pair that could not be read keeps its index: runs of consecutive
    # readable pairs go to C as separate batches with their own first seed
    with est._lock:
        start = 0
        while start < len(good):
            end = start + 1
            while end < len(good) and where[end] == where[end - 1] + 1:
                end += 1
            results = _run_batch(est, good[start:end], first_index + where[start], nthreads, base_seed)
            for j, r in enumerate(results):
                slots[where[start + j]] = r
            start = end
    return slots
