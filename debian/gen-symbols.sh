#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: gen-symbols.sh src/libepipolar.map > debian/libepipolar1.symbols
# The dpkg symbols file of libepipolar1, from the linker version script (the
# one list of exported symbols): each node LIBEPIPOLAR_X.Y and each symbol in
# it are first in upstream version X.Y.0.
set -eu
map=$1
echo "libepipolar.so.1 libepipolar1 #MINVER#"
echo "* Build-Depends-Package: libepipolar-dev"
sed -e 's|/\*.*\*/||' "$map" | awk '
  /^[[:space:]]*\/\*/ { incomment = 1 }
  incomment { if ($0 ~ /\*\//) incomment = 0; next }
  /^LIBEPIPOLAR_[0-9]+\.[0-9]+[[:space:]]*\{/ {
    node = $1; sub(/\{.*/, "", node)
    ver = node; sub(/^LIBEPIPOLAR_/, "", ver)
    printf " %s@%s %s.0\n", node, node, ver
    next
  }
  node != "" && /^[[:space:]]*epi_[A-Za-z0-9_]+[[:space:]]*;/ {
    sym = $1; sub(/;.*/, "", sym)
    printf " %s@%s %s.0\n", sym, node, ver
  }'
