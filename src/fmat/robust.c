/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Robust estimation: which correspondences are mismatches (outliers)?
 *
 * The papers assume inliers and point to RANSAC and LMedS for the rest
 * (000 section 1, 001 section 4.6). This file is the hypothesise-and-verify
 * loop around the optimal methods: 7-point samples (seven_point.c) drawn by
 * the handle's generator, each hypothesis scored on all points by its
 * Sampson distance d_i (the square root of 000 eq. 80), then the inliers
 * of the best handed to the configured method (the caller's fit function)
 * for the final F, and the inliers recomputed for it. docs/robust.md has
 * the user's view and the measurements. Scores, lower is better:
 *   RANSAC     the number of outliers, d_i > t;
 *   MSAC       sum min(d_i^2, t^2) (truncated quadratic: inliers count by
 *              how well they fit);
 *   LMedS      the median of d_i^2 (the h-th smallest, h = floor((n + 8) / 2)
 *              for 7 parameters); the inliers are then d_i <= 2.5 s with
 *              s = 1.4826 (1 + 5 / (n - 7)) sqrt(median) (Rousseeuw & Leroy);
 *   LO-RANSAC  MSAC, and promising new best samples are refined by the fit
 *              function on their inliers (Chum, Matas & Kittler 2003).
 *
 * Search. The points are visited in a random order; a hypothesis whose
 * own sample violates the oriented epipolar constraint is dropped unscored,
 * the others by Wald's sequential test (Matas & Chum 2005) after a few
 * dozen points when they are clearly wrong, and scoring stops as soon as a
 * hypothesis can no longer beat the best. A sample that beats every earlier
 * sample is a candidate: it is checked for a dominant plane, refined
 * (LO-RANSAC) and kept if it then beats the best refined one. The search
 * stops when k = log(1 - confidence) / log(1 - w^7) samples have been
 * drawn for the best's inlier fraction w (w reduced for the sequential
 * test's misses).
 *
 * Degeneracy guard (DEGENSAC, Chum, Werner & Matas 2005): when five or more
 * of the seven sample points lie on one plane, the sample's F is consistent
 * with that plane and any two further points, and is wrong. Each candidate
 * is tested: from F and three sample points the homography of their plane
 * compatible with F is H = [e']x F - e' (M^-1 b)^T (M the three points of
 * image 1, b_i = (x'_i x A x_i).(x'_i x e') / |x'_i x e'|^2, A = [e']x F);
 * five triplets of the sample are enough, since every 5-subset of 7
 * contains one. If H explains >= 5 of the 7 points, F is searched again as
 * [e']x H with e' from two points off the plane (plane and parallax), and
 * the better of the two goes on. Scenes dominated by one plane are then
 * flagged on the final inliers by the homography test of homography.c (the
 * caller's EPI_W_HOMOGRAPHY).
 *
 * Final refit (epi__rs_refit): widening, and for hard problems an inner
 * resampling, against bent basins, plain refits until the set within t is
 * stable, then deletion tests against mismatches that the fit absorbs
 * (deleted residuals, group deletion, bounded influence), then the final
 * fit, which is exactly the configured method on the inliers.
 *
 * Everything is computed in the caller's normalised frame (centred, divided
 * by f0), where G is the transpose of the papers' F: q2^T G q1 = 0. Nothing
 * here allocates except one scratch block per estimate.
 */
#include <stdint.h>

#include "methods.h"

#define EPI__LO_MAX_STEPS 2      /* fits per local optimisation */
#define EPI__REFIT_MAX 6         /* refits while the inlier set changes */
#define EPI__PP_MAX_TRIALS 1000  /* plane-and-parallax samples per degenerate hypothesis */
#define EPI__EASY_TRIALS 30.0    /* see epi__rs_hard */
#define EPI__DELETION_MIN 20     /* fewest inliers for the deletion tests of epi__rs_refit */
#define EPI__LOW_LEVERAGE 3.0    /* h <= 3 x the mean leverage 7 / m: judged as a member of the fit */
#define EPI__LOW_LEVERAGE_MAX 0.5 /* ... but at most this (fits of 20-40 points) */
#define EPI__SINGLE_MAX 8        /* points of high leverage also deleted alone (epi__rs_refit) */
#define EPI__SINGLE_HMAX 0.7     /* ... those above 5 (7 / m), but at most this */
#define EPI__SINGLE_STEPS 3      /* trial fits of each such deletion */
#define EPI__INNER_SAMPLES 20    /* subsets of the inner resampling (epi__rs_inner) */
#define EPI__INNER_SIZE 14       /* points per subset: twice the minimal sample */
#define EPI__INNER_MAX 150       /* more inliers than this: no inner resampling */

/* ---------------------------------------------------------------- generator */

/* splitmix64 (Steele, Lea & Flood 2014): a 64-bit state, one multiply-xorshift
 * output function; its state lives in the handle, seeded per estimate */
static uint64_t epi__rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void epi__robust_seed(uint64_t *state, uint64_t seed)
{
    *state = seed;
    (void)epi__rng_next(state); /* decorrelate neighbouring seeds */
}

/* uniform in [0, n), n >= 1, without modulo bias */
static size_t epi__rng_below(uint64_t *s, size_t n)
{
    const uint64_t m = (uint64_t)n, lim = UINT64_MAX - UINT64_MAX % m;
    uint64_t r;
    do
        r = epi__rng_next(s);
    while (r >= lim);
    return (size_t)(r % m);
}

/* ---------------------------------------------------------------- state */

typedef struct epi__rs {
    const epi__robust_opts *o;
    size_t n;
    const double *x1, *x2; /* the caller's pixels */
    const epi__frame *fr;
    epi__robust_fit_fn fit;
    void *ctx;
    epi__msg *msg;
    uint64_t *rng;
    /* scratch, sized by n */
    double *q;             /* 4n: normalised x1, y1, x2, y2 of each point */
    double *sel;           /* n: squared distances for the median (LMedS), leverages (refit) */
    double *xs1, *xs2;     /* 2n each: a subset, in pixels, for the fit function */
    size_t *off;           /* n: points off a homography */
    size_t *perm;          /* n: q[k] is the point perm[k] (a random order, for the sequential test) */
    unsigned char *m1, *m2, *m3, *m4; /* n each: inlier sets (m4 in the caller's order) */
    /* squared thresholds in the normalised frame */
    double t2;             /* inliers: d^2 <= t2 */
    double tH2;            /* homography transfer, 2 t2 (a 2-D residual of two noisy points) */
    /* the best hypothesis (after refinement), and the best raw sample score */
    int have;
    double G[9], score;
    size_t count;          /* its inliers */
    double raw;
    long trials, degenerate;
    /* sequential probability ratio test of the raw hypotheses */
    double sprt_delta;     /* estimated fraction of points consistent with a wrong hypothesis */
    double sprt_rejected;  /* number of rejections that estimate is averaged over */
} epi__rs;

/* a hypothesis being refined */
typedef struct epi__rs_model {
    double G[9], score;
    size_t count;
} epi__rs_model;

static double epi__sq(double v) { return v * v; }

/* squared Sampson distance of point q = (x1, y1, x2, y2) for G, normalised units */
static inline double epi__rs_d2(const double G[9], const double *q)
{
    const double l0 = G[0] * q[0] + G[1] * q[1] + G[2];
    const double l1 = G[3] * q[0] + G[4] * q[1] + G[5];
    const double l2 = G[6] * q[0] + G[7] * q[1] + G[8];
    const double k0 = G[0] * q[2] + G[3] * q[3] + G[6];
    const double k1 = G[1] * q[2] + G[4] * q[3] + G[7];
    const double e = q[2] * l0 + q[3] * l1 + l2;
    const double den = l0 * l0 + l1 * l1 + k0 * k0 + k1 * k1;
    if (den > 0.0)
        return e * e / den;
    return e == 0.0 ? 0.0 : HUGE_VAL;
}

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
    if (4.0 * v * v <= (a0 * a0 + a1 * a1 + a2 * a2) * (l0 * l0 + l1 * l1 + l2 * l2))
        return 0;
    return v > 0.0 ? 1 : -1;
}

static int epi__rs_epipole2(const double G[9], double e[3]);

/* 0 if the points idx[0..k) (on their epipolar lines of G) are clearly on
 * both sides, else 1 (also for G without an epipole: rank < 2) */
static int epi__rs_oriented(const epi__rs *s, const double G[9], const size_t *idx, int k)
{
    double e[3];
    int j, front = 0, back = 0;
    if (epi__rs_epipole2(G, e) < 0)
        return 1;
    for (j = 0; j < k; j++) {
        int side = epi__rs_side(G, e, s->q + 4 * idx[j]);
        front += side > 0;
        back += side < 0;
    }
    return !(front > 0 && back > 0);
}

/* k-th smallest of v[0..n) (v is reordered): Hoare's selection */
static double epi__select(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot)
                i++;
            while (v[j] > pivot)
                j--;
            if (i <= j) {
                double t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    return v[k];
}

/* LMedS's order statistic: the h-th smallest d^2 with h = floor((n + 8) / 2),
 * Rousseeuw's choice for p = 7 parameters (about the median for large n; for
 * n <= 14 the median would be one of the 7 zeros of the sample itself) */
static size_t epi__median_index(size_t n)
{
    size_t k = (n + 8) / 2 - 1;
    return k < n ? k : n - 1;
}

/* The threshold A of the sequential test: a hypothesis is dropped once the
 * likelihood ratio of "wrong" over "right" exceeds it, so a right one is
 * dropped with probability about 1 / A. */
#define EPI__SPRT_A 1000.0

/* Sequential probability ratio test (Matas & Chum 2005, Wald's test): the
 * points, in random order, are consistent (d <= t) with probability eps for
 * a right hypothesis and delta for a wrong one; after each point the ratio
 * lambda is multiplied by delta / eps or (1 - delta) / (1 - eps). A wrong
 * hypothesis is dropped after a few dozen points instead of hundreds; the
 * stopping rule accounts for the right ones dropped. @return 1 if G passes
 * (*score_out is then its exact score), 0 if it is dropped or cannot beat
 * @p bound, -1 if the test cannot tell (eps <= delta: score it exactly). */
static int epi__rs_sprt(epi__rs *s, const double G[9], double bound, double *score_out)
{
    const size_t n = s->n;
    const double eps = s->have ? (double)s->count / (double)n : 0.1;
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
                if (s->sprt_delta < 1e-3)
                    s->sprt_delta = 1e-3;
                return 0;
            }
        }
        if (sum >= bound)
            return 0;
    }
    *score_out = sum;
    return 1;
}

/* Score of G over all points, lower is better; HUGE_VAL as soon as it cannot
 * be below @p bound. */
static double epi__rs_score(epi__rs *s, const double G[9], double bound)
{
    const size_t n = s->n;
    const double *q = s->q;
    size_t i;
    switch (s->o->kind) {
    case EPI_FMAT_ROBUST_RANSAC: {
        double out = 0.0;
        for (i = 0; i < n; i++)
            if (epi__rs_d2(G, q + 4 * i) > s->t2) {
                out += 1.0;
                if (out >= bound)
                    return HUGE_VAL;
            }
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
        return epi__select(s->sel, n, k);
    }
    default: { /* MSAC, LO-RANSAC */
        double sum = 0.0;
        for (i = 0; i < n; i++) {
            double d2 = epi__rs_d2(G, q + 4 * i);
            sum += d2 < s->t2 ? d2 : s->t2;
            if (sum >= bound)
                return HUGE_VAL;
        }
        return sum;
    }
    }
}

/* inlier set of G under t2 into mask (may be NULL); @return the count */
static size_t epi__rs_inliers(const epi__rs *s, const double G[9], double t2, unsigned char *mask)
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

/* LMedS inlier threshold (squared, normalised) from the median of d^2 */
static double epi__lmeds_t2(size_t n, double median)
{
    double s2 = epi__sq(1.4826 * (1.0 + 5.0 / (double)(n - 7))) * median;
    /* rounding floor: on exact data the median is at the 1e-30 level */
    const double floor2 = 1e-24;
    return 6.25 * (s2 > floor2 ? s2 : floor2); /* (2.5 s)^2 */
}

static size_t epi__rs_count(const epi__rs *s, const epi__rs_model *c)
{
    double t2 = s->t2;
    if (s->o->kind == EPI_FMAT_ROBUST_LMEDS)
        t2 = epi__lmeds_t2(s->n, c->score);
    return epi__rs_inliers(s, c->G, t2, NULL);
}

/* samples needed for the confidence at inlier fraction w and sample size m */
static double epi__trials_needed(double confidence, double w, int m)
{
    double p;
    if (w >= 1.0 || confidence <= 0.0)
        return 0.0;
    if (confidence >= 1.0 || w <= 0.0)
        return HUGE_VAL;
    p = pow(w, m);
    if (!(p > 0.0))
        return HUGE_VAL;
    return ceil(log1p(-confidence) / log1p(-p));
}

/* A hard problem: a hypothesis with @p count inliers still needs more than
 * EPI__EASY_TRIALS samples. Easy ones (few mismatches) stop after a dozen
 * samples anyway and their inliers are clear: the inner resampling and
 * the single deletions would only cost fits there. */
static int epi__rs_hard(const epi__rs *s, size_t count)
{
    return epi__trials_needed(s->o->confidence, (double)count / (double)s->n, 7) > EPI__EASY_TRIALS;
}


/* user F from G (normalised frame) */
static void epi__rs_F_from_G(const epi__rs *s, const double G[9], double F[9])
{
    double u[9];
    epi__mat3_transpose(G, u);
    epi__frame_u_to_F(s->fr, u, F);
}

/* G (normalised frame) from a user F */
static void epi__rs_G_from_F(const epi__rs *s, const double F[9], double G[9])
{
    double u[9];
    epi__frame_F_to_u(s->fr, F, u);
    epi__mat3_transpose(u, G);
}

/* the points of mask, in pixels, into xs1, xs2; @return their number */
static size_t epi__rs_compact(epi__rs *s, const unsigned char *mask)
{
    size_t i, m = 0;
    /* in the caller's order: the final fit is then exactly what
     * epi_fmat_estimate computes on the inliers alone */
    for (i = 0; i < s->n; i++)
        s->m4[s->perm[i]] = mask[i];
    for (i = 0; i < s->n; i++)
        if (s->m4[i]) {
            s->xs1[2 * m] = s->x1[2 * i];
            s->xs1[2 * m + 1] = s->x1[2 * i + 1];
            s->xs2[2 * m] = s->x2[2 * i];
            s->xs2[2 * m + 1] = s->x2[2 * i + 1];
            m++;
        }
    return m;
}

/* ---------------------------------------------------------------- degeneracy */

/* left epipole e2 (G^T e2 = 0): the largest cross product of two columns */
static int epi__rs_epipole2(const double G[9], double e[3])
{
    double c[3][3], x[3][3], best = 0.0;
    int a, k, ib = -1;
    for (a = 0; a < 3; a++)
        for (k = 0; k < 3; k++)
            c[a][k] = G[3 * k + a];
    epi__cross3(c[0], c[1], x[0]);
    epi__cross3(c[0], c[2], x[1]);
    epi__cross3(c[1], c[2], x[2]);
    for (a = 0; a < 3; a++) {
        double v = epi__dot3(x[a], x[a]);
        if (v > best) {
            best = v;
            ib = a;
        }
    }
    if (ib < 0)
        return -1;
    memcpy(e, x[ib], sizeof x[ib]);
    return 0;
}

static void epi__skew(const double e[3], double S[9])
{
    S[0] = 0.0;   S[1] = -e[2]; S[2] = e[1];
    S[3] = e[2];  S[4] = 0.0;   S[5] = -e[0];
    S[6] = -e[1]; S[7] = e[0];  S[8] = 0.0;
}

/* squared transfer distance |x2 - H x1| in image 2 (normalised units) */
static double epi__rs_transfer2(const double H[9], const double *q)
{
    double p0 = H[0] * q[0] + H[1] * q[1] + H[2];
    double p1 = H[3] * q[0] + H[4] * q[1] + H[5];
    double p2 = H[6] * q[0] + H[7] * q[1] + H[8];
    if (!(fabs(p2) > 1e-12 * (fabs(p0) + fabs(p1))))
        return HUGE_VAL;
    return epi__sq(p0 / p2 - q[2]) + epi__sq(p1 / p2 - q[3]);
}

/* The homography of the plane through the points idx[0..2] compatible
 * with G (Hartley & Zisserman, result 13.6): H = A - e' v^T with A = [e']x G
 * and M v = b, M the three points of image 1, b_k = (x'_k x A x_k).(x'_k x
 * e') / |x'_k x e'|^2. @return 0, or -1 for a collinear triplet. */
static int epi__rs_compatible_h(const epi__rs *s, const double G[9], const size_t idx[3], double H[9])
{
    double e[3], S[9], A[9], M[9], b[3], v[3], det;
    int k, j;
    if (epi__rs_epipole2(G, e) < 0)
        return -1;
    epi__skew(e, S);
    epi__mat3_mul(S, G, A);
    for (k = 0; k < 3; k++) {
        const double *q = s->q + 4 * idx[k];
        double p1[3] = { q[0], q[1], 1.0 }, p2[3] = { q[2], q[3], 1.0 }, Ap[3], c1[3], c2[3], w;
        epi__matvec(3, A, p1, Ap);
        epi__cross3(p2, Ap, c1);
        epi__cross3(p2, e, c2);
        w = epi__dot3(c2, c2);
        if (!(w > 0.0))
            return -1;
        b[k] = epi__dot3(c1, c2) / w;
        memcpy(M + 3 * k, p1, sizeof p1);
    }
    det = epi__det3(M);
    if (!(fabs(det) > 1e-12)) /* collinear triplet: no plane */
        return -1;
    for (j = 0; j < 3; j++) { /* v = M^-1 b by Cramer's rule */
        double Mj[9];
        memcpy(Mj, M, sizeof Mj);
        for (k = 0; k < 3; k++)
            Mj[3 * k + j] = b[k];
        v[j] = epi__det3(Mj) / det;
    }
    for (k = 0; k < 3; k++)
        for (j = 0; j < 3; j++)
            H[3 * k + j] = A[3 * k + j] - e[k] * v[j];
    return 0;
}

/* Is the sample H-degenerate for G? Then H_out is the plane's homography
 * and plane_out the three sample points it was built from. */
static int epi__rs_h_degenerate(const epi__rs *s, const double G[9], const size_t smp[7], double H_out[9],
                                size_t plane_out[3])
{
    /* every 5-subset of {0..6} contains one of these triplets */
    static const int trip[5][3] = { { 0, 1, 2 }, { 3, 4, 5 }, { 0, 1, 6 }, { 3, 4, 6 }, { 2, 5, 6 } };
    int t, k;
    for (t = 0; t < 5; t++) {
        size_t idx[3];
        double H[9];
        int agree = 0;
        for (k = 0; k < 3; k++)
            idx[k] = smp[trip[t][k]];
        if (epi__rs_compatible_h(s, G, idx, H) < 0)
            continue;
        for (k = 0; k < 7; k++)
            agree += epi__rs_transfer2(H, s->q + 4 * smp[k]) <= s->tH2;
        if (agree >= 5) {
            memcpy(H_out, H, sizeof H);
            memcpy(plane_out, idx, sizeof idx);
            return 1;
        }
    }
    return 0;
}

/* Plane and parallax: F = [e']x H with e' the meet of the lines through
 * H x_a and x'_a for two points a, b off the plane; the best such F goes
 * to c (c->score = HUGE_VAL on entry: it is kept however it compares with
 * the degenerate sample, which it is refined and compared with after). */
static void epi__rs_plane_parallax(epi__rs *s, const double H[9], epi__rs_model *c)
{
    size_t i, noff = 0;
    double needed;
    long t, cap;
    for (i = 0; i < s->n; i++)
        if (epi__rs_transfer2(H, s->q + 4 * i) > s->tH2)
            s->off[noff++] = i;
    if (noff < 2)
        return;
    cap = s->o->max_trials < EPI__PP_MAX_TRIALS ? s->o->max_trials : EPI__PP_MAX_TRIALS;
    needed = (double)cap;
    for (t = 0; t < cap && (double)t < needed; t++) {
        size_t a = s->off[epi__rng_below(s->rng, noff)], b = s->off[epi__rng_below(s->rng, noff)];
        double la[3], lb[3], e[3], S[9], Gp[9], sc;
        int k, pass;
        if (a == b)
            continue;
        for (k = 0; k < 2; k++) {
            const double *q = s->q + 4 * (k == 0 ? a : b);
            double p1[3] = { q[0], q[1], 1.0 }, p2[3] = { q[2], q[3], 1.0 }, Hp[3];
            epi__matvec(3, H, p1, Hp);
            epi__cross3(Hp, p2, k == 0 ? la : lb);
        }
        epi__cross3(la, lb, e);
        if (!(epi__dot3(e, e) > 0.0))
            continue;
        epi__skew(e, S);
        epi__mat3_mul(S, H, Gp);
        if (!(epi__normalize9(Gp) > 0.0) || !epi__all_finite(Gp, 9))
            continue;
        {
            const size_t pair[2] = { a, b };
            if (!epi__rs_oriented(s, Gp, pair, 2))
                continue;
        }
        pass = s->o->kind == EPI_FMAT_ROBUST_LMEDS ? -1 : epi__rs_sprt(s, Gp, c->score, &sc);
        if (pass == 0)
            continue; /* dropped by the sequential test */
        if (pass < 0)
            sc = epi__rs_score(s, Gp, c->score);
        if (sc < c->score) {
            double w;
            memcpy(c->G, Gp, sizeof Gp);
            c->score = sc;
            c->count = epi__rs_count(s, c);
            /* the good pairs are the inliers off the plane */
            w = ((double)c->count - (double)(s->n - noff)) / (double)noff;
            if (s->o->adaptive && w > 0.0)
                needed = epi__trials_needed(s->o->confidence, w > 1.0 ? 1.0 : w, 2);
        }
    }
}

/* ---------------------------------------------------------------- refinement */

/* Widen, then narrow: fits on the points within 3 t, 2 t and 1.5 t of G,
 * each started from the last. They pull F back to inliers it had pushed
 * just outside t: a hypothesis bent by a dominant plane or by a few
 * mismatches of high leverage can sit in a basin where every fit at t
 * alone keeps the same set (Lebeda, Matas & Chum 2012 shrink the
 * threshold the same way). Easy problems too: with 10% mismatches at
 * N = 100, one call in twenty settled on a set without an inlier that
 * the fit on the points within t of the outlier-free optimum keeps
 * (3000 calls: such calls fell from 160 to 75, and the squared error of
 * F, summed over the calls, from 1.097 to 1.080 times the outlier-free
 * optimum's, for 5% more time). */
static epi_status epi__rs_widen(epi__rs *s, double t2, double G[9])
{
    static const double widen[3] = { 9.0, 4.0, 2.25 };
    int k;
    for (k = 0; k < 3; k++) {
        double F0[9], F1[9];
        epi_status st;
        size_t m = epi__rs_inliers(s, G, widen[k] * t2, s->m1);
        if (m < 8)
            break;
        epi__rs_compact(s, s->m1);
        epi__rs_F_from_G(s, G, F0);
        st = s->fit(s->ctx, F0, s->xs1, s->xs2, m, F1);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            break;
        }
        epi__rs_G_from_F(s, F1, G);
    }
    return EPI_OK;
}

/* Inner resampling (the inner RANSAC of Chum, Matas & Kittler 2003, once,
 * before the final refit of a hard problem). A few mismatches of high
 * leverage can bend the best hypothesis so far that it keeps them (fitted
 * to a pixel) and pushes the inliers of the opposite region just beyond
 * t: every refit on its own set then stays in that basin (bench/robust: most
 * failures at N = 100 with 50% mismatches). Least squares on random
 * subsets of EPI__INNER_SIZE of its inliers: with a fraction p of
 * mismatches among them, (1 - p)^14 of the subsets are clean (about 40% at
 * p = 6%). A subset whose F gives a new inlier set is refitted on that set
 * (a trial fit) and wins if it scores better than G; the refit goes on
 * from the winner. Only for at most EPI__INNER_MAX inliers: a mismatch
 * bends F by its leverage, about 7 / m, and with many inliers the subsets'
 * fits cost more than they find (bench/robust at N = 1000: no such
 * failure, 25% more time). */
static epi_status epi__rs_inner(epi__rs *s, double t2, double G[9])
{
    size_t m = 0, i, k, *pool = s->off;
    double best;
    int r;
    for (i = 0; i < s->n; i++) { /* the incumbent's set, as a mask (m3) and a list (pool) */
        s->m3[i] = epi__rs_d2(G, s->q + 4 * i) <= t2;
        if (s->m3[i])
            pool[m++] = i;
    }
    if (m < 2 * EPI__INNER_SIZE || m > EPI__INNER_MAX)
        return EPI_OK;
    best = epi__rs_score(s, G, HUGE_VAL);
    for (r = 0; r < EPI__INNER_SAMPLES; r++) {
        epi__data d;
        double u[9], Gk[9], F0[9], F1[9], sc;
        size_t mk;
        epi_status st;
        memset(s->m1, 0, s->n);
        for (k = 0; k < EPI__INNER_SIZE;) { /* distinct points of the pool */
            size_t j = pool[epi__rng_below(s->rng, m)];
            if (!s->m1[j]) {
                s->m1[j] = 1;
                k++;
            }
        }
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
        if (mk < 8 || memcmp(s->m2, s->m3, s->n) == 0)
            continue; /* too few, or the incumbent's set again */
        epi__rs_compact(s, s->m2);
        epi__rs_F_from_G(s, Gk, F0);
        st = s->fit(s->ctx, F0, s->xs1, s->xs2, mk, F1);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            continue;
        }
        epi__rs_G_from_F(s, F1, Gk);
        sc = epi__rs_score(s, Gk, best);
        if (sc < best) {
            best = sc;
            memcpy(G, Gk, sizeof Gk);
            epi__rs_inliers(s, G, t2, s->m3);
        }
    }
    return EPI_OK;
}

/* The caller's method on the inliers of the best hypothesis, started from
 * it, while that lowers the score and changes the inlier set. Failures of
 * the fit (a degenerate subset) end it; only running out of memory is
 * passed on. */
static epi_status epi__rs_local_opt(epi__rs *s, epi__rs_model *c)
{
    int step;
    for (step = 0; step < EPI__LO_MAX_STEPS; step++) {
        double F0[9], F[9], Gn[9], sc;
        size_t m;
        epi_status st;
        m = epi__rs_inliers(s, c->G, s->t2, s->m1);
        if (m < 8 || (step > 0 && memcmp(s->m1, s->m2, s->n) == 0))
            break; /* the fit would repeat the last one */
        memcpy(s->m2, s->m1, s->n);
        epi__rs_compact(s, s->m1);
        epi__rs_F_from_G(s, c->G, F0);
        st = s->fit(s->ctx, F0, s->xs1, s->xs2, m, F);
        if (st == EPI_E_NO_MEMORY)
            return st;
        if (st < 0) {
            epi__msg_clear(s->msg);
            break;
        }
        epi__rs_G_from_F(s, F, Gn);
        sc = epi__rs_score(s, Gn, c->score);
        if (!(sc < c->score))
            break;
        memcpy(c->G, Gn, sizeof Gn);
        c->score = sc;
        c->count = epi__rs_count(s, c);
    }
    return EPI_OK;
}

/* Local optimisation costs a few fits: not for weak candidates, with
 * little more support than a wrong hypothesis gets by chance (the
 * sequential test's delta) or less than half the best's: the next samples
 * will beat them anyway. (Refining only after the first 30 samples saved
 * a fifth of the time at 10% mismatches but lost a fifth of the successes
 * on scenes with 90% of the inliers on one plane, bench/robust section 3:
 * the plane-and-parallax candidates need the refined best to compete
 * with.) */
static int epi__rs_lo_worth(const epi__rs *s, const epi__rs_model *c)
{
    return s->o->kind == EPI_FMAT_ROBUST_LO_RANSAC && (double)c->count >= 5.0 * s->sprt_delta * (double)s->n &&
           (!s->have || (double)c->count >= 0.5 * (double)s->count);
}

/* A sample whose hypothesis beats every earlier sample: guard it, refine
 * it, and keep it if it then beats the best refined hypothesis. Samples
 * compete with samples (the raw score), not with refined hypotheses: a
 * sample of the right basin would otherwise lose to a refined hypothesis of
 * a wrong one and never be refined. */
static epi_status epi__rs_candidate(epi__rs *s, const double G[9], double score, const size_t smp[7])
{
    epi__rs_model c, pp;
    double H[9];
    size_t plane[3];
    int refined = 0;
    memcpy(c.G, G, sizeof c.G);
    c.score = score;
    c.count = epi__rs_count(s, &c);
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

/* ---------------------------------------------------------------- search */

/* The inlier fraction w of the stopping rule. A right sample passes the
 * sequential test with probability 1 - 1 / A. LMedS counts its inliers for
 * the stop within the threshold t: its own 2.5 s grows with a wrong
 * hypothesis' median and would stop the search at once. */
static double epi__rs_stop_fraction(const epi__rs *s)
{
    double w = (double)(s->o->kind == EPI_FMAT_ROBUST_LMEDS ? epi__rs_inliers(s, s->G, s->t2, NULL) : s->count) /
               (double)s->n;
    if (s->o->kind != EPI_FMAT_ROBUST_LMEDS)
        w *= pow(1.0 - 1.0 / EPI__SPRT_A, 1.0 / 7.0);
    return w;
}

static epi_status epi__rs_search(epi__rs *s)
{
    const epi__robust_opts *o = s->o;
    double needed = (double)o->max_trials;
    long t;
    s->have = 0;
    s->score = HUGE_VAL;
    s->raw = HUGE_VAL;
    s->sprt_delta = 0.05;
    s->sprt_rejected = 0.0;
    for (t = 0; t < o->max_trials && (double)t < needed; t++) {
        size_t smp[7];
        double q1[14], q2[14], G[27];
        int k, j, m;
        for (k = 0; k < 7; k++) { /* seven distinct points */
            int dup;
            do {
                smp[k] = epi__rng_below(s->rng, s->n);
                dup = 0;
                for (j = 0; j < k; j++)
                    dup |= smp[j] == smp[k];
            } while (dup);
            q1[2 * k] = s->q[4 * smp[k]];
            q1[2 * k + 1] = s->q[4 * smp[k] + 1];
            q2[2 * k] = s->q[4 * smp[k] + 2];
            q2[2 * k + 1] = s->q[4 * smp[k] + 3];
        }
        s->trials++;
        m = epi__seven_point_solve(q1, q2, G);
        for (j = 0; j < m; j++) {
            double sc;
            int pass;
            if (!epi__rs_oriented(s, G + 9 * j, smp, 7))
                continue;
            pass = o->kind == EPI_FMAT_ROBUST_LMEDS ? -1 : epi__rs_sprt(s, G + 9 * j, s->raw, &sc);
            if (pass == 0)
                continue;
            if (pass < 0)
                sc = epi__rs_score(s, G + 9 * j, s->raw);
            if (sc < s->raw) {
                EPI_TRY(epi__rs_candidate(s, G + 9 * j, sc, smp));
                if (o->adaptive && s->have)
                    needed = epi__trials_needed(o->confidence, epi__rs_stop_fraction(s), 7);
            }
        }
    }
    EPI_FAIL_IF(!s->have, s->msg, EPI_E_DEGENERATE,
                "robust estimation: none of %ld samples of 7 correspondences determined F "
                "(coincident or collinear points)", s->trials);
    return EPI_OK;
}

/* Leverage h_i of every point for the fit G on the points of mask: the
 * fraction of a point's residual that the fit absorbs. With the residuals
 * (u, xi_i) / sqrt(u, V0 u) linearised in the tangent space of u, the hat
 * matrix has the diagonal h_i = (xi_i, V xi_i) / (u, V0[xi_i] u), V =
 * (P M P)^-_7 and M = sum xi xi^T / (u, V0 u) over mask (the matrix of the
 * KCR bound, 000 eq. 12, at sigma = 1); the h_i of the fit add up to 7. A
 * point outside the fit gets the leverage it would have in it, h / (1 + h)
 * for its h = (xi_i, V xi_i) / (u, V0 u). */
static epi_status epi__rs_leverage(epi__rs *s, const double G[9], const unsigned char *mask, double t2c, double *h)
{
    epi__data d;
    double u[9], M[81], V[81];
    size_t i, j, m = 0;
    d.fr = *s->fr;
    d.tilde = NULL;
    d.x1 = s->xs1;
    d.x2 = s->xs2;
    epi__mat3_transpose(G, u);
    /* M over the fit (the caller's order, as every fit sees it) */
    d.n = epi__rs_compact(s, mask);
    if (epi__accum_ml(&d, u, M, NULL, NULL) < 0)
        return EPI_E_NUMERICAL;
    EPI_TRY(epi__cov_u_from_M(u, M, 1.0, V));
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
    epi__leverage_forms(&d, u, V, h); /* h[0 .. m-1], then spread out in place from the end */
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
        st = s->fit(s->ctx, Fa, s->xs1, s->xs2, m - 1, Fb);
        memcpy(Fa, Fb, sizeof Fa);
    }
    if (st < 0)
        return st;
    epi__rs_G_from_F(s, Fa, Gi);
    *d2_out = epi__rs_d2(Gi, s->q + 4 * i);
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
 *   missed one or two inliers in a third of the calls at N = 100, and in
 *   those calls the squared error of F was 40% above the outlier-free
 *   optimum's (a point of low leverage cannot hide a mismatch: the fit
 *   moves towards it by a fraction h_i of its distance).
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
 *   synthetic scenes of bench/robust exceed 5 (7 / m) in 0.03% of cases,
 *   most such mismatches do; points that carry the geometry (the few off
 *   a dominant plane) keep most of their inliers, with a tighter t.
 * A point of the fit that fails a deletion test while within t of F is
 * not readmitted (else it could come and go forever); one that fails by
 * its plain distance may come back. The trial fits start from the last
 * F; once the set is stable, the final fit (the configured method exactly
 * as epi_fmat_estimate runs it on these points alone) must leave it stable.
 * Then F is the fit on the mask, every inlier has d_i <= t and every point
 * with d_i > t is an outlier. (Should the set not settle within
 * EPI__REFIT_MAX fits, the mask is the set recomputed from the last F,
 * without points beyond t.) */
static epi_status epi__rs_refit(epi__rs *s, double t2, double F_out[9])
{
    double G[9], Gh[9] = { 0 }, F[9] = { 0 }, Fh[9], F0[9];
    unsigned char *fit = s->m1, *nfit = s->m2, *tmp;
    double *h = s->sel;
    size_t m, i;
    int r, final_next = 0, have_fit = 0, hard;
    memcpy(G, s->G, sizeof G);
    hard = epi__rs_hard(s, s->count);
    EPI_TRY(epi__rs_widen(s, t2, G));
    if (hard)
        EPI_TRY(epi__rs_inner(s, t2, G));
    m = epi__rs_inliers(s, G, t2, fit);
    /* 1. plain refits (trial fits, started from G) until the set within t is stable */
    for (r = 0; r < EPI__REFIT_MAX; r++) {
        size_t mnew;
        EPI_FAIL_IF(m < 8, s->msg, EPI_E_DEGENERATE,
                    "robust estimation: only %zu of %zu correspondences are inliers (threshold %g px), at least "
                    "8 are needed; raise EPI_FMAT_ROBUST_THRESHOLD or check the matches",
                    m, s->n, sqrt(t2) * s->fr->f0);
        epi__rs_compact(s, fit);
        epi__rs_F_from_G(s, G, F0);
        EPI_TRY(s->fit(s->ctx, F0, s->xs1, s->xs2, m, F));
        epi__rs_G_from_F(s, F, G);
        mnew = epi__rs_inliers(s, G, t2, nfit);
        have_fit = memcmp(fit, nfit, s->n) == 0; /* G is then the fit on its own set */
        tmp = fit;
        fit = nfit;
        nfit = tmp;
        m = mnew;
        if (have_fit)
            break;
    }
    /* 2. the deletion tests; trial fits until the set is stable, then the
     * final fit on it, which must leave it stable too */
    memset(s->m3, 0, s->n); /* points a deletion test took out of the fit: they stay out */
    for (r = 0;; r++) {
        size_t nhigh = 0, mnew = 0;
        double hgroup, hmax, hlow, hsingle, single_d2[EPI__SINGLE_MAX];
        size_t single_idx[EPI__SINGLE_MAX];
        int nsingle, k;
        int tests;
        const int final = final_next || r + 1 >= EPI__REFIT_MAX;
        if (final || !have_fit) {
            EPI_FAIL_IF(m < 8, s->msg, EPI_E_DEGENERATE,
                        "robust estimation: only %zu of %zu correspondences are inliers (threshold %g px), at "
                        "least 8 are needed; raise EPI_FMAT_ROBUST_THRESHOLD or check the matches",
                        m, s->n, sqrt(t2) * s->fr->f0);
            epi__rs_compact(s, fit);
            epi__rs_F_from_G(s, G, F0);
            EPI_TRY(s->fit(s->ctx, final ? NULL : F0, s->xs1, s->xs2, m, F));
            epi__rs_G_from_F(s, F, G);
        }
        have_fit = 0;
        hgroup = 21.0 / (double)m > 0.1 ? 21.0 / (double)m : 0.1;
        hmax = 35.0 / (double)m;
        hlow = EPI__LOW_LEVERAGE * 7.0 / (double)m;
        if (hlow > EPI__LOW_LEVERAGE_MAX)
            hlow = EPI__LOW_LEVERAGE_MAX;
        /* leverages of the fit and of the points that could join it: d (1 - h) <= t */
        EPI_FAIL_IF(epi__rs_leverage(s, G, fit, t2 / ((1.0 - hlow) * (1.0 - hlow)) * 1.0000001, h) < 0, s->msg,
                    EPI_E_NUMERICAL, "robust estimation: the leverages of the inliers are not defined");
        /* with fewer than EPI__DELETION_MIN points each holds a good part of
         * the 7 degrees of freedom: the first-order deletion tests would
         * reject inliers, so the set is then the points within t */
        tests = m >= EPI__DELETION_MIN;
        /* group deletion: the fit without the high-leverage points of the fit */
        for (i = 0; i < s->n; i++) {
            nfit[i] = fit[i] && !(h[i] <= hgroup);
            nhigh += nfit[i];
        }
        if (tests && nhigh >= 2 && m - nhigh >= 8) { /* one alone is tested by its own deleted residual */
            epi_status st;
            for (i = 0; i < s->n; i++)
                nfit[i] = fit[i] && !nfit[i];
            epi__rs_compact(s, nfit);
            st = s->fit(s->ctx, F, s->xs1, s->xs2, m - nhigh, Fh);
            if (st == EPI_E_NO_MEMORY)
                return st;
            if (st < 0) { /* the rest does not determine F: no group test */
                epi__msg_clear(s->msg);
                nhigh = 0;
            } else {
                epi__rs_G_from_F(s, Fh, Gh);
            }
        } else {
            nhigh = 0;
        }
        /* In a hard problem of at most EPI__INNER_MAX inliers, the points
         * of the group above 5 times the mean leverage (at most 0.7) also
         * alone: a mismatch at the image border next to inliers of high
         * leverage can pass the group test, whose fit loses those inliers
         * too (a scene of bench/robust_scene.c, N = 100, 50% mismatches:
         * a mismatch 9 px off kept at 0.5 px, 2.63 px from the group's fit
         * against a threshold of 2.65, 4.2 px from the fit without it
         * alone). Over 3000 calls at N = 100 with 30 / 50 / 70% mismatches
         * this took the squared error against the outlier-free optimum's
         * from 1.08 / 1.21 / 4.1 to 1.06 / 1.15 / 4.0 (as D) and the
         * failures from 22 / 43 / 319 to 17 / 39 / 308, at no measurable
         * cost; for every point of the group, or at N = 1000, it cost
         * 20-80% more time. */
        nsingle = 0;
        hsingle = hmax < EPI__SINGLE_HMAX ? hmax : EPI__SINGLE_HMAX;
        if (tests && nhigh > 0 && hard && m <= EPI__INNER_MAX)
            for (i = 0; i < s->n && nsingle < EPI__SINGLE_MAX; i++)
                if (fit[i] && !(h[i] <= hsingle)) {
                    epi_status st = epi__rs_deleted_alone(s, fit, m, F, i, &single_d2[nsingle]);
                    if (st == EPI_E_NO_MEMORY)
                        return st;
                    if (st < 0) {
                        epi__msg_clear(s->msg);
                        continue;
                    }
                    single_idx[nsingle++] = i;
                }
        /* the new set */
        for (i = 0; i < s->n; i++) {
            const double d2_plain = epi__rs_d2(G, s->q + 4 * i);
            double d2, t2i = t2;
            if (fit[i] && nhigh > 0 && !(h[i] <= hgroup)) {
                d2 = epi__rs_d2(Gh, s->q + 4 * i); /* deleted with its group */
            } else {
                d2 = d2_plain;
                if (tests && fit[i] && !(h[i] <= hlow)) {
                    double keep = 1.0 - h[i]; /* deleted residual d_(i) = d_i / (1 - h_i) */
                    d2 = keep > 1e-12 ? d2 / (keep * keep) : (d2 == 0.0 ? 0.0 : HUGE_VAL);
                } else if (tests && !fit[i] && h[i] <= hlow) {
                    d2 *= (1.0 - h[i]) * (1.0 - h[i]); /* its distance once in the fit, d_i (1 - h_i) */
                }
            }
            for (k = 0; k < nsingle; k++) /* ... and alone */
                if (single_idx[k] == i && single_d2[k] > d2)
                    d2 = single_d2[k];
            if (tests && !(h[i] <= hmax)) /* bounded influence */
                t2i *= hmax / h[i];
            nfit[i] = d2 <= t2i && !s->m3[i];
            /* a point of the fit that fails a deletion test (its plain distance
             * is within t): banned, or it could come back by that distance,
             * fail again, and the set would never settle. A point that fails
             * by its plain distance is not: it drifted out as F moved and
             * comes back if F moves back. (Banning these too, inliers just
             * beyond t after an early refit were lost for good: 3000 calls at
             * N = 100 with 50% mismatches missed inliers in 285 calls, now
             * in 225.) */
            s->m3[i] |= fit[i] && !nfit[i] && d2_plain <= t2;
            mnew += nfit[i];
        }
        tmp = fit;
        fit = nfit;
        nfit = tmp;
        m = mnew;
        final_next = memcmp(fit, nfit, s->n) == 0;
        if (final_next && final)
            break; /* stable: F is the final fit on its own inlier set */
        if (r + 1 >= EPI__REFIT_MAX) { /* the limit: the recomputed set, within t of F */
            for (i = 0; i < s->n; i++)
                if (fit[i] && epi__rs_d2(G, s->q + 4 * i) > t2) {
                    fit[i] = 0;
                    m--;
                }
            break;
        }
    }
    EPI_FAIL_IF(m < 8, s->msg, EPI_E_DEGENERATE,
                "robust estimation: only %zu of %zu correspondences are inliers of the final F (threshold %g px)",
                m, s->n, sqrt(t2) * s->fr->f0);
    memcpy(s->G, G, sizeof G);
    if (fit != s->m1)
        memcpy(s->m1, fit, s->n);
    s->count = m;
    memcpy(F_out, F, sizeof F);
    return EPI_OK;
}

epi_status epi__robust_estimate(epi__msg *msg, const epi__allocator *al, const epi__robust_opts *o,
                                const double *x1, const double *x2, size_t n, const epi__frame *fr,
                                epi__robust_fit_fn fit, void *ctx, uint64_t *rng, unsigned char *mask_out,
                                double F_out[9], epi__robust_info *info)
{
    epi__rs s;
    void *block;
    size_t i, nd;
    double t2 = 0.0, F[9];
    epi_status st;

    memset(&s, 0, sizeof s);
    s.o = o;
    s.n = n;
    s.x1 = x1;
    s.x2 = x2;
    s.fr = fr;
    s.fit = fit;
    s.ctx = ctx;
    s.msg = msg;
    s.rng = rng;
    s.t2 = epi__sq(o->threshold / fr->f0);
    s.tH2 = 2.0 * s.t2;
    EPI_FAIL_IF(!(s.t2 > 0.0) || !isfinite(s.t2), msg, EPI_E_INVALID_ARG,
                "EPI_FMAT_ROBUST_THRESHOLD = %g px is not usable with f0 = %g px", o->threshold, fr->f0);

    /* one block: 9n doubles, 2n indices, 4n bytes (n <= SIZE_MAX / 64 is checked by the caller) */
    nd = 9 * n + 2 * n * ((sizeof(size_t) + sizeof(double) - 1) / sizeof(double)) +
         (4 * n + sizeof(double) - 1) / sizeof(double);
    block = epi__alloc_array(al, nd, sizeof(double));
    EPI_FAIL_IF(block == NULL, msg, EPI_E_NO_MEMORY, "cannot allocate the robust estimation's %zu doubles", nd);
    s.q = (double *)block;
    s.sel = s.q + 4 * n;
    s.xs1 = s.sel + n;
    s.xs2 = s.xs1 + 2 * n;
    s.off = (size_t *)(void *)(s.xs2 + 2 * n);
    s.perm = s.off + n;
    s.m1 = (unsigned char *)(void *)(s.perm + n);
    s.m2 = s.m1 + n;
    s.m3 = s.m2 + n;
    s.m4 = s.m3 + n;
    /* the points in a random order (Fisher-Yates): the sequential test and
     * the early ends of scoring must not see them in the caller's order */
    epi__robust_seed(rng, o->seed);
    for (i = 0; i < n; i++)
        s.perm[i] = i;
    for (i = n - 1; i > 0; i--) {
        size_t j = epi__rng_below(rng, i + 1), t = s.perm[i];
        s.perm[i] = s.perm[j];
        s.perm[j] = t;
    }
    for (i = 0; i < n; i++) {
        const size_t j = s.perm[i];
        s.q[4 * i] = (x1[2 * j] - fr->c1x) / fr->f0;
        s.q[4 * i + 1] = (x1[2 * j + 1] - fr->c1y) / fr->f0;
        s.q[4 * i + 2] = (x2[2 * j] - fr->c2x) / fr->f0;
        s.q[4 * i + 3] = (x2[2 * j + 1] - fr->c2y) / fr->f0;
    }

    st = epi__rs_search(&s);
    if (st >= 0) {
        t2 = o->kind == EPI_FMAT_ROBUST_LMEDS ? epi__lmeds_t2(n, s.score) : s.t2;
        st = epi__rs_refit(&s, t2, F);
    }
    if (st >= 0) {
        double score = epi__rs_score(&s, s.G, HUGE_VAL);
        for (i = 0; i < n; i++)
            mask_out[s.perm[i]] = s.m1[i];
        memcpy(F_out, F, sizeof F);
        info->inliers = s.count;
        info->trials = s.trials;
        info->degenerate = s.degenerate;
        info->threshold = o->kind == EPI_FMAT_ROBUST_LMEDS ? sqrt(t2) * fr->f0 : o->threshold;
        /* the score of the returned F: RANSAC its inlier count, the others in px^2 */
        info->score = o->kind == EPI_FMAT_ROBUST_RANSAC ? (double)n - score : score * fr->f0 * fr->f0;
    }
    epi__release(al, block);
    return st;
}
