# SPDX-License-Identifier: BSD-3-Clause
"""The result classes' declared attributes are the runtime ones: every
annotation and typed property exists on a real result with a value of the
declared type, every attribute a result has at run time (info keys
included) is declared, and examples/python/typed_results.py, which reads
every attribute, passes ``mypy --strict`` and runs."""
from __future__ import annotations

import os
import subprocess
import sys
import typing
import warnings
from typing import Any, Dict, Set

import numpy as np
import pytest

import epipolar
from scenes import make_scene

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
EXAMPLE = os.path.join(ROOT, "examples", "python", "typed_results.py")


def _results() -> Dict[str, Any]:
    s = make_scene(60, noise=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        return {
            "fmat": epipolar.find_fundamental(s.x1, s.x2),
            "robust": epipolar.find_fundamental(s.x1, s.x2, robust="lo_ransac"),
            "essential": epipolar.find_essential(s.x1, s.x2, s.K1, s.K2),
            "recon": epipolar.reconstruct(s.x1, s.x2, principal_point=(320.0, 240.0)),
        }


def _declared(cls: type) -> Dict[str, Any]:
    """Annotated attributes and typed properties of a class (and its bases)."""
    out: Dict[str, Any] = {}
    for klass in reversed(cls.__mro__):
        if klass is object:
            continue
        mod = sys.modules[klass.__module__].__dict__
        for name, hint in typing.get_type_hints(klass, mod).items():
            out[name] = hint
        for name, value in vars(klass).items():
            if isinstance(value, property) and not name.startswith("_") and value.fget is not None:
                out[name] = typing.get_type_hints(value.fget, mod).get("return", Any)
    return out


def _check(value: Any, hint: Any) -> bool:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if hint is Any:
        return True
    if origin is typing.Union:
        return any(_check(value, a) for a in args)
    if hint is type(None):
        return value is None
    if origin is np.ndarray:
        dtype = typing.get_args(args[1])[0]
        return isinstance(value, np.ndarray) and value.dtype == np.dtype(dtype)
    if origin in (list, tuple):
        return isinstance(value, origin) and all(_check(v, args[0]) for v in value)
    if origin is dict:
        return isinstance(value, dict)
    if hint is float:
        return isinstance(value, (float, int)) and not isinstance(value, bool)
    return isinstance(value, hint)


@pytest.mark.parametrize("name", ["fmat", "robust", "essential", "recon"])
def test_declared_attributes_match_runtime(name: str) -> None:
    r = _results()[name]
    declared = _declared(type(r))
    assert len(declared) >= 10
    for attr, hint in declared.items():
        assert hasattr(r, attr), attr
        assert _check(getattr(r, attr), hint), (attr, hint, type(getattr(r, attr)))
    runtime: Set[str] = {k for k in vars(r) if not k.startswith("_")} | set(getattr(r, "info", {}) or {})
    if name == "essential":
        runtime.discard("info")
    missing = sorted(runtime - set(declared))
    assert not missing, "attributes without a declaration: %s" % missing


def test_help_shows_the_attributes() -> None:
    import pydoc
    text = pydoc.render_doc(epipolar.FundamentalResult, renderer=pydoc.plaintext)
    for attr in ("sigma", "residual", "iterations", "inliers", "covariance", "method_used"):
        assert attr in text


def test_example_runs() -> None:
    if not os.path.exists(EXAMPLE):
        pytest.skip("examples/ is not next to the package")
    out = subprocess.run([sys.executable, EXAMPLE], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "reconstruction:" in out.stdout


def test_example_passes_mypy_strict() -> None:
    pytest.importorskip("mypy")
    if not os.path.exists(EXAMPLE):
        pytest.skip("examples/ is not next to the package")
    out = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", EXAMPLE],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr


TYPED_MODULES = ["epipolar._epipolar", "epipolar._fmat", "epipolar._recon", "epipolar._geometry", "epipolar._emat",
                 "epipolar._batch", "epipolar._errors"]


def test_stubs_match_runtime(tmp_path: Any) -> None:
    """mypy's stubtest: the stub of the cffi module (_epipolar.pyi) and the
    inline annotations of the result modules agree with what they are at
    run time."""
    pytest.importorskip("mypy")
    out = subprocess.run([sys.executable, "-m", "mypy.stubtest"] + TYPED_MODULES, capture_output=True, text=True,
                         timeout=300, cwd=str(tmp_path))  # no Python files there: epipolar resolves as installed
    assert out.returncode == 0, out.stdout + out.stderr


def test_result_modules_pass_mypy_strict(tmp_path: Any) -> None:
    pytest.importorskip("mypy")
    args = [a for m in TYPED_MODULES[1:] for a in ("-m", m)]
    out = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental"] + args,
                         capture_output=True, text=True, timeout=300, cwd=str(tmp_path))  # no Python files there: epipolar resolves as installed
    assert out.returncode == 0, out.stdout + out.stderr
