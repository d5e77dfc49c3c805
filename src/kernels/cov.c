/* SPDX-License-Identifier: BSD-3-Clause */
/* Geometry of the constraint det F = 0 (000 eqs. 9-11) and the covariance of
 * an estimate / the KCR bound (eq. 12). */
#include "kernels.h"

double epi__det9(const double u[9]) { return epi__det3(u); }

void epi__tangent_projector(const double u[9], double P[81])
{
    double c[9];
    int i, j;
    epi__cofactor(u, c);
    epi__normalize9(c);
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            P[9 * i + j] = (i == j ? 1.0 : 0.0) - u[i] * u[j] - c[i] * c[j];
}

void epi__project_sym(const double u[9], const double X[81], double Y[81])
{
    double P[81], PX[81];
    int i, j, l;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            P[9 * i + j] = (i == j ? 1.0 : 0.0) - u[i] * u[j];
    epi__mat_mul(9, 9, 9, P, X, PX);
    for (i = 0; i < 9; i++) /* the lower triangle, mirrored: Y is symmetric to the bit */
        for (j = 0; j <= i; j++) {
            double s = 0.0;
            for (l = 0; l < 9; l++)
                s += PX[9 * i + l] * P[9 * l + j];
            Y[9 * i + j] = Y[9 * j + i] = s;
        }
}

epi_status epi__cov_u(const epi__data *d, const double u[9], double sigma2, double V_out[81])
{
    double M[81];
    EPI_TRY(epi__accum_ml(d, u, M, NULL, NULL));
    return epi__cov_u_from_M(u, M, sigma2, V_out);
}

epi_status epi__cov_u_from_M(const double u[9], const double M[81], double sigma2, double V_out[81])
{
    /* sum (P xi)(P xi)^T / (u, V0 u) = P M P; its tangent space has dimension
     * 7 (u and its cofactor are both normal to U), so the pseudo-inverse is
     * of rank 7, not the 8 printed in eq. (12). */
    double P[81], PM[81], PMP[81], inv[81];
    int i, j;
    epi__tangent_projector(u, P);
    epi__mat_mul(9, 9, 9, P, M, PM);
    epi__mat_mul(9, 9, 9, PM, P, PMP);
    for (i = 0; i < 9; i++) /* exact symmetry for the eigen-solver */
        for (j = 0; j < i; j++)
            PMP[9 * i + j] = PMP[9 * j + i] = 0.5 * (PMP[9 * i + j] + PMP[9 * j + i]);
    EPI_TRY(epi__la_sym_pinv(9, PMP, 7, inv));
    for (i = 0; i < 81; i++)
        V_out[i] = sigma2 * inv[i];
    return EPI_OK;
}
