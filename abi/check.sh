#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# ABI gate: compare the built libepipolar.so with the committed baseline.
# Usage: abi/check.sh BUILD_DIR        (a RelWithDebInfo/Debug build: abidiff needs DWARF)
#
# Passes when abidiff finds nothing, or only ADDED functions/variables that
# all carry a version node the baseline does not have (a new
# LIBEPIPOLAR_x.y node in src/libepipolar.map). Fails on any removed or
# changed function, variable or type reachable from the public header
# (abidiff exit bit 8, or bit 4 with a Removed/Changed count), on added
# symbols in an old node, and on a SONAME different from the baseline's.
# The rule for updating the baseline is in abi/README.md.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(dirname "$here")
build=${1:?usage: abi/check.sh BUILD_DIR}
# overridable for abi/selftest.sh, which runs this script on a toy library
baseline=${ABI_BASELINE:-$here/libepipolar.abi}
supp=${ABI_SUPPRESSIONS:-$here/suppressions.txt}
headers=${ABI_HEADERS:-$top/include}
name=${ABI_LIBNAME:-libepipolar}
node=${ABI_NODE:-LIBEPIPOLAR_}
lib=$(ls "$build"/$name.so.*.*.* 2>/dev/null | head -n 1)
[ -n "$lib" ] || { echo "abi: no $name.so.X.Y.Z in $build"; exit 1; }
command -v abidiff > /dev/null || { echo "abi: abidiff missing (Debian package abigail-tools)"; exit 1; }
readelf -S "$lib" | grep -q debug_info || { echo "abi: $lib has no debug info (build RelWithDebInfo)"; exit 1; }

base_soname=$(sed -n "s/.*soname='\([^']*\)'.*/\1/p" "$baseline" | head -n 1)
soname=$(readelf -d "$lib" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')
if [ "$soname" != "$base_soname" ]; then
  echo "abi: FAIL: SONAME $soname, baseline $base_soname: a new major version needs a new baseline (abi/README.md)"
  exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
set +e
abidiff --headers-dir2 "$headers" --suppressions "$supp" --no-added-syms \
  "$baseline" "$lib" > "$tmp/report" 2>&1
rc=$?
abidiff --headers-dir2 "$headers" --suppressions "$supp" "$baseline" "$lib" > "$tmp/full" 2>&1
set -e

if [ "$rc" -eq 0 ] && ! grep -Eq "[1-9][0-9]* Added" "$tmp/full"; then
  echo "abi: identical to the baseline ($(basename "$lib") vs $(basename "$baseline"))"
  exit 0
fi
cat "$tmp/full"
if [ $((rc & 1)) -ne 0 ] || [ $((rc & 2)) -ne 0 ]; then
  echo "abi: FAIL: abidiff could not compare (exit $rc)"; exit 1
fi
if [ $((rc & 8)) -ne 0 ]; then
  echo "abi: FAIL: incompatible change (removed or changed symbol or type)"; exit 1
fi
# bit 4 alone: read the summary lines (the report without added symbols)
if grep -Eq '[1-9][0-9]* Removed|[1-9][0-9]* Changed|[1-9][0-9]* (removed|changed)' "$tmp/report"; then
  echo "abi: FAIL: a function, variable or type was removed or changed"; exit 1
fi
# added symbols must be in a version node the baseline does not know
sed -n "s/.*version='\(${node}[^']*\)'.*/\1/p" "$baseline" | sort -u > "$tmp/old_nodes"
grep -Eo "\\{[a-z_0-9]+@@?${node}[0-9.]+\\}" "$tmp/full" | sed 's/.*@@*//; s/}//' | sort -u > "$tmp/added_nodes" || true
if [ ! -s "$tmp/added_nodes" ] && grep -Eq "[1-9][0-9]* Added" "$tmp/full"; then
  echo "abi: FAIL: added symbols without a version node"; exit 1
fi
if comm -12 "$tmp/old_nodes" "$tmp/added_nodes" | grep -q .; then
  echo "abi: FAIL: symbols added to an existing node ($(comm -12 "$tmp/old_nodes" "$tmp/added_nodes" | tr '\n' ' '))"
  echo "     add a new node LIBEPIPOLAR_x.y in src/libepipolar.map for them"
  exit 1
fi
echo "abi: compatible: only additions, in new node(s) $(tr '\n' ' ' < "$tmp/added_nodes")"
exit 0
