/* SPDX-License-Identifier: BSD-3-Clause */
/* Sampson errors of correspondences for a user F (000 eq. 80, in pixels):
 * the public epi_sampson_errors and the per-point form of model selection. */
#include "kernels.h"

/* eq. (80) in pixels: e = p2^T F p1 and den = |(F p1)_12|^2 + |(F^T p2)_12|^2 */
static void epi__sampson_terms(const double F[9], const double *q1, const double *q2, double *e, double *den)
{
    double p1[3] = { q1[0], q1[1], 1.0 }, p2[3] = { q2[0], q2[1], 1.0 }, l2[3], l1x, l1y;
    epi__matvec(3, F, p1, l2);
    l1x = F[0] * p2[0] + F[3] * p2[1] + F[6];
    l1y = F[1] * p2[0] + F[4] * p2[1] + F[7];
    *e = epi__dot3(p2, l2);
    *den = l2[0] * l2[0] + l2[1] * l2[1] + l1x * l1x + l1y * l1y;
}

double epi__sampson_px(const double F[9], const double q1[2], const double q2[2])
{
    double e, den;
    epi__sampson_terms(F, q1, q2, &e, &den);
    if (den > 0.0)
        return e * e / den;
    return e == 0.0 ? 0.0 : HUGE_VAL;
}

epi_status epi_sampson_errors(const double F[9], const double *x1, const double *x2, size_t n, double *err_out)
{
    size_t i;
    int pass;
    if (F == NULL || x1 == NULL || x2 == NULL || err_out == NULL)
        return EPI_E_INVALID_ARG;
    if (n > ((size_t)-1) / (8 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(F, 9) || !epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n))
        return EPI_E_NONFINITE;
    if (epi__overlaps(err_out, n * sizeof(double), x1, 2 * n * sizeof(double)) ||
        epi__overlaps(err_out, n * sizeof(double), x2, 2 * n * sizeof(double)) ||
        epi__overlaps(err_out, n * sizeof(double), F, 9 * sizeof(double)))
        return EPI_E_ALIASING;
    if (!(epi__norm9(F) > 0.0))
        return EPI_E_DEGENERATE; /* F = 0 is not a fundamental matrix */
    /* two passes, so that err_out is untouched when some error is undefined */
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < n; i++) {
            double e, den, v;
            epi__sampson_terms(F, x1 + 2 * i, x2 + 2 * i, &e, &den);
            if (den > 0.0)
                v = e * e / den;
            else if (e == 0.0)
                v = 0.0;
            else /* F p1 and F^T p2 have no image component: F is not a fundamental matrix */
                return EPI_E_DEGENERATE;
            if (!isfinite(v))
                return EPI_E_NUMERICAL;
            if (pass == 1)
                err_out[i] = v;
        }
    return EPI_OK;
}
