#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# CI stage: the library for small targets (docs/embedded.md). Builds it with
# gcc and with clang at -Os (MinSizeRel), warnings as errors, runs the C
# tests of each build (the stack budget is checked on the gcc build, the
# header modes in both), and prints the size of the library's code and data
# (size(1) over the objects of libepipolar.a: text, data, bss). Prints one
# line with its time.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
bash .ci/deps.sh
JOBS=${JOBS:-$(nproc)}
for cc in gcc clang; do
  b=build-os-$cc
  CC=$cc cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=MinSizeRel -DEPI_WERROR=ON -DEPI_BUILD_TOOLS=OFF \
        -DEPI_BUILD_BENCH=OFF -DEPI_BUILD_FUZZ=OFF -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_JAVA=OFF > /dev/null
  cmake --build "$b" -j"$JOBS" > /dev/null
  # bitid fingerprints the reference build (gcc, RelWithDebInfo, x86-64): other compilers and
  # options round differently
  ctest --test-dir "$b" -j"$JOBS" --output-on-failure -E '^bitid$'
  lib=$(find "$b" -maxdepth 1 -name 'libepipolar.a')
  so=$(find "$b" -maxdepth 1 -name 'libepipolar.so.*.*.*')
  totals=$(size -t "$lib" | tail -1)
  read -r text data bss _ <<< "$totals"
  echo "size ($cc -Os, $(uname -m)): libepipolar.a text $text B, data $data B, bss $bss B;" \
       "libepipolar.so $(stat -c %s "$so") B (with symbols)"
  if [ "$cc" = gcc ]; then
    ctest --test-dir "$b" -R '^stack_budget$' -V | sed -n 's/^[0-9]*: //p' | grep -v 'Test command' | grep -E 'budget|epi_fmat_estimate|epi_recon_run|deepest|largest'
  fi
done
echo "embedded stage: $(( $(date +%s) - t0 )) s"
