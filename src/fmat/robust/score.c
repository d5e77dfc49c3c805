/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Scoring of hypotheses: the oriented epipolar constraint on a sample,
 * Wald's sequential test, the scores of RANSAC, MSAC and LMedS, inlier
 * sets, and the stopping rule. Also the conversions between the caller's
 * F and the normalised G, and the subsets handed to the fit function.
 */
#include "robust.h"

/* The side test ignores points whose two lines are not clearly parallel:
 * v^2 <= |a|^2 |l|^2 cos^2(60 deg), i.e. EPI__SIDE_COS2_INV v^2 <= ... */
#define EPI__SIDE_COS2_INV 4.0

/* Sequential test: the inlier fraction of a right hypothesis before any is
 * known, the initial fraction delta of points consistent with a wrong one,
 * and delta's lower bound. */
#define EPI__SPRT_EPS0 0.1
#define EPI__SPRT_DELTA_MIN 1e-3

/* LMedS scale (Rousseeuw & Leroy): s = 1.4826 (1 + 5 / (n - 7)) sqrt(median),
 * inliers within 2.5 s; the squared scale has a rounding floor since on
 * exact data the median is at the 1e-30 level. */
#define EPI__LMEDS_CONSISTENCY 1.4826
#define EPI__LMEDS_SMALL_N 5.0
#define EPI__LMEDS_CUT 2.5
#define EPI__LMEDS_FLOOR2 1e-24

/* Oriented epipolar constraint (Chum, Werner & Matas 2004): a scene point
 * in front of both cameras gives e' x x' = c G x with c > 0, the same sign
 * for every such point (homogeneous points with last coordinate 1, e' the
 * left epipole, G^T e' = 0; the signs of G and e' are free, their product
 * is not). A sample whose seven points get both signs from their own G
 * would have a point behind a camera: it holds a mismatch or G is wrong,
 * and is dropped before it is scored (at 70% mismatches most samples
 * are). Only samples are tested: with the right F, a mismatch near its
 * epipolar line is on the inliers' side of e' whenever e' lies outside the
 * image (e' x x' and G x then differ only near e'), so the inlier test
 * stays the distance alone. The side of a point whose two lines are not
 * clearly parallel (beyond 60 degrees: only near an epipole, where it is
 * ill-conditioned) does not count. */

/* +1, -1: the side of point q for G with left epipole e; 0: not clear */
static int epi__rs_side(const double G[9], const double e[3], const double *q)
{
    const double l0 = G[0] * q[0] + G[1] * q[1] + G[2];
    const double l1 = G[3] * q[0] + G[4] * q[1] + G[5];
    const double l2 = G[6] * q[0] + G[7] * q[1] + G[8];
    const double a0 = e[1] - e[2] * q[3];
    const double a1 = e[2] * q[2] - e[0];
    const double a2 = e[0] * q[3] - e[1] * q[2];
    const double v = a0 * l0 + a1 * l1 + a2 * l2;
    if (EPI__SIDE_COS2_INV * v * v <= (a0 * a0 + a1 * a1 + a2 * a2) * (l0 * l0 + l1 * l1 + l2 * l2))
        return 0;
    return v > 0.0 ? 1 : -1;
}

int epi__rs_oriented(const epi__rs *s, const double G[9], const size_t *idx, int k)
{
    double e[3];
    int j, front = 0, back = 0;
    if (epi__rs_epipole2(G, e) < 0)
        return 1; /* no epipole (rank < 2): nothing to test */
    for (j = 0; j < k; j++) { /* until both sides are seen (most samples at 70% mismatches) */
        int side = epi__rs_side(G, e, s->q + 4 * idx[j]);
        front |= side > 0;
        back |= side < 0;
        if (front && back)
            return 0;
    }
    return 1;
}

/* LMedS's order statistic: the h-th smallest d^2 with h = floor((n + 8) / 2),
 * Rousseeuw's choice for p = 7 parameters (about the median for large n; for
 * n <= 14 the median would be one of the 7 zeros of the sample itself) */
static size_t epi__median_index(size_t n)
{
    size_t k = (n + EPI__RS_SAMPLE + 1) / 2 - 1;
    return k < n ? k : n - 1;
}

/* Sequential probability ratio test (Matas & Chum 2005, Wald's test): the
 * points, in random order, are consistent (d <= t) with probability eps for
 * a right hypothesis and delta for a wrong one; after each point the ratio
 * lambda is multiplied by delta / eps or (1 - delta) / (1 - eps). A wrong
 * hypothesis is dropped after a few dozen points instead of hundreds; the
 * stopping rule accounts for the right ones dropped. */
int epi__rs_sprt(epi__rs *s, const double G[9], double bound, double *score_out, size_t *count_out)
{
    const size_t n = s->n;
    const double eps = s->have ? (double)s->count / (double)n : EPI__SPRT_EPS0;
    const double delta = s->sprt_delta;
    const int ransac = s->o->kind == EPI_FMAT_ROBUST_RANSAC;
    double lambda = 1.0, sum = 0.0, up, down;
    size_t i, consistent = 0;
    if (!(eps > delta) || eps >= 1.0) { /* the test cannot tell: score exactly */
        *score_out = HUGE_VAL;
        return -1;
    }
    up = (1.0 - delta) / (1.0 - eps);
    down = delta / eps;
    for (i = 0; i < n; i++) {
        double d2 = epi__rs_d2(G, s->q + 4 * i);
        if (d2 <= s->t2) {
            consistent++;
            lambda *= down;
            sum += ransac ? 0.0 : d2;
        } else {
            lambda *= up;
            sum += ransac ? 1.0 : s->t2;
            if (lambda > EPI__SPRT_A) {
                /* a wrong hypothesis: update delta, the running mean of their consistent fraction */
                double f = (double)consistent / (double)(i + 1);
                s->sprt_rejected += 1.0;
                s->sprt_delta += (f - s->sprt_delta) / s->sprt_rejected;
                if (s->sprt_delta < EPI__SPRT_DELTA_MIN)
                    s->sprt_delta = EPI__SPRT_DELTA_MIN;
                return 0;
            }
        }
        if (sum >= bound)
            return 0;
    }
    *score_out = sum;
    *count_out = consistent;
    return 1;
}

double epi__rs_screen(epi__rs *s, const double G[9], double bound, size_t *count_out)
{
    /* LMedS's median has no per-point consistency to test sequentially */
    double sc;
    int pass = s->o->kind == EPI_FMAT_ROBUST_LMEDS ? -1 : epi__rs_sprt(s, G, bound, &sc, count_out);
    if (pass == 0)
        return HUGE_VAL;
    if (pass < 0)
        sc = epi__rs_score(s, G, bound, count_out);
    return sc;
}

double epi__rs_msac_inliers(const epi__rs *s, const double G[9], double bound, unsigned char *mask, size_t *count_out)
{
    /* sum of min(d^2, t^2); a completed pass also gives the inliers within
     * t, as a count and, when mask is not NULL, as a mask */
    const double *q = s->q;
    double sum = 0.0;
    size_t i, c = 0;
    for (i = 0; i < s->n; i++) {
        const double d2 = epi__rs_d2(G, q + 4 * i);
        const int in = d2 <= s->t2;
        sum += d2 < s->t2 ? d2 : s->t2;
        c += (size_t)in;
        if (mask != NULL)
            mask[i] = (unsigned char)in;
        if (sum >= bound)
            return HUGE_VAL;
    }
    if (count_out != NULL)
        *count_out = c;
    return sum;
}

double epi__rs_score(epi__rs *s, const double G[9], double bound, size_t *count_out)
{
    const size_t n = s->n;
    const double *q = s->q;
    size_t i;
    switch (s->o->kind) {
    case EPI_FMAT_ROBUST_RANSAC: {
        double out = 0.0;
        size_t c = 0;
        for (i = 0; i < n; i++) {
            const double d2 = epi__rs_d2(G, q + 4 * i);
            c += d2 <= s->t2;
            if (d2 > s->t2) {
                out += 1.0;
                if (out >= bound)
                    return HUGE_VAL;
            }
        }
        if (count_out != NULL)
            *count_out = c;
        return out;
    }
    case EPI_FMAT_ROBUST_LMEDS: {
        /* median < bound needs more than n - 1 - k points below the bound */
        const size_t k = epi__median_index(n), allowed = n - 1 - k;
        size_t above = 0;
        for (i = 0; i < n; i++) {
            double d2 = epi__rs_d2(G, q + 4 * i);
            s->sel[i] = d2;
            if (!(d2 < bound) && ++above > allowed)
                return HUGE_VAL;
        }
        {
            /* the k-th smallest (select permutes sel), then the count
             * within the threshold of that median */
            const double med = epi__select(s->sel, n, k), t2 = epi__lmeds_t2(n, med);
            if (count_out != NULL) {
                size_t c = 0;
                for (i = 0; i < n; i++)
                    c += s->sel[i] <= t2;
                *count_out = c;
            }
            return med;
        }
    }
    default: /* MSAC, LO-RANSAC */
        return epi__rs_msac_inliers(s, G, bound, NULL, count_out);
    }
}

size_t epi__rs_inliers(const epi__rs *s, const double G[9], double t2, unsigned char *mask)
{
    size_t i, c = 0;
    for (i = 0; i < s->n; i++) {
        int in = epi__rs_d2(G, s->q + 4 * i) <= t2;
        c += (size_t)in;
        if (mask != NULL)
            mask[i] = (unsigned char)in;
    }
    return c;
}

double epi__lmeds_t2(size_t n, double median)
{
    double s2 = epi__sq(EPI__LMEDS_CONSISTENCY * (1.0 + EPI__LMEDS_SMALL_N / (double)(n - EPI__RS_SAMPLE))) * median;
    return (EPI__LMEDS_CUT * EPI__LMEDS_CUT) * (s2 > EPI__LMEDS_FLOOR2 ? s2 : EPI__LMEDS_FLOOR2);
}

/* The inlier fraction w of the stopping rule. A right sample passes the
 * sequential test with probability 1 - 1 / A. LMedS counts its inliers for
 * the stop within the threshold t: its own 2.5 s grows with a wrong
 * hypothesis' median and would stop the search at once. */
double epi__rs_stop_fraction(const epi__rs *s)
{
    double w = (double)(s->o->kind == EPI_FMAT_ROBUST_LMEDS ? epi__rs_inliers(s, s->G, s->t2, NULL) : s->count) /
               (double)s->n;
    if (s->o->kind != EPI_FMAT_ROBUST_LMEDS)
        w *= pow(1.0 - 1.0 / EPI__SPRT_A, 1.0 / (double)EPI__RS_SAMPLE);
    return w;
}

/* Easy problems (few mismatches) stop after a dozen samples anyway and
 * their inliers are clear: the inner resampling and the single deletions
 * would only cost fits there. */
int epi__rs_hard(const epi__rs *s, size_t count)
{
    return epi__trials_needed(s->o->confidence, (double)count / (double)s->n, EPI__RS_SAMPLE) > EPI__EASY_TRIALS;
}

void epi__rs_F_from_G(const epi__rs *s, const double G[9], double F[9])
{
    double u[9];
    epi__mat3_transpose(G, u);
    epi__frame_u_to_F(s->fr, u, F);
}

void epi__rs_G_from_F(const epi__rs *s, const double F[9], double G[9])
{
    double u[9];
    epi__frame_F_to_u(s->fr, F, u);
    epi__mat3_transpose(u, G);
}

size_t epi__rs_compact(epi__rs *s, const unsigned char *mask)
{
    size_t i, m = 0;
    /* in the caller's order: the final fit is then exactly what
     * epi_fmat_estimate computes on the inliers alone */
    for (i = 0; i < s->n; i++)
        s->m4[s->perm[i]] = mask[i];
    /* every point is written at m, which advances only past those of the
     * mask (m <= i: in bounds; no branch on the mask) */
    for (i = 0; i < s->n; i++) {
        s->xs1[2 * m] = s->x1[2 * i];
        s->xs1[2 * m + 1] = s->x1[2 * i + 1];
        s->xs2[2 * m] = s->x2[2 * i];
        s->xs2[2 * m + 1] = s->x2[2 * i + 1];
        m += s->m4[i] != 0;
    }
    return m;
}

epi_status epi__rs_fit_mask(epi__rs *s, const unsigned char *mask, size_t m, const double *G_start,
                            double G_out[9], double *F_out, epi__fit_moments *moments)
{
    double F0[9], F[9];
    epi_status st;
    epi__rs_compact(s, mask);
    if (G_start != NULL)
        epi__rs_F_from_G(s, G_start, F0);
    st = s->fit(s->ctx, G_start != NULL ? F0 : NULL, s->xs1, s->xs2, m, F_out != NULL ? F_out : F,
                G_start != NULL ? NULL : moments);
    if (st < 0)
        return st;
    epi__rs_G_from_F(s, F_out != NULL ? F_out : F, G_out);
    return st;
}
