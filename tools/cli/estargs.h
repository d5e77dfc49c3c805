/* SPDX-License-Identifier: BSD-3-Clause */
/* Command line and output helpers of `epipolar essential` and `epipolar homography` (estargs.c). */
#ifndef EPI_CLI_ESTARGS_H
#define EPI_CLI_ESTARGS_H

#include "cli.h"

#define EPI_CLI_EST_MAX_SET 32

typedef struct epi_cli_est_args {
    const char *command, *handle, *usage; /* set by the caller */
    const char *file;
    const char *inliers;                  /* --inliers FILE: the mask, one 1/0 line per correspondence */
    int has_K[2];
    double K[18];
    int n_set;
    int keys[EPI_CLI_EST_MAX_SET];
    double values[EPI_CLI_EST_MAX_SET];
} epi_cli_est_args;

/** @return 0, an exit code (> 0, printed), or -1 after --help (exit 0). */
int epi_cli_est_args_parse(epi_cli_est_args *a, int argc, char **argv);
/** The POINTS file. @return 0 or an exit code (printed). */
int epi_cli_est_load(const epi_cli_est_args *a, epi_cli_input *in);
void epi_cli_print_square(const char *indent, const double *m, int n);
void epi_cli_print_mask_summary(const unsigned char *mask, size_t n);
/** The library's failure, printed. @return the exit code. */
int epi_cli_est_fail(const char *command, epi_status st, const char *message);

#endif
