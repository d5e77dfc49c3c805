#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Install the build tree into a scratch prefix and run the Java example from
# there, with no library path: NativeLibrary must find libepipolar_jni.so
# from the installed jar's location, and the JNI library libepipolar.so
# through its RPATH.
#   run_installed.sh CMAKE BUILD_DIR PREFIX JAVA EXAMPLE_JAR JAR_DIR
set -eu
cmake=$1 build=$2 prefix=$3 java=$4 example=$5 jardir=$6
rm -rf "$prefix"
mkdir -p "$prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$prefix/install.log"
unset EPIPOLAR_JNI_LIBRARY LD_LIBRARY_PATH
exec "$java" -Xcheck:jni -cp "$prefix/$jardir/epipolar.jar:$example" FundamentalExample
