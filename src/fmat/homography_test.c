/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Is the scene planar (or the motion a pure rotation)? Then a homography
 * x2 ~ H x1 explains the correspondences and F is not determined by them
 * (001 section 4.6). Kanatani's geometric AIC (J + 2 (d N + p) sigma^2,
 * F: d = 3, p = 7; H: d = 2, p = 8) prefers H when
 * J_H - J_F < 2 (N - 1) sigma^2 with sigma^2 = J_F / (N - 7). But when a
 * homography holds, F is not unique and over-fits the noise (J_F below
 * (N - 7) sigma^2, see src/recon/homography_diagnosis.c), which puts the
 * AIC boundary inside the distribution and misses pure rotations. We compare the two
 * models' noise estimates instead, the rule the reconstruction uses too:
 *     H explains the data when J_H / (2N - 8) <= 2 J_F / (N - 7),
 * i.e. when the parallax p per point satisfies p^2 < 2 sigma^2 (the AIC
 * boundary is p^2 < sigma^2).
 *
 * H is fitted in the kernels' frame (centred pixels, third coordinate f0) by
 * Sampson-weighted linear least squares on the two independent rows of
 * x2 x (H x1) = 0, starting from the unweighted DLT; J_H is the sum of the
 * homography's Sampson errors. The fit costs a few 9x9 eigenproblems, so it
 * runs only when the spectrum of M_LS shows three small eigenvalues (a
 * homography leaves a 3-D family of F, F = H^-T [a]x, in the papers'
 * transposed convention).
 */
#include "methods.h"

/* Weighted normal matrix (weights from h; unweighted if h == NULL) and the
 * Sampson residual of h (if h != NULL). */
static void epi__homog_accum(const epi__data *d, const double *h, double N[81], double *J)
{
    double xi[9], a[3], b[3], A[2][9], r[2], S[3], zero[9] = { 0 };
    double sumJ = 0.0;
    size_t i;
    int p, q;
    memset(N, 0, 81 * sizeof(double));
    for (i = 0; i < d->n; i++) {
        double W[3], det;
        epi__carrier(d, i, xi, a, b);
        epi__homography_rows(a, b, A);
        epi__homography_sampson_terms(h ? h : zero, a, b, r, S);
        det = S[0] * S[2] - S[1] * S[1];
        if (h != NULL && det > 0.0) { /* W = S^-1 */
            W[0] = S[2] / det;
            W[1] = -S[1] / det;
            W[2] = S[0] / det;
            sumJ += W[0] * r[0] * r[0] + 2.0 * W[1] * r[0] * r[1] + W[2] * r[1] * r[1];
        } else {
            double s = 1.0 / (b[2] * b[2] * a[2] * a[2]); /* constant scale */
            W[0] = W[2] = s;
            W[1] = 0.0;
            if (h != NULL)
                sumJ = HUGE_VAL;
        }
        for (p = 0; p < 9; p++)
            for (q = p; q < 9; q++)
                N[9 * p + q] += W[0] * A[0][p] * A[0][q] + W[1] * (A[0][p] * A[1][q] + A[1][p] * A[0][q]) +
                                W[2] * A[1][p] * A[1][q];
    }
    epi__symmetrize_upper(9, N);
    if (J != NULL)
        *J = sumJ;
}

int epi__fmat_homography_screen(const double ls_eval[9])
{
    /* Three eigenvalues at the noise level: a homography may explain the
     * data. On noisy planar scenes lambda3 / lambda1 stayed below 3 in our
     * trials; general scenes go down to about 2.5 only at large noise. The
     * factor 30 keeps the screen well clear of the planar cases, and the
     * comparison of noise estimates below makes the decision. */
    return ls_eval[2] <= 30.0 * (ls_eval[0] > 0.0 ? ls_eval[0] : 0.0) + 1e-300;
}

epi_status epi__fmat_homography_residual(const epi__data *d, double *J_H)
{
    double N[81], eval[9], evec[81], h[9], J = HUGE_VAL;
    int k;
    epi__homog_accum(d, NULL, N, NULL);
    EPI_TRY(epi__la_sym_eig(9, N, eval, evec));
    memcpy(h, evec, sizeof h);
    for (k = 0; k < 4; k++) { /* Sampson-weighted refits */
        double Jk;
        epi__homog_accum(d, h, N, &Jk);
        J = Jk;
        EPI_TRY(epi__la_sym_eig(9, N, eval, evec));
        memcpy(h, evec, sizeof h);
    }
    epi__homog_accum(d, h, N, &J);
    *J_H = J;
    return EPI_OK;
}

int epi__fmat_prefers_homography(double J_F, double J_H, size_t n)
{
    return J_H / (2.0 * (double)n - 8.0) <= 2.0 * J_F / ((double)n - 7.0);
}
