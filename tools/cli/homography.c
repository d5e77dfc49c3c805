/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epipolar homography [--method dlt|optimal|gold_standard] [--robust ...]
 * [--K1 ... [--K2 ...]] POINTS: the homography x2 ~ H x1 (epi_hmat,
 * docs/homography.md). Prints H, the inliers, sigma and the 9 x 9
 * covariance of the unit-norm H; with cameras also the motion and plane
 * from H (epi_hmat_decompose on the inliers: R, t/d, n and the number of
 * physically valid solutions), or the rotation when H is one
 * (epi_hmat_rotation). Every epi_hmat parameter is an option.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "estargs.h"

static const char usage[] =
    "usage: epipolar homography [--method METHOD] [--robust METHOD] [--threshold PX] [--seed S]\n"
    "                           [--K1 fx,fy,cx,cy[,skew]|FILE [--K2 ...]] [--inliers FILE] [--PARAMETER VALUE ...]\n"
    "                           POINTS\n"
    "  POINTS: a text file of x1 y1 x2 y2 lines (pixels), or - for standard input; the options are the\n"
    "  parameters of epi_hmat (`epipolar params`), 'robust_' dropped where it leads.\n";

static void info_line(const epi_hmat *h, const char *label, epi_hmat_info key, const char *fmt)
{
    double v;
    if (epi_hmat_get_info(h, key, &v) == EPI_OK) {
        printf("%-15s", label);
        printf(fmt, v);
        putchar('\n');
    }
}

/* R, t/d and n from H and the cameras, on the inliers */
static void motion(const double H[9], const epi_cli_est_args *a, const epi_cli_input *in, const unsigned char *mask)
{
    double R[18], t[6], nrm[6], *p;
    size_t i, k = 0, m = 0;
    int c, count = 0;
    epi_status st;
    for (i = 0; i < in->n; i++)
        m += mask[i] != 0;
    p = (double *)malloc(4 * m * sizeof(double) + 1);
    if (p == NULL)
        return;
    for (i = 0; i < in->n; i++)
        if (mask[i]) {
            memcpy(p + 2 * k, in->x1 + 2 * i, 2 * sizeof(double));
            memcpy(p + 2 * (m + k), in->x2 + 2 * i, 2 * sizeof(double));
            k++;
        }
    st = epi_hmat_decompose(H, a->K, a->K + 9, p, p + 2 * m, m, R, t, nrm, &count);
    free(p);
    if (st >= 0) {
        printf("Solutions      %d (X2 = R X1 + t, plane n^T X1 = d: t/d and the unit normal n)%s\n", count,
               count > 1 ? "; the data cannot resolve the two-fold ambiguity" : "");
        for (c = 0; c < count; c++) {
            printf("R[%d]\n", c + 1);
            epi_cli_print_mat(stdout, "  ", R + 9 * c);
            printf("t/d[%d]         [ %.8f %.8f %.8f ]\n", c + 1, t[3 * c], t[3 * c + 1], t[3 * c + 2]);
            printf("n[%d]           [ %.8f %.8f %.8f ]\n", c + 1, nrm[3 * c], nrm[3 * c + 1], nrm[3 * c + 2]);
        }
    } else if (epi_hmat_rotation(H, a->K, a->K + 9, R) >= 0) {
        printf("Solutions      0 with a plane (%s): H is a rotation, X2 = R X1\n", epi_status_name(st));
        epi_cli_print_mat(stdout, "  ", R);
    } else {
        printf("Solutions      none: %s (%s)\n", epi_status_message(st), epi_status_name(st));
    }
}

static int report(const epi_hmat *h, epi_status st, const double H[9], const epi_cli_input *in,
                  const epi_cli_est_args *a, unsigned char *mask)
{
    double cov[81];
    printf("Input          %zu correspondences from %s\n", in->n, in->source);
    printf("Status         %s\n", epi_status_message(st));
    if (st != EPI_OK && epi_hmat_last_message(h)[0])
        printf("               %s\n", epi_hmat_last_message(h));
    printf("H              (x2 ~ H x1 in pixels, unit Frobenius norm)\n");
    epi_cli_print_mat(stdout, "  ", H);
    if (epi_hmat_inliers(h, mask, in->n) != EPI_OK)
        memset(mask, 1, in->n);
    epi_cli_print_mask_summary(mask, in->n);
    info_line(h, "Threshold", EPI_HMAT_INFO_ROBUST_THRESHOLD, "%.6g px (Sampson distance)");
    info_line(h, "Trials", EPI_HMAT_INFO_TRIALS, "%.0f samples of 4");
    info_line(h, "Residual J", EPI_HMAT_INFO_RESIDUAL, "%.6g px^2 (Sampson error sum)");
    info_line(h, "Sigma", EPI_HMAT_INFO_SIGMA, "%.6g px (sqrt(J / (2N - 8)))");
    info_line(h, "Iterations", EPI_HMAT_INFO_ITERATIONS, "%.0f");
    if (epi_hmat_covariance(h, cov) == EPI_OK) {
        printf("Covariance     of the unit-norm H, indexed like its entries (rank 8)\n");
        epi_cli_print_square("  ", cov, 9);
    }
    if (a->has_K[0])
        motion(H, a, in, mask);
    return a->inliers ? epi_cli_write_mask(a->inliers, mask, in->n) : EPI_EXIT_OK;
}

int epi_cli_homography(int argc, char **argv)
{
    epi_cli_est_args a;
    epi_cli_input in;
    epi_hmat *h;
    double H[9];
    unsigned char *mask;
    epi_status st = EPI_OK;
    int i, rc;
    memset(&a, 0, sizeof a);
    a.command = "homography";
    a.handle = "epi_hmat";
    a.usage = usage;
    rc = epi_cli_est_args_parse(&a, argc, argv);
    if (rc != 0)
        return rc < 0 ? EPI_EXIT_OK : rc;
    if ((rc = epi_cli_est_load(&a, &in)) != 0)
        return rc;
    h = epi_hmat_create();
    mask = (unsigned char *)malloc(in.n + 1);
    if (h == NULL || mask == NULL) {
        fprintf(stderr, "epipolar homography: out of memory\n");
        rc = EPI_EXIT_FAILED;
    }
    for (i = 0; rc == 0 && i < a.n_set; i++)
        if ((st = epi_hmat_set_param(h, (epi_hmat_param)a.keys[i], a.values[i])) < 0)
            rc = epi_cli_est_fail("homography", st, epi_hmat_last_message(h));
    if (rc == 0) {
        st = epi_hmat_estimate(h, in.x1, in.x2, in.n, H);
        rc = st < 0 ? epi_cli_est_fail("homography", st, epi_hmat_last_message(h)) : report(h, st, H, &in, &a, mask);
    }
    free(mask);
    epi_hmat_free(h);
    epi_cli_input_free(&in);
    return rc;
}
