# SPDX-License-Identifier: BSD-3-Clause
"""Geometric verification of many pairs on a Dask cluster (``epipolar[dask]``).

Each partition is verified by one :func:`~epipolar.find_fundamental_many`
call on the worker that holds it, and every pair is seeded by its global
index, so the results are those of one ``find_fundamental_many`` over all
pairs, bit for bit, whatever the partitioning, the number of workers or
the cluster (a :class:`distributed.LocalCluster`, or a scheduler address
of a multi-machine cluster: ``Client("tcp://scheduler:8786")``; see
docs/scale.md).

- :func:`verify_bag`: a :class:`dask.bag.Bag` of ``(x1, x2)`` items, in
  order; pair k is item k. Returns a Bag of results (one per item, a failed
  pair an :class:`~epipolar.EpipolarError`).
- :func:`verify_dataframe`: a :class:`dask.dataframe.DataFrame` with one row
  per correspondence, columns ``pair`` (non-negative int, the pair's global
  index), ``x1, y1, x2, y2`` (px); the rows of a pair in one partition
  (e.g. after ``set_index("pair")`` or when written that way). Returns a
  DataFrame with one row per pair: ``pair``, ``status``, ``inliers``,
  ``residual``, ``F`` (9 row-major entries, a tuple) and ``inlier_mask``
  (bytes, one 0/1 per correspondence in row order); a failed pair has its
  negative status and NaN entries.

Options are those of :func:`~epipolar.find_fundamental` (e.g.
``robust="lo_ransac"``); ``threads`` is the library's worker count inside
each task (leave it at 1 when Dask already runs one task per core).
"""
from __future__ import annotations

from typing import Any, List, Sequence

import numpy as np

try:
    import dask
    import dask.bag as db
    import pandas as pd
except ImportError as exc:  # pragma: no cover - the extra is missing
    raise ImportError("epipolar.dask needs Dask: pip install 'epipolar[dask]'") from exc

from ._batch import find_fundamental_many

__all__ = ["verify_bag", "verify_dataframe"]

_COLUMNS = ["pair", "status", "inliers", "residual", "F", "inlier_mask"]


def _starts(lengths: Sequence[int]) -> List[int]:
    out, s = [], 0
    for n in lengths:
        out.append(s)
        s += n
    return out


def _verify_partition(part: Any, starts: Sequence[int], i: int, threads: int, options: dict) -> list:
    return find_fundamental_many(list(part), threads=threads, first_index=starts[i], **options)


def verify_bag(bag: "db.Bag", *, threads: int = 1, **options: Any) -> "db.Bag":
    """Verify a Bag of ``(x1, x2)`` pairs; lazy (call ``.compute()``).

    Partition i is seeded from the number of items before it, which is
    computed in the same graph (each partition is materialised once)."""
    parts = bag.to_delayed(optimize_graph=False)
    lengths = [dask.delayed(len)(p) for p in parts]
    starts = dask.delayed(_starts)(lengths)
    out = [dask.delayed(_verify_partition)(p, starts, i, threads, options) for i, p in enumerate(parts)]
    return db.from_delayed(out)


def _runs(ids: np.ndarray) -> List[slice]:
    """Slices of consecutive increasing ids."""
    cuts = np.flatnonzero(np.diff(ids) != 1) + 1
    bounds = [0] + cuts.tolist() + [len(ids)]
    return [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:])]


def _verify_frame(df: "pd.DataFrame", threads: int, options: dict) -> "pd.DataFrame":
    if "pair" not in df.columns:
        df = df.reset_index()
    if len(df) == 0:
        return _empty()
    ids = df["pair"].to_numpy()
    order = np.argsort(ids, kind="stable")  # rows of a pair keep their order
    ids = ids[order]
    x1 = df[["x1", "y1"]].to_numpy(dtype=np.float64)[order]
    x2 = df[["x2", "y2"]].to_numpy(dtype=np.float64)[order]
    uniq, first = np.unique(ids, return_index=True)
    bounds = list(first) + [len(ids)]
    pairs = [(x1[a:b], x2[a:b]) for a, b in zip(bounds[:-1], bounds[1:])]
    rows = []
    for run in _runs(uniq):
        results = find_fundamental_many(pairs[run], threads=threads, first_index=int(uniq[run.start]), **options)
        for pid, r in zip(uniq[run], results):
            if isinstance(r, Exception):
                rows.append((int(pid), int(r.status), 0, np.nan, (np.nan,) * 9, b""))
            else:
                rows.append((int(pid), int(r.status), int(r.inliers), float(r.residual), tuple(r.F.ravel().tolist()),
                             r.inlier_mask.astype(np.uint8).tobytes()))
    return pd.DataFrame(rows, columns=_COLUMNS)


def _empty() -> "pd.DataFrame":
    return pd.DataFrame({"pair": pd.Series([], dtype="int64"), "status": pd.Series([], dtype="int64"),
                         "inliers": pd.Series([], dtype="int64"), "residual": pd.Series([], dtype="float64"),
                         "F": pd.Series([], dtype="object"), "inlier_mask": pd.Series([], dtype="object")})


def verify_dataframe(df: Any, *, threads: int = 1, **options: Any) -> Any:
    """Verify a DataFrame of correspondences (see the module docstring); lazy."""
    return df.map_partitions(_verify_frame, threads, options, meta=_empty())
