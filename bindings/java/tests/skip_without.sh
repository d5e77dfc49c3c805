#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Run a test only when a path exists: exit 77 (ctest "skipped") otherwise.
#   skip_without.sh PATH COMMAND...
path=$1
shift
if [ ! -e "$path" ]; then
    echo "skipped: $path not found"
    exit 77
fi
exec "$@"
