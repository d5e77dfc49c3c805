# SPDX-License-Identifier: BSD-3-Clause
"""Options and result keys, read from the header's enums through cffi.

Option names are the C parameter names without their prefix, in lower case
(EPI_FMAT_MAX_ITER -> ``max_iter``); enum-valued options take the C enum
names the same way (EPI_FMAT_METHOD_GOLD_STANDARD -> ``"gold_standard"``).
A parameter added to the header is therefore an option here without any
change to this package.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Tuple

from ._arrays import scalar
from ._epipolar import ffi


def enum_names(ctype: str, prefix: str) -> Dict[str, int]:
    """{lower-case name without prefix: value} of a C enum."""
    out = {}
    for name, value in ffi.typeof(ctype).relements.items():
        if name.startswith(prefix):
            out[name[len(prefix):].lower()] = value
    return out


class ParamSpace:
    """The parameters of one handle type (an enum of keys plus the enums of
    the enum-valued parameters)."""

    def __init__(
        self,
        key_enum: str,
        key_prefix: str,
        choices: Mapping[str, Tuple[str, str]],
        flags: Iterable[str] = (),
    ) -> None:
        self.keys: Dict[str, int] = enum_names(key_enum, key_prefix)
        self.choices: Dict[str, Dict[str, int]] = {
            opt: enum_names(ctype, prefix) for opt, (ctype, prefix) in choices.items() if opt in self.keys
        }
        self.rchoices: Dict[str, Dict[int, str]] = {
            opt: {v: k for k, v in names.items()} for opt, names in self.choices.items()
        }
        self.flags = frozenset(f for f in flags if f in self.keys)
        self._cache: Dict[Tuple[str, type, Any], Tuple[int, float]] = {}

    def key(self, name: str) -> int:
        try:
            return self.keys[name]
        except KeyError:
            raise TypeError(
                "unknown option %r; valid options are: %s" % (name, ", ".join(sorted(self.keys)))
            ) from None

    def encode(self, name: str, value: Any) -> Tuple[int, float]:
        """(C key, C value) for option ``name`` = ``value``; type errors are
        raised here, range errors by the library when the value is set."""
        ck = (name, type(value), value)  # the type too: True == 1 but they differ here
        try:  # the common (hashable) values are cached: this is on the per-call path
            return self._cache[ck]
        except (KeyError, TypeError):
            pass
        key = self.key(name)
        names = self.choices.get(name)
        if names is not None and isinstance(value, str):
            try:
                number = float(names[value.lower()])
            except KeyError:
                raise ValueError(
                    "%s must be one of %s, got %r" % (name, ", ".join(repr(n) for n in names), value)
                ) from None
        elif name in self.flags and isinstance(value, bool):
            number = 1.0 if value else 0.0
        else:
            number = scalar(value, name)
        try:
            if len(self._cache) < 256:
                self._cache[ck] = (key, number)
        except TypeError:
            pass
        return key, number

    def decode(self, name: str, number: float) -> Any:
        """The Python value of option ``name`` read back from C."""
        names = self.rchoices.get(name)
        if names is not None and number in names:
            return names[int(number)]
        if name in self.flags:
            return bool(number)
        if float(number).is_integer() and name in _INTEGER_OPTIONS:
            return int(number)
        return number


# options whose value is a count or an index
_INTEGER_OPTIONS = frozenset({"max_iter", "point_i", "point_j", "robust_max_trials", "seed"})

FMAT = ParamSpace(
    "epi_fmat_param",
    "EPI_FMAT_",
    {
        "method": ("enum epi_fmat_method", "EPI_FMAT_METHOD_"),
        "init": ("enum epi_fmat_init", "EPI_FMAT_INIT_"),
        "ml_solver": ("enum epi_fmat_solver", "EPI_FMAT_SOLVER_"),
        "centering": ("enum epi_fmat_centering", "EPI_FMAT_CENTER_"),
        "robust": ("enum epi_fmat_robust", "EPI_FMAT_ROBUST_"),
    },
    flags=("homography_check", "robust_adaptive", "robust_degeneracy_check"),
)

METHODS: Dict[str, int] = FMAT.choices["method"]
METHOD_NAMES: Dict[int, str] = FMAT.rchoices["method"]

# result keys of epi_fmat_get_info, and how each is returned
FMAT_INFO: Dict[str, int] = enum_names("epi_fmat_info", "EPI_FMAT_INFO_")


def _method_of(number: float) -> Any:
    return METHOD_NAMES.get(int(number), int(number))


def info_converter(name: str) -> Optional[Callable[[float], Any]]:
    """How the result key ``name`` is returned (None: as a float)."""
    if name in ("iterations", "n", "inliers", "trials", "degenerate_samples"):
        return int
    if name in ("converged", "homography_preferred"):
        return bool
    if name == "method_used":
        return _method_of
    return None
