#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Regenerate the ABI baseline abi/libepipolar.abi from a build of the
# release (see abi/README.md for when this is allowed).
# Usage: abi/update.sh BUILD_DIR   (RelWithDebInfo, gcc, the release commit)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(dirname "$here")
build=${1:?usage: abi/update.sh BUILD_DIR}
lib=$(ls "$build"/libepipolar.so.*.*.* 2>/dev/null | head -n 1)
[ -n "$lib" ] || { echo "no libepipolar.so.X.Y.Z in $build"; exit 1; }
readelf -S "$lib" | grep -q debug_info || { echo "$lib has no debug info (build RelWithDebInfo)"; exit 1; }
# no paths or source locations in the baseline: it must not depend on the
# machine or change when code moves inside a file
abidw --headers-dir "$top/include" --no-corpus-path --no-comp-dir-path --no-show-locs \
  --out-file "$here/libepipolar.abi" "$lib"
echo "abi/libepipolar.abi regenerated from $(basename "$lib"):"
grep -c '<elf-symbol ' "$here/libepipolar.abi" | sed 's/^/  symbols: /'
sed -n "s/.*soname='\([^']*\)'.*/  soname: \1/p" "$here/libepipolar.abi" | head -n 1
