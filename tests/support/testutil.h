/* SPDX-License-Identifier: BSD-3-Clause */
/* Small helpers shared by the Check suites (public API only). */
#ifndef EPI_TESTUTIL_H
#define EPI_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "epipolar.h"

/* distance between unit-norm 9-vectors up to sign */
static inline double epi_t_fdist(const double *a, const double *b)
{
    double p = 0, m = 0;
    int i;
    for (i = 0; i < 9; i++) {
        p += (a[i] - b[i]) * (a[i] - b[i]);
        m += (a[i] + b[i]) * (a[i] + b[i]);
    }
    return sqrt(p < m ? p : m);
}

/* estimate with one method (and optional extra parameter), returns status */
static inline epi_status epi_t_estimate(int method, const double *x1, const double *x2, size_t n, double *F,
                                        double *J_out)
{
    epi_fmat *e = epi_fmat_create();
    epi_status st;
    if (e == NULL)
        return EPI_E_NO_MEMORY;
    epi_fmat_set_param(e, EPI_FMAT_METHOD, method);
    st = epi_fmat_estimate(e, x1, x2, n, F);
    if (J_out != NULL && st >= 0)
        epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, J_out);
    epi_fmat_free(e);
    return st;
}

static inline void epi_t_fill(double *v, size_t n, double x)
{
    size_t i;
    for (i = 0; i < n; i++)
        v[i] = x;
}

/* angle of the rotation A B^T, degrees (from the chord |A - B|_F) */
static inline double epi_t_rot_err_deg(const double A[9], const double B[9])
{
    double d = 0;
    int i;
    for (i = 0; i < 9; i++)
        d += (A[i] - B[i]) * (A[i] - B[i]);
    d = sqrt(d) / (2 * sqrt(2.0));
    return 2 * asin(d < 1 ? d : 1) * 180 / 3.14159265358979323846;
}

/* angle between two directions, degrees (any lengths) */
static inline double epi_t_dir_err_deg(const double a[3], const double b[3])
{
    double c[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * 180 /
           3.14159265358979323846;
}

static inline int epi_t_all_equal(const double *v, size_t n, double x)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (memcmp(&v[i], &x, sizeof x) != 0)
            return 0;
    return 1;
}

/* 1 when every file rel[0..n-1] exists under root (../shared/data); else
 * says which is missing and returns 0, and the suite exits 77 (skipped)
 * before it has created anything, so that a skip leaks nothing. */
static inline int epi_t_have_data(const char *root, const char *const *rel, int n)
{
    char path[1024];
    int k;
    for (k = 0; k < n; k++) {
        FILE *f;
        snprintf(path, sizeof path, "%s/%s", root, rel[k]);
        f = fopen(path, "r");
        if (f == NULL) {
            printf("%s not found: skipped\n", path);
            return 0;
        }
        fclose(f);
    }
    return 1;
}

#endif
