/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The reprojection-error Gold Standard on the essential manifold: minimise
 *     E(R, t) = sum_i |x~_i|^2
 * over the pose, x~_i the optimal correction of correspondence i to the
 * epipolar constraint of F = K2^-T [t]x R K1^-1 (the points eliminated), by
 * the alternation of the F Gold Standard (000 section 7 "Procedure", 001
 * section 4.3.4) with the F step restricted to the essential manifold:
 *   1. x~ = 0 and (R, t) the Sampson refit (refine.c);
 *   2. x~ updated at x^ = x - x~ by the first-order correction of 000
 *      eq. (99) (001 eq. (4.49)), the kernels' epi__carrier_at and
 *      epi__correction, the same step as F's Gold Standard;
 *   3. (R, t) refitted by Levenberg-Marquardt on the distances of the
 *      corrected carrier xi^ of eq. (94) (epi__emat_refine with x~);
 *   4. back to 2 until the pose moves by less than EPI__EMAT_GS_STEP.
 * At the fixed point x^ satisfies the constraint of (R, t) exactly and the
 * cost of step 3 equals the reprojection error.
 */
#include <math.h>
#include <string.h>

#include "../kernels/kernels.h"
#include "emat.h"

/* The alternation converges linearly, in 4-7 rounds to 1e-7 on the sphere
 * scenes of check_emat_gs (sigma 2 px); below that each round's
 * Levenberg-Marquardt, stopped at a relative decrease of EPI_EMAT_TOL,
 * moves the pose by a few 1e-8 and the rounds only creep. 1e-6 is 0.2% of
 * the pose's standard deviation at sigma = 0.5 px and N = 1000 (5e-4 rad). */
#define EPI__EMAT_GS_ROUNDS 20 /* alternations at most */
#define EPI__EMAT_GS_STEP 1e-6 /* a pose step below this (epi__emat_gs_step) has settled */

/* step 2 for the pose (R, t); @return sum |x~|^2 (px^2) */
static double epi__emat_gs_correct(const epi__emat_problem *pb, const double R[9], const double t[3],
                                   double *tilde)
{
    epi__frame fr;
    double E[9], F[9], u[9], sum = 0.0;
    size_t i;
    /* the kernels' frame: origin at the pixel origin, scale sqrt(fx1 fx2) */
    fr.c1x = fr.c1y = fr.c2x = fr.c2y = 0.0;
    fr.f0 = 1.0 / sqrt(pb->Ki1[0] * pb->Ki2[0]);
    epi__emat_e_from_pose(R, t, E);
    epi__emat_f_from_e(E, pb->Ki1, pb->Ki2, F);
    epi__frame_F_to_u(&fr, F, u);
    for (i = 0; i < pb->m; i++) {
        const size_t p = pb->idx != NULL ? pb->idx[i] : i;
        const double x[4] = { pb->x1[2 * p], pb->x1[2 * p + 1], pb->x2[2 * p], pb->x2[2 * p + 1] };
        double xi[9], a[3], b[3], tn[4], Ei;
        epi__carrier_at(fr.f0, x, tilde + 4 * i, xi, a, b);
        Ei = epi__correction(u, xi, a, b, tn);
        if (Ei < 0.0) /* x^ at the epipoles: no direction of correction, x~ kept */
            Ei = epi__dot3(tilde + 4 * i, tilde + 4 * i) + tilde[4 * i + 3] * tilde[4 * i + 3];
        else
            memcpy(tilde + 4 * i, tn, sizeof tn);
        sum += Ei;
    }
    return sum;
}

/* |R - R0| + |t - t0| (Frobenius): about the rotation angle plus the angle
 * between the translations, resolved down to rounding (an angle from acos
 * of a cosine bottoms out at 1e-8) */
static double epi__emat_gs_step(const double R0[9], const double t0[3], const double R[9], const double t[3])
{
    double s = 0.0;
    int k;
    for (k = 0; k < 9; k++)
        s += (R[k] - R0[k]) * (R[k] - R0[k]);
    for (k = 0; k < 3; k++)
        s += (t[k] - t0[k]) * (t[k] - t0[k]);
    return sqrt(s);
}

epi_status epi__emat_gold_standard(const epi__emat_problem *pb, int max_iter, double tol, double *tilde,
                                   double R[9], double t[3], double *E_out, int *rounds_out)
{
    epi__emat_problem gp = *pb;
    double Rc[9], tc[3], E, J;
    int k, settled = 0;
    memcpy(Rc, R, sizeof Rc);
    memcpy(tc, t, sizeof tc);
    memset(tilde, 0, 4 * pb->m * sizeof(double)); /* step 1 */
    gp.tilde = tilde;
    E = epi__emat_gs_correct(&gp, Rc, tc, tilde);
    for (k = 1; k <= EPI__EMAT_GS_ROUNDS && !settled; k++) {
        double R0[9], t0[3];
        memcpy(R0, Rc, sizeof R0);
        memcpy(t0, tc, sizeof t0);
        if (epi__emat_refine(&gp, max_iter, tol, Rc, tc, &J, NULL) < 0) /* step 3 */
            return EPI_E_NUMERICAL;
        E = epi__emat_gs_correct(&gp, Rc, tc, tilde); /* step 2 */
        if (!isfinite(E))
            return EPI_E_NUMERICAL;
        settled = epi__emat_gs_step(R0, t0, Rc, tc) < EPI__EMAT_GS_STEP;
        if (rounds_out != NULL)
            *rounds_out = k;
    }
    memcpy(R, Rc, sizeof Rc);
    memcpy(t, tc, sizeof tc);
    *E_out = E;
    return settled ? EPI_OK : EPI_W_NOT_CONVERGED;
}
