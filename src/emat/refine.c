/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The 5-DOF maximum-likelihood refit of E: minimise
 *     J(R, t) = sum_i d_i^2,  d_i = e_i / sqrt(g_i),
 *     e_i = x2_i^T F x1_i,  g_i = |(F x1_i)_12|^2 + |(F^T x2_i)_12|^2,
 *     F = K2^-T [t]x R K1^-1,
 * the Sampson distances in pixels (the first-order ML cost of Kanatani &
 * Sugaya for Gaussian pixel noise, eq. (14) of the fmat chapter, here on
 * the essential manifold), by Levenberg-Marquardt in the local chart
 *     R = exp([w]x) R0,   t = cos|a| t0 + sin|a| B a / |a|,
 * B an orthonormal 3 x 2 basis of the tangent plane of the unit sphere at
 * t0; the chart is re-centred at every accepted step. The same Gauss-
 * Newton matrix H = sum grad d_i grad d_i^T gives the covariance
 * sigma^2 H^-1 of (w, a) at the estimate, and, at the true pose and true
 * points, the KCR lower bound (kcr_e.c). With corrections x~ (the Gold
 * Standard, gold_e.c) the distances are those of the corrected carrier
 * xi^ of 000 eq. (94), in pixels, at x^ = x - x~.
 */
#include <math.h>
#include <string.h>

#include "emat.h"

#define EPI__EMAT_LM_LAMBDA0 1e-3
#define EPI__EMAT_LM_MAX_LAMBDA 1e12

/* an orthonormal basis B (columns b1, b2) of the plane orthogonal to t */
static void epi__emat_tangent(const double t[3], double b1[3], double b2[3])
{
    double e[3] = { 0.0, 0.0, 0.0 }, nrm;
    int k = 0;
    if (fabs(t[1]) < fabs(t[k]))
        k = 1;
    if (fabs(t[2]) < fabs(t[k]))
        k = 2;
    e[k] = 1.0;
    epi__cross3(t, e, b1);
    nrm = sqrt(epi__dot3(b1, b1));
    b1[0] /= nrm; b1[1] /= nrm; b1[2] /= nrm;
    epi__cross3(t, b1, b2);
}

/* dF/dp_k for the five chart coordinates at (R, t) */
static void epi__emat_dF(const epi__emat_problem *pb, const double R[9], const double t[3],
                         const double b1[3], const double b2[3], double dF[5][9])
{
    double S[9], dE[9], T[9];
    int k;
    for (k = 0; k < 5; k++) {
        if (k < 3) { /* [t]x [e_k]x R */
            const double ek[3] = { k == 0, k == 1, k == 2 };
            double ax[3];
            int j;
            for (j = 0; j < 3; j++) { /* [e_k]x R: column j is e_k x R_j */
                const double rj[3] = { R[j], R[3 + j], R[6 + j] };
                epi__cross3(ek, rj, ax);
                T[j] = ax[0]; T[3 + j] = ax[1]; T[6 + j] = ax[2];
            }
            S[0] = 0.0;   S[1] = -t[2]; S[2] = t[1];
            S[3] = t[2];  S[4] = 0.0;   S[5] = -t[0];
            S[6] = -t[1]; S[7] = t[0];  S[8] = 0.0;
            epi__mat3_mul(S, T, dE);
        } else {
            epi__emat_e_from_pose(R, k == 3 ? b1 : b2, dE);
        }
        epi__emat_f_from_e(dE, pb->Ki1, pb->Ki2, dF[k]);
    }
}

/* the pose's F and its derivatives dF/dp_k for the chart at (R, t) */
static void epi__emat_chart(const epi__emat_problem *pb, const double R[9], const double t[3], double F[9],
                            double dF[5][9])
{
    double E[9], b1[3], b2[3];
    epi__emat_tangent(t, b1, b2);
    epi__emat_e_from_pose(R, t, E);
    epi__emat_f_from_e(E, pb->Ki1, pb->Ki2, F);
    epi__emat_dF(pb, R, t, b1, b2, dF);
}

/* the distance d of point p (with corrections tl, 4 px, or zeros) and its
 * gradient jd over the chart; @return 0, or -1 when it is not defined */
static int epi__emat_point(const epi__emat_problem *pb, const double F[9], double dF[5][9], size_t p,
                           const double *tl, double *d_out, double jd[5])
{
    /* u, v: the points x^ = x - x~ (the observed points without corrections) */
    const double u[3] = { pb->x1[2 * p] - tl[0], pb->x1[2 * p + 1] - tl[1], 1.0 };
    const double v[3] = { pb->x2[2 * p] - tl[2], pb->x2[2 * p + 1] - tl[3], 1.0 };
    const double vo[3] = { pb->x2[2 * p], pb->x2[2 * p + 1], 1.0 };
    double Fu[3], Ftv[3], e, g, sg, d, G[9];
    int a, b, k;
    epi__matvec(3, F, u, Fu);
    Ftv[0] = F[0] * v[0] + F[3] * v[1] + F[6];
    Ftv[1] = F[1] * v[0] + F[4] * v[1] + F[7];
    /* e = x^2^T F x^1 + x~2^T (F x^1)_12 + x~1^T (F^T x^2)_12 = x2^T F x^1 + x^2^T F x~1,
     * the first-order residual of 000 eq. (94) (xi^ . u) in pixels; x~ = 0: the Sampson residual */
    e = epi__dot3(vo, Fu);
    if (pb->tilde != NULL)
        e += tl[0] * Ftv[0] + tl[1] * Ftv[1];
    g = Fu[0] * Fu[0] + Fu[1] * Fu[1] + Ftv[0] * Ftv[0] + Ftv[1] * Ftv[1];
    if (!(g > 0.0))
        return -1;
    sg = sqrt(g);
    d = e / sg;
    /* dd/dF_ab = v_a u_b / sqrt(g) - e / (2 g^1.5) dg/dF_ab,
     * dg/dF_ab = 2 [a < 2] (F u)_a u_b + 2 [b < 2] (F^T v)_b v_a */
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double dg = 0.0;
            if (a < 2)
                dg += 2.0 * Fu[a] * u[b];
            if (b < 2)
                dg += 2.0 * Ftv[b] * v[a];
            G[3 * a + b] = (vo[a] * u[b] + (b < 2 ? v[a] * tl[b] : 0.0)) / sg - 0.5 * d / g * dg;
        }
    for (k = 0; k < 5; k++)
        jd[k] = epi__dot9(G, dF[k]);
    *d_out = d;
    return 0;
}

static const double epi__emat_no_tilde[4] = { 0.0, 0.0, 0.0, 0.0 };

/* H = sum grad d grad d^T, grad = sum d grad d, J = sum d^2 at (R, t) */
static epi_status epi__emat_normal(const epi__emat_problem *pb, const double R[9], const double t[3],
                                   double H[25], double grad[5], double *J_out)
{
    double F[9], dF[5][9], J = 0.0;
    size_t i;
    int a, b;
    epi__emat_chart(pb, R, t, F, dF);
    memset(H, 0, 25 * sizeof(double));
    memset(grad, 0, 5 * sizeof(double));
    for (i = 0; i < pb->m; i++) {
        const size_t p = pb->idx != NULL ? pb->idx[i] : i;
        const double *tl = pb->tilde != NULL ? pb->tilde + 4 * i : epi__emat_no_tilde;
        double d, jd[5];
        if (epi__emat_point(pb, F, dF, p, tl, &d, jd) != 0)
            return EPI_E_NUMERICAL;
        for (a = 0; a < 5; a++) {
            grad[a] += d * jd[a];
            for (b = a; b < 5; b++)
                H[5 * a + b] += jd[a] * jd[b];
        }
        J += d * d;
    }
    for (a = 0; a < 5; a++)
        for (b = 0; b < a; b++)
            H[5 * a + b] = H[5 * b + a];
    if (!isfinite(J) || !epi__all_finite(H, 25))
        return EPI_E_NUMERICAL;
    *J_out = J;
    return EPI_OK;
}

epi_status epi__emat_leverages(const epi__emat_problem *pb, const double R[9], const double t[3], size_t n,
                               double *d2_out, double *h_out)
{
    double H[25], g[5], J, F[9], dF[5][9], Hi[25];
    size_t i;
    int k;
    EPI_TRY(epi__emat_normal(pb, R, t, H, g, &J));
    for (k = 0; k < 5; k++) { /* H^-1, column by column */
        double e[5] = { 0.0, 0.0, 0.0, 0.0, 0.0 }, c[5];
        int j;
        e[k] = 1.0;
        if (epi__la_solve(5, H, e, c) != EPI_OK)
            return EPI_E_NUMERICAL;
        for (j = 0; j < 5; j++)
            Hi[5 * j + k] = c[j];
    }
    epi__emat_chart(pb, R, t, F, dF);
    for (i = 0; i < n; i++) {
        double d, jd[5], h = 0.0;
        int a, b;
        if (epi__emat_point(pb, F, dF, i, epi__emat_no_tilde, &d, jd) != 0) {
            d2_out[i] = HUGE_VAL; /* no distance: never an inlier */
            h_out[i] = 0.0;
            continue;
        }
        for (a = 0; a < 5; a++)
            for (b = 0; b < 5; b++)
                h += jd[a] * Hi[5 * a + b] * jd[b];
        d2_out[i] = d * d;
        h_out[i] = h;
    }
    return EPI_OK;
}

/* (R, t) moved by the chart step p = (w, a) */
static void epi__emat_step(const double R[9], const double t[3], const double p[5], double R_out[9],
                           double t_out[3])
{
    double dR[9], b1[3], b2[3], a, c, s;
    int k;
    epi__rotation_from_vector(p, dR);
    epi__mat3_mul(dR, R, R_out);
    epi__emat_tangent(t, b1, b2);
    a = sqrt(p[3] * p[3] + p[4] * p[4]);
    c = cos(a);
    s = a > 0.0 ? sin(a) / a : 1.0;
    for (k = 0; k < 3; k++)
        t_out[k] = c * t[k] + s * (p[3] * b1[k] + p[4] * b2[k]);
    a = sqrt(epi__dot3(t_out, t_out));
    for (k = 0; k < 3; k++)
        t_out[k] /= a;
}

epi_status epi__emat_refine(const epi__emat_problem *pb, int max_iter, double tol, double R[9], double t[3],
                            double *J_out, int *iter_out)
{
    double H[25], g[5], J, lambda = EPI__EMAT_LM_LAMBDA0, Rc[9], tc[3];
    int it, converged = 0;
    memcpy(Rc, R, sizeof Rc);
    memcpy(tc, t, sizeof tc);
    EPI_TRY(epi__emat_normal(pb, Rc, tc, H, g, &J));
    for (it = 0; it < max_iter && !converged;) {
        double A[25], p[5], Rn[9], tn[3], Hn[25], gn[5], Jn, mg[5];
        int k;
        for (k = 0; k < 25; k++)
            A[k] = H[k];
        for (k = 0; k < 5; k++) {
            A[6 * k] += lambda * (H[6 * k] > 0.0 ? H[6 * k] : 1.0);
            mg[k] = -g[k];
        }
        if (epi__la_solve(5, A, mg, p) != EPI_OK) {
            lambda *= 10.0;
            if (lambda > EPI__EMAT_LM_MAX_LAMBDA)
                break;
            continue;
        }
        epi__emat_step(Rc, tc, p, Rn, tn);
        if (epi__emat_normal(pb, Rn, tn, Hn, gn, &Jn) == EPI_OK && Jn <= J) {
            const double drop = J - Jn;
            it++;
            memcpy(Rc, Rn, sizeof Rc);
            memcpy(tc, tn, sizeof tc);
            memcpy(H, Hn, sizeof H);
            memcpy(g, gn, sizeof g);
            J = Jn;
            lambda = lambda / 10.0 > 1e-12 ? lambda / 10.0 : 1e-12;
            if (drop <= tol * J || sqrt(epi__dot3(p, p) + p[3] * p[3] + p[4] * p[4]) <= tol)
                converged = 1;
        } else {
            lambda *= 10.0;
            if (lambda > EPI__EMAT_LM_MAX_LAMBDA) {
                converged = 1; /* no descent direction left: a minimum to working precision */
                break;
            }
        }
    }
    memcpy(R, Rc, sizeof Rc);
    memcpy(t, tc, sizeof tc);
    *J_out = J;
    if (iter_out != NULL)
        *iter_out = it;
    return converged ? EPI_OK : EPI_W_NOT_CONVERGED;
}

epi_status epi__emat_covariance(const epi__emat_problem *pb, const double R[9], const double t[3],
                                double sigma2, double cov_out[36])
{
    double H[25], g[5], J, ev[5], V[25], P[25], G[30], b1[3], b2[3];
    int i, j, k;
    EPI_TRY(epi__emat_normal(pb, R, t, H, g, &J));
    if (epi__la_sym_eig(5, H, ev, V) != EPI_OK || !(ev[0] > 1e-14 * ev[4]))
        return EPI_E_NUMERICAL;
    for (i = 0; i < 5; i++) /* P = sigma2 V diag(1 / ev) V^T */
        for (j = 0; j < 5; j++) {
            double s = 0.0;
            for (k = 0; k < 5; k++)
                s += V[5 * k + i] * V[5 * k + j] / ev[k];
            P[5 * i + j] = sigma2 * s;
        }
    /* (w, t) = G (w, a): identity on w, B on a */
    epi__emat_tangent(t, b1, b2);
    memset(G, 0, sizeof G);
    G[0] = G[6] = G[12] = 1.0;
    for (k = 0; k < 3; k++) {
        G[5 * (3 + k) + 3] = b1[k];
        G[5 * (3 + k) + 4] = b2[k];
    }
    for (i = 0; i < 6; i++)
        for (j = i; j < 6; j++) {
            double s = 0.0;
            int a, b;
            for (a = 0; a < 5; a++)
                for (b = 0; b < 5; b++)
                    s += G[5 * i + a] * P[5 * a + b] * G[5 * j + b];
            cov_out[6 * i + j] = cov_out[6 * j + i] = s;
        }
    return EPI_OK;
}
