/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The 5-point minimal solver: the essential matrices through exactly five
 * correspondences of normalised coordinates y = K^-1 x.
 *
 * Formulation of Stewenius, Engels & Nister (2006), "Recent developments
 * on direct relative orientation", section 3 (the Groebner-basis /
 * action-matrix form of Nister 2004):
 *   1. The five rows y2_a y1_b of y2^T E y1 = 0 leave a four-dimensional
 *      null space {X, Y, Z, W}; E = x X + y Y + z Z + W (eq. 5).
 *   2. det E = 0 and 2 E E^T E - tr(E E^T) E = 0 (eqs. 3, 4) are ten
 *      cubics in (x, y, z) over the 20 monomials of degree <= 3.
 *   3. Gauss-Jordan elimination of the 10 x 20 coefficient matrix on its
 *      ten degree-3 columns expresses each degree-3 monomial in the basis
 *      b = (x^2, xy, xz, y^2, yz, z^2, x, y, z, 1) of the quotient ring.
 *   4. Multiplication by x maps the basis into itself: x b = M b (the
 *      action matrix), so each real eigenvector of M is b at a solution,
 *      and E ~ b_x X + b_y Y + b_z Z + b_1 W (no division by b_1).
 * The null space comes from Gauss-Jordan elimination with complete
 * pivoting of the 5 x 9 system (no LAPACK call), the eigenvectors from
 * dgeev (src/linalg). Every E returned has unit Frobenius norm and its
 * entry of largest magnitude positive.
 */
#include <math.h>
#include <string.h>

#include "emat.h"

/* a pivot below this fraction of the largest entry: the five rows (or
 * the ten cubics) are numerically dependent */
#define EPI__5PT_PIVOT_TOL 1e-11
/* a complex pair with |Im| below this fraction of the modulus is a
 * (perturbed) double real root and is kept */
#define EPI__5PT_IMAG_TOL 1e-9
/* Gauss-Newton steps of the root polish */
#define EPI__5PT_POLISH_STEPS 2

/* Cramer's rule for the 3 x 3 normal equations of the polish.
 * @return 0, or -1 if singular. */
static int epi__5pt_solve3(const double A[9], const double b[3], double x[3])
{
    const double det = epi__det3(A);
    double M[9];
    int k, i;
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return -1;
    for (k = 0; k < 3; k++) {
        memcpy(M, A, sizeof M);
        for (i = 0; i < 3; i++)
            M[3 * i + k] = b[i];
        x[k] = epi__det3(M) / det;
    }
    return 0;
}

/* Monomials. Linear forms have the coefficients of (x, y, z, 1), index
 * 0..3. Quadratic monomials are pairs of those, in the order
 * x^2 xy xz y^2 yz z^2 x y z 1; cubic ones are triples: first the ten of
 * degree 3 (x^3 x^2y x^2z xy^2 xyz xz^2 y^3 y^2z yz^2 z^3), then the
 * quadratic list times 1 (the basis b, cubic index 10 + quadratic index). */
static const unsigned char epi__5pt_qidx[4][4] = {
    {0, 1, 2, 6}, {1, 3, 4, 7}, {2, 4, 5, 8}, {6, 7, 8, 9}};
/* cubic index of (quadratic monomial k) * (linear variable i) */
static const unsigned char epi__5pt_cql[10][4] = {
    {0, 1, 2, 10},   {1, 3, 4, 11},   {2, 4, 5, 12},   {3, 6, 7, 13},   {4, 7, 8, 14},
    {5, 8, 9, 15},   {10, 11, 12, 16}, {11, 13, 14, 17}, {12, 14, 15, 18}, {16, 17, 18, 19}};

/* q = a b for linear forms a, b */
static void epi__5pt_mul11(const double a[4], const double b[4], double q[10])
{
    int i, j;
    memset(q, 0, 10 * sizeof(double));
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            q[epi__5pt_qidx[i][j]] += a[i] * b[j];
}

/* c += s q a for a quadratic q and a linear a */
static void epi__5pt_addmul21(double s, const double q[10], const double a[4], double c[20])
{
    int k, i;
    for (k = 0; k < 10; k++) {
        const double sq = s * q[k];
        for (i = 0; i < 4; i++)
            c[epi__5pt_cql[k][i]] += sq * a[i];
    }
}

/* Gauss-Jordan elimination with complete pivoting of the 5 x 9 system A
 * (row-major); the four null vectors as rows of N (each then normalised).
 * @return 0, or -1 if the rank is below 5. */
static int epi__5pt_null4(double A[45], double N[36])
{
    int col[9], r, i, j, k;
    double big = 0.0;
    for (j = 0; j < 9; j++)
        col[j] = j;
    for (i = 0; i < 45; i++)
        if (fabs(A[i]) > big)
            big = fabs(A[i]);
    if (!(big > 0.0) || !isfinite(big))
        return -1;
    for (r = 0; r < 5; r++) {
        int pr = r, pc = r;
        double p = 0.0, inv;
        for (i = r; i < 5; i++)
            for (j = r; j < 9; j++)
                if (fabs(A[9 * i + col[j]]) > p) {
                    p = fabs(A[9 * i + col[j]]);
                    pr = i;
                    pc = j;
                }
        if (!(p > EPI__5PT_PIVOT_TOL * big))
            return -1;
        if (pr != r)
            for (j = 0; j < 9; j++) {
                double t = A[9 * r + j];
                A[9 * r + j] = A[9 * pr + j];
                A[9 * pr + j] = t;
            }
        k = col[r]; col[r] = col[pc]; col[pc] = k;
        inv = 1.0 / A[9 * r + col[r]];
        for (j = 0; j < 9; j++)
            A[9 * r + j] *= inv;
        for (i = 0; i < 5; i++) {
            double f;
            if (i == r)
                continue;
            f = A[9 * i + col[r]];
            if (f != 0.0)
                for (j = 0; j < 9; j++)
                    A[9 * i + j] -= f * A[9 * r + j];
        }
    }
    /* free column col[5 + k]: 1 there, -A[i][free] in pivot column col[i] */
    for (k = 0; k < 4; k++) {
        double *v = N + 9 * k;
        memset(v, 0, 9 * sizeof(double));
        v[col[5 + k]] = 1.0;
        for (i = 0; i < 5; i++)
            v[col[i]] = -A[9 * i + col[5 + k]];
    }
    /* Gram-Schmidt: a well-conditioned basis for the cubics */
    for (k = 0; k < 4; k++) {
        double *v = N + 9 * k, nrm;
        for (i = 0; i < k; i++) {
            const double d = epi__dot9(v, N + 9 * i);
            for (j = 0; j < 9; j++)
                v[j] -= d * N[9 * i + j];
        }
        nrm = epi__norm9(v);
        if (!(nrm > 0.0))
            return -1;
        for (j = 0; j < 9; j++)
            v[j] /= nrm;
    }
    return 0;
}

/* The ten cubics (rows of C, 10 x 20) of E = x X + y Y + z Z + W, with
 * X..W the rows of N. Eqs. (3)-(4) of Stewenius et al. */
static void epi__5pt_cubics(const double N[36], double C[200])
{
    double L[9][4];   /* E_ij as a linear form */
    double P[9][10];  /* (E E^T)_ij, quadratic */
    double Q[10], tr[10];
    int i, j, k, m;
    for (i = 0; i < 9; i++) {
        L[i][0] = N[i];
        L[i][1] = N[9 + i];
        L[i][2] = N[18 + i];
        L[i][3] = N[27 + i];
    }
    memset(C, 0, 200 * sizeof(double));
    /* det E by the first row's cofactors */
    for (k = 0; k < 3; k++) {
        const int c1 = (k + 1) % 3, c2 = (k + 2) % 3;
        double a[10], b[10];
        epi__5pt_mul11(L[3 + c1], L[6 + c2], a);
        epi__5pt_mul11(L[3 + c2], L[6 + c1], b);
        for (m = 0; m < 10; m++)
            a[m] -= b[m];
        epi__5pt_addmul21(1.0, a, L[k], C);
    }
    /* E E^T (symmetric) and its trace */
    memset(tr, 0, sizeof tr);
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++) {
            memset(P[3 * i + j], 0, 10 * sizeof(double));
            for (k = 0; k < 3; k++) {
                epi__5pt_mul11(L[3 * i + k], L[3 * j + k], Q);
                for (m = 0; m < 10; m++)
                    P[3 * i + j][m] += Q[m];
            }
            if (j != i)
                memcpy(P[3 * j + i], P[3 * i + j], 10 * sizeof(double));
            else
                for (m = 0; m < 10; m++)
                    tr[m] += P[3 * i + i][m];
        }
    /* 2 (E E^T) E - tr(E E^T) E, entry (i, j) in row 1 + 3 i + j */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double *row = C + 20 * (1 + 3 * i + j);
            for (k = 0; k < 3; k++)
                epi__5pt_addmul21(2.0, P[3 * i + k], L[3 * k + j], row);
            epi__5pt_addmul21(-1.0, tr, L[3 * i + j], row);
        }
}

/* Gauss-Jordan on the first ten columns of C (row pivoting), then the
 * action matrix of x (10 x 10, row-major): M[j] is x b_j in the basis.
 * @return 0, or -1 if the degree-3 block is singular. */
static int epi__5pt_action(double C[200], double M[100])
{
    int r, i, j;
    double big = 0.0;
    for (i = 0; i < 10; i++) { /* rows to unit max-norm: comparable pivots */
        double m = 0.0;
        for (j = 0; j < 20; j++)
            if (fabs(C[20 * i + j]) > m)
                m = fabs(C[20 * i + j]);
        if (!(m > 0.0) || !isfinite(m))
            return -1;
        for (j = 0; j < 20; j++)
            C[20 * i + j] /= m;
    }
    for (r = 0; r < 10; r++) {
        int pr = r;
        double p = fabs(C[20 * r + r]), inv;
        for (i = r + 1; i < 10; i++)
            if (fabs(C[20 * i + r]) > p) {
                p = fabs(C[20 * i + r]);
                pr = i;
            }
        if (r == 0)
            big = p;
        if (!(p > EPI__5PT_PIVOT_TOL * big))
            return -1;
        if (pr != r)
            for (j = r; j < 20; j++) {
                double t = C[20 * r + j];
                C[20 * r + j] = C[20 * pr + j];
                C[20 * pr + j] = t;
            }
        inv = 1.0 / C[20 * r + r];
        for (j = r; j < 20; j++)
            C[20 * r + j] *= inv;
        for (i = 0; i < 10; i++) {
            double f;
            if (i == r)
                continue;
            f = C[20 * i + r];
            if (f != 0.0)
                for (j = r; j < 20; j++)
                    C[20 * i + j] -= f * C[20 * r + j];
        }
    }
    /* row c of [I | B]: m_c + sum_l B_cl b_l = 0, so m_c = -B_c . b */
    for (j = 0; j < 10; j++) {
        const int c = epi__5pt_cql[j][0];
        if (c < 10)
            for (i = 0; i < 10; i++)
                M[10 * j + i] = -C[20 * c + 10 + i];
        else {
            memset(M + 10 * j, 0, 10 * sizeof(double));
            M[10 * j + (c - 10)] = 1.0;
        }
    }
    return 0;
}

/* The ten constraints g(E) = (det E, 2 E E^T E - tr(E E^T) E) and, when
 * D is given, their derivative in direction D:
 *     d det = <cof E, D>,
 *     dT = 2 (D E^T E + E D^T E + E E^T D) - 2 <E, D> E - tr(E E^T) D. */
static void epi__5pt_constraints(const double E[9], const double *D, double g[10])
{
    double Et[9], EEt[9], T1[9], T2[9], tr = 0.0;
    int i;
    epi__mat3_transpose(E, Et);
    epi__mat3_mul(E, Et, EEt);
    tr = EEt[0] + EEt[4] + EEt[8];
    if (D == NULL) {
        g[0] = epi__det3(E);
        epi__mat3_mul(EEt, E, T1);
        for (i = 0; i < 9; i++)
            g[1 + i] = 2.0 * T1[i] - tr * E[i];
        return;
    } else {
        double cof[9], Dt[9], EtE[9], ED = epi__dot9(E, D);
        cof[0] = E[4] * E[8] - E[5] * E[7]; cof[1] = E[5] * E[6] - E[3] * E[8]; cof[2] = E[3] * E[7] - E[4] * E[6];
        cof[3] = E[2] * E[7] - E[1] * E[8]; cof[4] = E[0] * E[8] - E[2] * E[6]; cof[5] = E[1] * E[6] - E[0] * E[7];
        cof[6] = E[1] * E[5] - E[2] * E[4]; cof[7] = E[2] * E[3] - E[0] * E[5]; cof[8] = E[0] * E[4] - E[1] * E[3];
        g[0] = epi__dot9(cof, D);
        epi__mat3_transpose(D, Dt);
        epi__mat3_mul(Et, E, EtE);
        epi__mat3_mul(D, EtE, T1);           /* D E^T E */
        for (i = 0; i < 9; i++)
            g[1 + i] = 2.0 * T1[i] - 2.0 * ED * E[i] - tr * D[i];
        epi__mat3_mul(Dt, E, T2);            /* D^T E */
        epi__mat3_mul(E, T2, T1);            /* E D^T E */
        for (i = 0; i < 9; i++)
            g[1 + i] += 2.0 * T1[i];
        epi__mat3_mul(EEt, D, T1);           /* E E^T D */
        for (i = 0; i < 9; i++)
            g[1 + i] += 2.0 * T1[i];
    }
}

/* Gauss-Newton steps on the coefficients c of E = sum c_k N_k (the one of
 * largest magnitude held fixed): the eigenvector of a nearly repeated
 * eigenvalue is accurate to only ~eps / gap, the polished root to eps. */
static void epi__5pt_polish(const double N[36], double c[4])
{
    int it, i, j, k, p = 0;
    for (k = 1; k < 4; k++)
        if (fabs(c[k]) > fabs(c[p]))
            p = k;
    for (it = 0; it < EPI__5PT_POLISH_STEPS; it++) {
        double E[9], g[10], J[3][10], A[9], b[3], d[3];
        int free[3], m = 0;
        for (i = 0; i < 9; i++)
            E[i] = c[0] * N[i] + c[1] * N[9 + i] + c[2] * N[18 + i] + c[3] * N[27 + i];
        epi__5pt_constraints(E, NULL, g);
        for (k = 0; k < 4; k++)
            if (k != p) {
                free[m] = k;
                epi__5pt_constraints(E, N + 9 * k, J[m]);
                m++;
            }
        for (i = 0; i < 3; i++) {
            b[i] = 0.0;
            for (k = 0; k < 10; k++)
                b[i] -= J[i][k] * g[k];
            for (j = 0; j < 3; j++) {
                A[3 * i + j] = 0.0;
                for (k = 0; k < 10; k++)
                    A[3 * i + j] += J[i][k] * J[j][k];
            }
        }
        if (epi__5pt_solve3(A, b, d) != 0)
            return;
        for (i = 0; i < 3; i++)
            c[free[i]] += d[i];
    }
}

/* E from eigenvector b: b_x X + b_y Y + b_z Z + b_1 W, unit norm, largest
 * entry positive. @return 0, or -1 if E vanishes. */
static int epi__5pt_compose(const double N[36], const double b[10], double E[9])
{
    double c[4];
    int i, imax = 0;
    double nrm = sqrt(b[6] * b[6] + b[7] * b[7] + b[8] * b[8] + b[9] * b[9]);
    if (!(nrm > 0.0) || !isfinite(nrm))
        return -1;
    for (i = 0; i < 4; i++)
        c[i] = b[6 + i] / nrm;
    epi__5pt_polish(N, c);
    for (i = 0; i < 9; i++)
        E[i] = c[0] * N[i] + c[1] * N[9 + i] + c[2] * N[18 + i] + c[3] * N[27 + i];
    nrm = epi__norm9(E);
    if (!(nrm > 0.0) || !isfinite(nrm))
        return -1;
    for (i = 0; i < 9; i++) {
        E[i] /= nrm;
        if (fabs(E[i]) > fabs(E[imax]))
            imax = i;
    }
    if (E[imax] < 0.0)
        for (i = 0; i < 9; i++)
            E[i] = -E[i];
    return 0;
}

epi_status epi__five_point(const double *y1, const double *y2, double E_out[90], int *count_out)
{
    double A[45], N[36], C[200], M[100], wr[10], wi[10], V[100];
    int i, count = 0;
    for (i = 0; i < 5; i++) { /* coefficient of E_ab in y2^T E y1 is y2_a y1_b */
        const double a = y1[2 * i], b = y1[2 * i + 1], c = y2[2 * i], d = y2[2 * i + 1];
        double *r = A + 9 * i;
        r[0] = c * a; r[1] = c * b; r[2] = c;
        r[3] = d * a; r[4] = d * b; r[5] = d;
        r[6] = a;     r[7] = b;     r[8] = 1.0;
    }
    if (epi__5pt_null4(A, N) != 0)
        return EPI_E_DEGENERATE;
    epi__5pt_cubics(N, C);
    if (epi__5pt_action(C, M) != 0)
        return EPI_E_DEGENERATE;
    if (epi__la_eig_general(10, M, wr, wi, V) != EPI_OK)
        return EPI_E_NUMERICAL;
    for (i = 0; i < 10; i++) {
        if (wi[i] != 0.0) { /* a pair: rows i, i + 1 are Re and Im of one vector */
            if (fabs(wi[i]) <= EPI__5PT_IMAG_TOL * hypot(wr[i], wi[i]) &&
                epi__5pt_compose(N, V + 10 * i, E_out + 9 * count) == 0)
                count++;
            i++;
            continue;
        }
        if (epi__5pt_compose(N, V + 10 * i, E_out + 9 * count) == 0)
            count++;
    }
    *count_out = count;
    return EPI_OK;
}

epi_status epi_five_point(const double y1[10], const double y2[10], double E_out[90], int *count_out)
{
    double E[90];
    int count = 0;
    epi_status st;
    if (y1 == NULL || y2 == NULL || E_out == NULL || count_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!epi__all_finite(y1, 10) || !epi__all_finite(y2, 10))
        return EPI_E_NONFINITE;
    if (epi__overlaps(E_out, 90 * sizeof(double), y1, 10 * sizeof(double)) ||
        epi__overlaps(E_out, 90 * sizeof(double), y2, 10 * sizeof(double)) ||
        epi__overlaps(count_out, sizeof(int), y1, 10 * sizeof(double)) ||
        epi__overlaps(count_out, sizeof(int), y2, 10 * sizeof(double)) ||
        epi__overlaps(count_out, sizeof(int), E_out, 90 * sizeof(double)))
        return EPI_E_ALIASING;
    st = epi__five_point(y1, y2, E, &count);
    if (st < 0)
        return st;
    memcpy(E_out, E, (size_t)count * 9 * sizeof(double));
    *count_out = count;
    return EPI_OK;
}
