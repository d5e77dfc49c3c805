#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The distribution gates (docs/packaging.md), run by .ci/run after the
# reliability gates; .ci/test.sh has built $BUILD_DIR (default build).
#
#   python    on a clean clone, with no libepipolar installed and neither
#             PKG_CONFIG_PATH nor LD_LIBRARY_PATH: `pip install ./bindings/python`
#             in a fresh venv estimates F and shows the licence; then
#             `python -m build` (sdist, and the wheel built from it),
#             `auditwheel repair`, `auditwheel show`, no absolute rpath in the
#             wheel, and the Python tests against the repaired wheel in
#             another fresh venv
#   libonly   every option at its default on a machine where Check, SWIG,
#             Java and Python are hidden (pkg-config sees only LAPACKE, PATH
#             holds only the compiler tools, CMAKE_DISABLE_FIND_PACKAGE_* for
#             SWIG, Java, JNI, Python3): configure, build, install; then the
#             same sources as a sub-project
#   static    the README example as a fully static program, from
#             `pkg-config --static` and from epipolar::epipolar_static
#   debian    dpkg-buildpackage -us -uc -b, lintian without errors,
#             `apt-get install ./*.deb`, the consumer test against the
#             installed packages, python3-epipolar estimates F with Debian's
#             python3, then the packages are removed again
#   java      a program with only epipolar.jar on its class path (ctest
#             java_jar_only), and LICENSE in the tree and in the jar
#
# Installs what it needs (Debian: dpkg-dev debhelper lintian file git and
# the Python build dependencies of debian/control;
# PyPI, in venvs: build auditwheel patchelf and the test requirements). One
# timing line per stage; a failed stage does not stop the others; the script
# fails if any stage failed. PACKAGING_STAGES="python debian" runs a subset.
# (Inside the stage functions every step ends in "|| return 1": bash ignores
# set -e in functions whose status is tested.)
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
cd "$top"
BUILD=${BUILD_DIR:-build}
case "$BUILD" in /*) ;; *) BUILD="$top/$BUILD" ;; esac
STAGES=${PACKAGING_STAGES:-python libonly static debian java}
unset PKG_CONFIG_PATH LD_LIBRARY_PATH EPIPOLAR_SYSTEM_LIBRARY EPIPOLAR_JNI_LIBRARY
PY=/usr/bin/python3
PIP=(--disable-pip-version-check --no-input -q)
CMAKE=$(command -v cmake)

need=()
for p in dpkg-dev debhelper lintian file git python3-venv libgfortran-12-dev \
         dh-python python3-dev python3-setuptools python3-cffi; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ "${#need[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${need[@]}"
fi

DEB_PKGS="python3-epipolar epipolar libepipolar-dev libepipolar1"
WORK=$(mktemp -d /tmp/epi-packaging.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
version=$(sed -n 's/^#define EPI_VERSION_\(MAJOR\|MINOR\|PATCH\) *\([0-9]*\).*/\2/p' include/epipolar.h | paste -sd.)

# estimate F from a synthetic two-view scene with 0.5 px of noise
ESTIMATE='
import numpy as np, epipolar
rng = np.random.default_rng(7)
X = rng.uniform([-1, -1, 4], [1, 1, 6], (60, 3))
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
c, s = np.cos(0.1), np.sin(0.1)
R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
def project(P):
    x = P @ K.T
    return x[:, :2] / x[:, 2:]
x1 = project(X) + rng.normal(0, 0.5, (60, 2))
x2 = project(X @ R.T + [-1.0, 0.1, 0.05]) + rng.normal(0, 0.5, (60, 2))
r = epipolar.find_fundamental(x1, x2)
print("epipolar", epipolar.__version__, "F =", np.round(r.F, 8).tolist(), "sigma = %.3f px" % r.sigma)
assert abs(np.linalg.norm(r.F) - 1) < 1e-9 and abs(np.linalg.det(r.F)) < 1e-9 and 0.3 < r.sigma < 0.8
'

stage_python() {
  if pkg-config --exists libepipolar 2>/dev/null || ldconfig -p | grep -q libepipolar; then
    echo "packaging: a libepipolar is installed on this machine; the stage needs none"; return 1
  fi
  git clone -q "$top" "$WORK/clone" || return 1
  local src="$WORK/clone/bindings/python"
  "$PY" -m venv "$WORK/venv-src" || return 1
  "$WORK/venv-src/bin/pip" install "${PIP[@]}" "$src" || return 1
  (cd "$WORK" && "$WORK/venv-src/bin/python" -c "$ESTIMATE") || return 1
  local show
  show=$("$WORK/venv-src/bin/pip" show epipolar) || return 1
  printf '%s\n' "$show" | grep -E '^(Name|Version|License):'
  printf '%s\n' "$show" | grep -q '^License: BSD-3-Clause$' || { echo "pip show: no licence"; return 1; }

  "$PY" -m venv "$WORK/venv-tools" || return 1
  "$WORK/venv-tools/bin/pip" install "${PIP[@]}" build auditwheel patchelf || return 1
  "$WORK/venv-tools/bin/python" -m build -o "$WORK/dist" "$src" > "$WORK/build.log" 2>&1 ||
    { tail -40 "$WORK/build.log"; return 1; }
  ls "$WORK/dist"
  local sdist wheel
  sdist=$(ls "$WORK"/dist/*.tar.gz) wheel=$(ls "$WORK"/dist/*.whl)
  local list
  list=$(tar tzf "$sdist") || return 1
  echo "sdist: $(printf '%s\n' "$list" | grep -c '/csrc/src/.*\.c$') C sources"
  printf '%s\n' "$list" | grep -q "/csrc/src/.*\.c$" || { echo "sdist lacks the C sources"; return 1; }
  printf '%s\n' "$list" | grep -q "/csrc/include/epipolar.h$" || { echo "sdist lacks epipolar.h"; return 1; }
  printf '%s\n' "$list" | grep -q "^epipolar-$version/LICENSE$" || { echo "sdist lacks LICENSE"; return 1; }
  PATH="$WORK/venv-tools/bin:$PATH" "$WORK/venv-tools/bin/auditwheel" repair -w "$WORK/wheelhouse" "$wheel" \
    > "$WORK/repair.log" 2>&1 || { cat "$WORK/repair.log"; return 1; }
  local repaired
  repaired=$(ls "$WORK"/wheelhouse/*.whl)
  "$WORK/venv-tools/bin/auditwheel" show "$repaired" > "$WORK/show.log" || return 1
  head -3 "$WORK/show.log"
  grep -q 'platform tag: "manylinux_' "$WORK/show.log" || { echo "no manylinux tag"; return 1; }
  "$PY" -m zipfile -e "$repaired" "$WORK/unzipped" || return 1
  local bad=0 f paths
  for f in $(find "$WORK/unzipped" -name '*.so*' -type f); do
    paths=$(readelf -d "$f" | sed -n 's/.*(R\(UN\)\{0,1\}PATH).*\[\(.*\)\]/\2/p')
    echo "  ${f#"$WORK"/unzipped/}: rpath ${paths:-none}"
    case ":$paths" in *:/*) echo "absolute rpath in $f"; bad=1 ;; esac
  done
  [ "$bad" -eq 0 ] || return 1

  "$PY" -m venv "$WORK/venv-wheel" || return 1
  "$WORK/venv-wheel/bin/pip" install "${PIP[@]}" --prefer-binary "$repaired[test]" || return 1
  (cd "$WORK" && "$WORK/venv-wheel/bin/python" -c "$ESTIMATE") || return 1
  (cd "$WORK" && "$WORK/venv-wheel/bin/python" -m pytest -q -p no:cacheprovider "$WORK/clone/bindings/python/tests") ||
    return 1
}

stage_libonly() {
  [ -d "$WORK/clone" ] || git clone -q "$top" "$WORK/clone" || return 1
  # PATH: the compiler, binutils, make, pkg-config and sh, nothing else
  local bin="$WORK/toolbin" pc="$WORK/pc-lapacke" t
  mkdir -p "$bin" "$pc"
  for t in cc gcc as ld ld.bfd ar ranlib nm objdump objcopy strip readelf make pkg-config sh; do
    ln -s "$(command -v "$t")" "$bin/$t" || return 1
  done
  # pkg-config: LAPACKE and what it requires, nothing else (no check.pc)
  for t in lapacke lapack blas; do
    cp -L "$(pkg-config --variable=pcfiledir "$t")/$t.pc" "$pc/" || return 1
  done
  local hide=(-DCMAKE_DISABLE_FIND_PACKAGE_SWIG=ON -DCMAKE_DISABLE_FIND_PACKAGE_Java=ON
              -DCMAKE_DISABLE_FIND_PACKAGE_JNI=ON -DCMAKE_DISABLE_FIND_PACKAGE_Python3=ON)
  PATH="$bin" PKG_CONFIG_LIBDIR="$pc" "$CMAKE" -S "$WORK/clone" -B "$WORK/libonly" "${hide[@]}" \
    > "$WORK/libonly.log" 2>&1 || { cat "$WORK/libonly.log"; return 1; }
  grep -E "skipped|Static linking" "$WORK/libonly.log"
  PATH="$bin" "$CMAKE" --build "$WORK/libonly" -j"$(nproc)" > "$WORK/libonly-build.log" 2>&1 ||
    { tail -30 "$WORK/libonly-build.log"; return 1; }
  PATH="$bin" "$CMAKE" --install "$WORK/libonly" --prefix "$WORK/libonly-prefix" > /dev/null || return 1
  for t in include/epipolar.h lib/libepipolar.so.1 lib/libepipolar.a lib/pkgconfig/libepipolar.pc \
           lib/cmake/epipolar/epipolarConfig.cmake bin/epipolar; do
    [ -e "$WORK/libonly-prefix/$t" ] || { echo "not installed: $t"; return 1; }
  done
  echo "installed: $(cd "$WORK/libonly-prefix" && find . -type f | sort | tr '\n' ' ')"
  # as a sub-project: the optional parts are off, and one line says so
  mkdir -p "$WORK/sub"
  printf '%s\n' "cmake_minimum_required(VERSION 3.20)" "project(sub C)" \
    "add_subdirectory(\"$WORK/clone\" epipolar)" > "$WORK/sub/CMakeLists.txt"
  PATH="$bin" PKG_CONFIG_LIBDIR="$pc" "$CMAKE" -S "$WORK/sub" -B "$WORK/sub/build" > "$WORK/sub.log" 2>&1 ||
    { cat "$WORK/sub.log"; return 1; }
  grep "sub-project" "$WORK/sub.log" || { echo "no sub-project line"; return 1; }
}

stage_static() {
  sh tests/consumer/static.sh "$BUILD" "$top" "$WORK/static" "$CMAKE" || return 1
}

stage_debian() {
  git clone -q "$top" "$WORK/deb/libepipolar-$version" || return 1
  local deb="$WORK/deb/libepipolar-$version" v
  v=$(cd "$deb" && dpkg-parsechangelog -S Version)
  [ "${v%-*}" = "$version" ] || { echo "debian/changelog is at $v, epipolar.h at $version"; return 1; }
  (cd "$deb" && dpkg-buildpackage -us -uc -b > "$WORK/deb/build.log" 2>&1) ||
    { tail -40 "$WORK/deb/build.log"; return 1; }
  (cd "$WORK/deb" && ls ./*.deb && lintian --fail-on error ./*.changes) || return 1
  trap 'apt-get purge -y -q $DEB_PKGS >/dev/null 2>&1 || true; rm -rf "$WORK"' EXIT
  (cd "$WORK/deb" && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
     ./libepipolar1_*.deb ./libepipolar-dev_*.deb ./epipolar_*.deb ./python3-epipolar_*.deb \
     > "$WORK/deb/install.log") ||
    { cat "$WORK/deb/install.log"; return 1; }
  local c="$WORK/deb/consumer" out
  mkdir -p "$c"
  # the consumer test against the installed packages (no prefix, no paths)
  cc tests/consumer/main.c -o "$c/pc" $(pkg-config --cflags --libs libepipolar) -lm && "$c/pc" || return 1
  "$CMAKE" -S tests/consumer -B "$c/cmake" > "$c/cmake.log" && "$CMAKE" --build "$c/cmake" > "$c/build.log" ||
    { cat "$c/cmake.log" "$c/build.log"; return 1; }
  "$c/cmake/consumer_cmake" && "$c/cmake/consumer_cmake_static" || return 1
  (cd "$c" && epipolar demo > demo.txt) || return 1
  out=$(head -1 "$c/demo.txt")
  echo "installed epipolar: $out; manual: $(man -w epipolar 2>/dev/null || echo /usr/share/man/man1/epipolar.1.gz)"
  # python3-epipolar: Debian's interpreter and numpy, the extension linked to libepipolar.so.1
  (cd "$c" && /usr/bin/python3 -c "$ESTIMATE") || return 1
  /usr/bin/python3 -c "import epipolar; print('python3-epipolar loads', epipolar._epipolar.__file__)" || return 1
  readelf -d /usr/lib/python3/dist-packages/epipolar/_epipolar*.so | grep -q 'NEEDED.*libepipolar\.so\.1' ||
    { echo "python3-epipolar does not link libepipolar.so.1"; return 1; }
  apt-get purge -y -q $DEB_PKGS > /dev/null || return 1
}

stage_java() {
  [ -f LICENSE ] && head -1 LICENSE || return 1
  local jar="$BUILD/bindings/swig/epipolar.jar"
  if [ ! -f "$jar" ]; then
    echo "packaging: no $jar (the Java binding was not built)"; return 1
  fi
  local list
  list=$("$PY" -m zipfile -l "$jar") || return 1
  printf '%s\n' "$list" | grep -E "native/|LICENSE" || return 1
  ctest --test-dir "$BUILD" -R '^java_jar_only$' --output-on-failure || return 1
}

failed=()
for s in $STAGES; do
  t0=$(date +%s)
  if "stage_$s"; then r=ok; else r=FAILED; failed+=("$s"); fi
  echo "packaging: $s $r in $(( $(date +%s) - t0 )) s"
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "packaging: failed stages: ${failed[*]}"
  exit 1
fi
echo "packaging: all stages passed ($STAGES)"
