/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Internal interface of the essential-matrix module (src/emat): the
 * 5-point solver, the robust search, the maximum-likelihood refit on the
 * essential manifold, and the pose helpers they share.
 */
#ifndef EPI_EMAT_H
#define EPI_EMAT_H

#include <stddef.h>
#include <stdint.h>

#include "../internal.h"
#include "../linalg/linalg.h"

/** The 5-point solver without argument checks: y1, y2 are 5 interleaved
 *  normalised points each; up to 10 E (unit norm) into E_out.
 *  @return EPI_OK, EPI_E_DEGENERATE, EPI_E_NUMERICAL. */
epi_status epi__five_point(const double *y1, const double *y2, double E_out[90], int *count_out);

/* ---------------------------------------------------------------------
 * Cameras, errors and poses (pose.c)
 * --------------------------------------------------------------------- */

/** Inverse of a camera matrix with last row (0, 0, 1). @return 0, or -1. */
int epi__emat_kinv(const double K[9], double Kinv[9]);
/** F = K2^-T E K1^-1 for the inverses Ki1, Ki2. */
void epi__emat_f_from_e(const double E[9], const double Ki1[9], const double Ki2[9], double F[9]);
/** E = [t]x R. */
void epi__emat_e_from_pose(const double R[9], const double t[3], double E[9]);

/** Squared Sampson distance of the pixel pair (x1, x2) from F, px^2
 *  (HUGE_VAL when both epipolar lines vanish). */
static inline double epi__emat_sampson2(const double F[9], const double *x1, const double *x2)
{
    const double a0 = F[0] * x1[0] + F[1] * x1[1] + F[2];
    const double a1 = F[3] * x1[0] + F[4] * x1[1] + F[5];
    const double a2 = F[6] * x1[0] + F[7] * x1[1] + F[8];
    const double b0 = F[0] * x2[0] + F[3] * x2[1] + F[6];
    const double b1 = F[1] * x2[0] + F[4] * x2[1] + F[7];
    const double e = x2[0] * a0 + x2[1] * a1 + a2;
    const double g = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    return g > 0.0 ? e * e / g : HUGE_VAL;
}

/** The four (R, t) of E (R proper, |t| = 1) and the one with the most of
 *  the masked points (mask NULL: all) in front of both cameras; y1, y2
 *  normalised. @return 0, or -1 if E has no essential SVD.
 *  *front_out: points in front for the chosen pose. */
int epi__emat_pose_select(const double E[9], const double *y1, const double *y2, size_t n,
                          const unsigned char *mask, double R_out[9], double t_out[3], size_t *front_out);
/** 1 if the normalised pair is in front of both cameras (X2 = R X1 + t). */
int epi__emat_in_front(const double R[9], const double t[3], const double *y1, const double *y2);

/* ---------------------------------------------------------------------
 * Refit (refine.c): minimise the sum of squared Sampson distances in
 * pixels over the essential manifold, R = exp([w]x) R0, t on the sphere.
 * --------------------------------------------------------------------- */

typedef struct epi__emat_problem {
    const double *x1, *x2;   /* pixels, interleaved */
    const double *Ki1, *Ki2; /* K1^-1, K2^-1 */
    const size_t *idx;       /* the points used, m of them (NULL: 0..m-1) */
    size_t m;
    /* NULL: the Sampson distances; else 4m corrections (x~, y~, x~', y~')
     * in px of the points used, in their order: the distances are then the
     * first-order ones at x^ = x - x~ of the Gold Standard (gold_e.c) */
    const double *tilde;
} epi__emat_problem;

/** Levenberg-Marquardt from (R, t), at most max_iter steps, stop on a
 *  relative decrease below tol. J_out: the final sum of squared Sampson
 *  distances, px^2. @return EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_NUMERICAL. */
epi_status epi__emat_refine(const epi__emat_problem *pb, int max_iter, double tol, double R[9], double t[3],
                            double *J_out, int *iter_out);
/** The 6 x 6 covariance sigma2 H^-1 of (w, t) mapped from the 5 x 5 Gauss-
 *  Newton matrix H of the problem at (R, t) (rank 5: t varies on the
 *  sphere). @return EPI_OK, EPI_E_NUMERICAL (H singular). */
epi_status epi__emat_covariance(const epi__emat_problem *pb, const double R[9], const double t[3],
                                double sigma2, double cov_out[36]);

/** For each of the n points (0..n-1 of pb->x1, pb->x2): its squared Sampson
 *  distance at (R, t), px^2 (HUGE_VAL where undefined), and its leverage
 *  h = grad d^T H^-1 grad d in the fit of pb's points (H as in
 *  epi__emat_normal): the fraction of its residual the fit absorbs, to
 *  first order, for a point of the fit; h / (1 - h) of what it would have
 *  in the fit for one outside it. pb->tilde must be NULL.
 *  @return EPI_OK, EPI_E_NUMERICAL (H singular). */
epi_status epi__emat_leverages(const epi__emat_problem *pb, const double R[9], const double t[3], size_t n,
                               double *d2_out, double *h_out);

/** The reprojection-error Gold Standard on the essential manifold from
 *  the Sampson refit (R, t) of pb (pb->tilde ignored): the points are
 *  eliminated by optimal correction (x~ of 000 eq. (99), the kernels of
 *  F's Gold Standard) and the pose refitted by epi__emat_refine on the
 *  corrected distances, alternately, until the pose settles. tilde: 4 pb->m
 *  scratch, the final corrections (px). E_out: the reprojection error
 *  sum |x~|^2, px^2. @return EPI_OK, EPI_W_NOT_CONVERGED (R, t, E_out
 *  valid), EPI_E_NUMERICAL (R, t untouched). */
epi_status epi__emat_gold_standard(const epi__emat_problem *pb, int max_iter, double tol, double *tilde,
                                   double R[9], double t[3], double *E_out, int *rounds_out);

/* ---------------------------------------------------------------------
 * Robust search (robust_e.c): samples of 5, each E of the 5-point solver
 * scored by the Sampson distance in pixels.
 * --------------------------------------------------------------------- */

typedef struct epi__emat_search {
    const double *x1, *x2;   /* pixels */
    const double *y1, *y2;   /* normalised */
    size_t n;
    const double *Ki1, *Ki2;
    int kind;                /* enum epi_emat_robust, not NONE */
    double t2;               /* squared threshold, px^2 */
    double confidence, max_trials;
    int max_iter;            /* of the local optimisation's refits */
    double tol;
    uint64_t *rng;
    size_t *idx;             /* n scratch */
    unsigned char *mask;     /* n scratch */
    const double *start;     /* NULL, or an E that competes before the first sample */
} epi__emat_search;

/** Samples drawn at least by default (EPI_EMAT_ROBUST_MIN_TRIALS): on
 *  plane-dominated pairs most all-inlier samples lie on the plane and fix
 *  nothing off it, so the confidence bound alone stops too early. */
#define EPI__EMAT_MIN_TRIALS 1000

/** The best E of the search, at least EPI__EMAT_MIN_TRIALS samples (at
 *  most s->max_trials). @return EPI_OK, EPI_E_DEGENERATE (no sample gave
 *  an E). */
epi_status epi__emat_search_run(const epi__emat_search *s, double E_out[9], long *trials_out);
/** The same with at least min_trials samples. */
epi_status epi__emat_search_run_min(const epi__emat_search *s, double min_trials, double E_out[9],
                                    long *trials_out);
/** Cost of E over all points: RANSAC the outliers, otherwise
 *  sum min(d^2, t2); stops early once above bound. */
double epi__emat_cost(const epi__emat_search *s, const double E[9], double bound);
/** Cost of E as epi__emat_cost, with the points in mask-less scratch
 *  s->mask: an inlier behind a camera for E's pose (epi__emat_pose_select
 *  on the inliers) costs as an outlier. Never below epi__emat_cost. */
double epi__emat_cost_front(const epi__emat_search *s, const double E[9], double bound);
/** Inliers d^2 <= t2 of E into mask (and their indices into idx if not
 *  NULL). @return their number. */
size_t epi__emat_inliers_of(const double *x1, const double *x2, size_t n, const double Ki1[9],
                            const double Ki2[9], const double E[9], double t2, unsigned char *mask, size_t *idx);

/* ---------------------------------------------------------------------
 * Noise level (noise_e.c)
 * --------------------------------------------------------------------- */

/** The noise level sigma, px, of the correspondences under E: the fixed
 *  point of the truncated second moment of the Sampson distances within
 *  3 sigma, corrected for the mismatches near the epipolar lines, from
 *  sigma0 > 0. *few_out = 1 when fewer than EPI__EMAT_NOISE_MIN_POINTS
 *  points lie within 3 x the current estimate (which is returned), else 0. */
#define EPI__EMAT_NOISE_MIN_POINTS 20.0 /* fewer near E: E may fit them exactly (5 DOF), no estimate */
double epi__emat_noise_level(const double *x1, const double *x2, size_t n, const double Ki1[9], const double Ki2[9],
                             const double E[9], double sigma0, int *few_out);

#endif /* EPI_EMAT_H */
