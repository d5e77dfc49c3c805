/* SPDX-License-Identifier: BSD-3-Clause */
/* EFNS-based bundle adjustment, the Gold Standard (000 section 7 and its
 * "Procedure"; 001 section 4.3.4). The reprojection error (eq. 71) is
 * minimised by alternating: F for the current corrected points (EFNS on the
 * carriers xi^ of eq. 94), then the corrections x~ (eq. 99 / 001 eq. 4.14).
 * When EFNS does not converge the paper's fallback is used: projective
 * Gauss-Newton, then optimal correction, then 7-parameter LM.
 *
 * The alternation is run first in its joint form: EFNS iterations on the
 * plain carriers until F moves by less than EPI__GS_JOINT_START, then
 * EFNS iterations each of which first updates x~ for the current F (one
 * pass over the points for both, epi__gs_pass). Its fixed points are the
 * alternation's: F is the EFNS solution for the corrected points and x~
 * the corrections for F. Each round of the alternation runs EFNS to
 * convergence for corrections that the next round changes again (after
 * the first round F moves by some 1e-7, after the second by less than
 * tol), so the joint form reaches the same point within tol in about as
 * many passes as EFNS alone (the iteration counts of bench/speed), against
 * three rounds of EFNS and corrections. When it fails or does not converge
 * within EPI__GS_JOINT_MAX iterations, the rounds below are run from the
 * start. Trial fits of robust estimation (one step) run one round. */
#include "methods.h"

/* An alternation that still moves F by more than EPI__GS_STALL_STEP after
 * EPI__GS_STALL_ITER rounds will not settle. On consistent data the steps
 * fall by orders of magnitude within a few rounds; on point sets that no F
 * explains they stay large, the corrections stay at tens of pixels, and
 * without this rule the rounds would run to EPI_FMAT_MAX_ITER at many
 * times the cost of EFNS. */
#define EPI__GS_STALL_ITER 10
#define EPI__GS_STALL_STEP 1e-3

/* The joint form switches from plain EFNS iterations to corrected ones
 * once F moves by less than this: where EFNS's steps are this small its
 * iterations contract by two to three orders of magnitude (efns.c), so
 * the corrections, which move F by some 1e-7, are updated at about the
 * rate F settles. Farther out they would be recomputed at F that is still
 * moving, at the price of the slower pass. */
#define EPI__GS_JOINT_START 1e-4
/* EFNS converges in 6-14 iterations, some 30 with the paper's midpoint */
#define EPI__GS_JOINT_MAX 40

/* Not inlined: its 9 x 9 matrices would join the frame of the rounds
 * below, which call LM7 (the stack budget of tests/stack counts the
 * deepest chain). */
#if defined(__GNUC__)
#  define EPI__GS_NOINLINE __attribute__((noinline))
#else
#  define EPI__GS_NOINLINE
#endif

/* The joint form. it->converged = 0 when it did not converge (u and
 * tilde are then scratch). */
static EPI__GS_NOINLINE epi_status epi__gs_joint(epi__msg *msg, const epi__data *d, double u[9],
                                                const epi__opts *o, epi__iterinfo *it, double *tilde,
                                                double *E_out)
{
    epi__efns_relax r;
    double M[81], L[81], step = HUGE_VAL, E = 0.0;
    int k, corrected = 0, done = 0;
    epi__efns_relax_init(&r, o);
    memset(tilde, 0, 4 * d->n * sizeof(double)); /* step 2: x^ = x, x~ = 0 */
    it->converged = 0;
    EPI_TRY(epi__efns_start(msg, o, u));
    for (k = 1; k <= o->max_iter && k <= EPI__GS_JOINT_MAX; k++) {
        it->iterations = k;
        if (corrected > 0 || step < EPI__GS_JOINT_START) {
            /* steps 5-6 (eqs. 99-100) for u, then step 3 at the new x^ */
            EPI_FAIL_IF(epi__gs_pass(d, u, tilde, M, L, &E) < 0, msg, EPI_E_NUMERICAL,
                        "Gold Standard: a weight (u, V0 u) vanished or the corrections are not finite");
            corrected++;
        } else {
            EPI_FAIL_IF(epi__accum_ml(d, u, M, L, NULL) < 0, msg, EPI_E_NUMERICAL,
                        "EFNS: a weight (u, V0 u) vanished");
        }
        /* step 4, one EFNS iteration */
        EPI_TRY(epi__efns_step(msg, &r, M, L, u, o->tol, &step, &done));
        /* the corrections updated twice at the last F, as the alternation's
         * second round at the earliest: F moved by less than tol since */
        if (done && corrected >= 2) {
            it->converged = 1;
            break;
        }
    }
    *E_out = E;
    return EPI_OK;
}

/* Update x~ for u (eq. 99) and return E = sum |x~|^2 (001 eq. 4.16). */
static double epi__gs_update_tilde(const epi__data *d, const double u[9], double *tilde)
{
    double xi[9], a[3], b[3], E = 0.0;
    size_t i;
    for (i = 0; i < d->n; i++) {
        double Ei;
        epi__carrier(d, i, xi, a, b); /* at x^ = x - x~ (old x~) */
        Ei = epi__correction(u, xi, a, b, tilde + 4 * i);
        E += Ei > 0.0 ? Ei : 0.0;
    }
    return E;
}

epi_status epi__fmat_gold_standard(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o,
                                   epi__iterinfo *it, double *tilde, double *E_out, int *method_out)
{
    epi__data dh = *d;
    epi__iterinfo sub;
    double u0[9], E = 0.0, step;
    int k, all_converged = 1;
    *method_out = EPI_FMAT_METHOD_GOLD_STANDARD;
    if (!o->trial) {
        /* without a message: when it fails, the rounds decide */
        memcpy(u0, u, sizeof u0);
        if (epi__gs_joint(NULL, d, u, o, it, tilde, E_out) >= 0 && it->converged)
            return EPI_OK;
        memcpy(u, u0, sizeof u0);
    }
    memset(tilde, 0, 4 * d->n * sizeof(double)); /* step 2: x^ = x, x~ = 0 */
    dh.tilde = tilde;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        it->iterations = k;
        memcpy(u0, u, sizeof u0);
        /* step 4: minimise eq. (98) subject to det F = 0, from the last u.
         * In the first round x~ = 0 and xi^ is the plain carrier: d itself,
         * whose moments take the faster path of uncorrected data */
        EPI_TRY(epi__fmat_efns(msg, k == 1 ? d : &dh, u, o, &sub));
        if (!sub.converged) {
            epi__opts po = *o;
            memcpy(u, u0, sizeof u0);
            po.solver = EPI_FMAT_SOLVER_PGN;
            EPI_TRY(epi__fmat_pgn(msg, &dh, u, &po, &sub));
            EPI_TRY(epi__fmat_optimal_correct(msg, &dh, u, o, &sub));
            EPI_TRY(epi__fmat_svd_correct(msg, u));
            EPI_TRY(epi__fmat_lm7(msg, &dh, u, o, &sub));
            *method_out = EPI_FMAT_METHOD_LM7;
            all_converged &= sub.converged;
        }
        epi__u_align(u, u0);
        /* step 5: update x~ (eq. 99); step 6: x^ = x - x~ (eq. 100) */
        E = epi__gs_update_tilde(&dh, u, tilde);
        EPI_FAIL_IF(!isfinite(E), msg, EPI_E_NUMERICAL, "Gold Standard: the reprojection error is not finite");
        step = epi__u_distance(u, u0);
        if (k > 1 && step < o->tol) {
            it->converged = all_converged;
            break;
        }
        if (k >= EPI__GS_STALL_ITER && step > EPI__GS_STALL_STEP)
            break; /* not converged: EPI_W_NOT_CONVERGED */
    }
    *E_out = E;
    return EPI_OK;
}
