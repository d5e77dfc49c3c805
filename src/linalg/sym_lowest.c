/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The k <= 2 smallest eigenpairs of a symmetric matrix from a starting
 * guess of their span: block inverse iteration on a Cholesky factor of
 * A - sigma I with Rayleigh-Ritz, sigma just below the smallest Ritz value
 * of the start. The iterative estimators (FNS, EFNS) change their matrix
 * little from one iteration to the next, so the previous iterate spans the
 * wanted subspace nearly exactly and two or three solves with one 9x9
 * Cholesky factor (cholesky.c) replace a full decomposition (dsbev).
 *
 * Why the result is the smallest pair: a Cholesky factorisation of
 * A - sigma I exists only if every eigenvalue of A exceeds sigma, and then
 * (A - sigma I)^-1 amplifies the eigenvectors of the k smallest eigenvalues
 * most. Anything doubtful (the factorisation fails, the residual does not
 * fall below the tolerance within the iteration limit) returns
 * EPI_E_NO_RESULT, and the caller uses the full decomposition.
 */
#include "linalg.h"

#define EPI__LOWEST_MAX_ITER 6
/* sigma = (smallest Ritz value) - shift * trace / n, the shifts tried in
 * turn while the factorisation fails. The first is far below the gaps of
 * the moment matrices (relative 1e-9 and above) and far above the rounding
 * of a Cholesky factorisation (n eps). The others reach below the negative
 * eigenvalue that M - L has in EFNS's first iterations and in the trial
 * fits of robust estimation, which start from another set's F (far below
 * the first shifts, and still far above the next eigenvalues): a lower
 * shift costs iterations, not correctness. */
#define EPI__LOWEST_SHIFTS 5
static const double epi__lowest_shift[EPI__LOWEST_SHIFTS] = { 1e-11, 1e-8, 1e-5, 1e-4, 1e-3 };
/* accepted when |A s - theta s| <= EPI__LOWEST_RESID * trace for each vector */
#define EPI__LOWEST_RESID 1e-14

/* Orthonormalise the k rows of S (n long) in place; 0 if they are dependent. */
static int epi__orthonormalize(int n, int k, double *S)
{
    int j, i, l;
    for (j = 0; j < k; j++) {
        double nrm = 0.0;
        for (l = 0; l < j; l++) {
            double p = 0.0;
            for (i = 0; i < n; i++)
                p += S[l * n + i] * S[j * n + i];
            for (i = 0; i < n; i++)
                S[j * n + i] -= p * S[l * n + i];
        }
        for (i = 0; i < n; i++)
            nrm += S[j * n + i] * S[j * n + i];
        nrm = sqrt(nrm);
        if (!(nrm > 0.0) || !isfinite(nrm))
            return 0;
        for (i = 0; i < n; i++)
            S[j * n + i] /= nrm;
    }
    return 1;
}

/* Rayleigh-Ritz on the orthonormal rows of S: rotates them into the Ritz
 * vectors (ascending Ritz values theta), AS = A S rows; returns the largest
 * residual |A s - theta s|. */
static double epi__ritz(int n, int k, const double *A, double *S, double *AS, double theta[2])
{
    double h00, h01 = 0.0, h11 = 0.0, cs = 1.0, sn = 0.0, r = 0.0;
    int i, j;
    for (j = 0; j < k; j++)
        epi__matvec(n, A, S + j * n, AS + j * n);
    h00 = 0.0;
    for (i = 0; i < n; i++)
        h00 += S[i] * AS[i];
    theta[0] = h00;
    if (k == 2) {
        double t, tmp;
        for (i = 0; i < n; i++) {
            h01 += S[i] * AS[n + i];
            h11 += S[n + i] * AS[n + i];
        }
        /* Jacobi rotation diagonalising [[h00 h01] [h01 h11]] */
        if (h01 != 0.0) {
            t = epi__jacobi_rotation(h00, h11, h01, &cs, &sn);
            theta[0] = h00 - t * h01;
            theta[1] = h11 + t * h01;
        } else {
            theta[1] = h11;
        }
        for (i = 0; i < n; i++) {
            tmp = cs * S[i] - sn * S[n + i];
            S[n + i] = sn * S[i] + cs * S[n + i];
            S[i] = tmp;
            tmp = cs * AS[i] - sn * AS[n + i];
            AS[n + i] = sn * AS[i] + cs * AS[n + i];
            AS[i] = tmp;
        }
        if (theta[1] < theta[0]) { /* keep ascending order */
            double sw[EPI__LA_MAX_N];
            memcpy(sw, S, sizeof(double) * (size_t)n);
            memcpy(S, S + n, sizeof(double) * (size_t)n);
            memcpy(S + n, sw, sizeof(double) * (size_t)n);
            memcpy(sw, AS, sizeof(double) * (size_t)n);
            memcpy(AS, AS + n, sizeof(double) * (size_t)n);
            memcpy(AS + n, sw, sizeof(double) * (size_t)n);
            t = theta[0];
            theta[0] = theta[1];
            theta[1] = t;
        }
    }
    for (j = 0; j < k; j++) {
        double e = 0.0;
        for (i = 0; i < n; i++) {
            double q = AS[j * n + i] - theta[j] * S[j * n + i];
            e += q * q;
        }
        if (sqrt(e) > r)
            r = sqrt(e);
    }
    return r;
}

epi_status epi__la_sym_eig_lowest(int n, int k, const double *A, const double *start, double *eval_out,
                                  double *evec_out)
{
    double S[2 * EPI__LA_MAX_N], AS[2 * EPI__LA_MAX_N], Lf[EPI__LA_MAX_N * EPI__LA_MAX_N], theta[2];
    double trace = 0.0, sigma, resid;
    int i, it;
    if (n < 1 || n > EPI__LA_MAX_N || k < 1 || k > 2 || k > n || !epi__all_finite(A, (size_t)(n * n)) ||
        !epi__all_finite(start, (size_t)(n * k)))
        return EPI_E_NUMERICAL;
    for (i = 0; i < n; i++)
        trace += A[i * n + i];
    if (!(trace > 0.0))
        return EPI_E_NO_RESULT;
    memcpy(S, start, sizeof(double) * (size_t)(n * k));
    if (!epi__orthonormalize(n, k, S))
        return EPI_E_NO_RESULT;
    (void)epi__ritz(n, k, A, S, AS, theta);
    /* a factorisation that fails says that an eigenvalue lies at or below
     * sigma (the start's Ritz value is above the smallest eigenvalue, e.g.
     * a slightly negative one of M - L in the first FNS/EFNS iterations):
     * shift further down */
    for (i = 0;;) {
        int j;
        sigma = theta[0] - epi__lowest_shift[i] * trace / n;
        memcpy(Lf, A, sizeof(double) * (size_t)(n * n));
        for (j = 0; j < n; j++)
            Lf[j * n + j] -= sigma;
        if (epi__la_chol(n, Lf) == EPI_OK)
            break;
        if (++i >= EPI__LOWEST_SHIFTS)
            return EPI_E_NO_RESULT;
    }
    for (it = 0; it < EPI__LOWEST_MAX_ITER; it++) {
        /* S <- (A - sigma I)^-1 S; rows of S are the columns of a column-major n x k */
        if (epi__la_chol_solve(n, k, Lf, S) != EPI_OK || !epi__orthonormalize(n, k, S))
            return EPI_E_NO_RESULT;
        resid = epi__ritz(n, k, A, S, AS, theta);
        if (!(theta[0] > sigma))
            return EPI_E_NO_RESULT;
        if (resid <= EPI__LOWEST_RESID * trace) {
            memcpy(eval_out, theta, sizeof(double) * (size_t)k);
            memcpy(evec_out, S, sizeof(double) * (size_t)(n * k));
            return EPI_OK;
        }
    }
    return EPI_E_NO_RESULT;
}
