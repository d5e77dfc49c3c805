#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The README's first command: install what is missing, build, and run the
# demo (two planar grids, every method side by side, then the reconstruction).
# The demo writes epipolar-demo.{txt,svg,ply} to the current directory.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
bash "$top/.ci/deps.sh"
BUILD=${BUILD_DIR:-$top/build}
mkdir -p "$BUILD"
log="$BUILD/demo-build.log"
echo "Building libepipolar and the epipolar tool in $BUILD ..."
# The same configuration as .ci/test.sh (minus -Werror), so that the two
# commands can share one build folder.
if ! { cmake -S "$top" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo &&
       cmake --build "$BUILD" -j"$(nproc)" --target epipolar_cli; } > "$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "demo.sh: the build failed; the whole log is in $log" >&2
  exit 1
fi
echo "Running $BUILD/tools/epipolar demo"
echo
"$BUILD/tools/epipolar" demo
