/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The 7-point minimal solver: the fundamental matrices through exactly
 * seven correspondences.
 *
 * Seven epipolar equations q2^T G q1 = 0 (one linear row in the nine
 * entries of G each) leave a two-dimensional null space {A, B}. The rank
 * constraint det G = 0 on the pencil G = A + lambda B is a cubic in lambda,
 *     det(A + lambda B) = det A + lambda <cof A, B> + lambda^2 <cof B, A> + lambda^3 det B,
 * (cof the cofactor matrix, the gradient of det, 000 eq. 9), so there are
 * one or three real solutions.
 *
 * Everything runs in a normalised frame: q = ((x - c) / f0, (y - c) / f0, 1)
 * with the kernels' centring and f0 (epi__frame), where the entries of the
 * 7 x 9 system are O(1). The null space comes from Gaussian elimination of
 * the row differences (the last column is all ones) with row pivoting, or,
 * for the rare nearly dependent first columns, Gauss-Jordan elimination of
 * the whole system with complete pivoting (a few hundred flops, no LAPACK
 * call: the robust loop solves tens of thousands of samples, this is its
 * hot spot), the cubic by epi__poly3_roots (src/linalg/poly.c). G here is
 * the transpose of the papers' F in the same frame.
 */
#include "methods.h"

/* rank test of the 7 x 9 system (complete pivoting): a pivot below this
 * fraction of the largest entry means that the seven rows are
 * (numerically) dependent */
#define EPI__7PT_PIVOT_TOL 1e-11

/* the fast path (epi__null2_fast) hands the sample to complete pivoting
 * when a pivot of the row differences is below this fraction of the
 * largest entry of the system... */
#define EPI__7PT_PARTIAL_TOL 1e-3
/* ... and when |p8| / (big |P|_inf), the relative size of the smallest
 * singular value of the first seven columns (see epi__null2_fast), is
 * below this (the relative error of p8 is about 8 eps over this ratio),
 * or when an entry of the two null vectors before the change of basis
 * exceeds EPI__7PT_V_LIMIT (the pivot columns of the differences are
 * then ill-conditioned and the change of basis cancels digits). With these
 * limits few samples take the fallback, and the residuals |q2^T G q1| and
 * |det G| of the others are those of Gauss-Jordan on the whole system. */
#define EPI__7PT_P8_TOL 1e-4
#define EPI__7PT_V_LIMIT 1e4

/* a plain ternary (one maxsd), not fmax: a library call without
 * -ffinite-math-only (NaN inputs are dealt with in epi__null2) */
static inline double epi__7pt_max(double a, double b) { return a > b ? a : b; }

/* max(1, |x|, |y|), the largest |component| of (x, y, 1) */
static inline double epi__7pt_scale(double x, double y)
{
    return epi__7pt_max(epi__7pt_max(fabs(x), fabs(y)), 1.0);
}

/* Row i of the system without its last entry (always 1): the coefficient
 * of G_ab in q2^T G q1 is q2_a q1_b. */
static inline void epi__seven_point_row8(const double *q1, const double *q2, int i, double r[8])
{
    const double x1 = q1[2 * i], y1 = q1[2 * i + 1], x2 = q2[2 * i], y2 = q2[2 * i + 1];
    r[0] = x2 * x1; r[1] = x2 * y1; r[2] = x2;
    r[3] = y2 * x1; r[4] = y2 * y1; r[5] = y2;
    r[6] = x1;      r[7] = y1;
}

/* The 7 x 9 system, row-major (for complete pivoting). */
static void epi__seven_point_rows(const double *q1, const double *q2, double A[63])
{
    int i;
    for (i = 0; i < 7; i++) {
        epi__seven_point_row8(q1, q2, i, A + 9 * i);
        A[9 * i + 8] = 1.0;
    }
}

/* a /= |a| with one reciprocal; entries whose squares could leave the
 * normal range go through epi__normalize9, which rescales first.
 * @return the old norm (0: a unchanged). */
static inline double epi__7pt_normalize(double a[9])
{
    const double nrm2 = epi__dot9(a, a);
    double nrm, inv;
    int i;
    if (!(nrm2 >= 0x1p-900 && nrm2 <= 0x1p900)) /* also NaN */
        return epi__normalize9(a);
    nrm = sqrt(nrm2);
    inv = 1.0 / nrm;
    for (i = 0; i < 9; i++)
        a[i] *= inv;
    return nrm;
}

/* The canonical orthonormal null basis: N1 along the null vector with
 * entry 7 (y1) = 1 and entry 8 (the constant) = 0, N2 the rest of the
 * null vector with entries 7, 8 = (0, 1), orthogonalised against N1
 * (Gram-Schmidt: a well-conditioned pencil). The fast path gives it with
 * those free entries; complete pivoting with the free columns it picks
 * (the same solutions G, perhaps in another order or sign). @return 0,
 * or -1. */
static inline int epi__null2_orthonormalise(double N1[9], double N2[9])
{
    double proj;
    int j;
    if (!(epi__7pt_normalize(N1) > 0.0))
        return -1;
    proj = epi__dot9(N1, N2);
    for (j = 0; j < 9; j++)
        N2[j] -= proj * N1[j];
    if (!(epi__7pt_normalize(N2) > 0.0))
        return -1;
    return 0;
}

/* The two null vectors from [I | V] after complete pivoting: free column
 * col[7 + j] gives the null vector with 1 there and -V in the pivot
 * columns. @return 0, or -1. */
static int epi__null2_from_reduced(const double A[63], const int col[9], double N1[9], double N2[9])
{
    int k;
    memset(N1, 0, 9 * sizeof(double));
    memset(N2, 0, 9 * sizeof(double));
    N1[col[7]] = 1.0;
    N2[col[8]] = 1.0;
    for (k = 0; k < 7; k++) {
        N1[col[k]] = -A[9 * k + col[7]];
        N2[col[k]] = -A[9 * k + col[8]];
    }
    return epi__null2_orthonormalise(N1, N2);
}

/* Step k of the forward elimination of the 6 x 8 system D, stored by
 * columns (C[c][r] = D[r][c]: the update of a column is a contiguous,
 * fixed-length loop over the rows, which vectorises): the row of the
 * largest |entry| in column k (rows k..5) is swapped into row k, inv[k]
 * is its reciprocal pivot, and column k is cleared below it (the rows from
 * an even index on; the multipliers of rows <= k are 0, which leaves them
 * unchanged). @return 0, or 1 when that pivot is not above tol. */
static inline int epi__7pt_eliminate(double C[8][6], double inv[6], int k, double tol)
{
    double best = fabs(C[k][k]), f[6];
    int pr = k, r, c;
    for (r = k + 1; r < 6; r++)
        if (fabs(C[k][r]) > best) {
            best = fabs(C[k][r]);
            pr = r;
        }
    if (!(best > tol))
        return 1;
    if (pr != k)
        for (c = k; c < 8; c++) {
            const double t = C[c][k];
            C[c][k] = C[c][pr];
            C[c][pr] = t;
        }
    inv[k] = 1.0 / C[k][k];
    for (r = 0; r < 6; r++)
        f[r] = r > k ? C[k][r] * inv[k] : 0.0;
    for (c = k + 1; c < 8; c++) {
        const double pivot_row_c = C[c][k];
        for (r = (k + 1) & ~1; r < 6; r++)
            C[c][r] -= f[r] * pivot_row_c;
    }
    return 0;
}

/* The common case, a third of the work of Gauss-Jordan elimination on the
 * whole system. The last column of the system is all ones, so the
 * differences D_i = row_i - row_0 (i = 1..6, first eight columns) carry
 * every null vector v: D v[0..7] = 0 and v8 = -row_0 . v[0..7]. Gaussian
 * elimination of the 6 x 8 D with row pivoting in the natural column order
 * (pivot columns 0..5) and back substitution give the null vectors
 *     P = (-V0, 1, 0, p8),  R = (-V1, 0, 1, r8)
 * with free entries 6, 7. The canonical basis of the complete system
 * (free entries 7, 8 = (1, 0) and (0, 1), what Gauss-Jordan with the
 * natural order would give) is then sign(p8) (p8 R - r8 P) and
 * sign(p8) P: no further elimination. A small |p8| means that the first
 * seven columns are nearly dependent (A[:, 0..6] P[0..6] = -p8 1, so the
 * smallest singular value of A[:, 0..6] is at most sqrt(7) |p8| / |P|).
 * big_out receives the largest |entry| of the system, the largest product
 * of max(1, |x2|, |y2|) and max(1, |x1|, |y1|) over the points (the scale
 * of the tolerances). @return 0, or 1 when a pivot is below
 * EPI__7PT_PARTIAL_TOL big, |p8| below EPI__7PT_P8_TOL big |P|_inf, an
 * entry of V0 or V1 above EPI__7PT_V_LIMIT, or big
 * beyond 2^900 (the eliminated entries could overflow): complete pivoting
 * takes over. A NaN input never gets through: its row or column reaches
 * one of the tested pivots, or p8 or the normalisation of N1, as NaN
 * (0 NaN is NaN, so the multipliers of the finished rows do not hide it),
 * and every comparison with NaN fails. */
static int epi__null2_fast(const double *q1, const double *q2, double *big_out, double N1[9], double N2[9])
{
    double C[8][6], A0[8], inv[6], V0[6], V1[6], p8, r8, a, b, pmax, vmax, tol, big = 0.0;
    int i, k, c;
    for (i = 0; i < 7; i++)
        big = epi__7pt_max(epi__7pt_scale(q1[2 * i], q1[2 * i + 1]) * epi__7pt_scale(q2[2 * i], q2[2 * i + 1]), big);
    *big_out = big;
    epi__seven_point_row8(q1, q2, 0, A0);
    for (i = 0; i < 6; i++) {
        double t[8];
        epi__seven_point_row8(q1, q2, i + 1, t);
        for (c = 0; c < 8; c++)
            C[c][i] = t[c] - A0[c];
    }
    if (!(big <= 0x1p900))
        return 1;
    tol = EPI__7PT_PARTIAL_TOL * big;
    /* forward elimination, one call per pivot column so that every loop
     * has a constant trip count (fully unrolled); the last pivot has no
     * row below it */
    if (epi__7pt_eliminate(C, inv, 0, tol) || epi__7pt_eliminate(C, inv, 1, tol) ||
        epi__7pt_eliminate(C, inv, 2, tol) || epi__7pt_eliminate(C, inv, 3, tol) ||
        epi__7pt_eliminate(C, inv, 4, tol))
        return 1;
    if (!(fabs(C[5][5]) > tol))
        return 1;
    inv[5] = 1.0 / C[5][5];
    pmax = 1.0; /* |P[0..6]|_inf */
    vmax = 0.0; /* the largest |entry| of V0, V1 */
    p8 = -A0[6];
    r8 = -A0[7];
    for (k = 5; k >= 0; k--) { /* back substitution for the two free columns */
        double s0 = C[6][k], s1 = C[7][k];
        for (c = k + 1; c < 6; c++) {
            s0 -= C[c][k] * V0[c];
            s1 -= C[c][k] * V1[c];
        }
        V0[k] = s0 * inv[k];
        V1[k] = s1 * inv[k];
        pmax = epi__7pt_max(fabs(V0[k]), pmax);
        vmax = epi__7pt_max(fabs(V1[k]), vmax);
        p8 += A0[k] * V0[k];
        r8 += A0[k] * V1[k];
    }
    if (!(fabs(p8) > EPI__7PT_P8_TOL * big * pmax) || !(epi__7pt_max(pmax, vmax) <= EPI__7PT_V_LIMIT))
        return 1;
    a = fabs(p8);
    b = p8 > 0.0 ? r8 : -r8;
    for (c = 0; c < 6; c++) {
        N1[c] = b * V0[c] - a * V1[c];
        N2[c] = p8 > 0.0 ? -V0[c] : V0[c];
    }
    N1[6] = -b;
    N1[7] = a;
    N1[8] = 0.0;
    N2[6] = p8 > 0.0 ? 1.0 : -1.0;
    N2[7] = 0.0;
    N2[8] = a;
    return epi__null2_orthonormalise(N1, N2) < 0 ? 1 : 0;
}

/* Null space of the 7 x 9 matrix A (destroyed) whose largest |entry| is
 * big, by Gauss-Jordan elimination with complete pivoting: two
 * orthonormal 9-vectors. @return 0, or -1 if the rank is below 7. */
static int epi__null2_complete(double A[63], double big, double N1[9], double N2[9])
{
    int col[9], r, c, k;
    for (c = 0; c < 9; c++)
        col[c] = c;
    for (k = 0; k < 7; k++) {
        /* complete pivoting: the largest remaining entry */
        int pr = k, pc = k;
        double best = 0.0, piv;
        for (r = k; r < 7; r++)
            for (c = k; c < 9; c++)
                if (fabs(A[9 * r + col[c]]) > best) {
                    best = fabs(A[9 * r + col[c]]);
                    pr = r;
                    pc = c;
                }
        if (best <= EPI__7PT_PIVOT_TOL * big)
            return -1;
        if (pr != k)
            for (c = 0; c < 9; c++) {
                double t = A[9 * k + c];
                A[9 * k + c] = A[9 * pr + c];
                A[9 * pr + c] = t;
            }
        if (pc != k) {
            int t = col[k];
            col[k] = col[pc];
            col[pc] = t;
        }
        piv = A[9 * k + col[k]];
        for (c = 0; c < 9; c++)
            A[9 * k + c] /= piv;
        for (r = 0; r < 7; r++) { /* Gauss-Jordan: clear the column above and below */
            double f;
            if (r == k)
                continue;
            f = A[9 * r + col[k]];
            if (f != 0.0)
                for (c = 0; c < 9; c++)
                    A[9 * r + c] -= f * A[9 * k + c];
        }
    }
    return epi__null2_from_reduced(A, col, N1, N2);
}

/* Null space of the system of the seven correspondences: two orthonormal
 * 9-vectors. @return 0, or -1 if the rank is below 7 (or an input is not
 * finite). */
static int epi__null2(const double *q1, const double *q2, double N1[9], double N2[9])
{
    double big, A[63];
    if (epi__null2_fast(q1, q2, &big, N1, N2) == 0)
        return 0;
    /* the finiteness test only here: the fast path never accepts NaN, and
     * an infinite input makes big infinite */
    if (!isfinite(big) || !epi__all_finite(q1, 14) || !epi__all_finite(q2, 14))
        return -1;
    epi__seven_point_rows(q1, q2, A);
    return epi__null2_complete(A, big, N1, N2);
}

int epi__seven_point_solve(const double *q1, const double *q2, double G_out[27])
{
    double N1[9], N2[9], cof1[9], cof2[9], c[4], roots[3], G[27], det1, det2;
    const double *P, *Q; /* the pencil G = P + t Q with |det Q| >= |det P| */
    int m, k, i, count = 0;
    if (epi__null2(q1, q2, N1, N2) < 0)
        return 0;
    epi__cofactor(N1, cof1);
    epi__cofactor(N2, cof2);
    /* the root at t = infinity (G = Q) of one parametrisation is t = 0 of
     * the other: taking the larger of det N1, det N2 as the leading
     * coefficient keeps every root finite */
    det1 = N1[0] * cof1[0] + N1[1] * cof1[1] + N1[2] * cof1[2]; /* expansion along the first row */
    det2 = N2[0] * cof2[0] + N2[1] * cof2[1] + N2[2] * cof2[2];
    if (fabs(det2) >= fabs(det1)) {
        P = N1; Q = N2;
        c[0] = det1; c[1] = epi__dot9(cof1, N2); c[2] = epi__dot9(cof2, N1); c[3] = det2;
    } else {
        P = N2; Q = N1;
        c[0] = det2; c[1] = epi__dot9(cof2, N1); c[2] = epi__dot9(cof1, N2); c[3] = det1;
    }
    if (c[3] == 0.0) { /* both null vectors singular (exactly): they are two solutions */
        memcpy(G, P, 9 * sizeof(double));
        memcpy(G + 9, Q, 9 * sizeof(double));
        count = 2;
        if (c[2] != 0.0) { /* and t c2 + c1 = 0 */
            double t = -c[1] / c[2];
            for (i = 0; i < 9; i++)
                G[18 + i] = P[i] + t * Q[i];
            if (epi__normalize9(G + 18) > 0.0 && epi__all_finite(G + 18, 9))
                count = 3;
        }
        memcpy(G_out, G, (size_t)count * 9 * sizeof(double));
        return count;
    }
    m = epi__poly3_roots(c, roots);
    for (k = 0; k < m; k++) {
        const double t = roots[k];
        double *g = G + 9 * count;
        if (!isfinite(t))
            continue;
        if (fabs(t) <= 0x1p400) {
            /* P, Q orthonormal: |P + t Q| = sqrt(1 + t^2) up to rounding */
            const double inv = 1.0 / sqrt(1.0 + t * t), t_inv = t * inv;
            for (i = 0; i < 9; i++)
                g[i] = P[i] * inv + Q[i] * t_inv;
            count++;
        } else {
            for (i = 0; i < 9; i++)
                g[i] = P[i] + t * Q[i];
            if (epi__normalize9(g) > 0.0 && epi__all_finite(g, 9))
                count++;
        }
    }
    memcpy(G_out, G, (size_t)count * 9 * sizeof(double));
    return count;
}

epi_status epi_seven_point(const double *x1, const double *x2, double F_out[27], int *count_out)
{
    epi__frame fr;
    double q1[14], q2[14], G[27], F[27], u[9];
    int m, k, i;
    if (x1 == NULL || x2 == NULL || F_out == NULL || count_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!epi__all_finite(x1, 14) || !epi__all_finite(x2, 14))
        return EPI_E_NONFINITE;
    if (epi__overlaps(F_out, sizeof F, x1, sizeof q1) || epi__overlaps(F_out, sizeof F, x2, sizeof q2) ||
        epi__overlaps(F_out, sizeof F, count_out, sizeof *count_out) ||
        epi__overlaps(count_out, sizeof *count_out, x1, sizeof q1) ||
        epi__overlaps(count_out, sizeof *count_out, x2, sizeof q2))
        return EPI_E_ALIASING;
    EPI_TRY(epi__frame_init(NULL, &fr, x1, x2, 7, 0, 0.0, 0.0, 0.0));
    for (i = 0; i < 7; i++) {
        q1[2 * i] = (x1[2 * i] - fr.c1x) / fr.f0;
        q1[2 * i + 1] = (x1[2 * i + 1] - fr.c1y) / fr.f0;
        q2[2 * i] = (x2[2 * i] - fr.c2x) / fr.f0;
        q2[2 * i + 1] = (x2[2 * i + 1] - fr.c2y) / fr.f0;
    }
    m = epi__seven_point_solve(q1, q2, G);
    if (m == 0)
        return EPI_E_DEGENERATE; /* fewer than 7 independent equations: coincident or collinear points, ... */
    for (k = 0; k < m; k++) {
        /* papers' u = vec(G^T) in the same frame, then the user's F */
        epi__mat3_transpose(G + 9 * k, u);
        epi__frame_u_to_F(&fr, u, F + 9 * k);
        if (!epi__all_finite(F + 9 * k, 9))
            return EPI_E_NUMERICAL;
    }
    memcpy(F_out, F, (size_t)m * 9 * sizeof(double));
    *count_out = m;
    return EPI_OK;
}
