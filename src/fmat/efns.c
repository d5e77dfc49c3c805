/* SPDX-License-Identifier: BSD-3-Clause */
/* EFNS (000 section 5, eqs. 58-66; 001 section 4.3.5): iterations in the
 * 9-D u-space whose fixed points satisfy both the stationarity condition and
 * det F = 0. The two eigenvectors are those of the two smallest eigenvalues
 * (001), not the smallest in absolute value.
 *
 * Step 6 relaxation. The paper moves to the midpoint N[u + u'] because the
 * plain update u <- u' falls into 2-cycles. Near the solution the EFNS map
 * u -> u' multiplies the error along the cofactor direction u+ by about -2
 * and nearly annihilates it elsewhere, so the midpoint halves the error per
 * step (some 30 iterations for a tolerance of 1e-10). We relax the two parts
 * separately: u <- N[u + (I - (2/3) u+ u+^T)(u' - u)], which cancels the -2
 * along u+ and takes the full step elsewhere (typically 6-14 iterations).
 * The relaxation operator is invertible, so the fixed points are exactly
 * those of EFNS (u' = u). It is used only near convergence (steps below
 * EPI__EFNS_LOCAL); farther out, and whenever the step stops shrinking, the
 * paper's midpoint is used. */
#include "methods.h"

/* Far from convergence the paper's midpoint decides which stationary point
 * the iteration settles on (the split relaxation from the start can settle
 * on a stationary point other than the minimum at large noise: the check
 * efns_finds_the_minimum_at_large_noise of tests/check_fmat.c); the split
 * relaxation takes over only once the steps are this small, where both
 * reach the same point and the split one in fewer iterations (bench/speed
 * prints the iteration counts). */
#define EPI__EFNS_LOCAL 1e-2
/* The single step of a trial fit (robust estimation) switches later: a
 * full step while F is still far from its fit settles the refit on worse
 * inlier sets (bench/robust measures the error against the outlier-free
 * optimum). */
#define EPI__EFNS_LOCAL_TRIAL 1e-3

/* Y = P X P with P = I - c c^T (|c| = 1), in O(81): X - c w^T - w c^T + (c.w) c c^T, w = X c */
static void epi__efns_project(const double X[81], const double c[9], double Y[81])
{
    double w[9], cw;
    int i, j;
    epi__matvec(9, X, c, w);
    cw = epi__dot9(c, w);
    for (i = 0; i < 9; i++)
        for (j = 0; j <= i; j++)
            Y[9 * i + j] = Y[9 * j + i] = X[9 * i + j] - c[i] * w[j] - w[i] * c[j] + cw * c[i] * c[j];
}

void epi__efns_relax_init(epi__efns_relax *r, const epi__opts *o)
{
    r->local = o->trial ? EPI__EFNS_LOCAL_TRIAL : EPI__EFNS_LOCAL;
    r->prev_step = HUGE_VAL;
    r->growing = 0;
    r->midpoint = 0;
}

epi_status epi__efns_step(epi__msg *msg, epi__efns_relax *r, const double M[81], const double L[81], double u[9],
                          double tol, double *step_out, int *done)
{
    double X[81], Y[81], eval[9], evec[81], c[9], uh[9], un[9], dlt[9], start[18];
    const double *v1 = evec, *v2 = evec + 9;
    double p1, p2, step, dc;
    int i;
    *done = 0;
    /* step 2: X (eq. 20), P_u+ (eq. 58), Y = P X P (eq. 61) */
    for (i = 0; i < 81; i++)
        X[i] = M[i] - L[i];
    epi__cofactor(u, c);
    EPI_FAIL_IF(!(epi__normalize9(c) > 0.0), msg, EPI_E_DEGENERATE, "EFNS: F has rank below 2");
    epi__efns_project(X, c, Y);
    /* step 3: eq. (64), the two smallest eigenvalues. Y c = 0 and Y u is
     * small near the solution, so {u, c} spans a close guess of their
     * subspace: inverse iteration from it, the full decomposition when
     * that cannot certify its result */
    memcpy(start, u, 9 * sizeof(double));
    memcpy(start + 9, c, 9 * sizeof(double));
    if (epi__la_sym_eig_lowest(9, 2, Y, start, eval, evec) != EPI_OK)
        EPI_FAIL_IF(epi__la_sym_eig(9, Y, eval, evec) < 0, msg, EPI_E_NUMERICAL, "EFNS: eigen-decomposition failed");
    /* step 4: eq. (65) */
    p1 = epi__dot9(u, v1);
    p2 = epi__dot9(u, v2);
    for (i = 0; i < 9; i++)
        uh[i] = p1 * v1[i] + p2 * v2[i];
    /* step 5: eq. (66), u' = N[P u^] */
    dc = epi__dot9(c, uh);
    for (i = 0; i < 9; i++)
        un[i] = uh[i] - dc * c[i];
    EPI_FAIL_IF(!(epi__normalize9(un) > 0.0), msg, EPI_E_NUMERICAL, "EFNS: the projected vector vanished");
    epi__u_align(un, u);
    /* step 6: stop, or relax towards u' */
    step = epi__u_distance(un, u);
    *step_out = step;
    if (step < tol) {
        memcpy(u, un, sizeof un);
        *done = 1;
        return EPI_OK;
    }
    r->growing = (step >= r->prev_step) ? r->growing + 1 : 0;
    if (r->growing >= 2)
        r->midpoint = 1;
    r->prev_step = step;
    if (r->midpoint || step > r->local) {
        for (i = 0; i < 9; i++)
            u[i] += un[i];
    } else {
        for (i = 0; i < 9; i++)
            dlt[i] = un[i] - u[i];
        dc = epi__dot9(dlt, c);
        for (i = 0; i < 9; i++)
            u[i] += dlt[i] - (2.0 / 3.0) * dc * c[i];
    }
    epi__normalize9(u);
    return EPI_OK;
}

epi_status epi__efns_start(epi__msg *msg, const epi__opts *o, double u[9])
{
    /* A start of rank 3 (LS, Taubin) costs EFNS about one iteration more
     * than its rank-2 projection: its first steps, largely along u+, then
     * contract by a factor of about 0.5 instead of 1e-3 (bench/speed
     * prints the iteration counts). A trial fit starts from a rank-2 F. */
    if (o->trial)
        return EPI_OK;
    return epi__fmat_svd_correct(msg, u);
}

epi_status epi__fmat_efns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double M[81], L[81], step;
    epi__efns_relax r;
    int k, done = 0;
    epi__efns_relax_init(&r, o);
    it->converged = 0;
    EPI_TRY(epi__efns_start(msg, o, u));
    for (k = 1; k <= o->max_iter && !done; k++) {
        it->iterations = k;
        EPI_FAIL_IF(epi__accum_ml(d, u, M, L, NULL) < 0, msg, EPI_E_NUMERICAL, "EFNS: a weight (u, V0 u) vanished");
        EPI_TRY(epi__efns_step(msg, &r, M, L, u, o->tol, &step, &done));
    }
    it->converged = done;
    return EPI_OK;
}
