#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Usage: check_symbols.sh LIBRARY.so MAPFILE HEADER
# The dynamic exports of the library, the names in the version script and
# the EPI_API declarations of the public header must be the same set.
set -eu
lib=$1 map=$2 header=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
nm -D --defined-only "$lib" | awk '{print $NF}' | sed 's/@.*//' | grep -v '^LIBEPIPOLAR_' | sort -u > "$tmp/exports"
sed 's,/\*.*\*/,,g' "$map" | tr -d ' \t' | grep -E '^[a-z_][a-z0-9_]*;$' | tr -d ';' | sort -u > "$tmp/map"
# declarations: EPI_API <type> [*]name(   possibly across lines; take the word before '('
grep -v '^ *#' "$header" | tr '\n' ' ' | sed 's/EPI_API/\nEPI_API/g' | grep '^EPI_API' \
  | sed -E 's/^EPI_API[^(]*[ *]([a-z_][a-z0-9_]*)[ ]*\(.*/\1/' | sort -u > "$tmp/header"
status=0
for pair in "exports map" "map header" "exports header"; do
  set -- $pair
  if ! diff -u "$tmp/$1" "$tmp/$2" > "$tmp/diff"; then
    echo "symbol sets differ: $1 vs $2"; cat "$tmp/diff"; status=1
  fi
done
n=$(wc -l < "$tmp/exports")
[ "$status" -eq 0 ] && echo "symbols: $n exported = version script = header"
exit $status
