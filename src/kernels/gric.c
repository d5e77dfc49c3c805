/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Model selection between two-view relations by Torr's geometric robust
 * information criterion (GRIC; P. H. S. Torr, "Bayesian model estimation
 * and selection for epipolar geometry and generic manifold fitting", IJCV
 * 50(1), 2002, eq. (18)):
 *
 *     GRIC = sum_i rho(e_i^2 / sigma^2) + lambda1 d n + lambda2 k,
 *     rho(x) = min(x, lambda3 (r - d)),
 *
 * r = 4 the dimension of a correspondence (x1, y1, x2, y2), d the dimension
 * of the model's manifold in it (3 for F and E, 2 for H), k the number of
 * the model's parameters (7 for F, 5 for E, 8 for H, 3 for a rotation with
 * known cameras), lambda1 = ln r, lambda2 = ln(r n), lambda3 = 2. The first
 * term is the robust fit, the second the cost of the n points' positions on
 * the manifold, the third the cost of the model; the smaller GRIC wins. It is
 * Kanatani's geometric AIC with the BIC-like penalties and a robust cap, so
 * that mismatches count as a constant and not as their residual.
 */
#include "kernels.h"

#include <math.h>

double epi__gric_rho(double e2, double sigma, int d)
{
    const double cap = 2.0 * (4.0 - (double)d); /* lambda3 (r - d) */
    const double x = e2 / (sigma * sigma);
    return (x < cap) ? x : cap; /* a NaN residual counts as a mismatch */
}

double epi__gric_penalty(size_t n, int d, int k)
{
    return log(4.0) * (double)d * (double)n + log(4.0 * (double)n) * (double)k;
}

double epi__gric(const double *e2, size_t n, double sigma, int d, int k)
{
    double fit = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        fit += epi__gric_rho(e2[i], sigma, d);
    return fit + epi__gric_penalty(n, d, k);
}
