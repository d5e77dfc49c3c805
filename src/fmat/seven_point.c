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
 * 7 x 9 system are O(1). The null space comes from Gauss-Jordan elimination
 * with complete pivoting (a few hundred flops, no LAPACK call: the robust
 * loop solves thousands of samples), the cubic in closed form polished by
 * Newton steps. G here is the transpose of the papers' F in the same frame.
 */
#include "methods.h"

/* rank test of the 7 x 9 system: a pivot below this fraction of the
 * largest entry means that the seven rows are (numerically) dependent */
#define EPI__7PT_PIVOT_TOL 1e-11

static void epi__seven_point_rows(const double *q1, const double *q2, double A[63])
{
    int i;
    for (i = 0; i < 7; i++) {
        const double x1 = q1[2 * i], y1 = q1[2 * i + 1], x2 = q2[2 * i], y2 = q2[2 * i + 1];
        double *r = A + 9 * i;
        /* coefficient of G_ab in q2^T G q1 is q2_a q1_b */
        r[0] = x2 * x1; r[1] = x2 * y1; r[2] = x2;
        r[3] = y2 * x1; r[4] = y2 * y1; r[5] = y2;
        r[6] = x1;      r[7] = y1;      r[8] = 1.0;
    }
}

/* Null space of the 7 x 9 matrix A (destroyed): two orthonormal 9-vectors.
 * @return 0, or -1 if the rank is below 7. */
static int epi__null2(double A[63], double N1[9], double N2[9])
{
    int col[9], r, c, k, i, j;
    double big = 0.0, nrm;
    for (c = 0; c < 9; c++)
        col[c] = c;
    for (i = 0; i < 63; i++)
        if (fabs(A[i]) > big)
            big = fabs(A[i]);
    if (!(big > 0.0) || !isfinite(big))
        return -1;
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
    /* [I | V] in the permuted columns: free column col[7 + j] gives the
     * null vector with 1 there and -V in the pivot columns */
    memset(N1, 0, 9 * sizeof(double));
    memset(N2, 0, 9 * sizeof(double));
    N1[col[7]] = 1.0;
    N2[col[8]] = 1.0;
    for (k = 0; k < 7; k++) {
        N1[col[k]] = -A[9 * k + col[7]];
        N2[col[k]] = -A[9 * k + col[8]];
    }
    /* orthonormalise (Gram-Schmidt): a well-conditioned pencil */
    epi__normalize9(N1);
    nrm = epi__dot9(N1, N2);
    for (j = 0; j < 9; j++)
        N2[j] -= nrm * N1[j];
    if (!(epi__normalize9(N2) > 0.0))
        return -1;
    return 0;
}

static double epi__cubic_eval(const double c[4], double t)
{
    return ((c[3] * t + c[2]) * t + c[1]) * t + c[0];
}

/* Real roots of c[3] t^3 + c[2] t^2 + c[1] t + c[0] with c[3] != 0:
 * Cardano (one real root) or the trigonometric form (three), then two
 * Newton steps on the original polynomial. @return the number of roots. */
static int epi__cubic_roots(const double c[4], double t_out[3])
{
    const double b = c[2] / c[3], cc = c[1] / c[3], d = c[0] / c[3];
    const double p = cc - b * b / 3.0, q = 2.0 * b * b * b / 27.0 - b * cc / 3.0 + d;
    const double disc = 0.25 * q * q + p * p * p / 27.0;
    int m, i, k;
    if (disc > 0.0 || p >= 0.0) { /* one real root (or a triple root at p = q = 0) */
        double s = sqrt(disc > 0.0 ? disc : 0.0);
        double A = -cbrt(q >= 0.0 ? 0.5 * q + s : 0.5 * q - s); /* no cancellation */
        double B = A != 0.0 ? -p / (3.0 * A) : 0.0;
        t_out[0] = A + B - b / 3.0;
        m = 1;
    } else { /* three real roots */
        double r = 2.0 * sqrt(-p / 3.0);
        double arg = 3.0 * q / (p * r);
        double phi;
        if (arg > 1.0)
            arg = 1.0;
        if (arg < -1.0)
            arg = -1.0;
        phi = acos(arg) / 3.0;
        for (k = 0; k < 3; k++)
            t_out[k] = r * cos(phi - 2.0943951023931957 * k) - b / 3.0;
        m = 3;
    }
    for (i = 0; i < m; i++)
        for (k = 0; k < 2; k++) {
            double t = t_out[i];
            double f = epi__cubic_eval(c, t), df = (3.0 * c[3] * t + 2.0 * c[2]) * t + c[1];
            if (df != 0.0 && isfinite(f / df)) {
                double tn = t - f / df;
                if (fabs(epi__cubic_eval(c, tn)) <= fabs(f))
                    t_out[i] = tn;
            }
        }
    return m;
}

int epi__seven_point_solve(const double *q1, const double *q2, double G_out[27])
{
    double A[63], N1[9], N2[9], cof1[9], cof2[9], c[4], roots[3], G[27];
    const double *P, *Q; /* the pencil G = P + t Q with |det Q| >= |det P| */
    int m, k, i, count = 0;
    epi__seven_point_rows(q1, q2, A);
    if (epi__null2(A, N1, N2) < 0)
        return 0;
    epi__cofactor(N1, cof1);
    epi__cofactor(N2, cof2);
    /* the root at t = infinity (G = Q) of one parametrisation is t = 0 of
     * the other: taking the larger of det N1, det N2 as the leading
     * coefficient keeps every root finite */
    if (fabs(epi__det9(N2)) >= fabs(epi__det9(N1))) {
        P = N1; Q = N2;
        c[0] = epi__det9(N1); c[1] = epi__dot9(cof1, N2); c[2] = epi__dot9(cof2, N1); c[3] = epi__det9(N2);
    } else {
        P = N2; Q = N1;
        c[0] = epi__det9(N2); c[1] = epi__dot9(cof2, N1); c[2] = epi__dot9(cof1, N2); c[3] = epi__det9(N1);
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
    m = epi__cubic_roots(c, roots);
    for (k = 0; k < m; k++) {
        double *g = G + 9 * count;
        if (!isfinite(roots[k]))
            continue;
        for (i = 0; i < 9; i++)
            g[i] = P[i] + roots[k] * Q[i];
        if (epi__normalize9(g) > 0.0 && epi__all_finite(g, 9))
            count++;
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
