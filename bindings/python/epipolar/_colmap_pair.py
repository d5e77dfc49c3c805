# SPDX-License-Identifier: BSD-3-Clause
"""The model of one pair for :func:`epipolar.colmap.verify_database`: E
where both cameras are calibrated (``epi_emat``), else the batch's robust
F; then a robust H (``epi_hmat``) on the same matches and
``epi_model_select`` (Torr's GRIC) between the epipolar model and H. The
steps, settings and seeds are those of ``epipolar colmap-verify``
(tools/cli/colmap_models.c), so both write the same rows:

- CALIBRATED (2): E won (F = K2^-T E K1^-1 is written too);
- UNCALIBRATED (3): F won;
- PLANAR (4) / PANORAMIC (5): H won and both cameras are calibrated; the
  decomposition of H on its inliers gives t / d, the baseline over the plane
  distance: below tan(1 deg) (COLMAP's minimum triangulation angle), or no
  decomposition in front of the cameras, is a rotation;
- PLANAR_OR_PANORAMIC (6): H won without cameras;
- DEGENERATE (1): no model kept ``min_inliers`` matches.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional, Tuple

import numpy as np

from ._epipolar import ffi, lib

CONFIG_DEGENERATE = 1
CONFIG_CALIBRATED = 2
CONFIG_UNCALIBRATED = 3
CONFIG_PLANAR = 4
CONFIG_PLANAR_OR_PANORAMIC = 6
CONFIG_PANORAMIC = 5
#: samples of 4 for H at most: COLMAP's max_num_trials (as colmap-verify)
H_MAX_TRIALS = 10000
#: tan(1 deg): COLMAP's min_tri_angle, below it a planar pair is a rotation
PANORAMIC_PARALLAX = math.tan(math.radians(1.0))
#: pinhole-type COLMAP camera models: id -> (parameter count, one focal length)
PINHOLE_MODELS = {0: (3, True), 1: (4, False), 2: (4, True), 3: (5, True), 4: (8, False)}


def parse_camera(model: int, params: bytes, prior_focal_length: int, what: str) -> Optional[np.ndarray]:
    """K of a calibrated camera row, None for an uncalibrated one; raises
    ValueError (the message) for a calibrated row that is malformed."""
    if prior_focal_length == 0 or model not in PINHOLE_MODELS:
        return None
    nparams, one = PINHOLE_MODELS[model]
    if len(params) != 8 * nparams:
        raise ValueError("%s: params blob has %d bytes, camera model %d needs %d float64" %
                         (what, len(params), model, nparams))
    v = np.frombuffer(params, dtype="<f8")
    nf = 1 if one else 2
    for i in range(nf + 2):
        if not math.isfinite(v[i]) or (i < nf and not v[i] > 0):
            raise ValueError("%s: params[%d] = %g: %s" % (what, i, v[i], "a focal length must be positive and finite"
                                                          if i < nf else "the principal point must be finite"))
    return np.array([[v[0], 0.0, v[nf]], [0.0, v[nf - 1], v[nf + 1]], [0.0, 0.0, 1.0]])


def _inv(K: np.ndarray) -> np.ndarray:
    """The inverse of an upper-triangular camera matrix, entry by entry as colmap-verify computes it."""
    Ki = np.zeros((3, 3))
    Ki[0, 0] = 1.0 / K[0, 0]
    Ki[0, 1] = -K[0, 1] / (K[0, 0] * K[1, 1])
    Ki[0, 2] = (K[0, 1] * K[1, 2] - K[0, 2] * K[1, 1]) / (K[0, 0] * K[1, 1])
    Ki[1, 1] = 1.0 / K[1, 1]
    Ki[1, 2] = -K[1, 2] / K[1, 1]
    Ki[2, 2] = 1.0
    return Ki


def _mul(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    C = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            C[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]
    return C


def f_from_e(E: np.ndarray, K1: np.ndarray, K2: np.ndarray) -> np.ndarray:
    F = _mul(np.ascontiguousarray(_inv(K2).T), _mul(E, _inv(K1)))
    s = 0.0
    for v in F.ravel():
        s += v * v
    return F / math.sqrt(s)


@dataclass
class PairGeometry:
    config: int = CONFIG_DEGENERATE
    mask: Optional[np.ndarray] = None
    F: Optional[np.ndarray] = None
    E: Optional[np.ndarray] = None
    H: Optional[np.ndarray] = None


class PairVerifier:
    """One epi_emat and one epi_hmat with colmap-verify's settings."""

    def __init__(self, threshold: float) -> None:
        self._e = ffi.gc(lib.epi_emat_create(), lib.epi_emat_free)
        self._h = ffi.gc(lib.epi_hmat_create(), lib.epi_hmat_free)
        if self._e == ffi.NULL or self._h == ffi.NULL:
            raise MemoryError("cannot create the estimators: out of memory")
        for st in (lib.epi_emat_set_param(self._e, lib.EPI_EMAT_ROBUST, lib.EPI_EMAT_ROBUST_LO_RANSAC),
                   lib.epi_emat_set_param(self._e, lib.EPI_EMAT_ROBUST_THRESHOLD, threshold),
                   lib.epi_hmat_set_param(self._h, lib.EPI_HMAT_ROBUST, lib.EPI_HMAT_ROBUST_LO_RANSAC),
                   lib.epi_hmat_set_param(self._h, lib.EPI_HMAT_ROBUST_THRESHOLD, threshold),
                   lib.epi_hmat_set_param(self._h, lib.EPI_HMAT_ROBUST_MAX_TRIALS, H_MAX_TRIALS)):
            if st < 0:
                raise ValueError("robust_threshold = %r: %s" % (threshold, ffi.string(
                    lib.epi_hmat_last_message(self._h) if st else lib.epi_emat_last_message(self._e)).decode()))
        self._d = ffi.new("double *")

    def _essential(self, x1: np.ndarray, x2: np.ndarray, K1: np.ndarray, K2: np.ndarray, seed: float,
                   min_inliers: int) -> Optional[Tuple[np.ndarray, np.ndarray, float]]:
        n = x1.shape[0]
        E = np.empty((3, 3))
        mask = np.empty(n, dtype=np.uint8)
        if lib.epi_emat_set_param(self._e, lib.EPI_EMAT_SEED, seed) < 0 or \
                lib.epi_emat_estimate(self._e, ffi.from_buffer("double[]", x1), ffi.from_buffer("double[]", x2), n,
                                      ffi.from_buffer("double[]", K1), ffi.from_buffer("double[]", K2),
                                      ffi.from_buffer("double[]", E, require_writable=True)) < 0:
            return None
        if lib.epi_emat_get_info(self._e, lib.EPI_EMAT_INFO_INLIERS, self._d) < 0 or self._d[0] < min_inliers:
            return None
        if lib.epi_emat_get_info(self._e, lib.EPI_EMAT_INFO_SIGMA, self._d) < 0:
            return None
        sigma = self._d[0]
        if lib.epi_emat_inliers(self._e, ffi.from_buffer("unsigned char[]", mask, require_writable=True), n) < 0:
            return None
        return E, mask.astype(bool), sigma

    def _homography(self, x1: np.ndarray, x2: np.ndarray, seed: float,
                    min_inliers: int) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        n = x1.shape[0]
        H = np.empty((3, 3))
        mask = np.empty(n, dtype=np.uint8)
        if n < min_inliers or lib.epi_hmat_set_param(self._h, lib.EPI_HMAT_SEED, seed) < 0 or \
                lib.epi_hmat_estimate(self._h, ffi.from_buffer("double[]", x1), ffi.from_buffer("double[]", x2), n,
                                      ffi.from_buffer("double[]", H, require_writable=True)) < 0 or \
                lib.epi_hmat_get_info(self._h, lib.EPI_HMAT_INFO_INLIERS, self._d) < 0 or \
                self._d[0] < min_inliers:
            return None
        if lib.epi_hmat_inliers(self._h, ffi.from_buffer("unsigned char[]", mask, require_writable=True), n) < 0:
            return None
        return H, mask.astype(bool)

    def verify(self, x1: np.ndarray, x2: np.ndarray, K1: Optional[np.ndarray], K2: Optional[np.ndarray],
               fresult: Any, seed: float, min_inliers: int) -> PairGeometry:
        """``fresult``: the batch's result for the pair (an exception when it failed)."""
        x1 = np.ascontiguousarray(x1, dtype=np.float64)
        x2 = np.ascontiguousarray(x2, dtype=np.float64)
        calibrated = K1 is not None and K2 is not None
        g = PairGeometry()
        dof, sigma = 0, 0.0
        if calibrated:
            e = self._essential(x1, x2, K1, K2, seed, min_inliers)
            if e is not None:
                g.E, g.mask, sigma = e
                g.F = f_from_e(g.E, K1, K2)
                g.config, dof = CONFIG_CALIBRATED, 5
        if dof == 0 and not isinstance(fresult, Exception):
            m = int(np.count_nonzero(fresult.inlier_mask))
            if m >= min_inliers:
                g.F, g.mask = np.array(fresult.F, dtype=np.float64), np.asarray(fresult.inlier_mask, dtype=bool)
                g.config, dof = CONFIG_UNCALIBRATED, 7
                sigma = math.sqrt(fresult.residual / float(m - 7)) if m > 7 else 0.0
        h = self._homography(x1, x2, seed, min_inliers)
        if h is None:
            return g
        g.H = h[0]
        if dof != 0:
            if not (math.isfinite(sigma) and sigma > 0.0):
                return g
            # GRIC on the inliers of either model (colmap-verify's select_model says why)
            either = g.mask | h[1]
            a = np.ascontiguousarray(x1[either])
            b = np.ascontiguousarray(x2[either])
            model = ffi.new("int *")
            Fc = np.ascontiguousarray(g.F)
            if lib.epi_model_select(ffi.from_buffer("double[]", a), ffi.from_buffer("double[]", b), a.shape[0],
                                    ffi.from_buffer("double[]", Fc), dof, ffi.from_buffer("double[]", g.H), sigma,
                                    model, ffi.NULL) < 0 or model[0] != lib.EPI_RECON_MODEL_HOMOGRAPHY:
                return g
        g.mask = h[1]
        g.config = self._h_config(g.H, g.mask, x1, x2, K1, K2) if calibrated else CONFIG_PLANAR_OR_PANORAMIC
        return g

    @staticmethod
    def _h_config(H: np.ndarray, mask: np.ndarray, x1: np.ndarray, x2: np.ndarray, K1: np.ndarray,
                  K2: np.ndarray) -> int:
        a = np.ascontiguousarray(x1[mask])
        b = np.ascontiguousarray(x2[mask])
        R = np.empty(18)
        t = np.empty(6)
        nrm = np.empty(6)
        count = ffi.new("int *")
        st = lib.epi_hmat_decompose(ffi.from_buffer("double[]", H), ffi.from_buffer("double[]", K1),
                                    ffi.from_buffer("double[]", K2), ffi.from_buffer("double[]", a),
                                    ffi.from_buffer("double[]", b), a.shape[0],
                                    ffi.from_buffer("double[]", R, require_writable=True),
                                    ffi.from_buffer("double[]", t, require_writable=True),
                                    ffi.from_buffer("double[]", nrm, require_writable=True), count)
        if st < 0 or count[0] < 1:
            return CONFIG_PANORAMIC
        return CONFIG_PANORAMIC if math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) < PANORAMIC_PARALLAX \
            else CONFIG_PLANAR
