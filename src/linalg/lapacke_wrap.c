/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The only file that includes <lapacke.h>. Every call uses the *_work entry
 * point in column-major layout with workspace on our stack: in that mode
 * LAPACKE neither allocates nor transposes, and because the arguments are
 * validated here first, LAPACK's xerbla (which prints) is never reached.
 */
#include <lapacke.h>

#include "linalg.h"


static int epi__la_valid_order(int n) { return n >= 1 && n <= EPI__LA_MAX_N; }

/* Symmetric eigenproblems go through dsbev with the full band (kd = n - 1)
 * rather than dsyev: for n = 9 it costs the same with reference LAPACK and
 * gives the same eigenpairs to rounding, but it never calls dsymv, which
 * dsyev's tridiagonalisation (dsytd2) calls once per column and which
 * OpenBLAS's pthreads build (0.3.21) runs on its thread pool at any size:
 * there a 9x9 dsyev costs 2-10 times more, and its workers spin on the
 * other cores (docs/benchmarks.md, tests/lapack_threads). */
static epi_status epi__la_band_eig(int n, const double *A, double *w, double *z)
{
    double ab[EPI__LA_MAX_N * EPI__LA_MAX_N], work[3 * EPI__LA_MAX_N];
    int i, j;
    /* upper band storage, column-major: ab[kd + i - j + n j] = A(i, j), i <= j */
    for (j = 0; j < n; j++)
        for (i = 0; i <= j; i++)
            ab[(n - 1) + i - j + n * j] = A[n * i + j];
    /* dsbev needs work of 3n - 2 */
    if (LAPACKE_dsbev_work(LAPACK_COL_MAJOR, 'V', 'U', n, n - 1, ab, n, w, z, n, work) != 0)
        return EPI_E_NUMERICAL;
    return EPI_OK;
}

epi_status epi__la_sym_eig(int n, const double *A, double *eval_out, double *evec_out)
{
    double z[EPI__LA_MAX_N * EPI__LA_MAX_N], w[EPI__LA_MAX_N];
    if (!epi__la_valid_order(n) || !epi__all_finite(A, (size_t)(n * n)))
        return EPI_E_NUMERICAL;
    /* the eigenvectors come back as columns, i.e. as contiguous rows of our output */
    EPI_TRY(epi__la_band_eig(n, A, w, z));
    memcpy(eval_out, w, sizeof(double) * (size_t)n);
    memcpy(evec_out, z, sizeof(double) * (size_t)n * (size_t)n);
    return EPI_OK;
}

epi_status epi__la_sym_geneig(int n, const double *A, const double *B, double *eval_out, double *evec_out)
{
    /* B = R^T R (dpotrf), C = R^-T A R^-1, C y = lambda y, v = R^-1 y: the
     * reduction of dsygv (dsygst) written out, so that the eigenproblem goes
     * through dsbev as above; the triangular solves are O(n^3) loops */
    double r[EPI__LA_MAX_N * EPI__LA_MAX_N], X[EPI__LA_MAX_N * EPI__LA_MAX_N];
    double C[EPI__LA_MAX_N * EPI__LA_MAX_N], z[EPI__LA_MAX_N * EPI__LA_MAX_N], w[EPI__LA_MAX_N];
    double V[EPI__LA_MAX_N * EPI__LA_MAX_N];
    int i, j, l;
    if (!epi__la_valid_order(n) || !epi__all_finite(A, (size_t)(n * n)) ||
        !epi__all_finite(B, (size_t)(n * n)))
        return EPI_E_NUMERICAL;
    memcpy(r, B, sizeof(double) * (size_t)(n * n));
    /* column-major upper factor: R(i, j) = r[i + n j] for i <= j */
    if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', n, r, n) != 0)
        return EPI_E_NUMERICAL; /* B not positive definite */
    for (j = 0; j < n; j++) /* X = R^-T A: forward substitution, column j of A */
        for (i = 0; i < n; i++) {
            double s = A[n * i + j];
            for (l = 0; l < i; l++)
                s -= r[l + n * i] * X[n * l + j];
            X[n * i + j] = s / r[i + n * i];
        }
    for (i = 0; i < n; i++) /* C = X R^-1: row i of C solves c R = x */
        for (j = 0; j < n; j++) {
            double s = X[n * i + j];
            for (l = 0; l < j; l++)
                s -= C[n * i + l] * r[l + n * j];
            C[n * i + j] = s / r[j + n * j];
        }
    for (i = 0; i < n; i++) /* symmetric up to rounding: use the mean */
        for (j = 0; j < i; j++)
            C[n * i + j] = C[n * j + i] = 0.5 * (C[n * i + j] + C[n * j + i]);
    EPI_TRY(epi__la_band_eig(n, C, w, z));
    for (j = 0; j < n; j++) { /* v = R^-1 y (back substitution), then |v| = 1 */
        double *v = V + n * j, nrm = 0.0;
        const double *y = z + n * j;
        for (i = n - 1; i >= 0; i--) {
            double s = y[i];
            for (l = i + 1; l < n; l++)
                s -= r[i + n * l] * v[l];
            v[i] = s / r[i + n * i];
        }
        for (i = 0; i < n; i++)
            nrm += v[i] * v[i];
        nrm = sqrt(nrm);
        if (!(nrm > 0.0) || !isfinite(nrm))
            return EPI_E_NUMERICAL;
        for (i = 0; i < n; i++)
            v[i] /= nrm;
    }
    memcpy(eval_out, w, sizeof(double) * (size_t)n);
    memcpy(evec_out, V, sizeof(double) * (size_t)(n * n));
    return EPI_OK;
}

epi_status epi__la_svd3(const double A[9], double U_out[9], double s_out[3], double V_out[9])
{
    double a[9], s[3], u[9], vt[9], work[128];
    lapack_int info;
    int i, j;
    if (!epi__all_finite(A, 9))
        return EPI_E_NUMERICAL;
    /* row-major A seen column-major is A^T = U' S V'^T, so A = V' S U'^T */
    memcpy(a, A, sizeof a);
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', 3, 3, a, 3, s, u, 3, vt, 3, work, 128);
    if (info != 0)
        return EPI_E_NUMERICAL;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            U_out[3 * i + j] = vt[3 * i + j]; /* V'(i,j) = vt stored column-major as V'^T */
            V_out[3 * i + j] = u[i + 3 * j];  /* U'(i,j) */
        }
    memcpy(s_out, s, sizeof s);
    return EPI_OK;
}

epi_status epi__la_sym_pinv(int n, const double *A, int r, double *out)
{
    double eval[EPI__LA_MAX_N], evec[EPI__LA_MAX_N * EPI__LA_MAX_N];
    int keep[EPI__LA_MAX_N];
    int i, j, k;
    if (r < 0 || r > n)
        return EPI_E_NUMERICAL;
    EPI_TRY(epi__la_sym_eig(n, A, eval, evec));
    /* keep the r eigenvalues largest in absolute value */
    for (i = 0; i < n; i++)
        keep[i] = 0;
    for (k = 0; k < r; k++) {
        int best = -1;
        for (i = 0; i < n; i++)
            if (!keep[i] && (best < 0 || fabs(eval[i]) > fabs(eval[best])))
                best = i;
        keep[best] = 1;
    }
    memset(out, 0, sizeof(double) * (size_t)(n * n));
    for (k = 0; k < n; k++) {
        const double *v = evec + k * n;
        double inv;
        if (!keep[k])
            continue;
        if (eval[k] == 0.0)
            return EPI_E_NUMERICAL;
        inv = 1.0 / eval[k];
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                out[i * n + j] += inv * v[i] * v[j];
    }
    return EPI_OK;
}

epi_status epi__la_solve(int n, const double *A, const double *b, double *x_out)
{
    double a[EPI__LA_MAX_N * EPI__LA_MAX_N], x[EPI__LA_MAX_N];
    lapack_int ipiv[EPI__LA_MAX_N];
    lapack_int info;
    int i, j;
    if (!epi__la_valid_order(n) || !epi__all_finite(A, (size_t)(n * n)) || !epi__all_finite(b, (size_t)n))
        return EPI_E_NUMERICAL;
    for (i = 0; i < n; i++) /* to column-major */
        for (j = 0; j < n; j++)
            a[j * n + i] = A[i * n + j];
    memcpy(x, b, sizeof(double) * (size_t)n);
    info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, a, n, ipiv, x, n);
    if (info != 0)
        return EPI_E_NUMERICAL;
    if (!epi__all_finite(x, (size_t)n))
        return EPI_E_NUMERICAL;
    memcpy(x_out, x, sizeof(double) * (size_t)n);
    return EPI_OK;
}
