/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Least squares of (f, R, t) for one camera with an unknown focal length:
 * the sum of squared Sampson distances in pixels of
 * F = K2^-T [t]x R K1^-1, K = [f 0 cx; 0 f cy; 0 0 1], over log f, a
 * rotation increment R <- exp([w]x) R and t on the unit sphere (two
 * tangent directions): six parameters, the model's degrees of freedom.
 * Levenberg-Marquardt with forward-difference derivatives, the normal
 * equations accumulated point by point (no m x 6 Jacobian is stored).
 * This is the local optimisation of the robust search; the final focal
 * length is the joint maximum-likelihood refit of the pipeline
 * (focal_ml.c) on the inliers.
 */
#include "shared_focal.h"

#define EPI__SF_STEP 1e-7     /* forward-difference step of each parameter */
#define EPI__SF_LAMBDA0 1e-3  /* initial damping, relative to the diagonal */
#define EPI__SF_TRIES 8       /* damping increases per step at most */
#define EPI__SF_RTOL 1e-10    /* a relative decrease below this ends the iteration */

void epi__sf_fmat(double f, const double pp1[2], const double pp2[2], const double R[9], const double t[3],
                  double F_out[9])
{
    const double S[9] = { 0.0, -t[2], t[1], t[2], 0.0, -t[0], -t[1], t[0], 0.0 };
    double E[9], A[9];
    int i;
    epi__mat3_mul(S, R, E);
    /* F = Ki2^T E Ki1 with Ki = [1/f 0 -cx/f; 0 1/f -cy/f; 0 0 1]: scaled by f^2 */
    for (i = 0; i < 3; i++) { /* A = E Ki1 f */
        A[3 * i] = E[3 * i];
        A[3 * i + 1] = E[3 * i + 1];
        A[3 * i + 2] = f * E[3 * i + 2] - pp1[0] * E[3 * i] - pp1[1] * E[3 * i + 1];
    }
    for (i = 0; i < 3; i++) { /* F = f Ki2^T A */
        F_out[i] = A[i];
        F_out[3 + i] = A[3 + i];
        F_out[6 + i] = f * A[6 + i] - pp2[0] * A[i] - pp2[1] * A[3 + i];
    }
    (void)epi__normalize9(F_out);
}

/* signed Sampson distance of pair i, px (0 where both lines vanish) */
static double epi__sf_res(const double F[9], const double *x1, const double *x2)
{
    const double a0 = F[0] * x1[0] + F[1] * x1[1] + F[2];
    const double a1 = F[3] * x1[0] + F[4] * x1[1] + F[5];
    const double a2 = F[6] * x1[0] + F[7] * x1[1] + F[8];
    const double b0 = F[0] * x2[0] + F[3] * x2[1] + F[6];
    const double b1 = F[1] * x2[0] + F[4] * x2[1] + F[7];
    const double g = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    return g > 0.0 ? (x2[0] * a0 + x2[1] * a1 + a2) / sqrt(g) : 0.0;
}

/* the state moved by d = (w, two tangent steps of t, d log f) */
static void epi__sf_move(const double d[6], const double R[9], const double t[3], double lf, double Rn[9],
                         double tn[3], double *lfn)
{
    double W[9], b1[3], b2[3], e[3] = { 0.0, 0.0, 0.0 };
    int k, a = 0;
    epi__rotation_from_vector(d, W);
    epi__mat3_mul(W, R, Rn);
    for (k = 1; k < 3; k++) /* the axis least aligned with t gives the tangent basis */
        if (fabs(t[k]) < fabs(t[a]))
            a = k;
    e[a] = 1.0;
    epi__cross3(t, e, b1);
    {
        double nb = sqrt(epi__dot3(b1, b1));
        for (k = 0; k < 3; k++)
            b1[k] /= nb;
    }
    epi__cross3(t, b1, b2);
    for (k = 0; k < 3; k++)
        tn[k] = t[k] + d[3] * b1[k] + d[4] * b2[k];
    {
        double nt = sqrt(epi__dot3(tn, tn));
        for (k = 0; k < 3; k++)
            tn[k] /= nt;
    }
    *lfn = lf + d[5];
}

static double epi__sf_cost(const epi__sf_problem *pb, const double F[9])
{
    double c = 0.0;
    size_t j;
    for (j = 0; j < pb->m; j++) {
        const size_t i = pb->idx != NULL ? pb->idx[j] : j;
        const double r = epi__sf_res(F, pb->x1 + 2 * i, pb->x2 + 2 * i);
        c += r * r;
    }
    return c;
}

/* J^T J (6 x 6) and J^T r at the state */
static void epi__sf_normal(const epi__sf_problem *pb, const double R[9], const double t[3], double lf,
                           double A[36], double g[6])
{
    double F0[9], Fk[6][9];
    size_t j;
    int k, l;
    epi__sf_fmat(exp(lf), pb->pp1, pb->pp2, R, t, F0);
    for (k = 0; k < 6; k++) {
        double d[6] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }, Rk[9], tk[3], lk, sc;
        d[k] = EPI__SF_STEP;
        epi__sf_move(d, R, t, lf, Rk, tk, &lk);
        epi__sf_fmat(exp(lk), pb->pp1, pb->pp2, Rk, tk, Fk[k]);
        sc = epi__dot9(Fk[k], F0) < 0.0 ? -1.0 : 1.0; /* the same sign as F0: the residuals' signs follow */
        for (l = 0; l < 9; l++)
            Fk[k][l] *= sc;
    }
    memset(A, 0, 36 * sizeof(double));
    memset(g, 0, 6 * sizeof(double));
    for (j = 0; j < pb->m; j++) {
        const size_t i = pb->idx != NULL ? pb->idx[j] : j;
        const double *p1 = pb->x1 + 2 * i, *p2 = pb->x2 + 2 * i;
        const double r0 = epi__sf_res(F0, p1, p2);
        double J[6];
        for (k = 0; k < 6; k++)
            J[k] = (epi__sf_res(Fk[k], p1, p2) - r0) / EPI__SF_STEP;
        for (k = 0; k < 6; k++) {
            g[k] += J[k] * r0;
            for (l = 0; l <= k; l++)
                A[6 * k + l] += J[k] * J[l];
        }
    }
    for (k = 0; k < 6; k++)
        for (l = k + 1; l < 6; l++)
            A[6 * k + l] = A[6 * l + k];
}

epi_status epi__sf_refine(const epi__sf_problem *pb, int max_iter, double *f, double R[9], double t[3],
                          double *J_out)
{
    double Rc[9], tc[3], lf, F[9], cost, lambda = EPI__SF_LAMBDA0;
    int it;
    if (!(*f > 0.0) || !isfinite(*f) || pb->m < 6)
        return EPI_E_NUMERICAL;
    memcpy(Rc, R, sizeof Rc);
    memcpy(tc, t, sizeof tc);
    lf = log(*f);
    epi__sf_fmat(*f, pb->pp1, pb->pp2, Rc, tc, F);
    cost = epi__sf_cost(pb, F);
    if (!isfinite(cost))
        return EPI_E_NUMERICAL;
    for (it = 0; it < max_iter; it++) {
        double A[36], g[6];
        int tries, moved = 0;
        epi__sf_normal(pb, Rc, tc, lf, A, g);
        for (tries = 0; tries < EPI__SF_TRIES && !moved; tries++) {
            double B[36], b[6], d[6], Rn[9], tn[3], lfn, cn;
            int k;
            memcpy(B, A, sizeof B);
            for (k = 0; k < 6; k++) {
                B[7 * k] += lambda * A[7 * k] + 1e-12 * (A[0] + A[35] + 1e-300);
                b[k] = -g[k];
            }
            if (epi__la_solve(6, B, b, d) != EPI_OK || !epi__all_finite(d, 6)) {
                lambda *= 10.0;
                continue;
            }
            epi__sf_move(d, Rc, tc, lf, Rn, tn, &lfn);
            epi__sf_fmat(exp(lfn), pb->pp1, pb->pp2, Rn, tn, F);
            cn = epi__sf_cost(pb, F);
            if (isfinite(cn) && cn <= cost) {
                const double drop = cost - cn;
                memcpy(Rc, Rn, sizeof Rc);
                memcpy(tc, tn, sizeof tc);
                lf = lfn;
                cost = cn;
                lambda = lambda > 1e-9 ? lambda / 10.0 : lambda;
                moved = drop > EPI__SF_RTOL * (cost + 1e-300) ? 1 : 2;
            } else {
                lambda *= 10.0;
            }
        }
        if (moved != 1)
            break;
    }
    if (!isfinite(lf) || !(exp(lf) > 0.0) || !isfinite(exp(lf)))
        return EPI_E_NUMERICAL;
    *f = exp(lf);
    memcpy(R, Rc, sizeof Rc);
    memcpy(t, tc, sizeof tc);
    *J_out = cost;
    return EPI_OK;
}
