#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Branch coverage of src/ by the C tests (Check suites, reliability gates,
# fuzz corpus replay, CLI tests), measured with gcc --coverage and gcovr.
# Usage: tests/reliability/coverage.sh [BUILD_DIR] (default build-cov)
# The EPI_TESTING build includes the allocation-failure loop, so the
# out-of-memory paths count. Prints the gcovr summary and per-file table.
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build-cov}
cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS="--coverage -O0 -fprofile-update=atomic" \
  -DEPI_TESTING=ON -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_JAVA=OFF -DEPI_BUILD_BENCH=OFF > /dev/null
cmake --build "$build" -j"$(nproc)" > "$build.log" 2>&1 || { tail -n 30 "$build.log"; exit 1; }
find "$build" -name '*.gcda' -delete
# every C test; the consumer test builds its own program outside the tree
ctest --test-dir "$build" -j"$(nproc)" -E '^consumer$' > "$build/ctest.log" 2>&1 || {
  echo "note: some tests failed (coverage is still measured):"; grep -E 'Failed|\*\*\*' "$build/ctest.log" || true; }
# Only the shared library's objects: each source is also compiled into the
# static library, whose counters the static-linked tests fill; gcovr
# merges both object sets of the same source.
gcovr -r "$top" --object-directory "$build" --filter "$top/src/" --branches \
  --exclude-unreachable-branches --print-summary
