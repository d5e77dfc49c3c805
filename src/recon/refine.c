/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Maximum-likelihood pose for fixed focal lengths.
 *
 * The chapter obtains (R, t) from F in closed form (4.40)-(4.42) and then
 * triangulates for E = t x R (4.44): the reprojection error E of (4.52) is
 * that of the pose nearest to F, not the smallest one the pose can reach.
 * When the focal lengths are fixed (known, equalised or fixed method),
 * t x R has five degrees of freedom against F's seven, and the nearest pose
 * can be far from the best one (real cameras with some skew or aspect
 * ratio). This step minimises E itself over (R, t), |t| = 1, with the 3-D
 * points eliminated by the optimal triangulation of 4.5.2 (each evaluation
 * of E is that triangulation): a bundle adjustment over the pose.
 * Levenberg-Marquardt on the 4n corrections x~, forward-difference
 * Jacobian, systems accumulated point by point (no allocation).
 * With the free focal lengths the closed-form pose already reproduces F,
 * whose E is minimal (4.5.2), so the step is not needed there.
 */
#include "recon.h"

#define EPI__REF_NPAR 5

/* R = exp([w]x) R0, t = N[t0 + a b1 + b b2] with (b1, b2) spanning t0's
 * tangent plane: p = (w, a, b). */
static void epi__ref_pose(const double R0[9], const double t0[3], const double b1[3], const double b2[3],
                          const double p[5], double R[9], double t[3])
{
    double dR[9], nrm;
    int k;
    epi__rotation_from_vector(p, dR);
    epi__mat3_mul(dR, R0, R);
    for (k = 0; k < 3; k++)
        t[k] = t0[k] + p[3] * b1[k] + p[4] * b2[k];
    nrm = sqrt(epi__dot3(t, t));
    for (k = 0; k < 3; k++)
        t[k] /= nrm;
}

static void epi__ref_u(const epi__frame *fr, const double R[9], const double t[3], const double K1[9],
                       const double K2[9], double u[9])
{
    double F[9];
    epi__fmat_from_pose(R, t, K1, K2, F);
    epi__frame_F_to_u(fr, F, u);
}

static double epi__ref_cost(const epi__data *d, const double u[9], int max_iter)
{
    double E = 0.0;
    if (epi__triangulate(d, u, max_iter, NULL, NULL, &E) < 0)
        return HUGE_VAL;
    return E;
}

/* One step (3b)-(3e) of the triangulation (4.47)-(4.51) of point i for u,
 * from the correction t (px): t_out receives the next correction. */
static void epi__ref_step(const epi__data *d, const double u[9], size_t i, const double t[4], double t_out[4])
{
    const double p[4] = { d->x1[2 * i] - d->fr.c1x, d->x1[2 * i + 1] - d->fr.c1y, d->x2[2 * i] - d->fr.c2x,
                          d->x2[2 * i + 1] - d->fr.c2y };
    double xi[9], a[3], b[3];
    epi__carrier_at(d->fr.f0, p, t, xi, a, b);
    (void)epi__correction(u, xi, a, b, t_out); /* 0 at the epipoles: the point adds nothing to the Jacobian */
}

epi_status epi__refine_pose(const epi__data *d, const double K1[9], const double K2[9], int max_iter, double R[9],
                            double t[3], double *E_out)
{
    double b1[3], b2[3], a[3] = { 1.0, 0.0, 0.0 }, nrm, lambda = 1e-3, u[9], E;
    int it, k;
    /* tangent basis of t */
    if (fabs(t[0]) > 0.8) {
        a[0] = 0.0;
        a[1] = 1.0;
    }
    epi__cross3(t, a, b1);
    nrm = sqrt(epi__dot3(b1, b1));
    for (k = 0; k < 3; k++)
        b1[k] /= nrm;
    epi__cross3(t, b1, b2);
    epi__ref_u(&d->fr, R, t, K1, K2, u);
    E = epi__ref_cost(d, u, max_iter);
    if (!isfinite(E))
        return EPI_E_NUMERICAL;

    for (it = 0; it < max_iter && E > 0.0; it++) {
        double uk[EPI__REF_NPAR + 1][9], h = 1e-7, JtJ[25] = { 0 }, Jtr[5] = { 0 }, zero[5] = { 0 };
        double Rk[9], tk[3], tl0[4], tlk[4];
        int improved = 0, c, r;
        size_t i;
        for (k = 0; k < EPI__REF_NPAR; k++) {
            double p[5] = { 0, 0, 0, 0, 0 };
            p[k] = h;
            epi__ref_pose(R, t, b1, b2, p, Rk, tk);
            epi__ref_u(&d->fr, Rk, tk, K1, K2, uk[k + 1]);
        }
        epi__ref_pose(R, t, b1, b2, zero, Rk, tk);
        epi__ref_u(&d->fr, Rk, tk, K1, K2, uk[0]);
        for (i = 0; i < d->n; i++) {
            double Jc[5][4], ts0[4];
            epi__triangulate_one(d, uk[0], i, max_iter, tl0, NULL);
            /* the perturbed corrections: one step of the triangulation from
             * the converged tl0 (the step contracts errors in x~ strongly,
             * so its derivative in u is that of the converged x~ to first
             * order), differenced against the same step at the base pose */
            epi__ref_step(d, uk[0], i, tl0, ts0);
            for (k = 0; k < EPI__REF_NPAR; k++) {
                epi__ref_step(d, uk[k + 1], i, tl0, tlk);
                for (c = 0; c < 4; c++)
                    Jc[k][c] = (tlk[c] - ts0[c]) / h;
            }
            for (r = 0; r < EPI__REF_NPAR; r++) {
                for (c = 0; c < 4; c++)
                    Jtr[r] += Jc[r][c] * tl0[c];
                for (k = r; k < EPI__REF_NPAR; k++)
                    for (c = 0; c < 4; c++)
                        JtJ[5 * r + k] += Jc[r][c] * Jc[k][c];
            }
        }
        epi__symmetrize_upper(5, JtJ);
        if (!epi__all_finite(JtJ, 25) || !epi__all_finite(Jtr, 5))
            return EPI_E_NUMERICAL;
        while (lambda < 1e12) {
            double A[25], rhs[5], dp[5], Rn[9], tn[3], un[9], En;
            memcpy(A, JtJ, sizeof A);
            for (r = 0; r < 5; r++) {
                A[6 * r] += lambda * (JtJ[6 * r] > 1e-300 ? JtJ[6 * r] : 1e-300);
                rhs[r] = -Jtr[r];
            }
            if (epi__la_solve(5, A, rhs, dp) != EPI_OK) {
                lambda *= 10.0;
                continue;
            }
            epi__ref_pose(R, t, b1, b2, dp, Rn, tn);
            epi__ref_u(&d->fr, Rn, tn, K1, K2, un);
            En = epi__ref_cost(d, un, max_iter);
            if (En < E) {
                improved = (E - En) > 1e-9 * E; /* E to 9 digits: far below its noise */
                memcpy(R, Rn, sizeof Rn);
                memcpy(t, tn, sizeof tn);
                E = En;
                lambda = lambda * 0.1 > 1e-12 ? lambda * 0.1 : 1e-12;
                /* re-orthonormalise the tangent basis at the new t */
                epi__cross3(t, b2, b1);
                nrm = sqrt(epi__dot3(b1, b1));
                for (k = 0; k < 3; k++)
                    b1[k] /= nrm;
                epi__cross3(t, b1, b2);
                break;
            }
            lambda *= 10.0;
        }
        if (!improved)
            break;
    }
    *E_out = E;
    return EPI_OK;
}
