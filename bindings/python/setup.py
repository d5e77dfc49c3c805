# SPDX-License-Identifier: BSD-3-Clause
"""setuptools entry: the metadata is in pyproject.toml; this file adds what
must be computed at build time.

- version: EPI_VERSION_* of the epipolar.h the extension is compiled against
  (bundled: csrc/include; system library: the one pkg-config finds);
- cffi_modules: the extension epipolar._epipolar (build_ffi.py, bundled.py);
- sdist: csrc/ holds symbolic links to the repository's src/ and include/;
  the sdist gets real copies, so that it builds anywhere;
- EPIPOLAR_BUILD_BASE (optional environment variable): a directory for the
  build/ and *.egg-info artefacts, so that builds from several build trees
  do not share bindings/python/build.
"""
import os
import shutil
import sys

from setuptools import setup
from setuptools.command.sdist import sdist

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bundled  # noqa: E402
import gen_cdef  # noqa: E402


def _version() -> str:
    try:
        if bundled.use_system_library():
            return gen_cdef.generate().version
        return gen_cdef.generate(["-I" + bundled.include_dir()]).version
    except Exception as exc:
        raise SystemExit(
            "epipolar: cannot read epipolar.h (%s).\n"
            "With %s=1: install libepipolar, or set PKG_CONFIG_PATH to the directory holding "
            "libepipolar.pc (or, for a build tree, <build>/bindings/python/pkgconfig); see docs/python.md."
            % (exc, bundled.ENV)
        )


class SdistWithSources(sdist):
    """An sdist whose csrc/ and LICENSE are files, not links out of the tree."""

    def make_release_tree(self, base_dir, files):
        super().make_release_tree(base_dir, files)
        for name in ("csrc/src", "csrc/include", "LICENSE"):
            dst = os.path.join(base_dir, name)
            src = os.path.realpath(os.path.join(HERE, name))
            if os.path.lexists(dst):
                if os.path.isdir(dst) and not os.path.islink(dst):
                    shutil.rmtree(dst)
                else:
                    os.remove(dst)
            if os.path.isdir(src):
                shutil.copytree(src, dst, ignore=shutil.ignore_patterns("*.o", "__pycache__"))
            else:
                shutil.copyfile(src, dst)


options = {}
base = os.environ.get("EPIPOLAR_BUILD_BASE")
if base:
    base = os.path.abspath(base)
    os.makedirs(base, exist_ok=True)
    options = {"build": {"build_base": os.path.join(base, "build")}, "egg_info": {"egg_base": base}}

setup(
    version=_version(),
    cffi_modules=["build_ffi.py:ffibuilder"],
    cmdclass={"sdist": SdistWithSources},
    options=options,
)
