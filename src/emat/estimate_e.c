/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The estimation pipeline of epi_emat: normalised coordinates, an initial
 * E (the robust search, or the linear 8-point solution / the best 5-point
 * solution when every point is an inlier), the pose by cheirality, and the
 * Sampson refit on the inliers, repeated while the inlier set (the points
 * within the threshold, in front of the cameras, and of bounded influence:
 * epi__emat_bounded) changes, then the reprojection-error Gold Standard on the final inliers
 * (gold_e.c; EPI_EMAT_GOLD_STANDARD).
 * With the automatic threshold (EPI_EMAT_ROBUST_THRESHOLD = 0) the search
 * starts at EPI__EMAT_AUTO_START px with EPI_EMAT_ROBUST_MIN_TRIALS samples
 * (drawn, and at most): its only use is
 * the noise level under its best hypothesis (noise_e.c), which sets the
 * threshold to 3 sigma. When too few points lie within it to measure, the
 * threshold doubles (up to EPI__EMAT_AUTO_WIDEN times, with at least
 * EPI__EMAT_NOISE_MIN_POINTS points; once with fewer), and again while the
 * noise level under a widened search's hypothesis is above its threshold
 * (most of the inliers then lay outside it); still too few after a doubling,
 * it returns to the start. The search is
 * repeated at the new threshold (with the minimum of samples, uncapped,
 * the previous best competing as the incumbent) while that moves the threshold
 * by more than a factor EPI__EMAT_AUTO_SETTLE, and at least once after a
 * capped first search.
 * When the refit cannot be trusted (it fails, too few inliers remain, or
 * it keeps less than half of the search's inliers), the search's best
 * hypothesis is returned with EPI_W_UNREFINED.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "emat_handle.h"

#define EPI__EMAT_REFITS 4        /* refits while the inlier set changes */
#define EPI__EMAT_BOUNDED_LEVERAGE 5.0 /* h > 5 (5 / m): the threshold shrinks (bounded influence) */
#define EPI__EMAT_KEEP_FRACTION 0.5 /* a refit keeping fewer of the search's inliers is not trusted */
#define EPI__EMAT_AUTO_START 0.5    /* px: the automatic threshold's first search */
#define EPI__EMAT_AUTO_SETTLE 1.25  /* a new threshold within this factor of the last keeps the search */
#define EPI__EMAT_AUTO_ROUNDS 4     /* searches at most, with one widening (each further one adds one) */
#define EPI__EMAT_AUTO_WIDEN 5      /* doublings of the threshold at most (0.5 -> 16 px) */

typedef struct epi__emat_work {
    double *y;          /* 4n: y1 (2n) then y2 (2n) */
    double *tilde;      /* 4n: the Gold Standard's corrections */
    size_t *idx;        /* n */
    unsigned char *m2;  /* 2n: a refit's inliers, then the search's */
} epi__emat_work;

size_t epi__emat_ws_need(size_t n)
{
    /* the slices of epi__emat_work, as epi__emat_run takes them */
    size_t b = epi__ws_bytes(4 * n, sizeof(double));
    b = epi__size_add(b, epi__ws_bytes(4 * n, sizeof(double)));
    b = epi__size_add(b, epi__ws_bytes(n, sizeof(size_t)));
    return epi__size_add(b, epi__ws_bytes(2 * n, 1));
}

/* E of unit norm with its largest entry positive */
static void epi__emat_canonical(double E[9])
{
    int i, imax = 0;
    (void)epi__normalize9(E);
    for (i = 1; i < 9; i++)
        if (fabs(E[i]) > fabs(E[imax]))
            imax = i;
    if (E[imax] < 0.0)
        for (i = 0; i < 9; i++)
            E[i] = -E[i];
}

/* every point an inlier: the linear solution (n >= 8) or the 5-point
 * solution of the first five points with the least Sampson sum */
static epi_status epi__emat_initial(const epi__emat_search *s, double E_out[9])
{
    if (s->n >= 8) {
        double M[81], ev[9], V[81];
        size_t i;
        int a, b;
        memset(M, 0, sizeof M);
        for (i = 0; i < s->n; i++) {
            const double u[3] = { s->y1[2 * i], s->y1[2 * i + 1], 1.0 };
            const double v[3] = { s->y2[2 * i], s->y2[2 * i + 1], 1.0 };
            double r[9];
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++)
                    r[3 * a + b] = v[a] * u[b];
            for (a = 0; a < 9; a++)
                for (b = 0; b < 9; b++)
                    M[9 * a + b] += r[a] * r[b];
        }
        if (epi__la_sym_eig(9, M, ev, V) != EPI_OK)
            return EPI_E_NUMERICAL;
        memcpy(E_out, V, 9 * sizeof(double));
        return EPI_OK;
    } else {
        double E[90], best = HUGE_VAL;
        int count = 0, k;
        EPI_TRY(epi__five_point(s->y1, s->y2, E, &count));
        if (count == 0)
            return EPI_E_DEGENERATE;
        for (k = 0; k < count; k++) {
            const double c = epi__emat_cost(s, E + 9 * k, best);
            if (c < best) {
                best = c;
                memcpy(E_out, E + 9 * k, 9 * sizeof(double));
            }
        }
        return EPI_OK;
    }
}

/* clear the mask of points behind a camera; @return the points left */
static size_t epi__emat_drop_behind(const double R[9], const double t[3], const double *y1, const double *y2,
                                    size_t n, unsigned char *mask)
{
    size_t i, m = 0;
    for (i = 0; i < n; i++) {
        if (mask[i] && !epi__emat_in_front(R, t, y1 + 2 * i, y2 + 2 * i))
            mask[i] = 0;
        m += mask[i];
    }
    return m;
}

/* Bounded influence, as in the robust F's refit (src/fmat/robust/refit.c):
 * a mismatch within the threshold of its epipolar line cannot be told from
 * an inlier by its distance, but the depth its two points imply is unlike
 * the scene's, and so is its leverage h (a large parallax: it pulls t).
 * Accepting a point at distance d moves the pose by (d / sigma)^2 h in the
 * metric of the KCR bound (to first order), so above
 * EPI__EMAT_BOUNDED_LEVERAGE times the mean leverage 5 / m of a fit of m
 * points the threshold shrinks to T sqrt(c (5 / m) / h): no point moves the
 * pose more than an inlier at c (5 / m) and distance T would. A point of
 * the fit (in fit) is judged by its deleted residual d / (1 - h), the
 * distance it would have from the fit without it (the fit has moved
 * towards it by a fraction h), one outside by d and the leverage
 * h / (1 + h) it would have in the fit. A point that fails stays out (as
 * in the F refit: else it could come and go, in the fit judged by its
 * deleted residual, out of it by its distance). Clears those points of
 * mask (the candidates within T of the fit pb at (R, t)); scratch: 3 n,
 * the last n (the points that failed, 0 or 1) kept from call to call of
 * one refit. @return the points left (no new test if the leverages are
 * not defined) */
static size_t epi__emat_bounded(const epi__emat_problem *pb, const double R[9], const double t[3], size_t n,
                                double t2, const unsigned char *fit, double *scratch, unsigned char *mask)
{
    double *d2 = scratch, *h = scratch + n, *failed = scratch + 2 * n;
    const double hb = EPI__EMAT_BOUNDED_LEVERAGE * 5.0 / (double)pb->m;
    size_t i, m = 0;
    const int ok = epi__emat_leverages(pb, R, t, n, d2, h) == EPI_OK;
    for (i = 0; i < n; i++) {
        if (ok && mask[i] && failed[i] == 0.0) {
            const double hi = fit[i] ? h[i] : h[i] / (1.0 + h[i]);
            /* d^2 / (1 - h)^2 h > T^2 hb; 1 - h > 0 for a point of a fit of rank 5 */
            if (hi > hb && d2[i] * hi > t2 * hb * (fit[i] ? (1.0 - hi) * (1.0 - hi) : 1.0))
                failed[i] = 1.0;
        }
        if (failed[i] != 0.0)
            mask[i] = 0;
        m += mask[i];
    }
    return m;
}

static size_t epi__emat_indices(const unsigned char *mask, size_t n, size_t *idx)
{
    size_t i, m = 0;
    for (i = 0; i < n; i++)
        if (mask[i])
            idx[m++] = i;
    return m;
}

/* the refit loop from (R, t) and the inliers in mask (scratch: 3 n); on success R, t,
 * mask and *J, *m, *iter describe the refit */
static epi_status epi__emat_refit(epi_emat *est, const epi__emat_search *s, int drop, double R[9], double t[3],
                                  unsigned char *mask, unsigned char *m2, double *scratch, double *J, size_t *m,
                                  int *iter)
{
    epi_status st = EPI_OK;
    int r;
    memset(scratch + 2 * s->n, 0, s->n * sizeof(double)); /* no point has failed the bounded-influence test */
    for (r = 0; r < EPI__EMAT_REFITS; r++) {
        epi__emat_problem pb;
        double E[9];
        size_t k, m_new;
        int same = 1;
        if (drop)
            (void)epi__emat_drop_behind(R, t, s->y1, s->y2, s->n, mask);
        pb.x1 = s->x1; pb.x2 = s->x2; pb.Ki1 = s->Ki1; pb.Ki2 = s->Ki2; pb.idx = s->idx; pb.tilde = NULL;
        pb.m = epi__emat_indices(mask, s->n, s->idx);
        if (pb.m < 5)
            return EPI_E_TOO_FEW_POINTS;
        st = epi__emat_refine(&pb, (int)EPI__EMAT_P(est, EPI_EMAT_MAX_ITER), EPI__EMAT_P(est, EPI_EMAT_TOL), R, t,
                              J, iter);
        if (st < 0)
            return st;
        *m = pb.m;
        if (s->kind == EPI_EMAT_ROBUST_NONE)
            break;
        epi__emat_e_from_pose(R, t, E);
        m_new = epi__emat_inliers_of(s->x1, s->x2, s->n, s->Ki1, s->Ki2, E, s->t2, m2, NULL);
        if (drop)
            m_new = epi__emat_drop_behind(R, t, s->y1, s->y2, s->n, m2);
        m_new = epi__emat_bounded(&pb, R, t, s->n, s->t2, mask, scratch, m2);
        for (k = 0; k < s->n; k++)
            same &= m2[k] == mask[k];
        /* the last round keeps the set it fitted: mask, *m and *J describe one fit */
        if (same || m_new < 5 || r + 1 == EPI__EMAT_REFITS)
            break;
        memcpy(mask, m2, s->n);
    }
    return st;
}

/* sum of squared Sampson distances of the masked points (indices into idx) at (R, t), px^2 */
static double epi__emat_sampson_sum(const epi__emat_search *s, const double R[9], const double t[3],
                                    const unsigned char *mask, size_t *idx)
{
    double E[9], F[9], J = 0.0;
    size_t k, mm = epi__emat_indices(mask, s->n, idx);
    epi__emat_e_from_pose(R, t, E);
    epi__emat_f_from_e(E, s->Ki1, s->Ki2, F);
    for (k = 0; k < mm; k++)
        J += epi__emat_sampson2(F, s->x1 + 2 * idx[k], s->x2 + 2 * idx[k]);
    return J;
}

/* the reprojection-error Gold Standard from the Sampson refit (R, t) on the
 * inliers of mask; R, t, *J (Sampson, px^2) and *reproj (px^2) follow it
 * when it succeeds. @return its status; on failure (< 0) R, t are kept
 * and *reproj = 0 */
static epi_status epi__emat_gold(epi_emat *est, const epi__emat_search *s, const unsigned char *mask,
                                 double *tilde, double R[9], double t[3], double *J, double *reproj)
{
    epi__emat_problem pb;
    double Rg[9], tg[3], Eg = 0.0;
    epi_status st;
    pb.x1 = s->x1; pb.x2 = s->x2; pb.Ki1 = s->Ki1; pb.Ki2 = s->Ki2; pb.idx = s->idx; pb.tilde = NULL;
    pb.m = epi__emat_indices(mask, s->n, s->idx);
    memcpy(Rg, R, sizeof Rg);
    memcpy(tg, t, sizeof tg);
    *reproj = 0.0;
    if (pb.m <= 5)
        return EPI_E_TOO_FEW_POINTS;
    st = epi__emat_gold_standard(&pb, (int)EPI__EMAT_P(est, EPI_EMAT_MAX_ITER), EPI__EMAT_P(est, EPI_EMAT_TOL),
                                 tilde, Rg, tg, &Eg, NULL);
    if (st < 0)
        return st;
    memcpy(R, Rg, sizeof Rg);
    memcpy(t, tg, sizeof tg);
    *J = epi__emat_sampson_sum(s, R, t, mask, s->idx);
    *reproj = Eg;
    return st;
}

static double epi__emat_clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* the search, and with the automatic threshold its repetitions; s->t2 and
 * *thr end as the threshold used */
static epi_status epi__emat_search_auto(epi_emat *est, epi__emat_search *s, double *thr, double Eh[9], long *trials)
{
    const double lo = EPI__EMAT_P(est, EPI_EMAT_ROBUST_THRESHOLD_MIN), hi = EPI__EMAT_P(est, EPI_EMAT_ROBUST_THRESHOLD_MAX),
                 least = EPI__EMAT_P(est, EPI_EMAT_ROBUST_MIN_TRIALS);
    const int automatic = *thr == 0.0;
    /* with fewer points than the noise estimate needs, widening cannot
     * help: one doubling, then back to the start */
    const int chain = (double)s->n >= EPI__EMAT_NOISE_MIN_POINTS ? EPI__EMAT_AUTO_WIDEN : 1;
    int round, widened = 0, widenings = 0;
    double start, incumbent[9];
    epi_status st = EPI_OK;
    *trials = 0;
    start = epi__emat_clamp(EPI__EMAT_AUTO_START, lo, hi > lo ? hi : lo);
    if (automatic)
        *thr = start;
    /* a widening beyond the first adds a round of its own */
    for (round = 0; round < EPI__EMAT_AUTO_ROUNDS + (widenings > 1 ? widenings - 1 : 0); round++) {
        const double cap = s->max_trials;
        long k = 0;
        double tn;
        int capped;
        s->t2 = *thr * *thr;
        /* the first search at the start threshold serves the noise estimate:
         * its minimum of samples is enough for that, and at a start far below
         * 3 sigma the confidence bound would ask for the maximum; the later
         * ones start from the best so far */
        if (automatic && round == 0 && least < cap)
            s->max_trials = least;
        if (round > 0) {
            memcpy(incumbent, Eh, sizeof incumbent);
            s->start = incumbent;
        }
        st = epi__emat_search_run_min(s, least, Eh, &k);
        s->start = NULL;
        capped = (double)k >= s->max_trials && s->max_trials < cap;
        s->max_trials = cap;
        *trials += k;
        if (st != EPI_OK || !automatic)
            return st;
        {
            int few = 0;
            /* the noise level from the threshold itself in the first search
             * and after a widening (a guess below sigma: the iteration grows),
             * else from the sigma the threshold stands for (from 3 sigma, with
             * many mismatches, the ring [T, 2T] would hold too many of them
             * for their correction to be applied) */
            const double sigma0 = round == 0 || widened ? *thr : *thr / 3.0;
            tn = 3.0 * epi__emat_noise_level(s->x1, s->x2, s->n, s->Ki1, s->Ki2, Eh, sigma0, &few);
            /* too few points within the threshold to measure, or, after a
             * widening, a noise level above the threshold of the search that
             * gave the hypothesis (which then fitted a minority of its
             * inliers within it, and may be wrong): widen it */
            if ((few || (widened && tn > 3.0 * *thr)) && (round == 0 || widened) && widenings < chain &&
                (widenings == 0 || *thr < hi)) {
                tn = 2.0 * *thr;
                widenings++;
                widened = 1;
            } else if (few && widened) {
                tn = start; /* still too few: a handful of inliers, keep the start */
                *thr = tn;
                s->t2 = tn * tn;
                st = epi__emat_search_run_min(s, least, Eh, &k);
                *trials += k;
                return st;
            } else {
                widened = 0;
            }
            tn = epi__emat_clamp(tn, lo, hi > lo ? hi : lo);
        }
        /* settled, unless the capped first search may have stopped short of
         * its confidence: then the next round searches again, uncapped */
        if (tn <= EPI__EMAT_AUTO_SETTLE * *thr && tn * EPI__EMAT_AUTO_SETTLE >= *thr && !capped) {
            *thr = tn; /* the refit's inlier set uses the settled estimate */
            s->t2 = tn * tn;
            return st;
        }
        *thr = tn;
    }
    s->t2 = *thr * *thr;
    return st;
}

epi_status epi__emat_run(epi_emat *est, const double *x1, const double *x2, size_t n, const double Ki1[9],
                         const double Ki2[9])
{
    const epi__allocator *al = epi__ws_allocator(&est->ws);
    epi__emat_search s;
    epi__emat_work w;
    double Eh[9], R[9], t[3], Rh[9], th[3], J = 0.0, reproj = 0.0, thr = EPI__EMAT_P(est, EPI_EMAT_ROBUST_THRESHOLD);
    const int kind = (int)EPI__EMAT_P(est, EPI_EMAT_ROBUST), drop = EPI__EMAT_P(est, EPI_EMAT_DROP_BEHIND) != 0.0;
    size_t i, m_search, m = 0, front = 0;
    long trials = 0;
    int iter = 0, refined = 1;
    epi_status st, out = EPI_OK;

    w.y = (double *)epi__alloc_array(al, 4 * n, sizeof(double));
    w.tilde = (double *)epi__alloc_array(al, 4 * n, sizeof(double));
    w.idx = (size_t *)epi__alloc_array(al, n, sizeof(size_t));
    w.m2 = (unsigned char *)epi__alloc_array(al, 2 * n, 1);
    if (w.y == NULL || w.tilde == NULL || w.idx == NULL || w.m2 == NULL) {
        st = epi__fail(&est->msg, EPI_E_NO_MEMORY, "out of memory (work arrays for %zu points)", n);
        goto done;
    }
    for (i = 0; i < n; i++) { /* y = K^-1 x */
        w.y[2 * i] = Ki1[0] * x1[2 * i] + Ki1[1] * x1[2 * i + 1] + Ki1[2];
        w.y[2 * i + 1] = Ki1[4] * x1[2 * i + 1] + Ki1[3] * x1[2 * i] + Ki1[5];
        w.y[2 * n + 2 * i] = Ki2[0] * x2[2 * i] + Ki2[1] * x2[2 * i + 1] + Ki2[2];
        w.y[2 * n + 2 * i + 1] = Ki2[4] * x2[2 * i + 1] + Ki2[3] * x2[2 * i] + Ki2[5];
    }
    s.x1 = x1; s.x2 = x2; s.y1 = w.y; s.y2 = w.y + 2 * n; s.n = n; s.Ki1 = Ki1; s.Ki2 = Ki2;
    s.kind = kind; s.t2 = thr * thr;
    s.confidence = EPI__EMAT_P(est, EPI_EMAT_ROBUST_CONFIDENCE);
    s.max_trials = EPI__EMAT_P(est, EPI_EMAT_ROBUST_MAX_TRIALS);
    s.max_iter = (int)EPI__EMAT_P(est, EPI_EMAT_MAX_ITER);
    s.tol = EPI__EMAT_P(est, EPI_EMAT_TOL);
    s.rng = &est->rng;
    s.idx = w.idx;
    s.mask = w.m2 + n;
    s.start = NULL;
    epi__rng_seed(&est->rng, (uint64_t)EPI__EMAT_P(est, EPI_EMAT_SEED));

    if (kind == EPI_EMAT_ROBUST_NONE) {
        st = epi__emat_initial(&s, Eh);
        memset(est->mask, 1, n);
    } else {
        st = epi__emat_search_auto(est, &s, &thr, Eh, &trials);
        if (st == EPI_E_DEGENERATE)
            (void)epi__fail(&est->msg, st, "no sample of 5 out of %ld gave an essential matrix", trials);
        else if (st == EPI_OK)
            (void)epi__emat_inliers_of(x1, x2, n, Ki1, Ki2, Eh, s.t2, est->mask, NULL);
    }
    if (st < 0)
        goto done;
    m_search = 0;
    for (i = 0; i < n; i++)
        m_search += est->mask[i];
    if (epi__emat_pose_select(Eh, s.y1, s.y2, n, est->mask, Rh, th, &front) != 0) {
        st = epi__fail(&est->msg, EPI_E_DEGENERATE, "the best hypothesis has no essential decomposition");
        goto done;
    }
    memcpy(R, Rh, sizeof R);
    memcpy(t, th, sizeof t);
    memcpy(w.m2 + n, est->mask, n); /* the search's inliers, kept for a fallback */
    st = epi__emat_refit(est, &s, drop, R, t, est->mask, w.m2, w.tilde, &J, &m, &iter);
    if (st < 0 || (kind != EPI_EMAT_ROBUST_NONE && (double)m < EPI__EMAT_KEEP_FRACTION * (double)m_search)) {
        if (kind == EPI_EMAT_ROBUST_NONE) {
            (void)epi__fail(&est->msg, st < 0 ? st : EPI_E_DEGENERATE, "the refit on all %zu points failed", n);
            goto done;
        }
        (void)epi__fail(&est->msg, EPI_W_UNREFINED,
                        "the refit could not be trusted (%s, %zu of %zu search inliers kept): the best "
                        "hypothesis of the search is returned", st < 0 ? epi_status_message(st) : "ok", m,
                        m_search);
        refined = 0;
        out = EPI_W_UNREFINED;
        memcpy(est->mask, w.m2 + n, n);
        memcpy(R, Rh, sizeof R);
        memcpy(t, th, sizeof t);
        m = m_search;
        if (drop)
            m = epi__emat_drop_behind(R, t, s.y1, s.y2, n, est->mask);
        J = epi__emat_sampson_sum(&s, R, t, est->mask, w.idx);
        st = EPI_OK;
    } else {
        if (st == EPI_W_NOT_CONVERGED) {
            (void)epi__fail(&est->msg, st, "the refit reached %d iterations", iter);
            out = st;
        }
        if (EPI__EMAT_P(est, EPI_EMAT_GOLD_STANDARD) != 0.0 &&
            epi__emat_gold(est, &s, est->mask, w.tilde, R, t, &J, &reproj) == EPI_W_NOT_CONVERGED && out == EPI_OK) {
            (void)epi__fail(&est->msg, EPI_W_NOT_CONVERGED, "the Gold Standard did not settle within its rounds");
            out = EPI_W_NOT_CONVERGED;
        }
    }
    if (!isfinite(J)) { /* hostile data: never a non-finite residual as a success */
        st = epi__fail(&est->msg, EPI_E_NUMERICAL, "the residual of the result is not finite");
        goto done;
    }
    /* results */
    epi__emat_e_from_pose(R, t, est->E);
    epi__emat_canonical(est->E);
    memcpy(est->R, R, sizeof R);
    memcpy(est->t, t, sizeof t);
    front = 0;
    for (i = 0; i < n; i++)
        if (est->mask[i])
            front += (size_t)epi__emat_in_front(R, t, s.y1 + 2 * i, s.y2 + 2 * i);
    est->n = n;
    est->has_cov = 0;
    if (refined && m > 5) {
        epi__emat_problem pb;
        pb.x1 = x1; pb.x2 = x2; pb.Ki1 = Ki1; pb.Ki2 = Ki2; pb.idx = w.idx; pb.tilde = NULL;
        pb.m = epi__emat_indices(est->mask, n, w.idx);
        est->has_cov = epi__emat_covariance(&pb, R, t, J / (double)(pb.m - 5), est->cov) == EPI_OK;
    }
    est->info[EPI_EMAT_INFO_RESIDUAL - EPI_EMAT_INFO_RESIDUAL] = J;
    est->info[EPI_EMAT_INFO_SIGMA - EPI_EMAT_INFO_RESIDUAL] = m > 5 ? sqrt(J / (double)(m - 5)) : 0.0;
    est->info[EPI_EMAT_INFO_ITERATIONS - EPI_EMAT_INFO_RESIDUAL] = iter;
    est->info[EPI_EMAT_INFO_N - EPI_EMAT_INFO_RESIDUAL] = (double)n;
    est->info[EPI_EMAT_INFO_INLIERS - EPI_EMAT_INFO_RESIDUAL] = (double)m;
    est->info[EPI_EMAT_INFO_TRIALS - EPI_EMAT_INFO_RESIDUAL] = (double)trials;
    est->info[EPI_EMAT_INFO_ROBUST_THRESHOLD - EPI_EMAT_INFO_RESIDUAL] = kind == EPI_EMAT_ROBUST_NONE ? 0.0 : thr;
    est->info[EPI_EMAT_INFO_REFINED - EPI_EMAT_INFO_RESIDUAL] = refined;
    est->info[EPI_EMAT_INFO_IN_FRONT - EPI_EMAT_INFO_RESIDUAL] = (double)front;
    est->info[EPI_EMAT_INFO_REPROJECTION - EPI_EMAT_INFO_RESIDUAL] = reproj;
    st = out;
done:
    /* workspace slices go back in reverse order (LIFO) */
    epi__release(al, w.m2);
    epi__release(al, w.idx);
    epi__release(al, w.tilde);
    epi__release(al, w.y);
    return st;
}
