#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: static.sh BUILD_DIR SOURCE_DIR WORK_DIR CMAKE
# The README's C example as a fully static program (-static), linked once
# from `pkg-config --static --libs libepipolar` and once from the CMake
# package's epipolar::epipolar_static, against an installed copy of the
# build. Both run on the demo's correspondences (`epipolar demo`) and must
# print what the same example linked to the shared library prints.
# Exits 77 (skipped) when this machine cannot link static C programs at all.
set -eu
build=$1 src=$2 work=$3 cmake=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"
prefix="$work/prefix"
"$cmake" --install "$build" --prefix "$prefix" > install.log
libdir=$(ls -d "$prefix"/lib*/pkgconfig | head -n1)
libdir=${libdir%/pkgconfig}
export PKG_CONFIG_PATH="$libdir/pkgconfig"

printf 'int main(void) { return 0; }\n' > probe.c
if ! cc -static probe.c -o probe 2> probe.log; then
  echo "static.sh: this machine cannot link static programs (no libc.a: install libc6-dev)"
  exit 77
fi

# the example, taken from the README's "### C" section
sed -n '/^### C$/,/^### /p' "$src/README.md" | sed -n '/^```c$/,/^```$/p' | sed '1d;$d' > example.c
grep -q 'epi_fmat_estimate' example.c || { echo "static.sh: no C example found in README.md"; exit 1; }
"$build/tools/epipolar" demo > demo.log
test -s epipolar-demo.txt

cflags=$(pkg-config --cflags libepipolar)
cc $cflags example.c -o example_shared $(pkg-config --libs libepipolar)
LD_LIBRARY_PATH="$libdir" ./example_shared < epipolar-demo.txt > expected.txt

static_libs=$(pkg-config --static --libs libepipolar)
echo "pkg-config --static --libs libepipolar: $static_libs"
cc -static $cflags -DEPI_STATIC example.c -o example_pc_static $static_libs
"$cmake" -S "$src/tests/consumer/static" -B cmake-build -DCMAKE_PREFIX_PATH="$prefix" \
  -DEXAMPLE="$work/example.c" > cmake.log
"$cmake" --build cmake-build > cmake-build.log || { cat cmake-build.log; exit 1; }

status=0
for exe in ./example_pc_static ./cmake-build/example_static; do
  if file "$exe" 2>/dev/null | grep -q 'dynamically linked'; then
    echo "static.sh: $exe is dynamically linked"; status=1
  fi
  "$exe" < epipolar-demo.txt > out.txt
  if ! cmp -s out.txt expected.txt; then
    echo "static.sh: $exe printed something else than the shared build:"; cat out.txt; status=1
  fi
done
cat expected.txt
[ $status -eq 0 ] && echo "static consumer: pkg-config --static and epipolar::epipolar_static programs are static and print the same"
exit $status
