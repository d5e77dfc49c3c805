# SPDX-License-Identifier: BSD-3-Clause
"""Many independent essential-matrix estimations or reconstructions in one
call, on several threads.

Each pair is one ordinary call (:func:`find_essential`, :func:`reconstruct`)
on its own C handle; the C calls release the GIL, so ``threads`` workers run
in parallel. Pair k is seeded ``seed + first_index + k`` (``seed`` the
option, 0 by default), as :func:`find_fundamental_many` does, so its result
does not depend on the number of threads or on the other pairs. A pair that
fails is returned as its :class:`EpipolarError` in its place; the call never
raises for one bad pair.
"""
from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Iterable, List, Optional, Sequence, Tuple, Union

from ._emat import EssentialResult, find_essential
from ._errors import EpipolarError
from ._recon import Reconstruction, reconstruct

__all__ = ["find_essential_many", "reconstruct_many"]

_SEED_MOD = 2 ** 53


def _workers(threads: Optional[int]) -> int:
    if threads is None:
        return 1
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError("threads must be a positive integer or None, not %r" % (threads,))
    return threads


def _run(items: Sequence[Any], threads: Optional[int], call: Callable[[Any, int], Any]) -> List[Any]:
    def one(k: int) -> Any:
        try:
            return call(items[k], k)
        except EpipolarError as exc:
            return exc

    n = _workers(threads)
    if n == 1 or len(items) < 2:
        return [one(k) for k in range(len(items))]
    with ThreadPoolExecutor(max_workers=n) as pool:
        return list(pool.map(one, range(len(items))))


def _split(item: Any, what: str) -> Tuple[Any, Any, Tuple[Any, ...]]:
    try:
        parts = tuple(item)
    except TypeError as exc:
        raise TypeError("each pair must be (x1, x2) or (x1, x2, K1, K2), not %s" % type(item).__name__) from exc
    if len(parts) not in (2, 4):
        raise ValueError("each pair must be (x1, x2) or (x1, x2, K1, K2) for %s, not %d items" % (what, len(parts)))
    return parts[0], parts[1], parts[2:]


def find_essential_many(pairs: Iterable[Any], K1: Any = None, K2: Any = None, *, threads: Optional[int] = None,
                        robust: str = "lo_ransac", first_index: int = 0,
                        **options: Any) -> List[Union[EssentialResult, EpipolarError]]:
    """:func:`find_essential` for every pair: ``pairs`` yields ``(x1, x2)``
    (the cameras ``K1``, ``K2`` of the call) or ``(x1, x2, K1, K2)``; the
    options are those of :func:`find_essential`. Returns one
    :class:`EssentialResult` or :class:`EpipolarError` per pair, in order."""
    items = list(pairs)
    base = int(options.pop("seed", 0))

    def call(item: Any, k: int) -> EssentialResult:
        x1, x2, cams = _split(item, "find_essential_many")
        A, B = cams if cams else (K1, K2)
        if A is None:
            raise ValueError("find_essential_many: give K1 (and K2) or (x1, x2, K1, K2) pairs")
        return find_essential(x1, x2, A, B, robust=robust, seed=(base + first_index + k) % _SEED_MOD, **options)

    return _run(items, threads, call)


def reconstruct_many(pairs: Iterable[Any], *, threads: Optional[int] = None, first_index: int = 0,
                     **options: Any) -> List[Union[Reconstruction, EpipolarError]]:
    """:func:`reconstruct` for every pair: ``pairs`` yields ``(x1, x2)`` or
    ``(x1, x2, K1, K2)`` (the latter override ``K1=``/``K2=`` of the
    options); the keyword options are those of :func:`reconstruct` (e.g.
    ``K1=``, ``robust="lo_ransac"``, ``focal_method=``). Returns one
    :class:`Reconstruction` or :class:`EpipolarError` per pair, in order."""
    items = list(pairs)
    base = int(options.pop("seed", 0))

    def call(item: Any, k: int) -> Reconstruction:
        x1, x2, cams = _split(item, "reconstruct_many")
        kw = dict(options)
        if cams:
            kw["K1"], kw["K2"] = cams
        return reconstruct(x1, x2, seed=(base + first_index + k) % _SEED_MOD, **kw)

    return _run(items, threads, call)
