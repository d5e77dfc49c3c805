/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Focal length and rotation from a pure rotation with square pixels and a
 * known principal point: in coordinates centred at the principal point
 * and divided by a scale s, the homography is H = K R K^-1 with
 * K = diag(phi, phi, 1), phi = f / s (for a rotation the lines of sight
 * are the same before and after it). Start: R ~ K^-1 H K has orthogonal
 * rows and columns of equal norms, each a linear equation in phi^2 or
 * 1 / phi^2 for the entries of a general H; every positive root is tried
 * (and a coarse grid when none is). Then Gauss-Newton (damped) on the
 * Sampson error over (w, log phi), R = R(w) R0; the whitened residuals r
 * with |r|^2 = g^T (J J^T)^-1 g of the shared kernel make J^T J the
 * Fisher information, so sd(f) = f sd(log phi) with
 * sigma^2 = J / (2n - 4).
 */
#include "hmat.h"

typedef struct epi__rf {
    const double *x1, *x2;
    size_t n;
    double c1[2], c2[2], s; /* origins (principal points) and scale of the two images */
    int np;                 /* 4: phi free (K = diag(phi, phi, 1)); 3: the cameras K1s, K2s given */
    double K1s[9], K1sinv[9], K2s[9];
} epi__rf;

/* H = K2 R K1^-1 in the scaled frame */
static void epi__rf_model(const epi__rf *c, double phi, const double R[9], double H[9])
{
    int i, j;
    if (c->np == 3) {
        double T[9];
        epi__mat3_mul(R, c->K1sinv, T);
        epi__mat3_mul(c->K2s, T, H);
        return;
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            H[3 * i + j] = R[3 * i + j] * (i < 2 ? phi : 1.0) / (j < 2 ? phi : 1.0);
}

/* whitened residual r of point i: L^-1 g with L L^T = J J^T */
static void epi__rf_residual(const epi__rf *c, const double H[9], size_t i, double r[2])
{
    double a[3], b[3], g[2], C[3], L11, L21, dd;
    a[0] = (c->x1[2 * i] - c->c1[0]) / c->s;
    a[1] = (c->x1[2 * i + 1] - c->c1[1]) / c->s;
    b[0] = (c->x2[2 * i] - c->c2[0]) / c->s;
    b[1] = (c->x2[2 * i + 1] - c->c2[1]) / c->s;
    a[2] = b[2] = 1.0;
    epi__homography_sampson_terms(H, a, b, g, C);
    if (!(C[0] > 1e-300) || !((dd = C[2] - C[1] * C[1] / C[0]) > 1e-300)) {
        r[0] = r[1] = 1e100;
        return;
    }
    L11 = sqrt(C[0]);
    L21 = C[1] / L11;
    r[0] = g[0] / L11;
    r[1] = (g[1] - L21 * r[0]) / sqrt(dd);
}

static void epi__rf_params(const epi__rf *c, const double R0[9], const double p[4], double *phi, double R[9])
{
    double dR[9];
    epi__rotation_from_vector(p, dR);
    epi__mat3_mul(dR, R0, R);
    *phi = c->np == 4 ? exp(p[3]) : 1.0;
}

static double epi__rf_cost(const epi__rf *c, const double R0[9], const double p[4])
{
    double phi, R[9], H[9], r[2], J = 0.0;
    size_t i;
    epi__rf_params(c, R0, p, &phi, R);
    epi__rf_model(c, phi, R, H);
    for (i = 0; i < c->n; i++) {
        epi__rf_residual(c, H, i, r);
        J += r[0] * r[0] + r[1] * r[1];
    }
    return J;
}

/* N = Jr^T Jr and gr = Jr^T r at p (central differences; np x np, np) */
static void epi__rf_normal(const epi__rf *c, const double R0[9], const double p[4], double N[16], double gr[4])
{
    double phi, R[9], H[9], Hp[4][9], Hm[4][9], q[4];
    const double eps = 1e-6;
    const int np = c->np;
    size_t i;
    int k, l;
    epi__rf_params(c, R0, p, &phi, R);
    epi__rf_model(c, phi, R, H);
    for (k = 0; k < np; k++) {
        memcpy(q, p, sizeof q);
        q[k] = p[k] + eps;
        epi__rf_params(c, R0, q, &phi, R);
        epi__rf_model(c, phi, R, Hp[k]);
        q[k] = p[k] - eps;
        epi__rf_params(c, R0, q, &phi, R);
        epi__rf_model(c, phi, R, Hm[k]);
    }
    memset(N, 0, 16 * sizeof(double));
    memset(gr, 0, 4 * sizeof(double));
    for (i = 0; i < c->n; i++) {
        double r[2], rp[2], rm[2], Jr[2][4];
        epi__rf_residual(c, H, i, r);
        for (k = 0; k < np; k++) {
            epi__rf_residual(c, Hp[k], i, rp);
            epi__rf_residual(c, Hm[k], i, rm);
            Jr[0][k] = (rp[0] - rm[0]) / (2.0 * eps);
            Jr[1][k] = (rp[1] - rm[1]) / (2.0 * eps);
        }
        for (k = 0; k < np; k++) {
            gr[k] += Jr[0][k] * r[0] + Jr[1][k] * r[1];
            for (l = 0; l < np; l++)
                N[np * k + l] += Jr[0][k] * Jr[0][l] + Jr[1][k] * Jr[1][l];
        }
    }
}

/* the rotation nearest to K^-1 H K at phi, det +1 */
static int epi__rf_rotation(const double H[9], double phi, double R[9])
{
    double A[9], U[9], S[3], V[9], sgn;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            A[3 * i + j] = H[3 * i + j] * (j < 2 ? phi : 1.0) / (i < 2 ? phi : 1.0);
    sgn = epi__det3(A) >= 0.0 ? 1.0 : -1.0;
    for (i = 0; i < 9; i++)
        A[i] *= sgn;
    if (epi__la_svd3(A, U, S, V) < 0 || !(S[2] > 0.0))
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += U[3 * i + k] * V[3 * j + k];
            R[3 * i + j] = s;
        }
    return 1;
}

/* candidate phi^2 from the four orthogonality / equal-norm equations */
static int epi__rf_candidates(const double h[9], double phi2[24])
{
    double c[4];
    int k, m = 0, j;
    c[0] = -h[2] * h[5] / (h[0] * h[3] + h[1] * h[4]);
    c[1] = (h[5] * h[5] - h[2] * h[2]) / (h[0] * h[0] + h[1] * h[1] - h[3] * h[3] - h[4] * h[4]);
    c[2] = -(h[0] * h[1] + h[3] * h[4]) / (h[6] * h[7]);
    c[3] = (h[1] * h[1] + h[4] * h[4] - h[0] * h[0] - h[3] * h[3]) / (h[6] * h[6] - h[7] * h[7]);
    for (k = 0; k < 4; k++)
        if (isfinite(c[k]) && c[k] > 0.0)
            phi2[m++] = k < 2 ? c[k] : 1.0 / c[k];
    for (j = -8; j <= 8; j++) /* a coarse grid, f / s from 1/16 to 16 */
        phi2[m++] = pow(2.0, (double)j);
    return m;
}

/* the start: the best candidate focal length (np = 4), or the rotation
 * nearest to K2^-1 h K1 (np = 3) */
static int epi__rf_start(const epi__rf *c, const double h[9], double R0[9], double p[4])
{
    double phi2[24], best = HUGE_VAL;
    int m, k;
    memset(p, 0, 4 * sizeof(double));
    if (c->np == 3) {
        double T[9], A[9], K2inv[9] = { 1.0 / c->K2s[0], -c->K2s[1] / (c->K2s[0] * c->K2s[4]), 0, 0,
                                        1.0 / c->K2s[4], 0, 0, 0, 1 };
        epi__mat3_mul(h, c->K1s, T);
        epi__mat3_mul(K2inv, T, A);
        return epi__rf_rotation(A, 1.0, R0);
    }
    m = epi__rf_candidates(h, phi2);
    for (k = 0; k < m; k++) {
        double R[9], q[4] = { 0, 0, 0, 0 }, Jk;
        if (!epi__rf_rotation(h, sqrt(phi2[k]), R))
            continue;
        q[3] = 0.5 * log(phi2[k]);
        Jk = epi__rf_cost(c, R, q);
        if (Jk < best) {
            best = Jk;
            memcpy(R0, R, 9 * sizeof(double));
            p[3] = q[3];
        }
    }
    return isfinite(best);
}

/* Levenberg-Marquardt from the start; R0, p updated, *J_out the cost */
static void epi__rf_lm(const epi__rf *c, double R0[9], double p[4], double *J_out, int *converged)
{
    double J = epi__rf_cost(c, R0, p), N[16], gr[4], lambda = 1e-3;
    const int np = c->np;
    int it, k;
    *converged = 0;
    for (it = 0; it < 200; it++) {
        double A[16], step[4] = { 0, 0, 0, 0 }, q[4], Jn, rhs[4], sz = 0.0;
        epi__rf_normal(c, R0, p, N, gr);
        memcpy(A, N, sizeof A);
        for (k = 0; k < np; k++) {
            A[(np + 1) * k] *= 1.0 + lambda;
            rhs[k] = -gr[k];
        }
        if (epi__la_solve(np, A, rhs, step) < 0) {
            lambda *= 10.0;
            if (lambda > 1e12)
                break;
            continue;
        }
        for (k = 0; k < 4; k++) {
            q[k] = p[k] + step[k];
            sz += step[k] * step[k];
        }
        Jn = epi__rf_cost(c, R0, q);
        if (Jn <= J) {
            double R[9], phi;
            epi__rf_params(c, R0, q, &phi, R);
            memcpy(R0, R, 9 * sizeof(double));
            p[0] = p[1] = p[2] = 0.0;
            p[3] = q[3];
            J = Jn;
            lambda = fmax(lambda * 0.1, 1e-12);
            if (sqrt(sz) < 1e-12) {
                *converged = 1;
                break;
            }
        } else {
            lambda *= 10.0;
            if (lambda > 1e12) {
                *converged = 1; /* no descent left: at the minimum to working precision */
                break;
            }
        }
    }
    *J_out = J;
}

/* The general H (FNS) carried into the scaled frame of c. */
static epi_status epi__rf_homography(epi__rf *c, double hs[9])
{
    epi__data d;
    double h[9], G[9], A[9], ss = 0.0;
    double T[9] = { 0 }, Ti[9] = { 0 };
    epi__hopts o = { 100, 1e-10 };
    int it, conv;
    size_t i;
    d.n = c->n;
    d.x1 = c->x1;
    d.x2 = c->x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(NULL, &d.fr, c->x1, c->x2, c->n, 0, 0.0, 0.0, 0.0));
    EPI_TRY(epi__hmat_dlt(NULL, &d, h));
    EPI_TRY(epi__hmat_fns(NULL, &d, NULL, h, &o, &it, &conv));
    epi__hmat_to_px(&d.fr, h, G);
    for (i = 0; i < c->n; i++) {
        double u = c->x1[2 * i] - c->c1[0], v = c->x1[2 * i + 1] - c->c1[1];
        double p = c->x2[2 * i] - c->c2[0], q = c->x2[2 * i + 1] - c->c2[1];
        ss += u * u + v * v + p * p + q * q;
    }
    c->s = sqrt(ss / (2.0 * (double)c->n));
    if (!(c->s > 0.0) || !isfinite(c->s))
        return EPI_E_DEGENERATE;
    /* x_s = T_i x: T_i = [1/s 0 -c_i/s; 0 1/s -c_i/s; 0 0 1], so H_s = T_2 H T_1^-1 */
    T[0] = T[4] = 1.0 / c->s;
    T[2] = -c->c2[0] / c->s;
    T[5] = -c->c2[1] / c->s;
    T[8] = 1.0;
    Ti[0] = Ti[4] = c->s;
    Ti[2] = c->c1[0];
    Ti[5] = c->c1[1];
    Ti[8] = 1.0;
    epi__mat3_mul(G, Ti, A);
    epi__mat3_mul(T, A, hs);
    (void)epi__normalize9(hs);
    return EPI_OK;
}

static epi_status epi__rf_check(const double *x1, const double *x2, size_t n, const void *out1, size_t n1,
                                const void *out2, size_t n2)
{
    if (x1 == NULL || x2 == NULL || out1 == NULL)
        return EPI_E_INVALID_ARG;
    if (n < 4)
        return EPI_E_TOO_FEW_POINTS;
    if (n > ((size_t)-1) / (4 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n))
        return EPI_E_NONFINITE;
    if (epi__overlaps(out1, n1, x1, 2 * n * sizeof(double)) || epi__overlaps(out1, n1, x2, 2 * n * sizeof(double)) ||
        (out2 != NULL && (epi__overlaps(out2, n2, x1, 2 * n * sizeof(double)) ||
                          epi__overlaps(out2, n2, x2, 2 * n * sizeof(double)) || epi__overlaps(out1, n1, out2, n2))))
        return EPI_E_ALIASING;
    return EPI_OK;
}

epi_status epi_hmat_fit_rotation(const double *x1, const double *x2, size_t n, const double K1[9],
                                 const double K2[9], double R_out[9])
{
    epi__rf c;
    double hs[9], R0[9], p[4], J, Kinv[9];
    int conv, k;
    if (K1 == NULL || K2 == NULL)
        return EPI_E_INVALID_ARG;
    EPI_TRY(epi__rf_check(x1, x2, n, R_out, 9 * sizeof(double), NULL, 0));
    EPI_TRY(epi__hmat_camera_inverse(NULL, K1, Kinv));
    EPI_TRY(epi__hmat_camera_inverse(NULL, K2, Kinv));
    c.x1 = x1;
    c.x2 = x2;
    c.n = n;
    c.np = 3;
    c.c1[0] = K1[2];
    c.c1[1] = K1[5];
    c.c2[0] = K2[2];
    c.c2[1] = K2[5];
    EPI_TRY(epi__rf_homography(&c, hs));
    /* the cameras in the scaled frame: their principal points at the origin */
    memset(c.K1s, 0, sizeof c.K1s);
    memset(c.K2s, 0, sizeof c.K2s);
    c.K1s[0] = K1[0] / c.s;
    c.K1s[1] = K1[1] / c.s;
    c.K1s[4] = K1[4] / c.s;
    c.K2s[0] = K2[0] / c.s;
    c.K2s[1] = K2[1] / c.s;
    c.K2s[4] = K2[4] / c.s;
    c.K1s[8] = c.K2s[8] = 1.0;
    memset(c.K1sinv, 0, sizeof c.K1sinv);
    c.K1sinv[0] = 1.0 / c.K1s[0];
    c.K1sinv[1] = -c.K1s[1] / (c.K1s[0] * c.K1s[4]);
    c.K1sinv[4] = 1.0 / c.K1s[4];
    c.K1sinv[8] = 1.0;
    if (!epi__rf_start(&c, hs, R0, p))
        return EPI_E_DEGENERATE;
    epi__rf_lm(&c, R0, p, &J, &conv);
    for (k = 0; k < 9; k++)
        if (!isfinite(R0[k]))
            return EPI_E_NUMERICAL;
    memcpy(R_out, R0, sizeof R0);
    return conv ? EPI_OK : EPI_W_NOT_CONVERGED;
}

epi_status epi_hmat_rotation_focal(const double *x1, const double *x2, size_t n, const double pp[2], double *f_out,
                                   double *sd_out, double R_out[9])
{
    double f, sd, R[9];
    epi_status st;
    if (pp == NULL)
        return EPI_E_INVALID_ARG;
    EPI_TRY(epi__rf_check(x1, x2, n, f_out, sizeof(double), sd_out, sizeof(double)));
    if (!epi__all_finite(pp, 2))
        return EPI_E_NONFINITE;
    if (R_out != NULL && (epi__rf_check(x1, x2, n, R_out, 9 * sizeof(double), f_out, sizeof(double)) < 0 ||
                          (sd_out != NULL && epi__overlaps(R_out, 9 * sizeof(double), sd_out, sizeof(double)))))
        return EPI_E_ALIASING;
    st = epi__hmat_rotation_focal(x1, x2, n, pp, pp, &f, &sd, R);
    if (st < 0)
        return st;
    *f_out = f;
    if (sd_out != NULL)
        *sd_out = sd;
    if (R_out != NULL)
        memcpy(R_out, R, sizeof R);
    return st;
}

epi_status epi__hmat_rotation_focal(const double *x1, const double *x2, size_t n, const double pp1[2],
                                    const double pp2[2], double *f_out, double *sd_out, double R_out[9])
{
    epi__rf c;
    double hs[9], R0[9], p[4], J, N[16], gr[4], Ninv[16], e[4], f, sd, sigma2;
    int conv, k, l;
    c.x1 = x1;
    c.x2 = x2;
    c.n = n;
    c.np = 4;
    c.c1[0] = pp1[0];
    c.c1[1] = pp1[1];
    c.c2[0] = pp2[0];
    c.c2[1] = pp2[1];
    EPI_TRY(epi__rf_homography(&c, hs));
    if (!epi__rf_start(&c, hs, R0, p))
        return EPI_E_DEGENERATE;
    epi__rf_lm(&c, R0, p, &J, &conv);
    /* sd of log phi from the inverse of the Fisher information J^T J */
    epi__rf_normal(&c, R0, p, N, gr);
    for (k = 0; k < 4; k++) {
        for (l = 0; l < 4; l++)
            e[l] = (k == l);
        if (epi__la_solve(4, N, e, Ninv + 4 * k) < 0)
            return EPI_E_DEGENERATE;
    }
    if (!(Ninv[15] > 0.0) || !isfinite(Ninv[15]))
        return EPI_E_DEGENERATE; /* f not determined: a rotation about the optical axis only */
    sigma2 = J / (2.0 * (double)n - 4.0);
    f = exp(p[3]) * c.s;
    sd = f * sqrt(sigma2 * Ninv[15]);
    if (!isfinite(f) || !isfinite(sd) || !(f > 0.0))
        return EPI_E_NUMERICAL;
    if (sqrt(Ninv[15]) * sqrt(sigma2 > 0 ? sigma2 : 1.0) > 1e6)
        return EPI_E_DEGENERATE;
    *f_out = f;
    *sd_out = sd;
    memcpy(R_out, R0, sizeof R0);
    return conv ? EPI_OK : EPI_W_NOT_CONVERGED;
}
