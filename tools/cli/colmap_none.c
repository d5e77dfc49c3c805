/* SPDX-License-Identifier: BSD-3-Clause */
/* colmap-verify in a build without libsqlite3: it says so. */
#include "cli.h"

int epi_cli_colmap_verify(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "epipolar: colmap-verify: this build has no SQLite (install libsqlite3-dev and rebuild), "
                    "or use python -m epipolar.colmap\n");
    return EPI_EXIT_USAGE;
}
