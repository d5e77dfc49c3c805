#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the
# demo (two planar grids, every method side by side, then the reconstruction).
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
bash "$top/.ci/deps.sh"
BUILD=${BUILD_DIR:-$top/build}
cmake -S "$top" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$BUILD" -j"$(nproc)" --target epipolar_cli > /dev/null
"$BUILD/tools/epipolar" demo
