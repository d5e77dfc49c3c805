/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Cholesky factorisation and solves of the small (n <= 9) symmetric
 * positive definite matrices of the inverse iterations (sym_lowest.c),
 * written out: a 9x9 factor is some 120 multiply-adds (n^3 / 6), which
 * reference LAPACK's dpotrf reaches through its recursive dpotrf2 and BLAS
 * level 3 calls at several times that cost in argument checks and
 * dispatch, and OpenBLAS's pthreads build may run those BLAS calls on its
 * thread pool (tests/lapack_threads).
 * Storage as dpotrf's with uplo = 'U' in column-major order: A = R^T R,
 * R(i, j) = R[i + n j] for i <= j; the strict lower triangle is not read
 * and is left as it is.
 */
#include "linalg.h"

epi_status epi__la_chol(int n, double *A)
{
    int i, j, l;
    if (n < 1 || n > EPI__LA_MAX_N || !epi__all_finite(A, (size_t)(n * n)))
        return EPI_E_NUMERICAL;
    for (j = 0; j < n; j++) {
        double *cj = A + n * j; /* column j: R(0..j, j) */
        double d = cj[j];
        for (i = 0; i < j; i++) { /* R(i, j) = (A(i, j) - sum_l<i R(l, i) R(l, j)) / R(i, i) */
            const double *ci = A + n * i;
            double s = cj[i];
            for (l = 0; l < i; l++)
                s -= ci[l] * cj[l];
            cj[i] = s / ci[i];
            d -= cj[i] * cj[i];
        }
        /* not positive definite (or lost to rounding): as dpotrf, no factor */
        if (!(d > 0.0) || !isfinite(d))
            return EPI_E_NUMERICAL;
        cj[j] = sqrt(d);
    }
    return EPI_OK;
}

epi_status epi__la_chol_solve(int n, int k, const double *R, double *B)
{
    /* R^T R x = b for each of the k rows of B, by the two triangular solves */
    int i, j, l;
    if (n < 1 || n > EPI__LA_MAX_N || k < 1 || k > n)
        return EPI_E_NUMERICAL;
    for (j = 0; j < k; j++) {
        double *b = B + n * j;
        for (i = 0; i < n; i++) { /* R^T y = b */
            double s = b[i];
            for (l = 0; l < i; l++)
                s -= R[l + n * i] * b[l];
            b[i] = s / R[i + n * i];
        }
        for (i = n - 1; i >= 0; i--) { /* R x = y */
            double s = b[i];
            for (l = i + 1; l < n; l++)
                s -= R[i + n * l] * b[l];
            b[i] = s / R[i + n * i];
        }
    }
    return epi__all_finite(B, (size_t)(n * k)) ? EPI_OK : EPI_E_NUMERICAL;
}
