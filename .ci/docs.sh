#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The API reference: the C reference by Doxygen from the comments of
# include/epipolar.h and the Python reference by Sphinx autodoc from the
# docstrings, into build/docs/html (c/ and python/); warnings are errors.
# Runs after .ci/test.sh (the Python test environment, with the package
# installed, is build/bindings/python/venv).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
if ! command -v doxygen >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq doxygen >/dev/null
fi
out=build/docs
rm -rf "$out/doxygen" "$out/html"
mkdir -p "$out/html"
doxygen docs/reference/Doxyfile
cp -r "$out/doxygen/html" "$out/html/c"
py=build/bindings/python/venv/bin/python
if [ ! -x "$py" ]; then
  echo "docs: $py missing (run .ci/test.sh first)" >&2
  exit 1
fi
"$py" -m pip install -q "sphinx>=5"
"$py" -m sphinx -W --keep-going -q -b html docs/reference/python "$out/html/python"
echo "docs: C and Python reference in $out/html, $(( $(date +%s) - start )) s"
