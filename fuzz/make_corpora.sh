#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Regenerate the seed corpora fuzz/corpora/<target>/seed-* from synthetic
# data. Usage: fuzz/make_corpora.sh BUILD_DIR   (a configured build tree)
# Regression inputs (regress-*) are kept; old seeds are replaced.
set -eu
build=$1
here=$(cd "$(dirname "$0")" && pwd)
cmake --build "$build" --target epi_make_seeds > /dev/null
find "$here/corpora" -name 'seed-*' -type f -delete 2>/dev/null || true
mkdir -p "$here/corpora"
"$build/fuzz/epi_make_seeds" "$here/corpora"
for d in "$here"/corpora/*/; do
  printf '%s: %s seeds, %s regression inputs\n' "$(basename "$d")" \
    "$(find "$d" -name 'seed-*' | wc -l)" "$(find "$d" -name 'regress-*' | wc -l)"
done
