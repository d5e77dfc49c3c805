"""cffi builder (API, out-of-line mode) for epipolar._epipolar.

setuptools runs this through ``cffi_modules=["build_ffi.py:ffibuilder"]``.
Everything about the C library comes from pkg-config (``libepipolar``):

- installed library: ``pkg-config`` finds ``libepipolar.pc`` as usual;
- build tree: the CMake build writes ``libepipolar-uninstalled.pc`` into
  ``<build>/bindings/python/pkgconfig``; put that directory on
  PKG_CONFIG_PATH and pkg-config prefers it (docs/python.md).

The cdef is generated from the same epipolar.h the extension is compiled
against (gen_cdef.py); in API mode the C compiler then checks every
declaration, constant and enum value of the cdef against the header, with
warnings as errors. The extension links against the SONAME libepipolar.so.1.
"""
import os
import sys

from cffi import FFI

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gen_cdef  # noqa: E402


def make_builder() -> FFI:
    try:
        flags = gen_cdef.pkgconfig_flags()
    except Exception as exc:  # cffi raises PkgConfigError; report how to fix it
        raise RuntimeError(
            "pkg-config cannot find %s (%s). Install the C library, or point PKG_CONFIG_PATH at "
            "the directory holding libepipolar.pc (installed) or libepipolar-uninstalled.pc "
            "(<build>/bindings/python/pkgconfig, build tree); see docs/python.md."
            % (gen_cdef.PKGCONFIG_NAME, str(exc).strip())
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


ffibuilder = make_builder()

if __name__ == "__main__":
    # build in place for quick experiments: python build_ffi.py
    ffibuilder.compile(verbose=True)
