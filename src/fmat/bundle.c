/* SPDX-License-Identifier: BSD-3-Clause */
/* EFNS-based bundle adjustment, the Gold Standard (000 section 7 and its
 * "Procedure"; 001 section 4.3.4). The reprojection error (eq. 71) is
 * minimised by alternating: F for the current corrected points (EFNS on the
 * carriers xi^ of eq. 94), then the corrections x~ (eq. 99 / 001 eq. 4.14).
 * When EFNS does not converge the paper's fallback is used: projective
 * Gauss-Newton, then optimal correction, then 7-parameter LM. */
#include "methods.h"

/* An alternation that still moves F by more than EPI__GS_STALL_STEP after
 * EPI__GS_STALL_ITER rounds will not settle. On consistent data the steps
 * fall by orders of magnitude within a few rounds; on point sets that no F
 * explains they stay large, the corrections stay at tens of pixels, and
 * without this rule the rounds would run to EPI_FMAT_MAX_ITER at many
 * times the cost of EFNS. */
#define EPI__GS_STALL_ITER 10
#define EPI__GS_STALL_STEP 1e-3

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
