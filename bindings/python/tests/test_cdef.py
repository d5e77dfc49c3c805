# SPDX-License-Identifier: BSD-3-Clause
"""The binding cannot drift from the C API: the cdef is generated from
epipolar.h, and these tests read the header text independently."""
from __future__ import annotations

import os
import re
import shutil
import subprocess

import pytest

import epipolar
from epipolar import ffi, lib
from epipolar import _errors


def _strip_comments(text: str) -> str:
    return re.sub(r"/\*.*?\*/", " ", text, flags=re.S)


def api_functions(header_text: str):
    """Names declared with EPI_API (the exported functions), from the raw text."""
    text = _strip_comments(header_text)
    text = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))
    names = re.findall(r"\bEPI_API\b[^;(]*?\b([a-z_][a-z0-9_]*)\s*\(", text)
    # every EPI_API outside the macro definitions is one declaration
    assert len(names) == len(set(names)) == len(re.findall(r"\bEPI_API\b", text)), names
    return sorted(names)


def enum_constants(header_text: str):
    text = _strip_comments(header_text)
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"\b(EPI_[A-Z0-9_]+)\s*=\s*(-?\d+)", text)}


def test_every_api_function_is_callable_from_python(header_text):
    names = api_functions(header_text)
    assert len(names) >= 14, names  # the fmat API alone has 14
    missing = [n for n in names if not hasattr(lib, n)]
    assert not missing, "EPI_API functions missing from the cffi module: %s" % missing
    for n in names:
        assert callable(getattr(lib, n)), n
        # a real C function pointer of the compiled module, not a Python stand-in
        assert str(ffi.typeof(getattr(lib, n))).startswith("<ctype '"), n


def test_every_enum_constant_has_the_header_value(header_text):
    consts = enum_constants(header_text)
    assert "EPI_FMAT_METHOD_EFNS" in consts and "EPI_E_DEGENERATE" in consts
    for name, value in consts.items():
        assert getattr(lib, name) == value, name


def test_version_macros_match_header(header_text):
    v = {k: int(re.search(r"#define EPI_VERSION_%s (\d+)" % k, header_text).group(1)) for k in ("MAJOR", "MINOR", "PATCH")}
    assert epipolar.__version__ == "%d.%d.%d" % (v["MAJOR"], v["MINOR"], v["PATCH"])
    assert lib.EPI_VERSION_NUMBER == v["MAJOR"] * 10000 + v["MINOR"] * 100 + v["PATCH"]
    # the library loaded at run time is the one the package was built against
    assert lib.epi_version_number() == lib.EPI_VERSION_NUMBER
    assert epipolar.library_version == epipolar.__version__


def test_every_status_has_its_own_exception_or_warning_class(header_text):
    consts = enum_constants(header_text)
    for name, value in consts.items():
        if name.startswith("EPI_E_"):
            cls = _errors.error_class(value)
            assert cls is not epipolar.EpipolarError, "no exception class for %s" % name
            assert issubclass(cls, epipolar.EpipolarError)
        elif name.startswith("EPI_W_"):
            cls = _errors.warning_class(value)
            assert cls is not epipolar.EpipolarWarning, "no warning class for %s" % name
            assert issubclass(cls, epipolar.EpipolarWarning)


def test_every_status_class_is_exported():
    for cls in set(_errors._BY_NAME.values()):
        assert getattr(epipolar, cls.__name__) is cls


def test_every_fmat_parameter_is_an_option(header_text):
    consts = enum_constants(header_text)
    params = {n for n, v in consts.items() if n.startswith("EPI_FMAT_") and 100 <= v < 200}
    opts = epipolar.FundamentalEstimator().options
    assert {"EPI_FMAT_" + k.upper() for k in opts} == params
    infos = {n for n, v in consts.items() if n.startswith("EPI_FMAT_INFO_")}
    assert {"EPI_FMAT_INFO_" + k.upper() for k in epipolar._options.FMAT_INFO} == infos


def test_every_recon_parameter_is_an_option(header_text):
    consts = enum_constants(header_text)
    params = {n for n, v in consts.items() if n.startswith("EPI_RECON_") and 300 <= v < 400}
    opts = epipolar.Reconstructor().options
    assert {"EPI_RECON_" + k.upper() for k in opts} == params
    infos = {n for n, v in consts.items() if n.startswith("EPI_RECON_INFO_")}
    assert {"EPI_RECON_INFO_" + k.upper() for k in epipolar._recon.RECON_INFO} == infos
    focal = {n[len("EPI_FOCAL_"):].lower() for n in consts if n.startswith("EPI_FOCAL_")}
    assert focal == set(epipolar.FOCAL_METHODS) >= {"auto", "free", "equalised", "fixed", "known"}


def test_method_names_are_the_c_names_in_lower_case(header_text):
    consts = enum_constants(header_text)
    methods = {n[len("EPI_FMAT_METHOD_"):].lower(): v for n, v in consts.items() if n.startswith("EPI_FMAT_METHOD_")}
    assert methods == epipolar.METHODS
    assert set(methods) == {"ls", "taubin", "ml_svd", "ml_optimal", "lm7", "cfns", "efns", "hybrid", "gold_standard"}


def test_extension_links_the_library_of_its_build_mode():
    """System-library builds (EPIPOLAR_SYSTEM_LIBRARY=1) need libepipolar.so.1;
    bundled builds carry the library and export nothing but the module's entry."""
    readelf = shutil.which("readelf")
    if readelf is None:
        pytest.skip("readelf not available")
    so = epipolar._epipolar.__file__
    out = subprocess.run([readelf, "-d", "--dyn-syms", "-W", so], stdout=subprocess.PIPE, text=True,
                         check=True).stdout
    needed = re.findall(r"\(NEEDED\).*\[(.*)\]", out)
    if os.environ.get("EPIPOLAR_SYSTEM_LIBRARY", "") == "1":
        assert "libepipolar.so.1" in needed, needed
    else:
        assert not [n for n in needed if n.startswith("libepipolar")], needed
        exported = re.findall(r"\bGLOBAL\s+DEFAULT\s+\d+\s+(\S+)", out)
        assert [e for e in exported if e.startswith("epi_")] == [], exported
        assert any(e.startswith("PyInit_") for e in exported), exported
