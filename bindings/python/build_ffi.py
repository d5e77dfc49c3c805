# SPDX-License-Identifier: BSD-3-Clause
"""cffi builder (API, out-of-line mode) for epipolar._epipolar.

setuptools runs this through ``cffi_modules=["build_ffi.py:ffibuilder"]``.
Where the C library comes from is bundled.py's choice:

- bundled (default): the library's sources are compiled into the extension,
  which links LAPACKE only (found by pkg-config ``lapacke``);
- system (EPIPOLAR_SYSTEM_LIBRARY=1): everything comes from pkg-config
  ``libepipolar``: an installed library, or a build tree through
  ``<build>/bindings/python/pkgconfig`` on PKG_CONFIG_PATH (pkg-config
  prefers libepipolar-uninstalled.pc there); the extension links against
  the SONAME libepipolar.so.1.

The cdef is generated from the same epipolar.h the extension is compiled
against (gen_cdef.py); in API mode the C compiler then checks every
declaration, constant and enum value of the cdef against the header, with
warnings as errors.
"""
import os
import sys

from cffi import FFI

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bundled  # noqa: E402
import gen_cdef  # noqa: E402


def _system_builder() -> FFI:
    try:
        flags = gen_cdef.pkgconfig_flags()
    except Exception as exc:  # cffi raises PkgConfigError; report how to fix it
        raise RuntimeError(
            "pkg-config cannot find %s (%s). Install the C library, or point PKG_CONFIG_PATH at "
            "the directory holding libepipolar.pc (installed) or libepipolar-uninstalled.pc "
            "(<build>/bindings/python/pkgconfig, build tree), or unset %s to build the library "
            "into the extension; see docs/python.md."
            % (gen_cdef.PKGCONFIG_NAME, str(exc).strip(), bundled.ENV)
        ) from exc
    header = gen_cdef.read_header(gen_cdef.preprocessor_args(flags))
    builder = FFI()
    builder.cdef(header.cdef())
    builder.set_source_pkgconfig(
        "epipolar._epipolar",
        [gen_cdef.PKGCONFIG_NAME],
        "#include <%s>\n" % gen_cdef.HEADER,
        extra_compile_args=["-Werror"],
    )
    return builder


def _bundled_builder() -> FFI:
    kw = bundled.extension_kwargs()
    header = gen_cdef.read_header(["-I" + bundled.include_dir()])
    builder = FFI()
    builder.cdef(header.cdef())
    builder.set_source("epipolar._epipolar", "#include <%s>\n" % gen_cdef.HEADER, **kw)
    return builder


def make_builder() -> FFI:
    return _system_builder() if bundled.use_system_library() else _bundled_builder()


ffibuilder = make_builder()

if __name__ == "__main__":
    # build in place for quick experiments: python build_ffi.py
    ffibuilder.compile(verbose=True)
