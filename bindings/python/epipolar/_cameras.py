# SPDX-License-Identifier: BSD-3-Clause
"""Camera arguments: principal points, focal lengths and camera matrices
(``epi_recon_set_cameras``).

A camera matrix is OpenCV's cameraMatrix: a (3, 3) array-like (or its 9
row-major entries) ``[[fx, s, cx], [0, fy, cy], [0, 0, 1]]`` in px, fx, fy > 0.
With cameras set the reconstruction is calibrated: the focal method is
"known" and the focal lengths and principal points are those of K1, K2
(they override ``focal_lengths``, ``focal_method`` and ``principal_point``);
errors, thresholds and corrected points stay in the images' pixels.
A camera the library refuses (not finite, last row not (0, 0, 1), a focal
length not positive, ...) raises :class:`~epipolar.InvalidCameraError`.
"""
from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np

from . import _arrays
from ._epipolar import ffi, lib
from ._errors import raise_error

Cameras = Tuple[np.ndarray, np.ndarray]


def camera_pair(K1: Any, K2: Any) -> Optional[Cameras]:
    """(K1, K2) as (3, 3) float64 arrays, or None when both are None
    (shape and type checked here, the values by the library)."""
    if K1 is None and K2 is None:
        return None
    if K1 is None or K2 is None:
        raise ValueError("give both camera matrices K1 and K2 (or neither)")
    return _arrays.matrix3(K1, "K1"), _arrays.matrix3(K2, "K2")


def set_cameras(h: Any, cameras: Optional[Cameras]) -> None:
    """Set (or with None unset) the cameras of the epi_recon handle @p h."""
    if cameras is None:
        st = lib.epi_recon_set_cameras(h, ffi.NULL, ffi.NULL)
    else:
        st = lib.epi_recon_set_cameras(h, _arrays.c_in(cameras[0]), _arrays.c_in(cameras[1]))
    if st < 0:
        raise_error(st, lib.epi_recon_last_message(h), "K1, K2")


def principal_points(value: Any, name: str = "principal_point") -> Tuple[np.ndarray, np.ndarray]:
    """A principal point argument: (cx, cy) for both images, or
    [(cx1, cy1), (cx2, cy2)]; the two as float64 arrays."""
    arr = _arrays._numeric(value, name)
    if arr.shape == (2,):
        return arr, arr
    if arr.shape == (2, 2):
        return np.ascontiguousarray(arr[0]), np.ascontiguousarray(arr[1])
    raise ValueError("%s must be (cx, cy) or [(cx1, cy1), (cx2, cy2)], got shape %s" % (name, arr.shape))


def focal_pair(value: Any, name: str = "focal_lengths") -> np.ndarray:
    """A focal-length argument: one number (both cameras) or (f1, f2)."""
    pair = _arrays.optional_pair(value, name)
    assert pair is not None
    return np.array(pair, dtype=np.float64)
