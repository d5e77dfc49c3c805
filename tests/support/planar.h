/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Synthetic planar scenes and pure rotations for the homography tests and
 * benchmarks (public conventions: pixels, X2 = R X1 + t, x2 ~ H x1).
 * Camera 1 at the origin looking along z, the plane n^T X1 = d with n
 * tilted from the optical axis by `tilt` degrees about the x axis; the
 * points are uniform over a 500 x 500 px square of image 1 (600 x 600
 * images, principal point at the centre), back-projected onto the plane.
 */
#ifndef EPI_PLANAR_H
#define EPI_PLANAR_H

#include "synth.h"

typedef struct epi_planar_scene {
    size_t n;
    double X[3 * 512];
    double x1[2 * 512], x2[2 * 512];
    double R[9], t[3];     /* X2 = R X1 + t (t in plane-distance units: d = 1) */
    double nrm[3];         /* unit normal, n^T X1 = 1 */
    double K1[9], K2[9];
    double H[9];           /* true H, unit norm, sign fixed */
    double f;              /* focal length of both cameras, px */
} epi_planar_scene;

/** A plane tilted by @p tilt_deg seen from two cameras (rot: angle-axis of
 *  R, radians; t: translation, plane distance 1), or with t = 0 a pure
 *  rotation of points at depths 1..5 (the plane then only places them). */
void epi_planar_make(epi_planar_scene *s, epi_synth_rng *r, size_t n, double tilt_deg, const double rot[3],
                     const double t[3], double f);

#endif
