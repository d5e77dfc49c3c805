# SPDX-License-Identifier: BSD-3-Clause
"""Conversion of user input to the arrays the C library reads.

Every input is converted once to a C-contiguous float64 array (no copy when
it already is one) and its shape is checked here, before any C call, so a
wrong shape or length raises ValueError and a non-numeric input TypeError.
Values (NaN, infinity, too few points) are left to the library, which
checks them and reports its own status.
"""
from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np

from ._epipolar import ffi

# integer, unsigned, floating; bool, complex, strings and objects are refused
_NUMERIC_KINDS = "iuf"


def _numeric(value: Any, name: str) -> np.ndarray:
    if isinstance(value, np.ndarray):
        arr = value
    else:
        try:
            arr = np.asarray(value)
        except (ValueError, TypeError) as exc:  # ragged nested lists
            raise ValueError("%s must be a rectangular array of numbers: %s" % (name, exc)) from None
    if arr.dtype.kind not in _NUMERIC_KINDS:
        raise TypeError(
            "%s must hold real numbers, got an array of dtype %s" % (name, arr.dtype)
        )
    return np.ascontiguousarray(arr, dtype=np.float64)


def points(value: Any, name: str) -> np.ndarray:
    """Pixel coordinates as a C-contiguous (N, 2) float64 array.

    Accepted: (N, 2) x, y rows; OpenCV's (N, 1, 2) and (1, N, 2) (what
    ``cv2.goodFeaturesToTrack``, ``cv2.calcOpticalFlowPyrLK`` and
    ``cv2.KeyPoint_convert`` return); (N, 3) homogeneous rows x, y, w, which
    are divided by w (a row with w = 0 is a point at infinity and is
    refused); any real dtype, and nested lists.
    """
    arr = _numeric(value, name)
    shape = arr.shape
    if arr.ndim == 3 and shape[2] == 2 and (shape[1] == 1 or shape[0] == 1):
        arr = arr.reshape(-1, 2)
    elif arr.ndim == 2 and shape[1] == 3:
        w = arr[:, 2]
        zero = np.flatnonzero(w == 0)
        if zero.size:
            raise ValueError(
                "%s has homogeneous rows with w = 0 (points at infinity), first at row %d; "
                "give finite points, as (N, 2) x, y or (N, 3) x, y, w with w != 0" % (name, zero[0])
            )
        arr = np.ascontiguousarray(arr[:, :2] / w[:, None])
    elif arr.ndim != 2 or shape[1] != 2:
        raise ValueError(
            "%s must have shape (N, 2) (one x, y pixel pair per row), (N, 1, 2) or (1, N, 2) "
            "(OpenCV's point arrays) or (N, 3) (homogeneous x, y, w), got shape %s" % (name, shape)
        )
    return arr


def point_pair(x1: Any, x2: Any) -> Tuple[np.ndarray, np.ndarray]:
    """Two (N, 2) arrays of the same length N."""
    a = points(x1, "x1")
    b = points(x2, "x2")
    if a.shape[0] != b.shape[0]:
        raise ValueError(
            "x1 and x2 must have the same number of points, got %d and %d" % (a.shape[0], b.shape[0])
        )
    return a, b


def matrix3(value: Any, name: str) -> np.ndarray:
    """A 3x3 matrix (or its 9 row-major entries) as a C-contiguous (3, 3) float64 array."""
    arr = _numeric(value, name)
    if arr.shape == (9,):
        arr = arr.reshape(3, 3)
    if arr.shape != (3, 3):
        raise ValueError("%s must have shape (3, 3), got shape %s" % (name, arr.shape))
    return arr


def vector(value: Any, name: str, length: int) -> np.ndarray:
    arr = _numeric(value, name)
    if arr.shape != (length,):
        raise ValueError("%s must have shape (%d,), got shape %s" % (name, length, arr.shape))
    return arr


def scalar(value: Any, name: str) -> float:
    """A real number (int, float, NumPy scalar or 0-d array); bools and strings are refused."""
    if isinstance(value, (bool, np.bool_)) or isinstance(value, (str, bytes)):
        raise TypeError("%s must be a real number, got %r" % (name, value))
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TypeError("%s must be a real number, got %r" % (name, value)) from None


def optional_pair(value: Optional[Any], name: str) -> Optional[Tuple[float, float]]:
    """None, a number (used for both cameras) or a pair of numbers."""
    if value is None:
        return None
    if np.ndim(value) == 0:
        v = scalar(value, name)
        return (v, v)
    arr = _numeric(value, name).ravel()
    if arr.shape != (2,):
        raise ValueError("%s must be a number or a pair of numbers, got shape %s" % (name, np.shape(value)))
    return (float(arr[0]), float(arr[1]))


def c_in(arr: np.ndarray) -> Any:
    """A read-only ``double *`` view of a C-contiguous float64 array (no copy)."""
    return ffi.from_buffer("double[]", arr)


def c_out(arr: np.ndarray) -> Any:
    """A writable ``double *`` view of a C-contiguous float64 array (no copy):
    C writes the result straight into NumPy memory."""
    return ffi.from_buffer("double[]", arr, require_writable=True)
