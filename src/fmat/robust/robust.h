/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Robust estimation: which correspondences are mismatches (outliers)?
 * The state shared by the stages of src/fmat/robust/:
 *
 *   robust.c      the outer loop (epi__robust_estimate): the point order,
 *                 the search, the refit, the outputs
 *   score.c       Sampson distances, the oriented constraint, the scores,
 *                 Wald's sequential test, inlier sets, the stopping rule
 *   degeneracy.c  DEGENSAC: the plane of a sample, plane and parallax
 *   search.c      the sampling loop and the local optimisation of candidates
 *   refit.c       the final refit on the inliers and its deletion tests
 *
 * The papers assume inliers and point to RANSAC and LMedS for the rest
 * (000 section 1, 001 section 4.6). This is the hypothesise-and-verify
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
 * Everything is computed in the caller's normalised frame (centred, divided
 * by f0), where G is the transpose of the papers' F: q2^T G q1 = 0. Nothing
 * here allocates except one scratch block per estimate.
 */
#ifndef EPI_FMAT_ROBUST_H
#define EPI_FMAT_ROBUST_H

#include <stdint.h>

#include "../methods.h"

#define EPI__RS_SAMPLE 7     /* points of a minimal sample (7-point solver) */
#define EPI__RS_MIN_FIT 8    /* fewest points of a fit by the configured method */
#define EPI__RS_MAX_ROOTS 3  /* solutions of the 7-point solver */

/* The threshold A of the sequential test: a hypothesis is dropped once the
 * likelihood ratio of "wrong" over "right" exceeds it, so a right one is
 * dropped with probability about 1 / A. */
#define EPI__SPRT_A 1000.0

/* A hard problem: the best hypothesis still needs more than this many
 * samples (epi__rs_hard). */
#define EPI__EASY_TRIALS 30.0

/* Inner resampling and single deletions only up to this many inliers:
 * a mismatch bends F by its leverage, about 7 / m, and with many inliers
 * their fits cost more than they find. */
#define EPI__INNER_MAX 150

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
    epi__fit_moments *mom; /* the last final fit's moments (refit.c) */
    size_t *off;           /* n: points off a homography */
    size_t *perm;          /* n: q[k] is the point perm[k] (a random order, for the sequential test) */
    unsigned char *m1, *m2, *m3, *m4; /* n each: inlier sets (m4 in the caller's order) */
    /* squared thresholds in the normalised frame */
    double t2;             /* inliers: d^2 <= t2 */
    double tH2;            /* homography transfer: 2 t2 (a 2-D residual of two noisy points) */
    /* the best hypothesis (after refinement), and the best raw sample score */
    int have;
    double G[9], score;
    size_t count;          /* its inliers */
    double raw;
    long trials, degenerate;
    double needed;         /* samples the stopping rule asks for (search.c) */
    /* sequential probability ratio test of the raw hypotheses */
    double sprt_delta;     /* estimated fraction of points consistent with a wrong hypothesis */
    double sprt_rejected;  /* number of rejections that estimate is averaged over */
} epi__rs;

/* a hypothesis being refined */
typedef struct epi__rs_model {
    double G[9], score;
    size_t count;
} epi__rs_model;

static inline double epi__sq(double v) { return v * v; }

/* squared Sampson distance of point q = (x1, y1, x2, y2) for G, normalised
 * units: e^2 / |grad e|^2 with e = q2^T G q1 (000 eq. 80) */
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

/* ---- score.c */
/** 0 if the points idx[0..k) (on their epipolar lines of G) are clearly on
 *  both sides of the epipole (a point behind a camera), else 1. */
int epi__rs_oriented(const epi__rs *s, const double G[9], const size_t *idx, int k);
/** Wald's test of G against @p bound: 1 passed (*score_out exact,
 *  *count_out its inliers within t), 0 dropped, -1 cannot tell (score it
 *  with epi__rs_score). */
int epi__rs_sprt(epi__rs *s, const double G[9], double bound, double *score_out, size_t *count_out);
/** Sequential test (except LMedS) then the exact score: HUGE_VAL when G
 *  is dropped or cannot beat @p bound. A score below the bound comes with
 *  the model's inlier count in *count_out (as epi__rs_score's). */
double epi__rs_screen(epi__rs *s, const double G[9], double bound, size_t *count_out);
/** Score of G over all points, lower is better; HUGE_VAL as soon as it
 *  cannot be below @p bound. A score below the bound comes with the
 *  model's inlier count in *count_out when that is not NULL (the points
 *  within t; LMedS: within its threshold from the median): one pass over
 *  the points for both. */
double epi__rs_score(epi__rs *s, const double G[9], double bound, size_t *count_out);
/** The score of MSAC and LO-RANSAC (epi__rs_score) with, when it is below
 *  @p bound, the inliers within t in mask (may be NULL; n bytes,
 *  overwritten from the start as far as the pass went) and *count_out
 *  (may be NULL). */
double epi__rs_msac_inliers(const epi__rs *s, const double G[9], double bound, unsigned char *mask,
                            size_t *count_out);
/** Inlier set of G under t2 into mask (may be NULL); @return the count. */
size_t epi__rs_inliers(const epi__rs *s, const double G[9], double t2, unsigned char *mask);
/** LMedS inlier threshold (squared, normalised) from the median of d^2. */
double epi__lmeds_t2(size_t n, double median);
/** The inlier fraction of the stopping rule for the best so far. */
double epi__rs_stop_fraction(const epi__rs *s);
/** 1 if a hypothesis with @p count inliers still needs more than
 *  EPI__EASY_TRIALS samples. */
int epi__rs_hard(const epi__rs *s, size_t count);
/** User F from G, and G from a user F (normalised frame). */
void epi__rs_F_from_G(const epi__rs *s, const double G[9], double F[9]);
void epi__rs_G_from_F(const epi__rs *s, const double F[9], double G[9]);
/** The points of mask, in pixels and the caller's order, into xs1, xs2;
 *  @return their number. */
size_t epi__rs_compact(epi__rs *s, const unsigned char *mask);
/** The fit function on the m points of mask: a trial fit started from
 *  G_start, or the final fit when G_start is NULL (with its moments when
 *  @p moments is not NULL). On success G_out (may alias G_start) and F_out
 *  (may be NULL) receive the result; a failure's status is returned as it
 *  is (the caller decides whether it only ends a trial). */
epi_status epi__rs_fit_mask(epi__rs *s, const unsigned char *mask, size_t m, const double *G_start,
                            double G_out[9], double *F_out, epi__fit_moments *moments);

/* ---- degeneracy.c */
/** Left epipole e2 (G^T e2 = 0); -1 for rank < 2. */
int epi__rs_epipole2(const double G[9], double e[3]);
/** The homography of the plane through the points idx[0..2] compatible with G. */
int epi__rs_compatible_h(const epi__rs *s, const double G[9], const size_t idx[3], double H[9]);
/** Is the sample H-degenerate for G (>= 5 of its 7 points on one plane)? */
int epi__rs_h_degenerate(const epi__rs *s, const double G[9], const size_t smp[7], double H_out[9],
                         size_t plane_out[3]);
/** The best plane-and-parallax F for H into c. */
void epi__rs_plane_parallax(epi__rs *s, const double H[9], epi__rs_model *c);

/* ---- search.c */
/** The sampling loop: s->G, s->score, s->count receive the best hypothesis. */
epi_status epi__rs_search(epi__rs *s);

/* ---- refit.c */
/** Refit on the inliers until the inlier set is stable; the last fit is
 *  F_out, s->m1 its inliers (in the order of s->q), s->count their number. */
epi_status epi__rs_refit(epi__rs *s, double t2, double F_out[9]);

#endif /* EPI_FMAT_ROBUST_H */
