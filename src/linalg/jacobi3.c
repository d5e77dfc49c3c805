/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * 3x3 singular values and the nearest matrix of rank 2 without LAPACK:
 * one-sided Jacobi (Hestenes 1958; Demmel & Veselic 1992 for its
 * accuracy). Each rotation of a pair of columns makes them orthogonal;
 * sweeps over the three pairs converge quadratically, and once every pair
 * is orthogonal to rounding, A V = C has orthogonal columns c_k whose norms
 * are the singular values, each to about eps times the largest, as
 * dgesvd's. A = sum c_k v_k^T, so dropping the shortest column gives the
 * nearest rank-2 matrix in the Frobenius norm (Eckart-Young). On 3 x 3 the
 * LAPACK call costs several times as much, most of it in argument checks
 * and machine-constant queries.
 */
#include "linalg.h"

#define EPI__LA_JACOBI_SWEEPS 30 /* 5-6 suffice; a bound against non-termination */
#define EPI__LA_JACOBI_TOL 1e-15 /* |c_p . c_q| below this times |c_p| |c_q|: orthogonal */

/* the columns c of A (scaled by its largest entry, so that no product
 * overflows) made orthogonal by rotations accumulated in V (columns v,
 * NULL: not kept); @return the scale */
static double epi__jacobi3(const double A[9], double c[3][3], double v[3][3])
{
    double scale = 0.0;
    int sweep, p, q, k;
    for (k = 0; k < 9; k++)
        scale = fabs(A[k]) > scale ? fabs(A[k]) : scale;
    for (k = 0; k < 9; k++)
        c[k % 3][k / 3] = scale > 0.0 ? A[k] / scale : 0.0; /* c[j]: column j */
    if (v != NULL)
        for (k = 0; k < 9; k++)
            v[k / 3][k % 3] = k / 3 == k % 3 ? 1.0 : 0.0;
    for (sweep = 0; sweep < EPI__LA_JACOBI_SWEEPS; sweep++) {
        int rotated = 0;
        for (p = 0; p < 2; p++)
            for (q = p + 1; q < 3; q++) {
                const double alpha = epi__dot3(c[p], c[p]), beta = epi__dot3(c[q], c[q]),
                             gamma = epi__dot3(c[p], c[q]);
                double cs, sn;
                if (!(fabs(gamma) > EPI__LA_JACOBI_TOL * sqrt(alpha * beta)))
                    continue; /* orthogonal to rounding (or a zero column) */
                rotated = 1;
                (void)epi__jacobi_rotation(alpha, beta, gamma, &cs, &sn);
                for (k = 0; k < 3; k++) {
                    const double x = c[p][k], y = c[q][k];
                    c[p][k] = cs * x - sn * y;
                    c[q][k] = sn * x + cs * y;
                    if (v != NULL) {
                        const double vx = v[p][k], vy = v[q][k];
                        v[p][k] = cs * vx - sn * vy;
                        v[q][k] = sn * vx + cs * vy;
                    }
                }
            }
        if (!rotated)
            break;
    }
    return scale;
}

epi_status epi__la_rank2_nearest(const double A[9], double out[9])
{
    double c[3][3], v[3][3], n[3], scale, B[9];
    int k, i, j, drop = 0;
    if (!epi__all_finite(A, 9))
        return EPI_E_NUMERICAL;
    scale = epi__jacobi3(A, c, v);
    for (k = 0; k < 3; k++) {
        n[k] = epi__dot3(c[k], c[k]);
        if (n[k] < n[drop])
            drop = k;
    }
    for (i = 0; i < 3; i++) /* sum over the two longer columns of c_k v_k^T */
        for (j = 0; j < 3; j++) {
            double sum = 0.0;
            for (k = 0; k < 3; k++)
                if (k != drop)
                    sum += c[k][i] * v[k][j];
            B[3 * i + j] = sum * scale;
        }
    if (!epi__all_finite(B, 9))
        return EPI_E_NUMERICAL;
    memcpy(out, B, sizeof B);
    return EPI_OK;
}

epi_status epi__la_svd3_values(const double A[9], double s_out[3])
{
    double c[3][3], s[3], scale;
    int p, q, k;
    if (!epi__all_finite(A, 9))
        return EPI_E_NUMERICAL;
    scale = epi__jacobi3(A, c, NULL);
    for (k = 0; k < 3; k++)
        s[k] = sqrt(epi__dot3(c[k], c[k])) * scale;
    for (p = 0; p < 2; p++) /* descending */
        for (q = p + 1; q < 3; q++)
            if (s[q] > s[p]) {
                const double tmp = s[p];
                s[p] = s[q];
                s[q] = tmp;
            }
    if (!epi__all_finite(s, 3))
        return EPI_E_NUMERICAL;
    memcpy(s_out, s, sizeof s);
    return EPI_OK;
}
