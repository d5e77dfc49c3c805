/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The statistically optimal homography: FNS (Chojnacki et al.; 000 eqs.
 * (19)-(25) with two constraint rows instead of one) and the Gold Standard
 * that minimises the reprojection error by the same fit on corrected
 * points (000 section 7, eqs. (94)-(99), for the homography).
 *
 * J(h) = sum g^T W g with g = A h and W = (J J^T)^-1, J the Jacobian of g in
 * (x1, y1, x2, y2), each column of J linear in h: dg_k/dc = D_kc . h. Then
 * grad J / 2 = (M - L) h with M = sum A^T W A and L = sum_c e_c e_c^T,
 * e_c = sum_k v_k D_kc, v = W g; FNS iterates h <- the eigenvector of M - L
 * of the smallest eigenvalue. The D_kc are sparse (kernels.h gives their
 * values D_kc . h):
 *     D_1x1 = -f0 e4 + y2 e7,  D_1y1 = -f0 e5 + y2 e8,  D_1x2 = 0,  D_1y2 = (0, 0, a)
 *     D_2x1 =  f0 e1 - x2 e7,  D_2y1 =  f0 e2 - x2 e8,  D_2x2 = (0, 0, -a),  D_2y2 = 0
 * (e_j the unit 9-vectors, 1-based; a = (x1, y1, f0)).
 */
#include "hmat.h"

/* J J^T at the bases, the two Jacobian rows' inner products (kernels.h) */
static int epi__hmat_weight(const double C[3], double W[3])
{
    const double det = C[0] * C[2] - C[1] * C[1];
    if (!(det > 1e-300 * (C[0] * C[2] + 1e-300)) || !isfinite(det))
        return 0;
    W[0] = C[2] / det;
    W[1] = -C[1] / det;
    W[2] = C[0] / det;
    return 1;
}

double epi__hmat_sampson(const double h[9], const double a[3], const double b[3])
{
    double g[2], C[3], W[3];
    epi__homography_sampson_terms(h, a, b, g, C);
    if (!epi__hmat_weight(C, W))
        return HUGE_VAL;
    return W[0] * g[0] * g[0] + 2.0 * W[1] * g[0] * g[1] + W[2] * g[1] * g[1];
}

/* The rows A* = A(x^) + sum_c t_c D_c(x^) of point i (t = NULL: A(x)). */
static void epi__hmat_rows_at(const double a[3], const double b[3], const double *ti, double A[2][9])
{
    int k;
    epi__homography_rows(a, b, A);
    if (ti == NULL)
        return;
    A[0][3] += -b[2] * ti[0];
    A[0][6] += b[1] * ti[0];
    A[0][4] += -b[2] * ti[1];
    A[0][7] += b[1] * ti[1];
    A[1][0] += b[2] * ti[0];
    A[1][6] += -b[0] * ti[0];
    A[1][1] += b[2] * ti[1];
    A[1][7] += -b[0] * ti[1];
    for (k = 0; k < 3; k++) {
        A[1][6 + k] -= a[k] * ti[2];
        A[0][6 + k] += a[k] * ti[3];
    }
}

/* M, and L (if not NULL) at h; J = sum g^T W g. */
static epi_status epi__hmat_accum_ml(const epi__data *d, const double *t, const double h[9], double M[81],
                                     double *L, double *J_out)
{
    double a[3], b[3], A[2][9], g0[2], C[3], W[3], J = 0.0;
    size_t i;
    int p, q, k;
    memset(M, 0, 81 * sizeof(double));
    if (L != NULL)
        memset(L, 0, 81 * sizeof(double));
    for (i = 0; i < d->n; i++) {
        double g[2], v[2], e[4][9];
        const double *ti = t != NULL ? t + 4 * i : NULL;
        epi__hmat_bases(d, t, i, a, b);
        epi__hmat_rows_at(a, b, ti, A);
        epi__homography_sampson_terms(h, a, b, g0, C);
        if (!epi__hmat_weight(C, W))
            return EPI_E_NUMERICAL;
        g[0] = epi__dot9(A[0], h);
        g[1] = epi__dot9(A[1], h);
        v[0] = W[0] * g[0] + W[1] * g[1];
        v[1] = W[1] * g[0] + W[2] * g[1];
        J += g[0] * v[0] + g[1] * v[1];
        for (p = 0; p < 9; p++)
            for (q = p; q < 9; q++)
                M[9 * p + q] += W[0] * A[0][p] * A[0][q] + W[1] * (A[0][p] * A[1][q] + A[1][p] * A[0][q]) +
                                W[2] * A[1][p] * A[1][q];
        if (L == NULL)
            continue;
        memset(e, 0, sizeof e);
        /* e_c = v1 D_1c + v2 D_2c for c = x1, y1, x2, y2 */
        e[0][0] = v[1] * b[2];
        e[0][3] = -v[0] * b[2];
        e[0][6] = v[0] * b[1] - v[1] * b[0];
        e[1][1] = v[1] * b[2];
        e[1][4] = -v[0] * b[2];
        e[1][7] = v[0] * b[1] - v[1] * b[0];
        for (k = 0; k < 3; k++) {
            e[2][6 + k] = -v[1] * a[k];
            e[3][6 + k] = v[0] * a[k];
        }
        for (k = 0; k < 4; k++)
            for (p = 0; p < 9; p++)
                if (e[k][p] != 0.0)
                    for (q = p; q < 9; q++)
                        L[9 * p + q] += e[k][p] * e[k][q];
    }
    epi__symmetrize_upper(9, M);
    if (L != NULL)
        epi__symmetrize_upper(9, L);
    if (J_out != NULL)
        *J_out = J;
    return isfinite(J) ? EPI_OK : EPI_E_NUMERICAL;
}

epi_status epi__hmat_accum(const epi__data *d, const double *t, const double h[9], double M[81], double *J_out)
{
    return epi__hmat_accum_ml(d, t, h, M, NULL, J_out);
}

epi_status epi__hmat_fns(epi__msg *msg, const epi__data *d, const double *t, double h[9], const epi__hopts *o,
                         int *iterations, int *converged)
{
    double M[81], L[81], X[81], eval[9], evec[81], hn[9];
    int it, k;
    *converged = 0;
    for (it = 1; it <= o->max_iter; it++) {
        double s = 0.0, dist;
        epi_status st = epi__hmat_accum_ml(d, t, h, M, L, NULL);
        EPI_FAIL_IF(st < 0, msg, st, "a point maps to the line at infinity of image 2: H is singular there");
        for (k = 0; k < 81; k++)
            X[k] = M[k] - L[k];
        EPI_TRY(epi__la_sym_eig(9, X, eval, evec));
        memcpy(hn, evec, sizeof hn);
        for (k = 0; k < 9; k++)
            s += hn[k] * h[k];
        if (s < 0.0)
            for (k = 0; k < 9; k++)
                hn[k] = -hn[k];
        dist = 0.0;
        for (k = 0; k < 9; k++)
            dist += (hn[k] - h[k]) * (hn[k] - h[k]);
        memcpy(h, hn, sizeof hn);
        *iterations = it;
        if (sqrt(dist) < o->tol) { /* eq. (25): stop when u no longer moves */
            *converged = 1;
            break;
        }
    }
    return EPI_OK;
}

/* t <- J^T W g* at x^ for h: the projection of x onto the linearised
 * homography about x^ (000 eq. (99) for two rows). Returns sum |t|^2. */
static double epi__hmat_correct(const epi__data *d, const double h[9], double *t)
{
    double E = 0.0;
    size_t i;
    for (i = 0; i < d->n; i++) {
        double a[3], b[3], A[2][9], g0[2], C[3], W[3], g[2], v[2], p3, *ti = t + 4 * i;
        double j10, j11, j20, j21;
        epi__hmat_bases(d, t, i, a, b);
        epi__hmat_rows_at(a, b, ti, A);
        epi__homography_sampson_terms(h, a, b, g0, C);
        if (!epi__hmat_weight(C, W))
            return HUGE_VAL;
        g[0] = epi__dot9(A[0], h);
        g[1] = epi__dot9(A[1], h);
        v[0] = W[0] * g[0] + W[1] * g[1];
        v[1] = W[1] * g[0] + W[2] * g[1];
        p3 = h[6] * a[0] + h[7] * a[1] + h[8] * a[2];
        j10 = -b[2] * h[3] + b[1] * h[6];
        j11 = -b[2] * h[4] + b[1] * h[7];
        j20 = b[2] * h[0] - b[0] * h[6];
        j21 = b[2] * h[1] - b[0] * h[7];
        ti[0] = j10 * v[0] + j20 * v[1];
        ti[1] = j11 * v[0] + j21 * v[1];
        ti[2] = -p3 * v[1];
        ti[3] = p3 * v[0];
        E += ti[0] * ti[0] + ti[1] * ti[1] + ti[2] * ti[2] + ti[3] * ti[3];
    }
    return E;
}

epi_status epi__hmat_gold(epi__msg *msg, const epi__data *d, double h[9], const epi__hopts *o, double *t,
                          int *iterations, int *converged, double *E_out)
{
    double E_prev = HUGE_VAL, E = HUGE_VAL;
    int outer, inner = 0, inner_conv = 1;
    memset(t, 0, 4 * d->n * sizeof(double));
    *converged = 0;
    *iterations = 0;
    for (outer = 1; outer <= o->max_iter; outer++) {
        int c;
        EPI_TRY(epi__hmat_fns(msg, d, outer == 1 ? NULL : t, h, o, &inner, &c));
        inner_conv &= c;
        E = epi__hmat_correct(d, h, t);
        EPI_FAIL_IF(!isfinite(E), msg, EPI_E_NUMERICAL, "a corrected point maps to the line at infinity");
        *iterations = outer;
        /* 000 section 7 step 4: stop when E no longer changes, or when h
         * no longer moves (then neither do the corrections: noise-free
         * data, where E is rounding noise) */
        if (fabs(E - E_prev) <= o->tol * (E + 1e-300) || E == 0.0 || (outer > 1 && c && inner == 1)) {
            *converged = inner_conv;
            break;
        }
        E_prev = E;
    }
    *E_out = E;
    return EPI_OK;
}
