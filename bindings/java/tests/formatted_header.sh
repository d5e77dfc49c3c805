#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The Java binding must not depend on the layout of include/epipolar.h: a
# copy of the source tree whose header went through clang-format (STYLE, a
# clang-format style: Google, LLVM, ...) builds the library and the Java
# binding, and the Java tests pass against it; the generated interface
# (epipolar_gen.i and the Java enums) is the same as that of REFERENCE_DIR,
# the bindings/swig build directory of the unformatted header.
#   formatted_header.sh SOURCE_DIR WORK_DIR CMAKE JUNIT_JAR STYLE REFERENCE_DIR
# Exit 77 (skipped) without clang-format.
set -eu
src=$1 work=$2 cmake=$3 junit=$4 style=$5 ref=$6
if ! command -v clang-format >/dev/null 2>&1; then
    echo "clang-format not found: skipped"
    exit 77
fi
rm -rf "$work"
mkdir -p "$work/src"
tar -C "$src" --exclude='./build*' --exclude='./.git' -cf - . | tar -C "$work/src" -xf -
h="$work/src/include/epipolar.h"
clang-format --style="$style" -i "$h"
if cmp -s "$src/include/epipolar.h" "$h"; then
    echo "clang-format --style=$style left epipolar.h unchanged: the test proves nothing" >&2
    exit 1
fi
echo "clang-format --style=$style: $(diff "$src/include/epipolar.h" "$h" | grep -c '^>') lines of epipolar.h rewritten"
"$cmake" -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DEPI_WERROR=ON \
    -DEPI_BUILD_PYTHON=OFF -DEPI_BUILD_FUZZ=OFF -DEPI_BUILD_BENCH=OFF -DEPI_BUILD_TOOLS=OFF \
    -DEPI_JUNIT_JAR="$junit" -DEPI_SHARED_DATA="$work/no-data" >"$work/configure.log" 2>&1 ||
    { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/build" -j2 --target epipolar_java_tests epi_java_reference >"$work/build.log" 2>&1 ||
    { tail -50 "$work/build.log"; exit 1; }
gen="$work/build/bindings/swig"
if ! diff "$ref/epipolar_gen.i" "$gen/epipolar_gen.i" || ! diff -r "$ref/java-enums" "$gen/java-enums"; then
    echo "the formatted header gives another SWIG interface" >&2
    exit 1
fi
echo "epipolar_gen.i and the Java enums: identical to those of the unformatted header"
cd "$work/build"
ctest -L java -E 'installed|example|MertonCollege|formatted_header' --output-on-failure
