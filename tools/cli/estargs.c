/* SPDX-License-Identifier: BSD-3-Clause */
/* The command line of `epipolar essential` and `epipolar homography`: a
 * POINTS file (or -), --K1/--K2 (cameras.c), --inliers FILE, and every
 * parameter of the estimator's handle as an option by the library's table
 * (epi_cli_param_option), so names, choices and bounds are the library's. */
#include <stdio.h>
#include <string.h>

#include "estargs.h"

static int usage_error(const epi_cli_est_args *a, const char *msg)
{
    fprintf(stderr, "epipolar %s: %s\n%s", a->command, msg, a->usage);
    return EPI_EXIT_USAGE;
}

int epi_cli_est_args_parse(epi_cli_est_args *a, int argc, char **argv)
{
    int i;
    char err[640];
    for (i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
            fputs(a->usage, stdout);
            printf("\nThe parameters (option --NAME, or --NAME without robust_), from the library:\n");
            epi_cli_params_print(a->handle);
            return -1;
        } else if (strcmp(s, "-") == 0 || s[0] != '-') {
            if (a->file != NULL)
                return usage_error(a, "one POINTS file only");
            a->file = s;
        } else if (s[1] == '-' && i + 1 < argc) {
            const char *name = s + 2, *val = argv[++i];
            if (strcmp(name, "K1") == 0 || strcmp(name, "K2") == 0) {
                int k = name[1] - '1';
                char why[512];
                if (epi_cli_camera_parse(val, a->K + 9 * k, why, sizeof why) < 0) {
                    snprintf(err, sizeof err, "--%s: %s", name, why);
                    return usage_error(a, err);
                }
                a->has_K[k] = 1;
            } else if (strcmp(name, "inliers") == 0) {
                a->inliers = val;
            } else if (a->n_set >= EPI_CLI_EST_MAX_SET) {
                return usage_error(a, "too many options");
            } else if (epi_cli_param_option(a->handle, name, val, &a->keys[a->n_set], &a->values[a->n_set], err,
                                            sizeof err) < 0) {
                return usage_error(a, err);
            } else {
                a->n_set++;
            }
        } else {
            snprintf(err, sizeof err, "unknown option or missing value '%s'", s);
            return usage_error(a, err);
        }
    }
    if (a->file == NULL)
        return usage_error(a, "no POINTS file (a text file of x1 y1 x2 y2 lines, or - for standard input)");
    if (a->has_K[1] && !a->has_K[0])
        return usage_error(a, "--K2 needs --K1");
    if (a->has_K[0] && !a->has_K[1])
        memcpy(a->K + 9, a->K, 9 * sizeof(double)); /* one camera for both images */
    return 0;
}

int epi_cli_est_load(const epi_cli_est_args *a, epi_cli_input *in)
{
    epi_cli_opts o;
    memset(&o, 0, sizeof o);
    o.file = a->file;
    return epi_cli_load_input(&o, in);
}

void epi_cli_print_square(const char *indent, const double *m, int n)
{
    int r, c;
    for (r = 0; r < n; r++) {
        printf("%s[", indent);
        for (c = 0; c < n; c++)
            printf(" %12.5e", m[n * r + c]);
        printf(" ]\n");
    }
}

void epi_cli_print_mask_summary(const unsigned char *mask, size_t n)
{
    size_t i, m = 0;
    for (i = 0; i < n; i++)
        m += mask[i] != 0;
    printf("Inliers        %zu of %zu correspondences\n", m, n);
    printf("Mask           ");
    for (i = 0; i < n && i < 200; i++)
        putchar(mask[i] ? '1' : '0');
    printf("%s\n", n > 200 ? " ... (all of it with --inliers FILE)" : "");
}

int epi_cli_est_fail(const char *command, epi_status st, const char *message)
{
    fprintf(stderr, "epipolar %s: %s (%s)%s%s\n", command, epi_status_message(st), epi_status_name(st),
            message[0] ? ": " : "", message);
    if (epi_cli_status_advice(st)[0])
        fprintf(stderr, "  what to do: %s\n", epi_cli_status_advice(st));
    return st == EPI_E_INVALID_CAMERA ? EPI_EXIT_USAGE : EPI_EXIT_FAILED;
}
