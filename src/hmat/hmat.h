/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Homography estimation in the kernels' frame (kernels.h): point i has the
 * bases a = (x1 - c1x, y1 - c1y, f0), b = (x2 - c2x, y2 - c2y, f0), and h
 * (9 doubles, row-major) satisfies b ~ h a. The constraint b x (h a) = 0
 * has the two independent rows g = A h of epi__homography_rows; their
 * gradients in (x1, y1, x2, y2) are linear in h as well, so the Sampson
 * weight W = (J J^T)^-1 depends on h only through J (Kanatani, Sugaya &
 * Kanazawa, "Guide to 3D Vision Computation", ch. 2.4; 000 section 3.2
 * for the same construction with one row).
 */
#ifndef EPI_HMAT_H
#define EPI_HMAT_H

#include <stdint.h>

#include "../kernels/kernels.h"

typedef struct epi__hopts {
    int max_iter;
    double tol;
} epi__hopts;

/** Bases of point i at x^ = x - t (t: 4n corrections in px, or NULL). */
static inline void epi__hmat_bases(const epi__data *d, const double *t, size_t i, double a[3], double b[3])
{
    a[0] = d->x1[2 * i] - d->fr.c1x;
    a[1] = d->x1[2 * i + 1] - d->fr.c1y;
    b[0] = d->x2[2 * i] - d->fr.c2x;
    b[1] = d->x2[2 * i + 1] - d->fr.c2y;
    if (t != NULL) {
        a[0] -= t[4 * i];
        a[1] -= t[4 * i + 1];
        b[0] -= t[4 * i + 2];
        b[1] -= t[4 * i + 3];
    }
    a[2] = b[2] = d->fr.f0;
}

/** Sampson error g^T (J J^T)^-1 g of h at the bases (px^2); HUGE_VAL where
 *  J J^T is singular (the point maps to the line at infinity). */
double epi__hmat_sampson(const double h[9], const double a[3], const double b[3]);

/* --- fits (dlt.c, fns_h.c) ----------------------------------------------- */

/** Normalised DLT: the unit h minimising sum |A h|^2 in the frame.
 *  @return EPI_E_DEGENERATE when the points leave h undetermined (the two
 *  smallest eigenvalues of sum A^T A both vanish). */
epi_status epi__hmat_dlt(epi__msg *msg, const epi__data *d, double h[9]);
/** FNS minimising the Sampson error sum g*^T W g* from the unit h given;
 *  with corrections t (4n, or NULL) the rows are the first-order
 *  expansion g* = g(x^) + J(x^) t about x^ = x - t. */
epi_status epi__hmat_fns(epi__msg *msg, const epi__data *d, const double *t, double h[9], const epi__hopts *o,
                         int *iterations, int *converged);
/** Gold Standard: FNS on the corrected rows, the corrections updated to the
 *  exact projection onto the homography, until the reprojection error E
 *  stops changing; t is 4n scratch that receives the corrections.
 *  @p E_out: E = sum |t|^2, px^2. */
epi_status epi__hmat_gold(epi__msg *msg, const epi__data *d, double h[9], const epi__hopts *o, double *t,
                          int *iterations, int *converged, double *E_out);
/** M = sum A^T W A at h (W from h, rows corrected by t if not NULL) and the
 *  Sampson error sum *J_out (may be NULL). @return EPI_E_NUMERICAL when a
 *  weight is singular. */
epi_status epi__hmat_accum(const epi__data *d, const double *t, const double h[9], double M[81], double *J_out);

/* --- frames and covariances (kcr_h.c) ------------------------------------- */

/** User H (pixels, unit norm, sign fixed) from the frame's h. */
void epi__hmat_to_px(const epi__frame *fr, const double h[9], double H_out[9]);
/** Frame h (unit norm) from a user H. */
void epi__hmat_from_px(const epi__frame *fr, const double H[9], double h_out[9]);
/** Covariance of the user H from M at the frame's h: sigma2 (P M P)^-_8
 *  carried through the frame change and the normalisation. */
epi_status epi__hmat_cov_px(const epi__frame *fr, const double h[9], const double M[81], double sigma2,
                            double V_out[81]);

/* --- robust estimation (robust_h.c) ---------------------------------------- */

typedef struct epi__hrobust_opts {
    int kind;           /* enum epi_hmat_robust */
    double threshold;   /* px */
    double confidence;
    long max_trials;
    int adaptive;
    int refit_method;   /* enum epi_hmat_method, for LO-RANSAC's local fits */
    epi__hopts fit;
} epi__hrobust_opts;

typedef struct epi__hrobust_result {
    long trials;
    double score;
    size_t inliers;
} epi__hrobust_result;

/** Draw 4-point samples with the generator *rng; the mask (n bytes) of the
 *  best hypothesis and that hypothesis (frame h) are returned.
 *  @return EPI_OK, EPI_E_DEGENERATE (no sample gave a homography). */
epi_status epi__hmat_robust(epi__msg *msg, const epi__data *d, const epi__hrobust_opts *o, uint64_t *rng,
                            unsigned char *mask, double h[9], epi__hrobust_result *res, double *scratch);
/** The correspondences of d with mask[i] = 1, into xs1, xs2 (2n each); the
 *  frame of d is kept. @return their number. */
size_t epi__hmat_subset(const epi__data *d, const unsigned char *mask, double *xs1, double *xs2, epi__data *out);
/* (the generator, distinct indices and the trials for a confidence: core/rng.c) */
/** mask[i] = 1 where the Sampson distance of h is <= threshold; returns the count. */
size_t epi__hmat_classify(const epi__data *d, const double h[9], double threshold, unsigned char *mask);

/* --- camera matrices (decompose.c) ------------------------------------------ */

/** EPI_OK if K is finite, upper triangular with last row (0, 0, 1) and
 *  positive focal lengths; K^-1 into Kinv. */
epi_status epi__hmat_camera_inverse(epi__msg *msg, const double K[9], double Kinv[9]);

/** f (f1 = f2) and R of a pure rotation for checked points and principal
 *  points pp1, pp2 (rotation_focal.c); every output is written. */
epi_status epi__hmat_rotation_focal(const double *x1, const double *x2, size_t n, const double pp1[2],
                                    const double pp2[2], double *f_out, double *sd_out, double R_out[9]);

#endif /* EPI_HMAT_H */
