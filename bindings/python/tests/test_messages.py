# SPDX-License-Identifier: BSD-3-Clause
"""Messages speak the caller's language: no message of the library (which
the Python, Java and CLI front ends pass on) names a C function, a C
constant, a numeric parameter key or a method number. Every status's
fixed sentence is checked, every string literal of src/ and tools/, and
the messages of the failure paths reachable from Python."""
from __future__ import annotations

import glob
import os
import re
import warnings
from typing import Callable, List

import numpy as np
import pytest

import epipolar
from epipolar import _errors
from epipolar._epipolar import ffi, lib
from scenes import make_scene

C_SPEAK = [
    re.compile(r"\bepi_[a-z0-9_]+\("),         # a C function call
    re.compile(r"\bepi_[a-z0-9]+_[a-z0-9_]+"),  # a C function name
    re.compile(r"\bEPI_[A-Z0-9_]+"),            # a C constant
    re.compile(r"parameter (key )?-?[0-9]"),     # a numeric parameter key
    re.compile(r"method -?[0-9]"),               # a method number
    re.compile(r"\b[0-9]+-dimensional"),         # "a 8-dimensional"
]
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def c_speak(text: str) -> List[str]:
    return [p.pattern for p in C_SPEAK if p.search(text)]


def test_every_status_sentence() -> None:
    assert len(_errors.STATUS_NAMES) >= 20
    for status in _errors.STATUS_NAMES:
        text = _errors.status_message(status)
        assert text and text != "unknown status"
        assert not c_speak(text), (status, text)


def _format_strings(path: str) -> List[str]:
    """The string literals of a C file outside comments and preprocessor lines."""
    with open(path, encoding="utf-8") as f:
        src = f.read()
    src = re.sub(r"/\*.*?\*/", " ", src, flags=re.S)
    src = re.sub(r"//[^\n]*", " ", src)
    src = re.sub(r"^\s*#[^\n]*", " ", src, flags=re.M)
    return re.findall(r'"((?:[^"\\\n]|\\.)*)"', src)


@pytest.mark.parametrize("tree", ["src", "tools"])
def test_message_table_of_the_sources(tree: str) -> None:
    files = glob.glob(os.path.join(ROOT, tree, "**", "*.c"), recursive=True)
    if not files:
        pytest.skip("the C sources are not next to the package")
    bad = []
    for path in files:
        for s in _format_strings(path):
            # file names and format specifiers only: not messages
            if re.fullmatch(r"[\w./%-]*\.(h|c|def|inc)", s):
                continue
            # a status's name alone is the C status the CLI shows in brackets
            # after the message ("... [EPI_E_DEGENERATE]"), as Python keeps
            # it in EpipolarError.status: not part of a sentence
            if re.fullmatch(r"EPI_OK|EPI_[EW]_[A-Z0-9_]+", s):
                continue
            if c_speak(s):
                bad.append("%s: %r" % (os.path.relpath(path, ROOT), s))
    assert not bad, "\n".join(bad)


def test_java_binding_messages() -> None:
    """The Java binding's own texts: the string literals of its classes and
    of the SWIG typemaps (whose C fragments end up in the JNI library)."""
    files = glob.glob(os.path.join(ROOT, "bindings", "java", "src", "**", "*.java"), recursive=True)
    files += glob.glob(os.path.join(ROOT, "bindings", "swig", "*.i"))
    if not files:
        pytest.skip("the Java binding's sources are not next to the package")
    bad = []
    for path in files:
        for s in _format_strings(path):
            # library and class names, typemap type strings, format specifiers
            if re.fullmatch(r"[\w./%$@:;\[\]-]*", s):
                continue
            if c_speak(s):
                bad.append("%s: %r" % (os.path.relpath(path, ROOT), s))
    assert not bad, "\n".join(bad)


def _message_of(call: Callable[[], object]) -> str:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            value = call()
            if isinstance(value, str):
                return value
        except epipolar.EpipolarError as e:
            assert isinstance(e.status, int) and e.status < 0  # the C status is kept
            return str(e)
        except (ValueError, TypeError) as e:
            return str(e)
    return " | ".join(str(w.message) for w in caught)


def _paths():
    s = make_scene(40, noise=0.5)
    planar = make_scene(40, noise=0.0, planar=True)
    x1, x2 = s.x1, s.x2
    nan = x1.copy()
    nan[3, 0] = np.nan
    same = np.tile(x1[:1], (20, 1))
    pp = (320.0, 240.0)
    bad_K = np.zeros((3, 3))
    K = s.K1
    return {
        "too_few": lambda: epipolar.find_fundamental(x1[:5], x2[:5]),
        "nonfinite": lambda: epipolar.find_fundamental(nan, x2),
        "identical": lambda: epipolar.find_fundamental(same, same, method="ls"),
        "planar": lambda: epipolar.find_fundamental(planar.x1, planar.x2, method="ls"),
        "bad_method": lambda: epipolar.find_fundamental(x1, x2, method="nope"),
        "bad_option": lambda: epipolar.find_fundamental(x1, x2, no_such_option=1),
        "out_of_range": lambda: epipolar.find_fundamental(x1, x2, max_iter=-3),
        "threshold": lambda: epipolar.find_fundamental(x1, x2, robust="ransac", robust_threshold=1e-11),
        "ml_init": lambda: epipolar.find_fundamental(x1, x2, method="ml_optimal", init="ml_optimal"),
        "no_pp": lambda: epipolar.reconstruct(x1, x2),
        "known_no_f": lambda: epipolar.reconstruct(x1, x2, principal_point=pp, focal_method="known"),
        "recon_planar": lambda: epipolar.reconstruct(planar.x1, planar.x2, principal_point=pp),
        "recon_ok": lambda: epipolar.reconstruct(x1, x2, principal_point=pp),
        "essential_bad_K": lambda: epipolar.find_essential(x1, x2, bad_K),
        "essential_few": lambda: epipolar.find_essential(x1[:3], x2[:3], K),
        "many": lambda: str(epipolar.find_fundamental_many([(x1[:5], x2[:5]), (x1, x2)])[0]),
        "focal": lambda: epipolar.focal_lengths(np.eye(3), pp),
    }


@pytest.mark.parametrize("name", sorted(_paths()))
def test_reachable_messages(name: str) -> None:
    text = _message_of(_paths()[name])
    if name != "recon_ok":  # every other path fails or warns
        assert text, name
    assert not c_speak(text), (name, text)


def test_unknown_key_from_c() -> None:
    """A key that is not in the table: the engine's message has no number."""
    h = lib.epi_fmat_create()
    try:
        st = lib.epi_fmat_set_param(h, 987654, 1.0)
        assert st < 0
        text = ffi.string(lib.epi_fmat_last_message(h)).decode()
        assert text and not c_speak(text), text
    finally:
        lib.epi_fmat_free(h)


def test_python_sources_name_no_c_function() -> None:
    """The binding's own messages (contexts of raise_error, exceptions it
    raises) name options and Python functions, not C functions."""
    pkg = os.path.join(os.path.dirname(epipolar.__file__))
    bad = []
    for path in glob.glob(os.path.join(pkg, "*.py")):
        with open(path, encoding="utf-8") as f:
            for no, line in enumerate(f, 1):
                if re.search(r"(raise_error\(|raise \w+\(|Error\()[^#]*[\"']epi_[a-z]+_", line):
                    bad.append("%s:%d: %s" % (os.path.basename(path), no, line.strip()))
    assert not bad, "\n".join(bad)
