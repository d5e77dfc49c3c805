# SPDX-License-Identifier: BSD-3-Clause
"""Where the C library of the extension comes from (build time only).

Two modes, chosen by the environment variable EPIPOLAR_SYSTEM_LIBRARY:

- bundled (default): the library's C sources (csrc/src, csrc/include) are
  compiled into the extension epipolar._epipolar itself, which then links
  only LAPACKE. Nothing has to be installed before ``pip install``, and the
  module loads without any library path. In the git tree csrc/ holds
  symbolic links to the repository's src/ and include/; the sdist holds
  copies (setup.py).
- system (EPIPOLAR_SYSTEM_LIBRARY=1): the extension links the installed
  libepipolar.so.1 found by pkg-config, as a distribution package does.
"""
import glob
import os
import sys
from typing import Dict, List

HERE = os.path.dirname(os.path.abspath(__file__))
CSRC = os.path.join(HERE, "csrc")
ENV = "EPIPOLAR_SYSTEM_LIBRARY"


def use_system_library() -> bool:
    return os.environ.get(ENV, "").strip().lower() in ("1", "yes", "true", "on")


def include_dir() -> str:
    path = os.path.join(CSRC, "include")
    if not os.path.isfile(os.path.join(path, "epipolar.h")):
        raise RuntimeError(
            "epipolar: %s has no epipolar.h: build from the libepipolar git tree or its sdist, "
            "or set %s=1 to use an installed libepipolar" % (path, ENV)
        )
    return path


def library_sources() -> List[str]:
    """Every .c file under src/, as the CMake build takes them (GLOB_RECURSE)."""
    files = sorted(glob.glob(os.path.join(CSRC, "src", "**", "*.c"), recursive=True))
    if not files:
        raise RuntimeError("epipolar: no C sources under %s" % os.path.join(CSRC, "src"))
    # relative paths: setuptools puts the objects under build/temp.*/csrc/...
    return [os.path.relpath(f, HERE) for f in files]


def _lapacke() -> Dict[str, list]:
    try:
        from cffi.pkgconfig import flags_from_pkgconfig

        return flags_from_pkgconfig(["lapacke"])
    except Exception:  # no pkg-config or no lapacke.pc: the usual names
        return {"libraries": ["lapacke"]}


def extension_kwargs() -> Dict[str, list]:
    """Keyword arguments for cffi's set_source in bundled mode."""
    kw = _lapacke()
    kw.setdefault("libraries", []).append("m")
    kw["sources"] = library_sources()
    kw["include_dirs"] = [include_dir(), os.path.join(CSRC, "src")] + kw.get("include_dirs", [])
    # the library's own flags (CMakeLists.txt): hidden by default; the
    # version script keeps its EPI_API symbols out of the module's exports
    kw["extra_compile_args"] = ["-fvisibility=hidden", "-Werror"] + kw.get("extra_compile_args", [])
    if sys.platform.startswith("linux"):
        kw["extra_link_args"] = ["-Wl,--version-script=" + os.path.join(HERE, "extension.map")] + kw.get(
            "extra_link_args", []
        )
    if os.name == "posix":
        # the workers of epi_fmat_estimate_batch (src/fmat/batch.c), as the
        # CMake build compiles them when it finds pthreads
        kw.setdefault("define_macros", []).append(("EPI_HAVE_PTHREADS", "1"))
        kw["extra_compile_args"].append("-pthread")
        kw["extra_link_args"] = kw.get("extra_link_args", []) + ["-pthread"]
    return kw
