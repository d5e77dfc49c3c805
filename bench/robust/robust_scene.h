/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Synthetic correspondences with mismatches for bench/robust and
 * tests/check_robust.c. Public conventions only: pixels, X2 = R X1 + t,
 * x2^T F x1 = 0, F row-major, unit norm.
 *
 * Two 1024 x 768 px cameras of focal length 1000 px (principal point at
 * the image centre) look at a box of points 8..12 m away; camera 2 is
 * moved 2 m sideways and turned back towards the box. Inliers are the true
 * projections (only points seen inside both images) plus N(0, sigma^2) on
 * every coordinate; outliers are independent uniform points of the two
 * images. The order is random, the truth is kept in is_inlier.
 */
#ifndef EPI_ROBUST_SCENE_H
#define EPI_ROBUST_SCENE_H

#include <stddef.h>
#include <stdint.h>

#define EPI_RS_WIDTH 1024.0
#define EPI_RS_HEIGHT 768.0

typedef struct epi_rs_rng {
    uint64_t s;
} epi_rs_rng;

void epi_rs_seed(epi_rs_rng *r, uint64_t seed);
double epi_rs_uniform(epi_rs_rng *r); /* [0, 1) */
double epi_rs_gauss(epi_rs_rng *r);   /* N(0, 1) */

typedef struct epi_rs_data {
    size_t n, n_in;
    double *x1, *x2;          /* observed, 2n each */
    double *t1, *t2;          /* true projections of the inliers (2n each; outliers: their observed points) */
    unsigned char *is_inlier; /* n */
    double F[9];              /* true F */
} epi_rs_data;

/** Allocate for n correspondences. @return 0, or -1 when out of memory. */
int epi_rs_alloc(epi_rs_data *d, size_t n);
void epi_rs_free(epi_rs_data *d);

/** Fill d (allocated for d->n) with round(outlier_ratio * n) outliers.
 *  plane_fraction > 0 puts that fraction of the inliers on one plane (the
 *  front face of the box), the rest stays in the volume. */
void epi_rs_make(epi_rs_data *d, double outlier_ratio, double sigma, double plane_fraction, epi_rs_rng *r);

/** Extract the true inliers (true projections, and noisy observations) of
 *  d into 2 * n_in doubles each (any output may be NULL). */
void epi_rs_inliers(const epi_rs_data *d, double *t1, double *t2, double *o1, double *o2);

/** |P (s F_hat - F)|^2: the squared error of a unit-norm estimate in the
 *  tangent space of the unit-norm, rank-2 F (P removes F and the normal of
 *  det F = 0; s = +-1 aligns the sign), the parametrisation of
 *  epi_kcr_bound. */
double epi_rs_tangent_err2(const double F[9], const double F_hat[9]);

/** The same error in the metric of the KCR bound: (P dF)^T C^+ (P dF) for
 *  C the bound of epi_kcr_bound on the true inliers t1, t2 (n_in points) at
 *  noise sigma, computed without C: C^+ = P M P / sigma^2 with M = sum
 *  xi xi^T / (F, V0[xi] F), xi = x2 (x) x1, so this is sum (xi_i, P dF)^2 /
 *  (sigma^2 (F, V0[xi_i] F)). Its mean over noise is 7 for an efficient
 *  estimator (to first order) in any parametrisation. */
double epi_rs_kcr_mahalanobis2(const double F[9], const double *t1, const double *t2, size_t n_in, double sigma,
                               const double F_hat[9]);

#endif
