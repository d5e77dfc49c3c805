/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Covariances of H: the first-order covariance of the estimate and the KCR
 * lower bound, both sigma^2 (P M P)^-_8 with M = sum A^T W A (the Fisher
 * information of h for Gaussian noise of sd sigma in both images, in the
 * frame; P = I - h h^T removes the scale), then carried to the unit-norm
 * pixel H that users see. The frame's bases are a = S1 (x1, y1, 1) and
 * b = S2 (x2, y2, 1), S_i = [1 0 -c_ix; 0 1 -c_iy; 0 0 f0], so H ~ S2^-1 h S1
 * and, to first order, dH = G dh with G = (I - H H^T) L / |L h|, L the
 * linear map h -> S2^-1 h S1.
 */
#include "hmat.h"

static void epi__hmat_frame_mats(const epi__frame *fr, double S1[9], double S2inv[9])
{
    memset(S1, 0, 9 * sizeof(double));
    memset(S2inv, 0, 9 * sizeof(double));
    S1[0] = S1[4] = 1.0;
    S1[2] = -fr->c1x;
    S1[5] = -fr->c1y;
    S1[8] = fr->f0;
    S2inv[0] = S2inv[4] = 1.0;
    S2inv[2] = fr->c2x / fr->f0;
    S2inv[5] = fr->c2y / fr->f0;
    S2inv[8] = 1.0 / fr->f0;
}

void epi__hmat_to_px(const epi__frame *fr, const double h[9], double H_out[9])
{
    double S1[9], S2inv[9], T[9];
    epi__hmat_frame_mats(fr, S1, S2inv);
    epi__mat3_mul(h, S1, T);
    epi__mat3_mul(S2inv, T, H_out);
    (void)epi__normalize9(H_out);
    epi__sign_fix9(H_out);
}

void epi__hmat_from_px(const epi__frame *fr, const double H[9], double h_out[9])
{
    /* h ~ S2 H S1^-1 */
    double S2[9] = { 1, 0, -fr->c2x, 0, 1, -fr->c2y, 0, 0, fr->f0 };
    double S1inv[9] = { 1, 0, fr->c1x / fr->f0, 0, 1, fr->c1y / fr->f0, 0, 0, 1.0 / fr->f0 }, T[9];
    epi__mat3_mul(H, S1inv, T);
    epi__mat3_mul(S2, T, h_out);
    (void)epi__normalize9(h_out);
}

epi_status epi__hmat_cov_px(const epi__frame *fr, const double h[9], const double M[81], double sigma2,
                            double V_out[81])
{
    double S1[9], S2inv[9], L[81], P[81], PMP[81], Vh[81], G[81], T[81], Hu[9], nrm, sgn;
    int i, j, k, l, p, q;
    epi__hmat_frame_mats(fr, S1, S2inv);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++)
                    L[9 * (3 * i + j) + 3 * k + l] = S2inv[3 * i + k] * S1[3 * l + j];
    for (p = 0; p < 81; p++)
        P[p] = ((p % 10) == 0 ? 1.0 : 0.0) - h[p / 9] * h[p % 9];
    for (p = 0; p < 9; p++)
        for (q = 0; q < 9; q++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += M[9 * p + k] * P[9 * k + q];
            T[9 * p + q] = s;
        }
    for (p = 0; p < 9; p++)
        for (q = p; q < 9; q++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += P[9 * p + k] * T[9 * k + q];
            PMP[9 * p + q] = PMP[9 * q + p] = s;
        }
    EPI_TRY(epi__la_sym_pinv(9, PMP, 8, Vh));
    epi__matvec(9, L, h, Hu);
    nrm = epi__normalize9(Hu);
    if (!(nrm > 0.0) || !isfinite(nrm))
        return EPI_E_NUMERICAL;
    /* G = (I - H H^T) L / |L h|; the sign fix of H flips G and leaves G V G^T */
    for (p = 0; p < 9; p++)
        for (q = 0; q < 9; q++) {
            double s = L[9 * p + q];
            for (k = 0; k < 9; k++)
                s -= Hu[p] * Hu[k] * L[9 * k + q];
            G[9 * p + q] = s / nrm;
        }
    for (p = 0; p < 9; p++)
        for (q = 0; q < 9; q++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += G[9 * p + k] * Vh[9 * k + q];
            T[9 * p + q] = s;
        }
    sgn = sigma2;
    for (p = 0; p < 9; p++)
        for (q = p; q < 9; q++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += T[9 * p + k] * G[9 * q + k];
            V_out[9 * p + q] = V_out[9 * q + p] = sgn * s;
        }
    for (p = 0; p < 81; p++)
        if (!isfinite(V_out[p]))
            return EPI_E_NUMERICAL;
    return EPI_OK;
}

epi_status epi_hmat_kcr_bound(const double *x1, const double *x2, size_t n, const double H[9], double sigma,
                              double cov_out[81])
{
    epi__data d;
    double h[9], M[81], V[81];
    size_t i;
    if (x1 == NULL || x2 == NULL || H == NULL || cov_out == NULL)
        return EPI_E_INVALID_ARG;
    if (n < 4)
        return EPI_E_TOO_FEW_POINTS;
    if (n > ((size_t)-1) / (4 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n) || !epi__all_finite(H, 9) || !isfinite(sigma))
        return EPI_E_NONFINITE;
    if (!(sigma >= 0.0))
        return EPI_E_INVALID_ARG;
    if (epi__overlaps(cov_out, 81 * sizeof(double), x1, 2 * n * sizeof(double)) ||
        epi__overlaps(cov_out, 81 * sizeof(double), x2, 2 * n * sizeof(double)) ||
        epi__overlaps(cov_out, 81 * sizeof(double), H, 9 * sizeof(double)))
        return EPI_E_ALIASING;
    for (i = 0; i < 9 && H[i] == 0.0; i++)
        ;
    if (i == 9)
        return EPI_E_INVALID_ARG;
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(NULL, &d.fr, x1, x2, n, 0, 0.0, 0.0, 0.0));
    epi__hmat_from_px(&d.fr, H, h);
    if (epi__hmat_dlt(NULL, &d, V) < 0) /* the points must fix H */
        return EPI_E_DEGENERATE;
    EPI_TRY(epi__hmat_accum(&d, NULL, h, M, NULL));
    EPI_TRY(epi__hmat_cov_px(&d.fr, h, M, sigma * sigma, cov_out));
    return EPI_OK;
}
