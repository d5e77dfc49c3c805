"""setuptools entry: the metadata is in pyproject.toml; this file adds what
must be computed at build time.

- version: EPI_VERSION_* of the epipolar.h found through pkg-config (the
  same header the extension is compiled against, see gen_cdef.py);
- cffi_modules: the extension epipolar._epipolar (build_ffi.py);
- EPIPOLAR_BUILD_BASE (optional environment variable): a directory for the
  build/ and *.egg-info artefacts, so that builds from several build trees
  do not share bindings/python/build.
"""
import os
import sys

from setuptools import setup

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import gen_cdef  # noqa: E402


def _version() -> str:
    try:
        return gen_cdef.generate().version
    except Exception as exc:
        raise SystemExit(
            "epipolar: cannot read epipolar.h through pkg-config (%s).\n"
            "Install libepipolar, or set PKG_CONFIG_PATH to the directory holding libepipolar.pc "
            "(or, for a build tree, <build>/bindings/python/pkgconfig); see docs/python.md." % exc
        )


options = {}
base = os.environ.get("EPIPOLAR_BUILD_BASE")
if base:
    base = os.path.abspath(base)
    os.makedirs(base, exist_ok=True)
    options = {"build": {"build_base": os.path.join(base, "build")}, "egg_info": {"egg_base": base}}

setup(version=_version(), cffi_modules=["build_ffi.py:ffibuilder"], options=options)
