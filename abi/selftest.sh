#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Proves that abi/check.sh fails when it must: a toy library (two
# functions, an enum, a version script) gets a baseline, then variants are
# built and checked. Each line states the expected verdict.
# Usage: abi/selftest.sh   (needs cc, abidw, abidiff; takes a few seconds)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc=${CC:-cc}

# $1 = variant name; writes $tmp/$1/{include/toy.h, toy.c, toy.map} and builds libtoy.so.1.0.0
build() {
  d=$tmp/$1
  mkdir -p "$d/include"
  enumv=${ENUMV:-"TOY_A = 1, TOY_B = 2"}
  gtype=${GTYPE:-size_t}
  {
    echo '#include <stddef.h>'
    echo "typedef enum toy_key { $enumv } toy_key;"
    [ -n "${NO_F:-}" ] || echo 'int toy_f(int x, toy_key k);'
    echo "double toy_g(const double *p, $gtype n);"
    [ -n "${EXTRA:-}" ] && echo 'int toy_h(void);'
    true
  } > "$d/include/toy.h"
  {
    echo '#include "toy.h"'
    [ -n "${NO_F:-}" ] || echo 'int toy_f(int x, toy_key k) { return x + (int)k; }'
    echo "double toy_g(const double *p, $gtype n) { return n ? p[0] : 0.0; }"
    [ -n "${EXTRA:-}" ] && echo 'int toy_h(void) { return 7; }'
    true
  } > "$d/toy.c"
  syms='toy_g;'
  [ -n "${NO_F:-}" ] || syms="toy_f; $syms"
  if [ "${EXTRA:-}" = old ]; then
    echo "TOY_1.0 { global: $syms toy_h; local: *; };" > "$d/toy.map"
  elif [ "${EXTRA:-}" = new ]; then
    printf 'TOY_1.0 { global: %s local: *; };\nTOY_1.1 { global: toy_h; } TOY_1.0;\n' "$syms" > "$d/toy.map"
  else
    echo "TOY_1.0 { global: $syms local: *; };" > "$d/toy.map"
  fi
  $cc -g -O0 -shared -fPIC -I"$d/include" -Wl,--version-script="$d/toy.map" -Wl,-soname,libtoy.so.1 \
    -o "$d/libtoy.so.1.0.0" "$d/toy.c"
}

check() { # $1 variant, $2 expected verdict (pass|fail)
  if ABI_BASELINE=$tmp/base.abi ABI_HEADERS=$tmp/$1/include ABI_LIBNAME=libtoy ABI_NODE=TOY_ \
     ABI_SUPPRESSIONS=$here/suppressions.txt sh "$here/check.sh" "$tmp/$1" > "$tmp/$1.log" 2>&1; then
    got=pass
  else
    got=fail
  fi
  if [ "$got" = "$2" ]; then
    echo "abi selftest: $1: $got (expected): $(tail -n 1 "$tmp/$1.log")"
  else
    echo "abi selftest: $1: $got, expected $2"; cat "$tmp/$1.log"; status=1
  fi
}

status=0
build base
abidw --headers-dir "$tmp/base/include" --no-corpus-path --no-comp-dir-path --no-show-locs \
  --out-file "$tmp/base.abi" "$tmp/base/libtoy.so.1.0.0"
check base pass
EXTRA=new build added-new-node;               check added-new-node pass
EXTRA=old build added-old-node;               check added-old-node fail
ENUMV="TOY_A = 1, TOY_B = 2, TOY_C = 3" build enum-added; check enum-added pass
ENUMV="TOY_A = 1, TOY_B = 5" build enum-changed;          check enum-changed fail
GTYPE=int build param-changed;                check param-changed fail
NO_F=1 build removed;                         check removed fail
exit $status
