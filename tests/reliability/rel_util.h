/* SPDX-License-Identifier: BSD-3-Clause */
/* Helpers of the reliability suites: sentinels for "outputs untouched",
 * the scenes of the bad-input matrix, F under a pixel transform, and the
 * properties every returned F must have. Public API only. */
#ifndef EPI_REL_UTIL_H
#define EPI_REL_UTIL_H

#include <check.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "epipolar.h"
#include "synth.h"

#define REL_SENTINEL (-12345.678)

static inline void rel_fill(double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        v[i] = REL_SENTINEL;
}

static inline int rel_untouched(const double *v, size_t n)
{
    const double s = REL_SENTINEL;
    size_t i;
    for (i = 0; i < n; i++)
        if (memcmp(&v[i], &s, sizeof s) != 0)
            return 0;
    return 1;
}

static inline int rel_is_documented(epi_status st, const epi_status *set, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++)
        if (set[i] == st)
            return 1;
    return 0;
}

#define REL_COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* distance between unit-norm 9-vectors up to sign */
static inline double rel_fdist(const double *a, const double *b)
{
    double p = 0, m = 0;
    int i;
    for (i = 0; i < 9; i++) {
        p += (a[i] - b[i]) * (a[i] - b[i]);
        m += (a[i] + b[i]) * (a[i] + b[i]);
    }
    return sqrt(p < m ? p : m);
}

static inline void rel_normalize(double *F)
{
    double s = 0;
    int i, big = 0;
    for (i = 0; i < 9; i++) {
        s += F[i] * F[i];
        if (fabs(F[i]) > fabs(F[big]))
            big = i;
    }
    s = sqrt(s);
    if (F[big] < 0)
        s = -s;
    for (i = 0; i < 9; i++)
        F[i] /= s;
}

static inline void rel_mul3(const double *A, const double *B, double *C)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* F of the points p' = A p (both images), A = [s 0 ox; 0 s oy; 0 0 1]:
 * F' = A^-T F A^-1, normalised and sign-fixed. */
static inline void rel_transform_F(const double *F, double s, double ox, double oy, double *Fout)
{
    const double Ai[9] = { 1 / s, 0, -ox / s, 0, 1 / s, -oy / s, 0, 0, 1 };
    const double AiT[9] = { 1 / s, 0, 0, 0, 1 / s, 0, -ox / s, -oy / s, 1 };
    double T[9];
    rel_mul3(AiT, F, T);
    rel_mul3(T, Ai, Fout);
    rel_normalize(Fout);
}

static inline double rel_det3(const double *F)
{
    return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
           F[2] * (F[3] * F[7] - F[4] * F[6]);
}

/* every F the library returns: finite, unit norm, det ~ 0, sign fixed */
static inline void rel_check_F(const double *F)
{
    double nrm = 0, big = 0;
    int i;
    for (i = 0; i < 9; i++) {
        ck_assert_msg(isfinite(F[i]), "F[%d] = %g", i, F[i]);
        nrm += F[i] * F[i];
        if (fabs(F[i]) > fabs(big))
            big = F[i];
    }
    ck_assert_msg(fabs(sqrt(nrm) - 1) <= 1e-12, "|F| = %.17g", sqrt(nrm));
    ck_assert_msg(fabs(rel_det3(F)) <= 1e-12, "det F = %g", rel_det3(F));
    ck_assert_msg(big > 0, "largest entry of F is negative");
}

/* the 8 well-spread points of the sphere scene used for n = 8 */
static inline void rel_eight_points(const epi_synth_scene *s, double *x1, double *x2)
{
    static const size_t idx[8] = { 0, 13, 27, 40, 52, 66, 80, 98 };
    int k;
    for (k = 0; k < 8; k++) {
        memcpy(x1 + 2 * k, s->x1 + 2 * idx[k], 2 * sizeof(double));
        memcpy(x2 + 2 * k, s->x2 + 2 * idx[k], 2 * sizeof(double));
    }
}

/* the left plane of the two-planes scene (points with X < 0): n_out points */
static inline void rel_planar(const epi_synth_scene *s, double *x1, double *x2, size_t *n_out)
{
    size_t i, n = 0;
    for (i = 0; i < s->n; i++)
        if (s->X[3 * i] < 0) {
            memcpy(x1 + 2 * n, s->x1 + 2 * i, 2 * sizeof(double));
            memcpy(x2 + 2 * n, s->x2 + 2 * i, 2 * sizeof(double));
            n++;
        }
    *n_out = n;
}

#endif
