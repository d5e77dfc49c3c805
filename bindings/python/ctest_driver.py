# SPDX-License-Identifier: BSD-3-Clause
"""ctest steps of the Python binding (see CMakeLists.txt and docs/python.md).

    ctest_driver.py --src DIR --work DIR --python PY venv
        create (or reuse) WORK/venv with the build, runtime and test
        requirements of pyproject.toml; reused while they are unchanged.
    ctest_driver.py ... build --pkgconfig DIR
        pip-install ./bindings/python into WORK/venv against the build tree
        (system-library mode, EPIPOLAR_SYSTEM_LIBRARY=1; DIR holds
        libepipolar-uninstalled.pc); check the import.
    ctest_driver.py ... pytest --header PATH [-- PYTEST ARGS]
        run the pytest suite with WORK/venv.
    ctest_driver.py ... run-script SCRIPT [ARGS]
        run SCRIPT with WORK/venv (exit code passed on; 77 = skipped).
    ctest_driver.py ... installed --build DIR --cmake CMAKE
        stage `cmake --install` of the build tree (DESTDIR), then in a brand
        new virtual environment `pip install ./bindings/python` against it
        (found by pkg-config with PKG_CONFIG_SYSROOT_DIR), print
        epipolar.__version__, check it loaded the staged libepipolar.so.1,
        and run the pytest suite there too.

Runs under the interpreter the tests use (Python >= 3.8, standard library only).
"""
from __future__ import annotations

import argparse
import glob
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import venv
from typing import Dict, List, Optional, Sequence

PIP_QUIET = ["--disable-pip-version-check", "--no-input", "-q"]


def log(msg: str) -> None:
    print("[python] " + msg, flush=True)


def run(cmd: Sequence[str], env: Optional[Dict[str, str]] = None, cwd: Optional[str] = None) -> None:
    log("$ " + " ".join(cmd))
    sys.stdout.flush()
    proc = subprocess.run(list(cmd), env=env, cwd=cwd)
    if proc.returncode != 0:
        log("command failed with exit code %d" % proc.returncode)
        sys.exit(proc.returncode if proc.returncode > 0 else 1)


def capture(cmd: Sequence[str], env: Optional[Dict[str, str]] = None, cwd: Optional[str] = None) -> str:
    log("$ " + " ".join(cmd))
    proc = subprocess.run(list(cmd), env=env, cwd=cwd, stdout=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        log("command failed with exit code %d" % proc.returncode)
        sys.exit(proc.returncode if proc.returncode > 0 else 1)
    return proc.stdout


def requirements(src: str) -> Dict[str, List[str]]:
    """build-system.requires, project.dependencies and the test extra."""
    path = os.path.join(src, "pyproject.toml")
    try:
        import tomllib  # Python >= 3.11

        with open(path, "rb") as f:
            data = tomllib.load(f)
        return {
            "build": list(data["build-system"]["requires"]),
            "runtime": list(data["project"].get("dependencies", [])),
            "test": list(data["project"].get("optional-dependencies", {}).get("test", [])),
        }
    except ImportError:  # older Python: the three arrays are one line each
        text = open(path).read()

        def array(key: str) -> List[str]:
            m = re.search(r"^%s\s*=\s*\[(.*?)\]" % re.escape(key), text, re.M)
            return re.findall(r'"([^"]+)"', m.group(1)) if m else []

        return {"build": array("requires"), "runtime": array("dependencies"), "test": array("test")}


def venv_python(path: str) -> str:
    return os.path.join(path, "bin", "python")


def make_venv(path: str) -> None:
    if os.path.exists(path):
        shutil.rmtree(path)
    log("creating virtual environment %s" % path)
    venv.EnvBuilder(with_pip=True, clear=True).create(path)


def base_env() -> Dict[str, str]:
    env = dict(os.environ)
    # these tests build and test the binding against this build's library
    # (pkg-config), not the default that compiles the sources into it
    env["EPIPOLAR_SYSTEM_LIBRARY"] = "1"
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # no __pycache__ in the source tree
    env.pop("PYTHONPATH", None)
    env.pop("PYTHONHOME", None)
    return env


# ------------------------------------------------------------------ steps
def step_venv(args: argparse.Namespace) -> None:
    """The shared test environment, reused across ctest runs."""
    path = os.path.join(args.work, "venv")
    reqs = requirements(args.src)
    # wheel: the build below runs without isolation, and setuptools < 70
    # (Debian's venv seeds 66) needs it for bdist_wheel
    wanted = reqs["build"] + ["wheel"] + reqs["runtime"] + reqs["test"]
    stamp_data = json.dumps(
        {"python": os.path.realpath(args.python), "version": sys.version, "requirements": wanted}, sort_keys=True
    )
    stamp = os.path.join(path, ".epipolar-stamp")
    py = venv_python(path)
    if os.path.exists(stamp) and os.path.exists(py) and open(stamp).read() == stamp_data:
        probe = subprocess.run([py, "-c", "import cffi, numpy, pytest, cv2, setuptools"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if probe.returncode == 0:
            log("reusing %s (requirements unchanged)" % path)
            return
    make_venv(path)
    run([py, "-m", "pip", "install"] + PIP_QUIET + ["--prefer-binary"] + wanted, env=base_env())
    with open(stamp, "w") as f:
        f.write(stamp_data)
    run([py, "-c", "import cffi, numpy, cv2, pytest; print('cffi', cffi.__version__, 'numpy', numpy.__version__, "
                   "'opencv', cv2.__version__, 'pytest', pytest.__version__)"])


def step_build(args: argparse.Namespace) -> None:
    """Build and install the package against the build tree."""
    py = venv_python(os.path.join(args.work, "venv"))
    env = base_env()
    env["PKG_CONFIG_PATH"] = args.pkgconfig + os.pathsep + env.get("PKG_CONFIG_PATH", "")
    env["EPIPOLAR_BUILD_BASE"] = os.path.join(args.work, "setuptools")
    run([py, "-m", "pip", "install"] + PIP_QUIET +
        ["--no-build-isolation", "--no-deps", "--force-reinstall", "--no-cache-dir", args.src], env=env)
    run([py, "-c", "import epipolar; print('epipolar', epipolar.__version__, 'library', epipolar.library_version)"],
        env=base_env(), cwd=args.work)


def pytest_cmd(py: str, src: str, work: str, extra: Sequence[str]) -> List[str]:
    # the cache goes to the build tree; the tests import the installed
    # package (the working directory is the build tree, not the source)
    return [py, "-m", "pytest", "-o", "cache_dir=" + os.path.join(work, "pytest_cache"),
            os.path.join(src, "tests")] + list(extra)


def step_pytest(args: argparse.Namespace) -> None:
    py = venv_python(os.path.join(args.work, "venv"))
    env = base_env()
    env["EPIPOLAR_HEADER"] = args.header
    run(pytest_cmd(py, args.src, args.work, args.pytest_args), env=env, cwd=args.work)


def step_run_script(args: argparse.Namespace) -> None:
    """A script (a benchmark in --check mode) with the test environment;
    its exit code is the step's (77: skipped)."""
    py = venv_python(os.path.join(args.work, "venv"))
    run([py, args.script] + list(args.script_args), env=base_env(), cwd=args.work)


def step_installed(args: argparse.Namespace) -> None:
    """Issue item 1: a fresh virtual environment, `pip install ./bindings/python`
    against an installed library, then the import and the tests."""
    top = os.path.join(args.work, "installed")
    if os.path.exists(top):
        shutil.rmtree(top)
    root = os.path.join(top, "root")
    env = base_env()
    env["DESTDIR"] = root
    run([args.cmake, "--install", args.build], env=env)
    pcs = glob.glob(os.path.join(root, "**", "pkgconfig", "libepipolar.pc"), recursive=True)
    headers = glob.glob(os.path.join(root, "**", "epipolar.h"), recursive=True)
    if len(pcs) != 1 or len(headers) != 1:
        log("staged install has %d libepipolar.pc and %d epipolar.h" % (len(pcs), len(headers)))
        sys.exit(1)
    pcdir = os.path.dirname(pcs[0])
    libdir = os.path.dirname(pcdir)

    # pkg-config sees the staged files as if they were installed at their
    # prefix; nothing from the build tree is on any search path
    env = base_env()
    env.pop("DESTDIR", None)
    env["PKG_CONFIG_PATH"] = pcdir
    env["PKG_CONFIG_SYSROOT_DIR"] = root
    env["PKG_CONFIG_DISABLE_UNINSTALLED"] = "1"
    env["EPIPOLAR_BUILD_BASE"] = os.path.join(top, "setuptools")
    env.pop("LD_LIBRARY_PATH", None)
    path = os.path.join(top, "venv")
    make_venv(path)
    py = venv_python(path)
    run([py, "-m", "pip", "install"] + PIP_QUIET + ["--prefer-binary", args.src], env=env)

    # the staged library stands in for the system one: the loader needs its directory
    renv = base_env()
    renv["LD_LIBRARY_PATH"] = libdir
    renv["EPIPOLAR_HEADER"] = headers[0]
    out = capture([py, "-c", "import epipolar; print(epipolar.__version__)"], env=renv, cwd=top)
    sys.stdout.write(out)
    version = out.strip()
    expected = capture([sys.executable, os.path.join(args.src, "gen_cdef.py"), "--header",
                        "-I", os.path.dirname(headers[0])], env=env).split()[-1]
    if version != expected:
        log("epipolar.__version__ is %r, the installed header says %r" % (version, expected))
        sys.exit(1)
    loaded = capture([py, "-c", "import epipolar, sys; "
                      "print([l.split()[-1] for l in open('/proc/self/maps') if 'libepipolar.so' in l][0])"],
                     env=renv, cwd=top).strip()
    if os.path.realpath(os.path.dirname(loaded)) != os.path.realpath(libdir):
        log("the extension loaded %s, not the staged library in %s" % (loaded, libdir))
        sys.exit(1)
    log("loaded %s" % loaded)
    reqs = requirements(args.src)
    run([py, "-m", "pip", "install"] + PIP_QUIET + ["--prefer-binary"] + reqs["test"], env=env)
    run(pytest_cmd(py, args.src, top, args.pytest_args), env=renv, cwd=top)


def main(argv: Sequence[str]) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--src", required=True, help="bindings/python source directory")
    p.add_argument("--work", required=True, help="build directory for the binding")
    p.add_argument("--python", default=sys.executable, help="interpreter for the virtual environments")
    sub = p.add_subparsers(dest="step", required=True)
    sub.add_parser("venv")
    b = sub.add_parser("build")
    b.add_argument("--pkgconfig", required=True)
    t = sub.add_parser("pytest")
    t.add_argument("--header", required=True)
    r = sub.add_parser("run-script")
    r.add_argument("script")
    r.add_argument("script_args", nargs=argparse.REMAINDER)
    i = sub.add_parser("installed")
    i.add_argument("--build", required=True)
    i.add_argument("--cmake", default="cmake")
    argv = list(argv)
    extra: List[str] = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    args = p.parse_args(argv)
    args.pytest_args = extra
    os.makedirs(args.work, exist_ok=True)
    {"venv": step_venv, "build": step_build, "pytest": step_pytest, "installed": step_installed,
     "run-script": step_run_script}[args.step](args)


if __name__ == "__main__":
    main(sys.argv[1:])
