/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Small dense linear algebra. The LAPACK-backed routines live in
 * lapacke_wrap.c, the only file that includes <lapacke.h>; they take
 * matrices of order n <= EPI__LA_MAX_N, validate their arguments, use
 * workspace on the stack (so LAPACK never allocates and xerbla is never
 * reached) and map LAPACK's info to a status. The inline helpers below are
 * fixed-size 3-vector / 3x3 / 9-vector kernels.
 *
 * Storage: all matrices are row-major. Symmetric matrices are the same in
 * either order. Eigenvectors are returned one per row: vec[j*n + i] is
 * component i of the eigenvector of the j-th smallest eigenvalue.
 */
#ifndef EPI_LINALG_H
#define EPI_LINALG_H

#include <math.h>
#include <string.h>

#include "../internal.h"

#define EPI__LA_MAX_N 9

/** Eigenvalues (ascending) and eigenvectors (rows) of the symmetric n x n A. */
epi_status epi__la_sym_eig(int n, const double *A, double *eval_out, double *evec_out);
/** Cholesky factor of the symmetric n x n A in place (dpotrf's layout,
 *  upper); cholesky.c. @return EPI_E_NUMERICAL unless A is positive definite. */
epi_status epi__la_chol(int n, double *A);
/** Solve A X = B for k right-hand sides (the rows of B, in place) with the
 *  factor from epi__la_chol (as dpotrs); cholesky.c. */
epi_status epi__la_chol_solve(int n, int k, const double *R, double *B);
/** The k (1 or 2) smallest eigenvalues (ascending) and their eigenvectors
 *  (rows) of the symmetric n x n A, by inverse iteration from start (k rows
 *  spanning a guess of their subspace); sym_lowest.c.
 *  @return EPI_E_NO_RESULT when it cannot certify the result quickly (the
 *  caller then uses epi__la_sym_eig), outputs untouched. */
epi_status epi__la_sym_eig_lowest(int n, int k, const double *A, const double *start, double *eval_out,
                                  double *evec_out);
/** Generalised problem A v = lambda B v, B symmetric positive definite;
 *  eigenvalues ascending, eigenvectors as rows, each of unit norm.
 *  @return EPI_E_NUMERICAL if B is not positive definite. */
epi_status epi__la_sym_geneig(int n, const double *A, const double *B, double *eval_out, double *evec_out);
/** SVD of a 3x3 matrix: A = U diag(s) V^T, s descending; U, V row-major. */
epi_status epi__la_svd3(const double A[9], double U_out[9], double s_out[3], double V_out[9]);
/** The singular values of a 3x3 matrix only, descending (one-sided Jacobi, jacobi3.c). */
epi_status epi__la_svd3_values(const double A[9], double s_out[3]);
/** The nearest matrix of rank <= 2 to a 3x3 A in the Frobenius norm (A less
 *  sigma3 u3 v3^T; one-sided Jacobi, jacobi3.c). @return EPI_E_NUMERICAL
 *  for non-finite A (out untouched). */
epi_status epi__la_rank2_nearest(const double A[9], double out[9]);
/** Pseudo-inverse of rank r of the symmetric n x n A (its r largest
 *  eigenvalues in absolute value are inverted, the rest dropped). */
epi_status epi__la_sym_pinv(int n, const double *A, int r, double *out);
/** Solve A x = b for a general n x n A (LU with pivoting). */
epi_status epi__la_solve(int n, const double *A, const double *b, double *x_out);

/** Real roots of c[3] x^3 + c[2] x^2 + c[1] x + c[0] (c[3] != 0) into r,
 *  ascending, a multiple root once (poly.c). @return their number, 1..3
 *  (0 when c[3] = 0 or the coefficients are not finite). */
int epi__poly3_roots(const double c[4], double r[3]);

/* --- fixed-size helpers ------------------------------------------------ */

static inline double epi__dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/** The rotation (cs, sn) that diagonalises the symmetric [[alpha, gamma],
 *  [gamma, beta]] (gamma != 0) by the smaller angle, as a Jacobi step of
 *  the one-sided and two-sided methods takes it (Golub & Van Loan, sec.
 *  8.5); @return its tangent. */
static inline double epi__jacobi_rotation(double alpha, double beta, double gamma, double *cs, double *sn)
{
    const double zeta = (beta - alpha) / (2.0 * gamma);
    const double t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
    *cs = 1.0 / sqrt(1.0 + t * t);
    *sn = *cs * t;
    return t;
}

static inline double epi__dot9(const double *a, const double *b)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        s += a[i] * b[i];
    return s;
}

static inline double epi__norm9(const double *a) { return sqrt(epi__dot9(a, a)); }

/** a /= |a|; returns the old norm (0 leaves a unchanged). Entries far
 *  from 1 (beyond 2^+-400, e.g. F from a focal length of 1e100 px) are
 *  first scaled by a power of two, which is exact: their squares would
 *  underflow into subnormals (a norm off by 1e-8, found by the recon
 *  fuzzer) or overflow; in range nothing changes, bit for bit. */
static inline double epi__normalize9(double *a)
{
    double nrm, big = 0.0;
    int i, e = 0;
    for (i = 0; i < 9; i++)
        if (fabs(a[i]) > big)
            big = fabs(a[i]);
    if (big > 0.0 && isfinite(big) && (big < 0x1p-400 || big > 0x1p400)) {
        (void)frexp(big, &e); /* big = m 2^e, 0.5 <= m < 1 (frexp, not ilogb: silence.sh's allow list) */
        for (i = 0; i < 9; i++)
            a[i] = scalbn(a[i], -e);
    }
    nrm = epi__norm9(a);
    if (nrm > 0.0)
        for (i = 0; i < 9; i++)
            a[i] /= nrm;
    else if (e != 0)
        for (i = 0; i < 9; i++)
            a[i] = scalbn(a[i], e);
    return e != 0 ? scalbn(nrm, e) : nrm;
}

static inline void epi__cross3(const double *a, const double *b, double *out)
{
    double c0 = a[1] * b[2] - a[2] * b[1];
    double c1 = a[2] * b[0] - a[0] * b[2];
    double c2 = a[0] * b[1] - a[1] * b[0];
    out[0] = c0;
    out[1] = c1;
    out[2] = c2;
}

/** C = A B for 3x3 row-major (C may alias neither). */
static inline void epi__mat3_mul(const double *A, const double *B, double *C)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/** C = A B for row-major A (n x m) and B (m x p), each entry summed from
 *  0 in the order of l; C must not overlap A or B. */
static inline void epi__mat_mul(int n, int m, int p, const double *A, const double *B, double *C)
{
    int i, j, l;
    for (i = 0; i < n; i++)
        for (j = 0; j < p; j++) {
            double s = 0.0;
            for (l = 0; l < m; l++)
                s += A[m * i + l] * B[p * l + j];
            C[p * i + j] = s;
        }
}

static inline void epi__mat3_transpose(const double *A, double *T)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            T[3 * j + i] = A[3 * i + j];
}

static inline double epi__det3(const double *A)
{
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

/** Rotation by angle |w| about N[w] (Rodrigues), row-major. */
static inline void epi__rotation_from_vector(const double *w, double *R)
{
    double th = sqrt(epi__dot3(w, w));
    double k[3], c, s, v;
    if (th < 1e-300) {
        memset(R, 0, 9 * sizeof(double));
        R[0] = R[4] = R[8] = 1.0;
        return;
    }
    k[0] = w[0] / th; k[1] = w[1] / th; k[2] = w[2] / th;
    c = cos(th); s = sin(th); v = 1.0 - c;
    R[0] = c + k[0] * k[0] * v;        R[1] = k[0] * k[1] * v - k[2] * s; R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s; R[4] = c + k[1] * k[1] * v;        R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s; R[7] = k[2] * k[1] * v + k[0] * s; R[8] = c + k[2] * k[2] * v;
}

/** out = A v for an n x n row-major A. */
static inline void epi__matvec(int n, const double *A, const double *v, double *out)
{
    int i, j;
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++)
            s += A[n * i + j] * v[j];
        out[i] = s;
    }
}

/** (v, A v) for an n x n row-major A. */
static inline double epi__quadform(int n, const double *A, const double *v)
{
    double s = 0.0;
    int i, j;
    for (i = 0; i < n; i++) {
        double r = 0.0;
        for (j = 0; j < n; j++)
            r += A[n * i + j] * v[j];
        s += v[i] * r;
    }
    return s;
}

#endif /* EPI_LINALG_H */
