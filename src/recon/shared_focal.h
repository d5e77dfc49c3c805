/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The robust search of one camera with an unknown focal length (f1 = f2 =
 * f, principal points known): hypotheses of 6 degrees of freedom (f and
 * the pose), scored by the Sampson distance in pixels of
 * F = K2^-T [t]x R K1^-1 with K = [f 0 cx; 0 f cy; 0 0 1]
 * (shared_focal_search.c), and the least-squares fit of (f, R, t) to the
 * Sampson distances of a set of correspondences (shared_focal_refine.c).
 */
#ifndef EPI_SHARED_FOCAL_H
#define EPI_SHARED_FOCAL_H

#include "recon.h"

/** The correspondences a refit runs on: pixels, principal points, and the
 *  indices of the m points used (NULL: 0 .. m-1). */
typedef struct epi__sf_problem {
    const double *x1, *x2;
    const double *pp1, *pp2;
    const size_t *idx;
    size_t m;
} epi__sf_problem;

/** Pixel F = K2^-T [t]x R K1^-1 of the shared focal length f (ideal
 *  cameras at pp1, pp2), public pose X2 = R X1 + t. */
void epi__sf_fmat(double f, const double pp1[2], const double pp2[2], const double R[9], const double t[3],
                  double F_out[9]);

/** Levenberg-Marquardt on the sum of squared Sampson distances (px^2) over
 *  (log f, R, t), |t| = 1, at most max_iter steps from the given start;
 *  f, R, t updated, *J_out the final sum. @return EPI_OK, or
 *  EPI_E_NUMERICAL (nothing changed). */
epi_status epi__sf_refine(const epi__sf_problem *pb, int max_iter, double *f, double R[9], double t[3],
                          double *J_out);

/** What the search found. */
typedef struct epi__sf_result {
    double f;          /* the shared focal length, px */
    double R[9], t[3]; /* public pose */
    double F[9];       /* pixel F of (f, R, t), unit norm */
    double sigma;      /* noise level of the inliers, px */
    double t_used;     /* inlier threshold, px */
    size_t inliers;
    double trials;     /* samples drawn */
} epi__sf_result;

/** Bytes the search allocates from the handle's allocator for n points. */
size_t epi__sf_memory(size_t n);

/** The robust search on n >= 7 checked correspondences with the robust
 *  parameters @p rc (threshold 0: automatic, 3 x the noise level); mask
 *  (n) receives the inliers (within the threshold and in front of both
 *  cameras). @return EPI_OK, EPI_E_DEGENERATE (no sample gave a
 *  plausible real focal length), EPI_E_NO_MEMORY. */
epi_status epi__sf_search(epi__msg *msg, const epi__allocator *a, const epi__recon_robust_config *rc,
                          const double *x1, const double *x2, size_t n, const double pp1[2], const double pp2[2],
                          int max_iter, unsigned char *mask, epi__sf_result *res);

#endif /* EPI_SHARED_FOCAL_H */
