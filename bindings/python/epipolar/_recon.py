# SPDX-License-Identifier: BSD-3-Clause
"""Two-view reconstruction (the epi_recon handle); its building blocks are in
_geometry.

Conventions (those of the C library, and OpenCV's):

- pixels: x right, y down; points are (N, 2) arrays, ``x1[i] <-> x2[i]``;
- cameras are ideal pinholes: square pixels, no skew, principal point
  ``(cx, cy)`` in px (required), focal lengths f1, f2 in px, i.e.
  ``K_i = [[f_i, 0, cx_i], [0, f_i, cy_i], [0, 0, 1]]``;
- camera frame: x right, y down, z forward; the pose maps camera-1 to
  camera-2 coordinates, ``X2 = R @ X1 + t`` (R a rotation), with
  ``|t| = 1`` unless a scale is chosen;
- F: ``x2_h^T F x1_h = 0``, unit norm; E = [t]x R and
  ``F ~ K2^-T E K1^-1``;
- reprojection errors are in px^2.

A principal point argument is a pair ``(cx, cy)`` used for both images, or
a (2, 2) array-like ``[(cx1, cy1), (cx2, cy2)]``; focal lengths are one
number (both cameras) or a pair ``(f1, f2)``.
"""
from __future__ import annotations

import threading
import warnings as _warnings
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

from . import _arrays, _cameras
from ._epipolar import ffi, lib
from ._errors import STATUS_NAMES, raise_error, status_message, warn_status, warning_class
from ._options import ParamSpace, enum_names, focal_prior_options

__all__ = [
    "Reconstruction",
    "Reconstructor",
    "reconstruct",
    "FOCAL_METHODS",
]

RECON = ParamSpace("recon")
#: focal-length methods: lower-case C names of enum epi_focal_method
FOCAL_METHODS: Dict[str, int] = RECON.choices["focal_method"]
_FOCAL_NAMES: Dict[int, str] = RECON.rchoices["focal_method"]
RECON_INFO: Dict[str, int] = enum_names("epi_recon_info", "EPI_RECON_INFO_")
_NO_RESULT = lib.EPI_E_NO_RESULT


def _info_converter(name: str) -> Optional[Callable[[float], Any]]:
    if name in ("n", "n_in_front", "fmat_status", "warnings", "inliers", "trials", "h_inliers", "epipolar_inliers"):
        return int
    if name == "model_selected":  # GRIC's choice with robust model selection, else None
        return lambda v: None if v < 0 else _MODEL_NAMES.get(int(v), int(v))
    if name == "focal_method_used":
        return lambda v: _FOCAL_NAMES.get(int(v), int(v))
    if name == "model":  # "fundamental", "essential", "homography", "rotation"
        return lambda v: _MODEL_NAMES.get(int(v), int(v))
    return None


_MODEL_NAMES: Dict[int, str] = {v: k for k, v in enum_names("enum epi_recon_model", "EPI_RECON_MODEL_").items()}


_INFO_PLAN = tuple((name, key, _info_converter(name)) for name, key in sorted(RECON_INFO.items(), key=lambda kv: kv[1]))


def _warning_bits(mask: int) -> List[int]:
    """Warning statuses w with bit (w - 1) set in EPI_RECON_INFO_WARNINGS."""
    return [w for w in sorted(STATUS_NAMES) if w > 0 and mask & (1 << (w - 1))]


class Reconstruction:
    """The result of a two-view reconstruction.

    Attributes:
        F: (3, 3) fundamental matrix of the F step, ``x2_h^T F x1_h = 0``, unit
            norm. The reconstructed cameras have their own F,
            ``fundamental_from_pose(R, t, (f1, f2), principal_points)``, which
            the corrected points satisfy exactly (it differs from this one
            when the focal-length model, e.g. f1 = f2, constrains F further).
        f1, f2: focal lengths, px; f1_sd, f2_sd: their standard deviations
            (first order from the covariance of F; 0 for known focal lengths).
        focal_method: the focal-length method used (for "auto" the winner).
        R: (3, 3) rotation, t: (3,) translation, ``X2 = R @ X1 + t``;
            ``|t|`` = :attr:`scale` (1 unless a scale was chosen).
        K1, K2: (3, 3) camera matrices: those given (``K1=``, ``K2=``), else
            from f1, f2 and the principal points.
        points3d: (N, 3) points in camera-1 (or the chosen world) coordinates.
        x1_corrected, x2_corrected: (N, 2) optimally corrected image points,
            px, whose lines of sight meet exactly.
        errors: (N,) reprojection error of each point, eq. (4.51), px^2.
        in_front: (N,) bool, the point lies in front of both cameras.
        inlier_mask: (N,) bool, the reconstruction used the correspondence
            (all True unless ``robust`` is set); an outlier's row of
            points3d, x1_corrected, x2_corrected and errors is NaN and its
            in_front False.
        reprojection_error: total E of eq. (4.52), px^2.
        n, n_in_front: number of points, and of points in front of both cameras.
        sigma: noise estimate of the F step, px; fmat_residual: its Sampson
            residual, px^2; fmat_status: the status of the F step.
        warnings: the warning statuses raised (from EPI_RECON_INFO_WARNINGS).
        status, message: the status returned (0, or the most serious
            warning) and the library's message.

    Every key of ``enum epi_recon_info`` is an attribute (C name without
    ``EPI_RECON_INFO_``, lower case); :attr:`info` holds them as a dict.
    """

    F: NDArray[np.float64]
    R: NDArray[np.float64]
    t: NDArray[np.float64]
    points3d: NDArray[np.float64]
    x1_corrected: NDArray[np.float64]
    x2_corrected: NDArray[np.float64]
    errors: NDArray[np.float64]
    in_front: NDArray[np.bool_]
    inlier_mask: NDArray[np.bool_]

    f1: float
    f2: float
    f1_sd: float
    f2_sd: float
    focal_method: str
    reprojection_error: float
    n: int
    n_in_front: int
    scale: float
    sigma: float
    fmat_status: int
    status: int
    message: str
    focal_method_used: str
    homography_residual: float
    fmat_residual: float
    warnings: List[int]
    model: str
    plane_nx: float
    plane_ny: float
    plane_nz: float
    inliers: int
    trials: int
    robust_threshold: float
    gric_epipolar: float
    gric_homography: float
    model_selected: Optional[str]
    h_inliers: int
    epipolar_inliers: int
    focal_criterion_free: float
    focal_criterion_equal: float
    focal_lr: float
    focal_f1_free: float
    focal_f2_free: float
    focal_f_equal: float
    focal_f1_sd_noise: float
    focal_f2_sd_noise: float
    focal_cov12: float
    focal_ml: float
    info: Dict[str, Any]
    principal_points: Tuple[NDArray[np.float64], NDArray[np.float64]]

    def __init__(self, arrays: Dict[str, np.ndarray], info: Dict[str, Any], status: int, message: str,
                 principal_points: Tuple[np.ndarray, np.ndarray],
                 cameras: Optional[Tuple[np.ndarray, np.ndarray]] = None) -> None:
        self.__dict__.update(info)
        self.__dict__.update(arrays)
        self.info = info
        self.focal_method = str(info.get("focal_method_used"))
        self.warnings = _warning_bits(int(info.get("warnings") or 0))
        self.status = status
        self.message = message
        self.principal_points = principal_points
        self._cameras = cameras

    @property
    def plane_normal(self) -> Optional[NDArray[np.float64]]:
        """Unit normal (3,) of the plane n . X1 = d in camera 1 when
        ``model == "homography"`` (a planar scene answered through its
        homography), else None."""
        if self.info.get("model") != "homography":
            return None
        return np.array([self.info["plane_nx"], self.info["plane_ny"], self.info["plane_nz"]])
    @property
    def K1(self) -> NDArray[np.float64]:
        if self._cameras is not None:
            return self._cameras[0].copy()
        pp = self.principal_points[0]
        return np.array([[self.f1, 0.0, pp[0]], [0.0, self.f1, pp[1]], [0.0, 0.0, 1.0]])

    @property
    def K2(self) -> NDArray[np.float64]:
        if self._cameras is not None:
            return self._cameras[1].copy()
        pp = self.principal_points[1]
        return np.array([[self.f2, 0.0, pp[0]], [0.0, self.f2, pp[1]], [0.0, 0.0, 1.0]])

    def __repr__(self) -> str:
        return "Reconstruction(n=%s, focal_method=%r, f1=%.6g, f2=%.6g, reprojection_error=%.6g, n_in_front=%s)" % (
            self.info.get("n"), self.focal_method, self.info.get("f1", float("nan")),
            self.info.get("f2", float("nan")), self.info.get("reprojection_error", float("nan")),
            self.info.get("n_in_front"))


class Reconstructor:
    """A reusable reconstruction pipeline (one C ``epi_recon`` handle):
    F (default Gold Standard), focal lengths, motion, optimal
    triangulation, 3-D points, cheirality, scale.

    Args:
        principal_point: (cx, cy) for both images, or [(cx1, cy1), (cx2, cy2)], px.
        focal_lengths: None (estimate them), or f / (f1, f2) in px, which
            selects ``focal_method="known"``.
        focal_method: "auto" (free against f1 = f2 by geometric MDL on the
            reprojection error), "free" (f1 != f2), "equalised", "fixed", "known".
        image_size: (width, height) in px instead of principal_point: the
            principal points are put at ((width - 1) / 2, (height - 1) / 2).
        K1, K2: optional (3, 3) camera matrices ``[[fx, s, cx], [0, fy, cy],
            [0, 0, 1]]`` of image 1 and image 2 (OpenCV's cameraMatrix, px):
            the calibrated case with real cameras (non-square pixels,
            skew); they override focal_lengths, focal_method and
            principal_point (see epipolar._cameras).
        world_frame: optional (Rc, tc): points3d are returned as
            ``Rc @ X1 + tc`` (eq. 4.60); R, t stay the relative pose.
        **options: the other C parameters in lower case: ``fmat_method``
            (an F method name), ``max_iter``, ``tol``, ``scale`` ("unit",
            "baseline", "distance"), ``baseline``, ``point_i``, ``point_j``,
            ``distance``, ``focal_sd_warn``, ``homography_test`` (bool),
            ``degeneracy_z``, ``degeneracy_tol``, ``refine_pose`` (bool:
            with fixed focal lengths, refine the closed-form pose to the
            minimum of the reprojection error (4.52)), ``focal_criterion``
            ("mdl", "aic"), ``focal_ml`` (bool: joint ML of f with the pose),
            ``focal_ambiguity_z``; the focal prior ``focal_prior=(f, sd)``
            for both cameras or ``((f1, sd1), (f2, sd2))`` (None for a camera
            without one; None: no prior), or its parameters
            ``focal_prior_f1``, ``focal_prior_sd1``, ``focal_prior_f2``,
            ``focal_prior_sd2`` (px; a Gaussian prior per camera, e.g. from
            EXIF, for a MAP estimate; sd 0 with f > 0: that focal length is
            known, the other estimated);
            ``robust_focal`` ("auto": the shared-focal search of (f, R, t)
            when focal_method assumes f1 = f2, else the 7-point F search;
            "fundamental", "shared": that search whatever the method).

    Threads: as for FundamentalEstimator, the GIL is released during C
    calls; one Reconstructor per thread runs in parallel.
    """

    def __init__(self, principal_point: Any = None, focal_lengths: Any = None, focal_method: Optional[str] = None,
                 *, image_size: Any = None, world_frame: Any = None, K1: Any = None, K2: Any = None,
                 **options: Any) -> None:
        handle = lib.epi_recon_create()
        if handle == ffi.NULL:
            raise MemoryError("out of memory: cannot create the reconstructor")
        self._h = ffi.gc(handle, lib.epi_recon_free)
        self._lock = threading.Lock()
        self._pp: Optional[Tuple[np.ndarray, np.ndarray]] = None
        self._cameras: Optional[Tuple[np.ndarray, np.ndarray]] = None
        self.set(principal_point=principal_point, focal_lengths=focal_lengths, focal_method=focal_method,
                 image_size=image_size, world_frame=world_frame, K1=K1, K2=K2, **options)

    def set(self, principal_point: Any = None, focal_lengths: Any = None, focal_method: Optional[str] = None,
            *, image_size: Any = None, world_frame: Any = None, K1: Any = None, K2: Any = None,
            **options: Any) -> "Reconstructor":
        """Change the settings (arguments as for the constructor; None keeps
        the current value; :meth:`set_cameras` (None, None) unsets the
        cameras). Returns self."""
        if "threshold" in options:  # the robust search's inlier threshold, px
            if "robust_threshold" in options:
                raise ValueError("give threshold or robust_threshold, not both")
            options["robust_threshold"] = options.pop("threshold")
        if "focal_prior" in options:  # the four focal_prior_* parameters at once
            options.update(focal_prior_options(options.pop("focal_prior")))
        cameras = _cameras.camera_pair(K1, K2)
        if cameras is not None and focal_lengths is not None:
            raise ValueError("give the camera matrices K1, K2 or focal_lengths, not both")
        if principal_point is not None and image_size is not None:
            raise ValueError("give principal_point or image_size, not both")
        if focal_lengths is not None:
            if focal_method not in (None, "auto", "known"):
                raise ValueError("focal_lengths are given, so focal_method must be 'known', got %r" % (focal_method,))
            f = _cameras.focal_pair(focal_lengths)
            options.update(focal_method="known", f1=f[0], f2=f[1])
        elif focal_method is not None:
            options["focal_method"] = focal_method
        encoded = [(name, RECON.encode(name, value)) for name, value in options.items()]
        pp = _cameras.principal_points(principal_point) if principal_point is not None else None
        size = _arrays.vector(image_size, "image_size", 2) if image_size is not None else None
        frame = None
        if world_frame is not None:
            try:
                Rc, tc = world_frame
            except (TypeError, ValueError):
                raise ValueError("world_frame must be a pair (Rc, tc)") from None
            frame = (_arrays.matrix3(Rc, "world_frame rotation"), _arrays.vector(tc, "world_frame translation", 3))
        with self._lock:
            h = self._h
            for name, (key, number) in encoded:
                st = lib.epi_recon_set_param(h, key, number)
                if st < 0:
                    raise_error(st, lib.epi_recon_last_message(h), "option %r" % name)
            if pp is not None:
                st = lib.epi_recon_set_principal_points(h, _arrays.c_in(pp[0]), _arrays.c_in(pp[1]))
                if st < 0:
                    raise_error(st, lib.epi_recon_last_message(h), "principal_point")
            if size is not None:
                st = lib.epi_recon_set_image_size(h, float(size[0]), float(size[1]))
                if st < 0:
                    raise_error(st, lib.epi_recon_last_message(h), "image_size")
            if frame is not None:
                st = lib.epi_recon_set_world_frame(h, _arrays.c_in(frame[0]), _arrays.c_in(frame[1]))
                if st < 0:
                    raise_error(st, lib.epi_recon_last_message(h), "world_frame")
            if pp is not None or size is not None:
                self._pp = self._read_principal_points()
            if cameras is not None:
                _cameras.set_cameras(h, cameras)
                self._cameras = (cameras[0].copy(), cameras[1].copy())
        return self

    def set_cameras(self, K1: Any, K2: Any) -> "Reconstructor":
        """Set the camera matrices (as ``K1=``, ``K2=``), or with
        ``(None, None)`` unset them: the focal method, focal lengths and
        principal points apply again. Returns self."""
        cameras = _cameras.camera_pair(K1, K2)
        with self._lock:
            _cameras.set_cameras(self._h, cameras)
            self._cameras = None if cameras is None else (cameras[0].copy(), cameras[1].copy())
        return self

    @property
    def cameras(self) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        """The camera matrices (K1, K2) set, or None."""
        return None if self._cameras is None else (self._cameras[0].copy(), self._cameras[1].copy())

    def _read_principal_points(self) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        pp1, pp2 = np.empty(2), np.empty(2)
        st = lib.epi_recon_get_principal_points(self._h, _arrays.c_out(pp1), _arrays.c_out(pp2))
        return (pp1, pp2) if st == 0 else None

    def get(self, name: str) -> Any:
        """The current value of option ``name``."""
        key = RECON.key(name)
        d = ffi.new("double *")
        with self._lock:
            st = lib.epi_recon_get_param(self._h, key, d)
        if st < 0:
            raise_error(st, None, "option %r" % name)
        return RECON.decode(name, d[0])

    @property
    def options(self) -> Dict[str, Any]:
        """All numeric options and their current values."""
        return {name: self.get(name) for name in sorted(RECON.keys, key=RECON.keys.__getitem__)}

    @property
    def principal_points(self) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        return None if self._pp is None else (self._pp[0].copy(), self._pp[1].copy())

    @staticmethod
    def bounds(name: str) -> Tuple[float, float]:
        """Inclusive bounds (lo, hi) of the numeric value of option ``name``."""
        key = RECON.key(name)
        lo_hi = ffi.new("double[2]")
        st = lib.epi_recon_param_bounds(key, lo_hi, lo_hi + 1)
        if st < 0:
            raise_error(st, None, "option %r" % name)
        return float(lo_hi[0]), float(lo_hi[1])

    def run(self, x1: Any, x2: Any) -> Reconstruction:
        """Reconstruct from correspondences ``x1[i] <-> x2[i]`` ((N, 2), px, N >= 8).

        Raises ValueError/TypeError for bad input (before C is called), an
        :class:`~epipolar.EpipolarError` subclass when the library fails
        (e.g. :class:`~epipolar.FocalLengthError`,
        :class:`~epipolar.PlanarSceneError`); nothing is returned then.
        Warnings (:class:`~epipolar.FocalUncertainWarning`,
        :class:`~epipolar.PointsBehindWarning`, ...) come with the result.
        """
        return self._run(x1, x2, 2)

    def _run(self, x1: Any, x2: Any, stacklevel: int) -> Reconstruction:
        a, b = _arrays.point_pair(x1, x2)
        n = a.shape[0]
        with self._lock:
            h = self._h
            st = lib.epi_recon_run(h, _arrays.c_in(a), _arrays.c_in(b), n)
            if st < 0:
                raise_error(st, lib.epi_recon_last_message(h))
            message = ffi.string(lib.epi_recon_last_message(h)).decode("utf-8", "replace") if st else ""
            info: Dict[str, Any] = {}
            d = ffi.new("double *")
            for name, key, conv in _INFO_PLAN:
                ist = lib.epi_recon_get_info(h, key, d)
                if ist == 0:
                    info[name] = d[0] if conv is None else conv(d[0])
                elif ist == _NO_RESULT:
                    info[name] = None
                else:
                    raise_error(ist, None, "reading info")
            out: Dict[str, np.ndarray] = {
                "F": np.empty((3, 3)),
                "R": np.empty((3, 3)),
                "t": np.empty(3),
                "points3d": np.empty((n, 3)),
                "x1_corrected": np.empty((n, 2)),
                "x2_corrected": np.empty((n, 2)),
                "errors": np.empty(n),
            }
            in_front = np.empty(n, dtype=np.bool_)  # bytes of 0 or 1, written by C
            inlier_mask = np.empty(n, dtype=np.bool_)
            c = _arrays.c_out
            for what, s in (
                ("reading F", lib.epi_recon_fundamental(h, c(out["F"]))),
                ("reading R and t", lib.epi_recon_pose(h, c(out["R"]), c(out["t"]))),
                ("reading points3d", lib.epi_recon_points(h, c(out["points3d"]), n)),
                ("reading x1_corrected and x2_corrected",
                 lib.epi_recon_corrected_points(h, c(out["x1_corrected"]), c(out["x2_corrected"]), n)),
                ("reading errors", lib.epi_recon_errors(h, c(out["errors"]), n)),
                ("reading in_front",
                 lib.epi_recon_in_front(h, ffi.from_buffer("unsigned char[]", in_front, require_writable=True), n)),
                ("reading inlier_mask",
                 lib.epi_recon_inliers(h, ffi.from_buffer("unsigned char[]", inlier_mask, require_writable=True), n)),
            ):
                if s < 0:
                    raise_error(s, None, what)
            out["in_front"] = in_front
            out["inlier_mask"] = inlier_mask
            cams = self._cameras
            pp: Optional[Tuple[np.ndarray, np.ndarray]]
            if cams is not None:
                pp = (cams[0][:2, 2].copy(), cams[1][:2, 2].copy())
            else:
                pp = self._pp if self._pp is not None else self._read_principal_points()
        if st > 0:
            _emit_warnings(st, message, int(info.get("warnings") or 0), stacklevel + 1)
        assert pp is not None  # a successful run had principal points or cameras
        return Reconstruction(out, info, st, message, (pp[0].copy(), pp[1].copy()),
                              None if cams is None else (cams[0].copy(), cams[1].copy()))


def _emit_warnings(status: int, message: str, mask: int, stacklevel: int) -> None:
    """The returned (most serious) warning with the library's message, then
    any other warning the run raised (EPI_RECON_INFO_WARNINGS)."""
    warn_status(status, message, stacklevel + 1)
    for w in _warning_bits(mask):
        if w != status:
            _warnings.warn(warning_class(w)(status_message(w), w), stacklevel=stacklevel + 1)


def reconstruct(x1: Any, x2: Any, principal_point: Any = None, focal_lengths: Any = None,
                focal_method: str = "auto", *, K1: Any = None, K2: Any = None, **options: Any) -> Reconstruction:
    """Two-view 3-D reconstruction from N >= 8 correspondences.

    Estimates F (Gold Standard unless ``fmat_method`` says otherwise), the
    focal lengths (unless given), the relative pose ``X2 = R @ X1 + t``
    (``|t| = 1`` by default) and the 3-D points by optimal triangulation.
    Arguments and options are those of :class:`Reconstructor`; the result is
    a :class:`Reconstruction`. With known K (``focal_lengths`` given),
    R, t and the points agree with cv2.recoverPose / cv2.triangulatePoints.
    ``K1=``, ``K2=`` give full camera matrices (non-square pixels, skew):
    the calibrated case; principal_point is then not needed.
    ``robust="lo_ransac"`` (or "ransac", "msac") runs a robust search first
    (5-point E with known cameras, else 7-point F; ``threshold=`` px, default
    the search's) and the pipeline on its inliers (``.inlier_mask``); with
    ``focal_method="equalised"`` or ``"fixed"`` (one camera, f1 = f2 unknown)
    the search has the 6-DOF shared-focal model instead of F's 7 DOF
    (``robust_focal``: "auto" by default, "fundamental", "shared");
    ``model_selection`` ("gric" by default, "guarded", "off") may answer
    through a homography instead (``.model``, ``.plane_normal``).
    """
    a, b = _arrays.point_pair(x1, x2)  # before any C call
    cameras = _cameras.camera_pair(K1, K2)
    if focal_lengths is not None and focal_method not in ("auto", "known"):
        raise ValueError("focal_lengths are given, so focal_method must be 'known', got %r" % (focal_method,))
    rec = Reconstructor(principal_point, focal_lengths, None if focal_lengths is not None else focal_method,
                        K1=None if cameras is None else cameras[0], K2=None if cameras is None else cameras[1],
                        **options)
    return rec._run(a, b, 2)
