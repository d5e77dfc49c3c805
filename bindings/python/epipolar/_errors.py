# SPDX-License-Identifier: BSD-3-Clause
"""One exception hierarchy for every failure status of the C library, one
warning class per warning status.

Status codes come from ``enum epi_status_code`` in epipolar.h: 0 success,
> 0 success with a warning (the result is written, so Python returns it and
emits an :class:`EpipolarWarning`), < 0 failure (nothing is written, so
Python raises an :class:`EpipolarError` and returns nothing).
"""
from __future__ import annotations

import warnings
from typing import Dict, Optional, Type

from ._epipolar import ffi, lib

__all__ = [
    "EpipolarError",
    "InvalidArgumentError",
    "OutOfMemoryError",
    "NonFiniteError",
    "SizeOverflowError",
    "NumericalError",
    "NoResultError",
    "AliasingError",
    "TooFewPointsError",
    "DegenerateConfigurationError",
    "ReconstructionError",
    "NoPrincipalPointError",
    "FocalLengthError",
    "FixatingConfigurationError",
    "SymmetricConfigurationError",
    "PureRotationError",
    "PlanarSceneError",
    "PureTranslationError",
    "AdvancingCameraError",
    "InvalidCameraError",
    "EpipolarWarning",
    "NotConvergedWarning",
    "HomographyWarning",
    "FocalUncertainWarning",
    "PointsBehindWarning",
    "PlanarSceneWarning",
    "PureRotationWarning",
    "UnrefinedWarning",
    "FocalAmbiguousWarning",
    "FocalModelRejectedWarning",
    "status_message",
]


def status_message(status: int) -> str:
    """The library's fixed English sentence for a status code."""
    text: str = ffi.string(lib.epi_status_message(int(status))).decode("utf-8", "replace")
    return text


class EpipolarError(Exception):
    """A call into libepipolar failed (status < 0); nothing was written.

    Attributes:
        status: the C status code (``EPI_E_*``, negative).
        message: the library's explanation (the handle's last message when
            there is one, else :func:`status_message`).
    """

    status: int
    message: str

    def __init__(self, message: str, status: Optional[int] = None) -> None:
        super().__init__(message)
        self.message = message
        self.status = status if status is not None else _STATUS_OF.get(type(self), 0)


class InvalidArgumentError(EpipolarError, ValueError):
    """EPI_E_INVALID_ARG: an option is unknown or outside its bounds."""


class OutOfMemoryError(EpipolarError, MemoryError):
    """EPI_E_NO_MEMORY: an allocation inside the library failed."""


class NonFiniteError(EpipolarError, ValueError):
    """EPI_E_NONFINITE: an input holds NaN or infinity."""


class SizeOverflowError(EpipolarError, OverflowError):
    """EPI_E_OVERFLOW: the number of points overflows the array sizes."""


class NumericalError(EpipolarError, ArithmeticError):
    """EPI_E_NUMERICAL: a decomposition failed or an intermediate became non-finite."""


class NoResultError(EpipolarError):
    """EPI_E_NO_RESULT: a result was read before a successful computation."""


class AliasingError(EpipolarError, ValueError):
    """EPI_E_ALIASING: an output array overlaps an input array."""


class TooFewPointsError(EpipolarError, ValueError):
    """EPI_E_TOO_FEW_POINTS: fewer than 8 correspondences."""


class DegenerateConfigurationError(EpipolarError):
    """EPI_E_DEGENERATE: the correspondences do not determine F (identical or
    collinear points, an exact homography, ...)."""


class ReconstructionError(EpipolarError):
    """Base of the reconstruction failures (-40 .. -59, chapter section 4.6)."""


class NoPrincipalPointError(ReconstructionError, ValueError):
    """EPI_E_NO_PRINCIPAL_POINT: the principal points were not given."""


class FocalLengthError(ReconstructionError):
    """EPI_E_FOCAL_IMAGINARY: a focal length cannot be computed (the square
    root's argument of eq. 4.30 is not positive, or xi, eta <= -1)."""


class FixatingConfigurationError(FocalLengthError):
    """EPI_E_FIXATING: fixating configuration; f and f' cannot be separated."""


class SymmetricConfigurationError(FocalLengthError):
    """EPI_E_SYMMETRIC: symmetric configuration; no focal length can be computed."""


class PureRotationError(ReconstructionError):
    """EPI_E_PURE_ROTATION: pure rotation or a scene too far away (no parallax)."""


class PlanarSceneError(ReconstructionError):
    """EPI_E_PLANAR_SCENE: a homography explains the data; F is not unique."""


class PureTranslationError(ReconstructionError):
    """EPI_E_PURE_TRANSLATION: pure translation with parallel optical axes."""


class AdvancingCameraError(ReconstructionError):
    """EPI_E_ADVANCING_CAMERA: the camera advances along its optical axis."""


class InvalidCameraError(ReconstructionError, ValueError):
    """EPI_E_INVALID_CAMERA: a camera matrix is not finite, singular, has a
    last row other than (0, 0, 1), or a focal length that is not positive."""


class EpipolarWarning(UserWarning):
    """A call succeeded with a warning (status > 0); the result was returned.

    Attributes:
        status: the C status code (``EPI_W_*``, positive).
        message: the library's explanation.
    """

    status: int
    message: str

    def __init__(self, message: str, status: Optional[int] = None) -> None:
        super().__init__(message)
        self.message = message
        self.status = status if status is not None else _STATUS_OF.get(type(self), 0)


class NotConvergedWarning(EpipolarWarning):
    """EPI_W_NOT_CONVERGED: an iteration reached its limit; the last iterate is returned."""


class HomographyWarning(EpipolarWarning):
    """EPI_W_HOMOGRAPHY: a homography explains the data about as well as F
    (planar scene or pure rotation): F is not well determined."""


class FocalUncertainWarning(EpipolarWarning):
    """EPI_W_FOCAL_UNCERTAIN: a focal length has a large relative standard deviation."""


class PointsBehindWarning(EpipolarWarning):
    """EPI_W_POINTS_BEHIND: some reconstructed points lie behind a camera."""


class PlanarSceneWarning(EpipolarWarning):
    """EPI_W_PLANAR_SCENE: planar scene; motion and structure come from the homography."""


class PureRotationWarning(EpipolarWarning):
    """EPI_W_PURE_ROTATION: pure rotation; the rotation comes from the homography, no structure."""


class UnrefinedWarning(EpipolarWarning):
    """EPI_W_UNREFINED: the refit on the inliers could not be trusted; the best
    consistent hypothesis of the robust search is returned."""


class FocalAmbiguousWarning(EpipolarWarning):
    """EPI_W_FOCAL_AMBIGUOUS: focal_method="auto" kept f1 = f2 but the data do
    not confirm it: the free focal lengths fit about as well and disagree
    beyond their standard deviations (widened by the part of the disagreement
    the noise does not explain), or they are not measured at all."""


class FocalModelRejectedWarning(EpipolarWarning):
    """EPI_W_FOCAL_MODEL_REJECTED: f1 = f2 was imposed (focal_method "equalised"
    or "fixed") but the free focal lengths fit the data better; the standard
    deviations are widened and the f1 = f2 focal length is unreliable."""


# C name -> class. Looked up by name so that the table needs no numbers;
# tests/test_cdef.py checks that every EPI_E_* / EPI_W_* of the header has
# its own class here (a new status in the header fails that test).
_BY_NAME: Dict[str, type] = {
    "EPI_E_INVALID_ARG": InvalidArgumentError,
    "EPI_E_NO_MEMORY": OutOfMemoryError,
    "EPI_E_NONFINITE": NonFiniteError,
    "EPI_E_OVERFLOW": SizeOverflowError,
    "EPI_E_NUMERICAL": NumericalError,
    "EPI_E_NO_RESULT": NoResultError,
    "EPI_E_ALIASING": AliasingError,
    "EPI_E_TOO_FEW_POINTS": TooFewPointsError,
    "EPI_E_DEGENERATE": DegenerateConfigurationError,
    "EPI_E_NO_PRINCIPAL_POINT": NoPrincipalPointError,
    "EPI_E_FOCAL_IMAGINARY": FocalLengthError,
    "EPI_E_FIXATING": FixatingConfigurationError,
    "EPI_E_SYMMETRIC": SymmetricConfigurationError,
    "EPI_E_PURE_ROTATION": PureRotationError,
    "EPI_E_PLANAR_SCENE": PlanarSceneError,
    "EPI_E_PURE_TRANSLATION": PureTranslationError,
    "EPI_E_ADVANCING_CAMERA": AdvancingCameraError,
    "EPI_E_INVALID_CAMERA": InvalidCameraError,
    "EPI_W_NOT_CONVERGED": NotConvergedWarning,
    "EPI_W_HOMOGRAPHY": HomographyWarning,
    "EPI_W_FOCAL_UNCERTAIN": FocalUncertainWarning,
    "EPI_W_POINTS_BEHIND": PointsBehindWarning,
    "EPI_W_PLANAR_SCENE": PlanarSceneWarning,
    "EPI_W_PURE_ROTATION": PureRotationWarning,
    "EPI_W_UNREFINED": UnrefinedWarning,
    "EPI_W_FOCAL_AMBIGUOUS": FocalAmbiguousWarning,
    "EPI_W_FOCAL_MODEL_REJECTED": FocalModelRejectedWarning,
}

STATUS_NAMES: Dict[int, str] = {  # the library's names (epi_status_name) of the header's codes
    value: ffi.string(lib.epi_status_name(value)).decode("ascii")
    for value in ffi.typeof("enum epi_status_code").relements.values()
}
_BY_STATUS: Dict[int, type] = {
    getattr(lib, name): cls for name, cls in _BY_NAME.items() if hasattr(lib, name)
}
_STATUS_OF: Dict[type, int] = {cls: status for status, cls in _BY_STATUS.items()}


def error_class(status: int) -> Type[EpipolarError]:
    """The exception class raised for a failure status."""
    cls = _BY_STATUS.get(status, EpipolarError)
    return cls if issubclass(cls, EpipolarError) else EpipolarError


def warning_class(status: int) -> Type[EpipolarWarning]:
    """The warning class emitted for a warning status."""
    cls = _BY_STATUS.get(status, EpipolarWarning)
    return cls if issubclass(cls, EpipolarWarning) else EpipolarWarning


def _text(message: object, status: int) -> str:
    """A cdata ``const char *`` message (or a str), falling back to the
    status sentence when the handle gave none."""
    if isinstance(message, str):
        text = message
    elif message is None or message == ffi.NULL:
        text = ""
    else:
        text = ffi.string(message).decode("utf-8", "replace")
    return text or status_message(status)


def raise_error(status: int, message: object = None, context: str = "") -> None:
    """Raise the exception for failure ``status`` (< 0)."""
    text = _text(message, status)
    if context:
        text = "%s: %s" % (context, text)
    raise error_class(status)(text, status)


def warn_status(status: int, message: object, stacklevel: int) -> None:
    """Emit the warning for ``status`` (> 0); ``stacklevel`` counts from the caller."""
    cls = warning_class(status)
    warnings.warn(cls(_text(message, status), status), stacklevel=stacklevel + 1)
