#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: run.sh BUILD_DIR CONSUMER_SRC WORK_DIR CMAKE
# Install the build into WORK_DIR/prefix, then build and run the consumer
# program with pkg-config and with find_package (shared and static).
set -eu
build=$1 src=$2 work=$3 cmake=$4
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"
libdir=$(ls -d "$prefix"/lib*/pkgconfig | head -n1)
libdir=${libdir%/pkgconfig}
export PKG_CONFIG_PATH="$libdir/pkgconfig"
# the .pc file records the configured prefix; point it at this one
cc_flags=$(pkg-config --define-variable=prefix="$prefix" --cflags libepipolar)
ld_flags=$(pkg-config --define-variable=prefix="$prefix" --libs libepipolar)
cc $cc_flags "$src/main.c" -o "$work/consumer_pc" $ld_flags -lm
LD_LIBRARY_PATH="$libdir" "$work/consumer_pc"
static_flags=$(pkg-config --define-variable=prefix="$prefix" --static --libs libepipolar)
cc $cc_flags -DEPI_STATIC "$src/main.c" -o "$work/consumer_pc_static" "$libdir/libepipolar.a" $(echo "$static_flags" | sed 's/-lepipolar//') -lm
"$work/consumer_pc_static"
"$cmake" -S "$src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/cmake.log"
"$cmake" --build "$work/cmake-build" > "$work/cmake-build.log"
LD_LIBRARY_PATH="$libdir" "$work/cmake-build/consumer_cmake"
"$work/cmake-build/consumer_cmake_static"
echo "consumer: pkg-config and find_package builds work"
