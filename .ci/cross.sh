#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# CI stage: cross-build the library and the C test suite for arm64 and
# armhf with Debian's cross compilers and multiarch LAPACKE, and run the C
# tests (ctest) under qemu-user (ARCHES="arm64" for one of them). Prints one
# line with the time of each architecture. Run as root (or with sudo).
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
ARCHES=${ARCHES:-arm64 armhf}
JOBS=${JOBS:-2}

triplet() {
  case "$1" in
    arm64) echo aarch64-linux-gnu ;;
    armhf) echo arm-linux-gnueabihf ;;
    *) echo "unknown architecture $1" >&2; exit 2 ;;
  esac
}

export DEBIAN_FRONTEND=noninteractive
pkgs=(cmake pkg-config python3 qemu-user)
for a in $ARCHES; do
  pkgs+=("crossbuild-essential-$a" "liblapacke-dev:$a" "check:$a")
done
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  for a in $ARCHES; do $SUDO dpkg --add-architecture "$a"; done
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

for a in $ARCHES; do
  t0=$(date +%s)
  b=build-cross-$a
  # the C library and C tests: no CLI (its tests are Python), bindings, benchmarks or fuzz replays
  cmake -S . -B "$b" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/linux-cross.cmake -DEPI_TRIPLET="$(triplet "$a")" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEPI_WERROR=ON -DEPI_BUILD_TOOLS=OFF -DEPI_BUILD_BENCH=OFF \
        -DEPI_BUILD_FUZZ=OFF -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_JAVA=OFF
  cmake --build "$b" -j"$JOBS"
  t1=$(date +%s)
  # consumer builds a host program against the installed library: not for a cross build.
  # Check's per-test time limits are for native speed: qemu-user is several times slower.
  # bitid fingerprints the x86-64 reference build: another architecture rounds differently.
  # armhf also leaves out the two longest suites under emulation (check_accuracy,
  # check_recon: half of its time), which run natively and under arm64, to keep
  # the stage within CI's time; CROSS_FULL=1 runs them there too.
  skip='consumer|bitid'
  if [ "$a" = armhf ] && [ -z "${CROSS_FULL:-}" ]; then skip="$skip|check_accuracy|check_recon"; fi
  st=0
  CK_TIMEOUT_MULTIPLIER=${CK_TIMEOUT_MULTIPLIER:-10} \
    ctest --test-dir "$b" -j"$JOBS" --output-on-failure -E "^($skip)\$" || st=$?
  t2=$(date +%s)
  echo "cross $a: build $((t1 - t0)) s, ctest under $(basename "$(grep -m1 '^EPI_QEMU:' "$b/CMakeCache.txt" | cut -d= -f2)") $((t2 - t1)) s, total $((t2 - t0)) s$([ "$st" -eq 0 ] || echo ", FAILED")"
  [ "$st" -eq 0 ] || exit "$st"
done
