#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: test_jar_only.sh JAVA JAR EXAMPLE.java WORK_DIR
# Runs the Java example (as a source file) with a copy of epipolar.jar alone
# in an empty directory on the class path: no library path, no installed
# JNI library next to it, so NativeLibrary must load the one inside the jar.
set -eu
java=$1 jar=$2 example=$3 work=$4
rm -rf "$work"
mkdir -p "$work/lib"
cp "$jar" "$work/lib/epipolar.jar"
unset EPIPOLAR_JNI_LIBRARY LD_LIBRARY_PATH
cd "$work"
ls lib
exec "$java" -Xcheck:jni -cp "$work/lib/epipolar.jar" "$example"
