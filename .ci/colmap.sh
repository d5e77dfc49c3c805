#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# COLMAP end to end (docs/scale.md): pycolmap from the package index extracts
# SIFT features of the Merton College I images and matches them without
# verification; COLMAP's geometric verification and epipolar.colmap's run on
# two copies of the database and COLMAP's incremental mapper on each
# (bench/python/colmap_e2e.py --check: ours registers every image COLMAP
# registers, with a mean reprojection error no higher). Needs the build tree
# of .ci/test.sh. The virtual environment and pip's downloads are cached
# under ${XDG_CACHE_HOME:-$HOME/.cache}/epipolar-ci (outside the clone).
# Skips (exit 0, says so) without the data or without network access to PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
BUILD=${BUILD_DIR:-build}
DATA=${EPI_SHARED_DATA:-$PWD/../shared/data}/merton_college_1/images
CACHE=${XDG_CACHE_HOME:-$HOME/.cache}/epipolar-ci
VENV=$CACHE/colmap-venv
if [ ! -d "$DATA" ]; then
  echo "colmap: $DATA not found: skipped"; exit 0
fi
mkdir -p "$CACHE"
export PIP_CACHE_DIR=$CACHE/pip PIP_DISABLE_PIP_VERSION_CHECK=1
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
if ! "$VENV/bin/python" -m pip install -q --prefer-binary "pycolmap>=3.12" numpy "cffi>=1.12" setuptools wheel; then
  echo "colmap: cannot install pycolmap from the package index: skipped"; exit 0
fi
PKG_CONFIG_PATH=$PWD/$BUILD/bindings/python/pkgconfig EPIPOLAR_BUILD_BASE=$PWD/$BUILD/colmap-e2e/setuptools \
  "$VENV/bin/python" -m pip install -q --no-build-isolation --no-deps --force-reinstall ./bindings/python
rc=0
(cd "$BUILD" && "$VENV/bin/python" ../bench/python/colmap_e2e.py --images "$DATA" --threads 2 --max-features 2048 \
   --cli "$PWD/tools/epipolar" --check) || rc=$?
echo "colmap: end to end on Merton College I, exit $rc, $(( $(date +%s) - start )) s"
[ "$rc" = 0 ] || [ "$rc" = 77 ]
