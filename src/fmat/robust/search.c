/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The search. The points are visited in a random order; a hypothesis whose
 * own sample violates the oriented epipolar constraint is dropped unscored,
 * the others by Wald's sequential test (Matas & Chum 2005) after a few
 * dozen points when they are clearly wrong, and scoring stops as soon as a
 * hypothesis can no longer beat the best. A sample that beats every earlier
 * sample is a candidate: it is checked for a dominant plane, refined
 * (LO-RANSAC, while the search is long enough for that to pay) and kept if
 * it then beats the best refined one. The search
 * stops when k = log(1 - confidence) / log(1 - w^7) samples have been
 * drawn for the best's inlier fraction w (w reduced for the sequential
 * test's misses).
 */
#include <string.h>

#include "robust.h"

#define EPI__LO_MAX_STEPS 2      /* fits per local optimisation */
/* A candidate is worth a local optimisation with at least this many times
 * the support a wrong hypothesis gets by chance (sprt_delta n) ... */
#define EPI__LO_MIN_CHANCE 5.0
/* ... and at least this fraction of the best's inliers */
#define EPI__LO_MIN_BEST 0.5
/* ... and only while the search still needs more samples than a local
 * optimisation costs (one trial fit and two scores of all points, about
 * ten samples of 7-point solutions and sequential tests) */
#define EPI__LO_PAYOFF 10.0
/* initial delta of the sequential test: points consistent with a wrong hypothesis */
#define EPI__SPRT_DELTA0 0.05

/* The caller's method on the inliers of the best hypothesis, started from
 * it, while that lowers the score and changes the inlier set. Failures of
 * the fit (a degenerate subset) end it; only running out of memory is
 * passed on. Local optimisation is LO-RANSAC's, whose score is MSAC's:
 * the score of each step's fit also gives that fit's inliers (s->m1) for
 * the next step. */
static epi_status epi__rs_local_opt(epi__rs *s, epi__rs_model *c)
{
    size_t m = epi__rs_inliers(s, c->G, s->t2, s->m1);
    int step;
    for (step = 0; step < EPI__LO_MAX_STEPS; step++) {
        double Gn[9], sc;
        size_t count;
        epi_status st;
        if (m < EPI__RS_MIN_FIT || (step > 0 && memcmp(s->m1, s->m2, s->n) == 0))
            break; /* the fit would repeat the last one */
        memcpy(s->m2, s->m1, s->n);
        st = epi__rs_fit_mask(s, s->m1, m, c->G, Gn, NULL, NULL);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            break;
        }
        sc = epi__rs_msac_inliers(s, Gn, c->score, s->m1, &count);
        if (!(sc < c->score))
            break;
        memcpy(c->G, Gn, sizeof Gn);
        c->score = sc;
        c->count = m = count;
    }
    return EPI_OK;
}

/* Local optimisation costs a few fits: not for weak candidates, with
 * little more support than a wrong hypothesis gets by chance (the
 * sequential test's delta) or less than half the best's: the next samples
 * will beat them anyway. Nor once the search ends within
 * EPI__LO_PAYOFF samples for the best's inliers: it would cost more than
 * the samples it could save, and the refit (refit.c) widens and refits
 * whatever the best is.
 * From the first sample on: the plane-and-parallax candidates of scenes
 * dominated by one plane need a refined best to compete with
 * (bench/robust section 3). */
static int epi__rs_lo_worth(const epi__rs *s, const epi__rs_model *c)
{
    return s->o->kind == EPI_FMAT_ROBUST_LO_RANSAC &&
           (double)c->count >= EPI__LO_MIN_CHANCE * s->sprt_delta * (double)s->n &&
           (!s->have || ((double)c->count >= EPI__LO_MIN_BEST * (double)s->count &&
                         s->needed - (double)s->trials > EPI__LO_PAYOFF));
}

/* A sample whose hypothesis beats every earlier sample: guard it, refine
 * it, and keep it if it then beats the best refined hypothesis. Samples
 * compete with samples (the raw score), not with refined hypotheses: a
 * sample of the right basin would otherwise lose to a refined hypothesis of
 * a wrong one and never be refined. */
static epi_status epi__rs_candidate(epi__rs *s, const double G[9], double score, size_t count, const size_t smp[7])
{
    epi__rs_model c, pp;
    double H[9];
    size_t plane[3];
    int refined = 0;
    memcpy(c.G, G, sizeof c.G);
    c.score = score;
    c.count = count;
    s->raw = score;
    if (epi__rs_lo_worth(s, &c)) {
        EPI_TRY(epi__rs_local_opt(s, &c));
        refined = 1;
    }
    if (s->o->degeneracy_check && epi__rs_h_degenerate(s, G, smp, H, plane)) {
        /* the plane-and-parallax F, refined in turn. H comes from the
         * refined F when there is one (the sample's is rough), and the raw
         * plane-and-parallax F may score worse than the degenerate one:
         * only its refinement finds the right basin */
        double Hr[9];
        s->degenerate++;
        if (refined && epi__rs_compatible_h(s, c.G, plane, Hr) == 0)
            memcpy(H, Hr, sizeof H);
        pp.score = HUGE_VAL;
        pp.count = 0;
        epi__rs_plane_parallax(s, H, &pp);
        if (pp.score < HUGE_VAL) {
            if (epi__rs_lo_worth(s, &pp))
                EPI_TRY(epi__rs_local_opt(s, &pp));
            if (pp.score < c.score)
                c = pp;
        }
    }
    if (c.score < s->score) {
        memcpy(s->G, c.G, sizeof c.G);
        s->score = c.score;
        s->count = c.count;
        s->have = 1;
    }
    return EPI_OK;
}

/* one sample of seven distinct points: their indices and normalised coordinates */
static void epi__rs_draw(epi__rs *s, size_t smp[EPI__RS_SAMPLE], double q1[2 * EPI__RS_SAMPLE],
                         double q2[2 * EPI__RS_SAMPLE])
{
    int k;
    epi__rng_distinct(s->rng, s->n, EPI__RS_SAMPLE, smp);
    for (k = 0; k < EPI__RS_SAMPLE; k++) {
        q1[2 * k] = s->q[4 * smp[k]];
        q1[2 * k + 1] = s->q[4 * smp[k] + 1];
        q2[2 * k] = s->q[4 * smp[k] + 2];
        q2[2 * k + 1] = s->q[4 * smp[k] + 3];
    }
}

epi_status epi__rs_search(epi__rs *s)
{
    const epi__robust_opts *o = s->o;
    long t;
    s->have = 0;
    s->score = HUGE_VAL;
    s->raw = HUGE_VAL;
    s->sprt_delta = EPI__SPRT_DELTA0;
    s->sprt_rejected = 0.0;
    s->needed = (double)o->max_trials;
    for (t = 0; t < o->max_trials && (double)t < s->needed; t++) {
        size_t smp[EPI__RS_SAMPLE];
        double q1[2 * EPI__RS_SAMPLE], q2[2 * EPI__RS_SAMPLE], G[9 * EPI__RS_MAX_ROOTS];
        int j, m;
        epi__rs_draw(s, smp, q1, q2);
        s->trials++;
        m = epi__seven_point_solve(q1, q2, G);
        for (j = 0; j < m; j++) {
            double sc;
            size_t count;
            if (!epi__rs_oriented(s, G + 9 * j, smp, EPI__RS_SAMPLE))
                continue;
            sc = epi__rs_screen(s, G + 9 * j, s->raw, &count);
            if (sc < s->raw) {
                EPI_TRY(epi__rs_candidate(s, G + 9 * j, sc, count, smp));
                if (o->adaptive && s->have)
                    s->needed = epi__trials_needed(o->confidence, epi__rs_stop_fraction(s), EPI__RS_SAMPLE);
            }
        }
    }
    EPI_FAIL_IF(!s->have, s->msg, EPI_E_DEGENERATE,
                "robust estimation: none of %ld samples of 7 correspondences determined F "
                "(coincident or collinear points)", s->trials);
    return EPI_OK;
}
