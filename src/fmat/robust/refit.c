/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The final refit (epi__rs_refit): widening, and for hard problems an inner
 * resampling, against bent basins; plain refits until the set within t is
 * stable; then rounds of deletion tests against mismatches that the fit
 * absorbs (deleted residuals, group deletion, bounded influence), each on
 * the final fit of the current set, which is exactly the configured
 * method on those points, until the set is stable.
 */
#include <string.h>

#include "robust.h"

/* Widening: squared multiples of t of the three fits, 3 t, 2 t, 1.5 t */
#define EPI__WIDEN_STEPS 3
static const double epi__widen2[EPI__WIDEN_STEPS] = { 9.0, 4.0, 2.25 };

#define EPI__REFIT_MAX 6         /* plain refits, and final fits, while the inlier set changes */
#define EPI__INNER_SAMPLES 20    /* subsets of the inner resampling (epi__rs_inner) */
#define EPI__INNER_SIZE 14       /* points per subset: twice the minimal sample */
#define EPI__DELETION_MIN 20     /* fewest inliers for the deletion tests */
/* Leverage limits, in multiples of the mean leverage 7 / m of a fit of m points: */
#define EPI__LOW_LEVERAGE 3.0    /* h <= 3 (7 / m): judged as a member of the fit */
#define EPI__LOW_LEVERAGE_MAX 0.5 /* ... but at most this (fits of 20-40 points) */
#define EPI__GROUP_LEVERAGE 3.0  /* h > 3 (7 / m), the usual 3 p / n rule: deleted as a group */
#define EPI__GROUP_LEVERAGE_MIN 0.1 /* ... and h > this */
#define EPI__BOUNDED_LEVERAGE 5.0 /* h > 5 (7 / m): the threshold shrinks (bounded influence) */
#define EPI__SINGLE_MAX 8        /* points of high leverage also deleted alone */
#define EPI__SINGLE_HMAX 0.7     /* ... those above 5 (7 / m), but at most this */
#define EPI__SINGLE_STEPS 3      /* trial fits of each such deletion */
/* the candidates of the leverage computation: d (1 - h_low) <= t, with a
 * relative margin against rounding at the boundary */
#define EPI__CANDIDATE_MARGIN 1.0000001
/* 1 - h below this: the deleted residual d / (1 - h) is unbounded */
#define EPI__KEEP_MIN 1e-12

/* Widen, then narrow: fits on the points within 3 t, 2 t and 1.5 t of G,
 * each started from the last. They pull F back to inliers it had pushed
 * just outside t: a hypothesis bent by a dominant plane or by a few
 * mismatches of high leverage can sit in a basin where every fit at t
 * alone keeps the same set (Lebeda, Matas & Chum 2012 shrink the
 * threshold the same way). Easy problems too: a set that misses an inlier
 * of the outlier-free optimum is found from a few mismatches on
 * (bench/robust measures the error against that optimum). */
static epi_status epi__rs_widen(epi__rs *s, double t2, double G[9])
{
    int k;
    for (k = 0; k < EPI__WIDEN_STEPS; k++) {
        epi_status st;
        size_t m = epi__rs_inliers(s, G, epi__widen2[k] * t2, s->m1);
        if (m < EPI__RS_MIN_FIT)
            break;
        st = epi__rs_fit_mask(s, s->m1, m, G, G, NULL, NULL);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            break;
        }
    }
    return EPI_OK;
}

/* Inner resampling (the inner RANSAC of Chum, Matas & Kittler 2003, once,
 * before the final refit of a hard problem). A few mismatches of high
 * leverage can bend the best hypothesis so far that it keeps them (fitted
 * to a pixel) and pushes the inliers of the opposite region just beyond
 * t: every refit on its own set then stays in that basin (bench/robust
 * shows such failures at N = 100 with 50% mismatches). Least squares on
 * random subsets of EPI__INNER_SIZE of its inliers: with a fraction p of
 * mismatches among them, (1 - p)^14 of the subsets are clean (about 40% at
 * p = 6%). A subset whose F gives a new inlier set is refitted on that set
 * (a trial fit) and wins if it scores better than G; the refit goes on
 * from the winner. Only for at most EPI__INNER_MAX inliers. */
static epi_status epi__rs_inner(epi__rs *s, double t2, double G[9])
{
    size_t m = 0, i, k, *pool = s->off, pick[EPI__INNER_SIZE];
    double best;
    int r;
    for (i = 0; i < s->n; i++) { /* the incumbent's set, as a mask (m3) and a list (pool) */
        s->m3[i] = epi__rs_d2(G, s->q + 4 * i) <= t2;
        if (s->m3[i])
            pool[m++] = i;
    }
    if (m < 2 * EPI__INNER_SIZE || m > EPI__INNER_MAX)
        return EPI_OK;
    best = epi__rs_score(s, G, HUGE_VAL, NULL);
    for (r = 0; r < EPI__INNER_SAMPLES; r++) {
        epi__data d;
        double u[9], Gk[9], sc;
        size_t mk;
        epi_status st;
        memset(s->m1, 0, s->n);
        epi__rng_distinct(s->rng, m, EPI__INNER_SIZE, pick); /* distinct points of the pool */
        for (k = 0; k < EPI__INNER_SIZE; k++)
            s->m1[pool[pick[k]]] = 1;
        d.n = epi__rs_compact(s, s->m1);
        d.x1 = s->xs1;
        d.x2 = s->xs2;
        d.fr = *s->fr;
        d.tilde = NULL;
        st = epi__fmat_ls_checked(s->msg, &d, u, NULL); /* u in the frame of all points: G = u^T */
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            continue;
        }
        epi__mat3_transpose(u, Gk);
        mk = epi__rs_inliers(s, Gk, t2, s->m2);
        if (mk < EPI__RS_MIN_FIT || memcmp(s->m2, s->m3, s->n) == 0)
            continue; /* too few, or the incumbent's set again */
        st = epi__rs_fit_mask(s, s->m2, mk, Gk, Gk, NULL, NULL);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            continue;
        }
        sc = epi__rs_score(s, Gk, best, NULL);
        if (sc < best) {
            best = sc;
            memcpy(G, Gk, sizeof Gk);
            epi__rs_inliers(s, G, t2, s->m3);
        }
    }
    return EPI_OK;
}

/* Leverage h_i of every point for the final fit G on the points of mask:
 * the fraction of a point's residual that the fit absorbs. With the
 * residuals (u, xi_i) / sqrt(u, V0 u) linearised in the tangent space of
 * u, the hat matrix has the diagonal h_i = (xi_i, V xi_i) / (u, V0[xi_i]
 * u), V = (P M P)^-_7 and M = sum xi xi^T / (u, V0 u) over mask (the
 * matrix of the KCR bound, 000 eq. 12, at sigma = 1); the h_i of the fit
 * add up to 7. A point outside the fit gets the leverage it would have in
 * it, h / (1 + h) for its h = (xi_i, V xi_i) / (u, V0 u). All of it in the
 * final fit's own frame, with the M it computed (mom): a leverage, a
 * fraction of a residual, does not depend on the frame. */
static epi_status epi__rs_leverage(epi__rs *s, const double G[9], const unsigned char *mask,
                                   const epi__fit_moments *mom, double t2c, double *h)
{
    epi__data d;
    double V[81];
    size_t i, j, m = 0;
    d.fr = mom->fr;
    d.tilde = NULL;
    d.x1 = s->xs1;
    d.x2 = s->xs2;
    EPI_TRY(epi__cov_u_from_M(mom->u, mom->M, 1.0, V));
    /* the candidates, in the order of s->q: the fit and the points with d^2 <= t2c */
    for (i = 0; i < s->n; i++)
        if (mask[i] || epi__rs_d2(G, s->q + 4 * i) <= t2c) {
            const size_t p = s->perm[i];
            s->xs1[2 * m] = s->x1[2 * p];
            s->xs1[2 * m + 1] = s->x1[2 * p + 1];
            s->xs2[2 * m] = s->x2[2 * p];
            s->xs2[2 * m + 1] = s->x2[2 * p + 1];
            s->m4[i] = 1;
            m++;
        } else {
            s->m4[i] = 0;
        }
    d.n = m;
    epi__leverage_forms(&d, mom->u, V, h); /* h[0 .. m-1], then spread out in place from the end */
    for (i = s->n, j = m; i-- > 0;) {
        if (!s->m4[i]) {
            h[i] = 1.0; /* not a candidate: its leverage is not used */
            continue;
        }
        {
            const double v = h[--j];
            h[i] = mask[i] ? v : (v < HUGE_VAL ? v / (1.0 + v) : 1.0);
        }
    }
    return EPI_OK;
}

/* The squared distance of point i of the fit from the F fitted without it
 * alone: EPI__SINGLE_STEPS trial fits, each started from the last (one
 * trial fit moves only part of the way when the point pulled F far). */
static epi_status epi__rs_deleted_alone(epi__rs *s, unsigned char *fit, size_t m, const double F[9], size_t i,
                                        double *d2_out)
{
    double Fa[9], Fb[9], Gi[9];
    epi_status st = EPI_OK;
    int k;
    fit[i] = 0;
    epi__rs_compact(s, fit);
    fit[i] = 1;
    memcpy(Fa, F, sizeof Fa);
    for (k = 0; k < EPI__SINGLE_STEPS && st >= 0; k++) {
        st = s->fit(s->ctx, Fa, s->xs1, s->xs2, m - 1, Fb, NULL);
        memcpy(Fa, Fb, sizeof Fa);
    }
    if (st < 0)
        return st;
    epi__rs_G_from_F(s, Fa, Gi);
    *d2_out = epi__rs_d2(Gi, s->q + 4 * i);
    return EPI_OK;
}

/* The refit's state: the current fit (G, F) on its set (fit, m points),
 * the set being built (nfit), the group fit Gh, the single deletions. */
typedef struct epi__refit {
    double t2;
    int hard;
    double G[9], F[9], Gh[9];
    epi__fit_moments *moments; /* of the final fit G, F (in the scratch block) */
    unsigned char *fit, *nfit;
    size_t m;
    /* leverage limits of the current round (see epi__rs_refit) */
    double hgroup, hmax, hlow, hsingle;
    int tests;             /* m >= EPI__DELETION_MIN: the deletion tests apply */
    size_t nhigh;          /* points deleted as a group (0: no group fit) */
    int nsingle;
    size_t single_idx[EPI__SINGLE_MAX];
    double single_d2[EPI__SINGLE_MAX];
} epi__refit;

static void epi__refit_swap(epi__refit *r)
{
    unsigned char *tmp = r->fit;
    r->fit = r->nfit;
    r->nfit = tmp;
}

static epi_status epi__refit_too_few(const epi__rs *s, const epi__refit *r)
{
    return epi__fail(s->msg, EPI_E_DEGENERATE,
                     "robust estimation: only %zu of %zu correspondences are inliers (threshold %g px), at least "
                     "8 are needed; raise robust_threshold or check the matches",
                     r->m, s->n, sqrt(r->t2) * s->fr->f0);
}

/* Step 1: plain refits (trial fits, started from G) until the set within t
 * is stable. @return 1 when G is the fit on its own set, 0 when the limit
 * was reached, < 0 on failure. */
static epi_status epi__refit_plain(epi__rs *s, epi__refit *r)
{
    int k;
    for (k = 0; k < EPI__REFIT_MAX; k++) {
        int stable;
        if (r->m < EPI__RS_MIN_FIT)
            return epi__refit_too_few(s, r);
        EPI_TRY(epi__rs_fit_mask(s, r->fit, r->m, r->G, r->G, r->F, NULL));
        r->m = epi__rs_inliers(s, r->G, r->t2, r->nfit);
        stable = memcmp(r->fit, r->nfit, s->n) == 0;
        epi__refit_swap(r);
        if (stable)
            return 1;
    }
    return 0;
}

/* The leverage limits of a fit of m points, in multiples of its mean
 * leverage 7 / m (each written c * 7 / m, folded to one division). */
static void epi__refit_limits(epi__refit *r)
{
    const double m = (double)r->m;
    r->hgroup = EPI__GROUP_LEVERAGE * EPI__RS_SAMPLE / m > EPI__GROUP_LEVERAGE_MIN
                    ? EPI__GROUP_LEVERAGE * EPI__RS_SAMPLE / m
                    : EPI__GROUP_LEVERAGE_MIN;
    r->hmax = EPI__BOUNDED_LEVERAGE * EPI__RS_SAMPLE / m;
    r->hlow = EPI__LOW_LEVERAGE * EPI__RS_SAMPLE / m;
    if (r->hlow > EPI__LOW_LEVERAGE_MAX)
        r->hlow = EPI__LOW_LEVERAGE_MAX;
    r->hsingle = r->hmax < EPI__SINGLE_HMAX ? r->hmax : EPI__SINGLE_HMAX;
    /* with fewer than EPI__DELETION_MIN points each holds a good part of
     * the 7 degrees of freedom: the first-order deletion tests would
     * reject inliers, so the set is then the points within t */
    r->tests = r->m >= EPI__DELETION_MIN;
}

/* Group deletion: the fit without the high-leverage points of the fit
 * (into Gh); r->nhigh = 0 when there is no such fit. */
static epi_status epi__refit_group(epi__rs *s, epi__refit *r, const double *h)
{
    size_t i, nhigh = 0;
    for (i = 0; i < s->n; i++) {
        r->nfit[i] = r->fit[i] && !(h[i] <= r->hgroup);
        nhigh += r->nfit[i];
    }
    r->nhigh = 0;
    /* one alone is tested by its own deleted residual */
    if (r->tests && nhigh >= 2 && r->m - nhigh >= EPI__RS_MIN_FIT) {
        double Fh[9];
        epi_status st;
        for (i = 0; i < s->n; i++)
            r->nfit[i] = r->fit[i] && !r->nfit[i];
        epi__rs_compact(s, r->nfit);
        st = s->fit(s->ctx, r->F, s->xs1, s->xs2, r->m - nhigh, Fh, NULL);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) { /* the rest does not determine F: no group test */
            epi__msg_clear(s->msg);
        } else {
            epi__rs_G_from_F(s, Fh, r->Gh);
            r->nhigh = nhigh;
        }
    }
    return EPI_OK;
}

/* In a hard problem of at most EPI__INNER_MAX inliers, the points of the
 * group above 5 times the mean leverage (at most 0.7) are also deleted
 * alone: a mismatch at the image border next to inliers of high leverage
 * can pass the group test, whose fit loses those inliers too, and then
 * stands out only from the fit without it alone (bench/robust_scene.c has
 * such a scene). Only there: for every point of the group, or with many
 * inliers, the fits cost far more than they find. */
static epi_status epi__refit_singles(epi__rs *s, epi__refit *r, const double *h)
{
    size_t i;
    r->nsingle = 0;
    if (!(r->tests && r->nhigh > 0 && r->hard && r->m <= EPI__INNER_MAX))
        return EPI_OK;
    for (i = 0; i < s->n && r->nsingle < EPI__SINGLE_MAX; i++)
        if (r->fit[i] && !(h[i] <= r->hsingle)) {
            epi_status st = epi__rs_deleted_alone(s, r->fit, r->m, r->F, i, &r->single_d2[r->nsingle]);
            if (st == EPI_E_NO_MEMORY)
                return st;
            if (st < 0) {
                epi__msg_clear(s->msg);
                continue;
            }
            r->single_idx[r->nsingle++] = i;
        }
    return EPI_OK;
}

/* The distance by which point i is judged (squared), see epi__rs_refit */
static double epi__refit_judged_d2(const epi__rs *s, const epi__refit *r, const double *h, size_t i,
                                   double d2_plain)
{
    double d2;
    int k;
    if (r->fit[i] && r->nhigh > 0 && !(h[i] <= r->hgroup)) {
        d2 = epi__rs_d2(r->Gh, s->q + 4 * i); /* deleted with its group */
    } else {
        d2 = d2_plain;
        if (r->tests && r->fit[i] && !(h[i] <= r->hlow)) {
            double keep = 1.0 - h[i]; /* deleted residual d_(i) = d_i / (1 - h_i) */
            d2 = keep > EPI__KEEP_MIN ? d2 / (keep * keep) : (d2 == 0.0 ? 0.0 : HUGE_VAL);
        } else if (r->tests && !r->fit[i] && h[i] <= r->hlow) {
            d2 *= (1.0 - h[i]) * (1.0 - h[i]); /* its distance once in the fit, d_i (1 - h_i) */
        }
    }
    for (k = 0; k < r->nsingle; k++) /* ... and alone */
        if (r->single_idx[k] == i && r->single_d2[k] > d2)
            d2 = r->single_d2[k];
    return d2;
}

/* The new set into nfit; s->m3 collects the banned points. @return its size. */
static size_t epi__refit_new_set(epi__rs *s, epi__refit *r, const double *h)
{
    size_t i, mnew = 0;
    for (i = 0; i < s->n; i++) {
        const double d2_plain = epi__rs_d2(r->G, s->q + 4 * i);
        const double d2 = epi__refit_judged_d2(s, r, h, i, d2_plain);
        double t2i = r->t2;
        if (r->tests && !(h[i] <= r->hmax)) /* bounded influence */
            t2i *= r->hmax / h[i];
        r->nfit[i] = d2 <= t2i && !s->m3[i];
        /* a point of the fit that fails a deletion test (its plain distance
         * is within t) is banned, or it could come back by that distance,
         * fail again, and the set would never settle. A point that fails
         * by its plain distance is not: it drifted out as F moved and
         * comes back if F moves back (banning it would lose inliers that an
         * early refit left just beyond t). */
        s->m3[i] |= r->fit[i] && !r->nfit[i] && d2_plain <= r->t2;
        mnew += r->nfit[i];
    }
    return mnew;
}

/* One round of step 2 on the current fit: the leverages, the group and
 * single deletions, and the new set (swapped into r->fit). */
static epi_status epi__refit_round(epi__rs *s, epi__refit *r)
{
    double *h = s->sel;
    epi__refit_limits(r);
    /* leverages of the fit and of the points that could join it: d (1 - h) <= t */
    EPI_FAIL_IF(epi__rs_leverage(s, r->G, r->fit, r->moments,
                                 r->t2 / ((1.0 - r->hlow) * (1.0 - r->hlow)) * EPI__CANDIDATE_MARGIN, h) < 0,
                s->msg, EPI_E_NUMERICAL, "robust estimation: the leverages of the inliers are not defined");
    EPI_TRY(epi__refit_group(s, r, h));
    EPI_TRY(epi__refit_singles(s, r, h));
    r->m = epi__refit_new_set(s, r, h);
    epi__refit_swap(r);
    return EPI_OK;
}

/* Refit on the inliers until the inlier set is stable; the last fit is F.
 *
 * The best hypothesis is first widened (epi__rs_widen) and, in a hard
 * problem (epi__rs_hard), resampled (epi__rs_inner). Then plain refits on
 * the points within t until that set is stable, and four refinements of
 * "the points within t":
 * - Deleted residuals. A mismatch that a sample's F happens to accept can
 *   have so much leverage that the refit bends towards it and keeps it (a
 *   point 20 px off the true F left at 2 px by the fit that includes it).
 *   So a point of the fit with a leverage above h_low = 3 (7 / m) (at most
 *   0.5) counts as an inlier by the distance it would have from the F
 *   fitted without it, d_i / (1 - h_i) to first order; such a point
 *   outside the fit by d_i itself.
 * - Points of low leverage (h_i <= h_low) are judged as members of the
 *   fit: by d_i when in it, by d_i (1 - h_i), the distance they would have
 *   once in it, when not. Judged by the deleted residual, an inlier whose
 *   noise puts it near t would be pushed out by the fit without it, and
 *   that fit moves further away from it: a self-confirming loop that
 *   misses inliers (a point of low leverage cannot hide a mismatch: the
 *   fit moves towards it by a fraction h_i of its distance).
 * - Group deletion. Two or three such mismatches can hold each other in
 *   place, so the points of high leverage, h_i > max(3 * 7 / m, 0.1) (the
 *   usual 3 p / n rule), are deleted together and tested by their distance
 *   from the F fitted without any of them.
 * - Bounded influence. A mismatch that lies within t of its epipolar line
 *   cannot be told from an inlier by its distance, but it usually pulls F
 *   far more than an inlier: its position along the line (its depth) is
 *   unlike the others', so its leverage is large. Accepting a point at
 *   distance d moves F by (d / sigma)^2 h_i in the metric of the KCR bound
 *   (to first order), so above 5 times the mean leverage 7 / m the
 *   threshold shrinks to t sqrt(5 (7 / m) / h_i), which bounds that move by
 *   what an inlier at 5 (7 / m) and distance t would cause. Inliers of the
 *   synthetic scenes of bench/robust rarely exceed 5 (7 / m), most such
 *   mismatches do; points that carry the geometry (the few off a dominant
 *   plane) keep most of their inliers, with a tighter t.
 * A point of the fit that fails a deletion test while within t of F is
 * not readmitted (else it could come and go forever); one that fails by
 * its plain distance may come back. The plain refits are trial fits, each
 * started from the last F. Every round of deletion tests then judges the
 * final fit on the current set (the configured method exactly as
 * epi_fmat_estimate runs it on these points alone), until a round leaves
 * the set as it is: a trial fit before it would only be replaced by the
 * final fit, which must leave the set stable anyway. Then F is the fit on
 * the mask, every inlier has d_i <= t and every point with d_i > t is an
 * outlier. (Should the set not settle within EPI__REFIT_MAX final fits,
 * the mask is the set recomputed from the last F, without points beyond
 * t.) */
epi_status epi__rs_refit(epi__rs *s, double t2, double F_out[9])
{
    epi__refit r;
    size_t i;
    int k;
    memset(&r, 0, sizeof r);
    r.t2 = t2;
    r.fit = s->m1;
    r.nfit = s->m2;
    r.moments = s->mom;
    memcpy(r.G, s->G, sizeof r.G);
    r.hard = epi__rs_hard(s, s->count);
    EPI_TRY(epi__rs_widen(s, t2, r.G));
    if (r.hard)
        EPI_TRY(epi__rs_inner(s, t2, r.G));
    r.m = epi__rs_inliers(s, r.G, t2, r.fit);
    /* 1. plain refits */
    EPI_TRY(epi__refit_plain(s, &r));
    /* 2. the deletion tests: the final fit on the set, a round of tests on
     * it, until the round leaves the set as it is */
    memset(s->m3, 0, s->n); /* points a deletion test took out of the fit: they stay out */
    for (k = 0;; k++) {
        if (r.m < EPI__RS_MIN_FIT)
            return epi__refit_too_few(s, &r);
        EPI_TRY(epi__rs_fit_mask(s, r.fit, r.m, NULL, r.G, r.F, r.moments));
        EPI_TRY(epi__refit_round(s, &r));
        if (memcmp(r.fit, r.nfit, s->n) == 0)
            break; /* stable: F is the final fit on its own inlier set */
        if (k + 1 >= EPI__REFIT_MAX) { /* the limit: the recomputed set, within t of F */
            for (i = 0; i < s->n; i++)
                if (r.fit[i] && epi__rs_d2(r.G, s->q + 4 * i) > t2) {
                    r.fit[i] = 0;
                    r.m--;
                }
            break;
        }
    }
    EPI_FAIL_IF(r.m < EPI__RS_MIN_FIT, s->msg, EPI_E_DEGENERATE,
                "robust estimation: only %zu of %zu correspondences are inliers of the final F (threshold %g px)",
                r.m, s->n, sqrt(t2) * s->fr->f0);
    memcpy(s->G, r.G, sizeof r.G);
    if (r.fit != s->m1)
        memcpy(s->m1, r.fit, s->n);
    s->count = r.m;
    memcpy(F_out, r.F, sizeof r.F);
    return EPI_OK;
}
