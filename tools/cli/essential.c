/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epipolar essential --K1 ... [--K2 ...] [OPTIONS] POINTS: the essential
 * matrix with known cameras (epi_emat: robust 5-point search and the
 * optimal refit, docs/calibrated.md). Prints E, the pose R, t (X2 = R X1 +
 * t, |t| = 1), the inliers, sigma and the 6 x 6 covariance of (w, t).
 * Every epi_emat parameter is an option (--robust, --threshold, --seed,
 * ...: `epipolar params`).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "estargs.h"

static const char usage[] =
    "usage: epipolar essential --K1 fx,fy,cx,cy[,skew]|FILE [--K2 ...] [--robust METHOD] [--threshold PX]\n"
    "                          [--seed S] [--inliers FILE] [--PARAMETER VALUE ...] POINTS\n"
    "  POINTS: a text file of x1 y1 x2 y2 lines (pixels), or - for standard input; the options are the\n"
    "  parameters of epi_emat (`epipolar params`), 'robust_' dropped where it leads.\n";

static void info_line(const epi_emat *e, const char *label, epi_emat_info key, const char *fmt)
{
    double v;
    if (epi_emat_get_info(e, key, &v) == EPI_OK) {
        printf("%-15s", label);
        printf(fmt, v);
        putchar('\n');
    }
}

static int report(const epi_emat *e, epi_status st, const double E[9], const epi_cli_input *in,
                  const epi_cli_est_args *a, unsigned char *mask)
{
    double R[9], t[3], cov[36];
    printf("Input          %zu correspondences from %s\n", in->n, in->source);
    printf("Status         %s\n", epi_status_message(st));
    if (st != EPI_OK && epi_emat_last_message(e)[0])
        printf("               %s\n", epi_emat_last_message(e));
    printf("E              (y2^T E y1 = 0, y = K^-1 x; unit Frobenius norm)\n");
    epi_cli_print_mat(stdout, "  ", E);
    if (epi_emat_pose(e, R, t) == EPI_OK) {
        printf("R              (X2 = R X1 + t)\n");
        epi_cli_print_mat(stdout, "  ", R);
        printf("t              [ %.8f %.8f %.8f ]\n", t[0], t[1], t[2]);
    }
    if (epi_emat_inliers(e, mask, in->n) == EPI_OK)
        epi_cli_print_mask_summary(mask, in->n);
    info_line(e, "In front", EPI_EMAT_INFO_IN_FRONT, "%.0f inliers in front of both cameras");
    info_line(e, "Threshold", EPI_EMAT_INFO_ROBUST_THRESHOLD, "%.6g px (Sampson distance)");
    info_line(e, "Trials", EPI_EMAT_INFO_TRIALS, "%.0f samples of 5");
    info_line(e, "Residual J", EPI_EMAT_INFO_RESIDUAL, "%.6g px^2 (Sampson error sum over the inliers)");
    info_line(e, "Sigma", EPI_EMAT_INFO_SIGMA, "%.6g px (sqrt(J / (inliers - 5)))");
    info_line(e, "Iterations", EPI_EMAT_INFO_ITERATIONS, "%.0f of the refit");
    if (epi_emat_covariance(e, cov) == EPI_OK) {
        printf("Covariance     (w, t): w the rotation vector of the error (rad), t the unit translation\n");
        epi_cli_print_square("  ", cov, 6);
    } else {
        printf("Covariance     none (the result is not a refit, or has no redundancy)\n");
    }
    return a->inliers ? epi_cli_write_mask(a->inliers, mask, in->n) : EPI_EXIT_OK;
}

int epi_cli_essential(int argc, char **argv)
{
    epi_cli_est_args a;
    epi_cli_input in;
    epi_emat *e;
    double E[9];
    unsigned char *mask;
    epi_status st = EPI_OK;
    int i, rc;
    memset(&a, 0, sizeof a);
    a.command = "essential";
    a.handle = "epi_emat";
    a.usage = usage;
    rc = epi_cli_est_args_parse(&a, argc, argv);
    if (rc != 0)
        return rc < 0 ? EPI_EXIT_OK : rc;
    if (!a.has_K[0]) {
        fprintf(stderr, "epipolar essential: --K1 is required (the camera matrix; --K2 too if it differs)\n%s", usage);
        return EPI_EXIT_USAGE;
    }
    if ((rc = epi_cli_est_load(&a, &in)) != 0)
        return rc;
    e = epi_emat_create();
    mask = (unsigned char *)malloc(in.n + 1);
    if (e == NULL || mask == NULL) {
        fprintf(stderr, "epipolar essential: out of memory\n");
        rc = EPI_EXIT_FAILED;
    }
    for (i = 0; rc == 0 && i < a.n_set; i++)
        if ((st = epi_emat_set_param(e, (epi_emat_param)a.keys[i], a.values[i])) < 0)
            rc = epi_cli_est_fail("essential", st, epi_emat_last_message(e));
    if (rc == 0) {
        st = epi_emat_estimate(e, in.x1, in.x2, in.n, a.K, a.K + 9, E);
        rc = st < 0 ? epi_cli_est_fail("essential", st, epi_emat_last_message(e)) : report(e, st, E, &in, &a, mask);
    }
    free(mask);
    epi_emat_free(e);
    epi_cli_input_free(&in);
    return rc;
}
