/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Calibrated synthetic scenes for the essential-matrix tests: random
 * relative poses, points in front of both cameras, two skewed, non-square
 * cameras (public conventions: X2 = R X1 + t, E = [t]x R, x = K y).
 */
#ifndef EPI_CALIB_SCENE_H
#define EPI_CALIB_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "synth.h"

/** The two cameras of the scenes (row-major K, skew and fy != fx). */
extern const double epi_calib_K1[9], epi_calib_K2[9];

/** E = [t]x R, unit norm, largest entry positive. */
void epi_calib_essential(const double R[9], const double t[3], double E[9]);
/** A random calibrated configuration: rotation up to 0.6 rad, a unit
 *  translation, n points at depth 2..10 in the field of view of both
 *  cameras (normalised coordinates y1, y2 within +-1; X: 3n or NULL). */
void epi_calib_config(epi_synth_rng *r, size_t n, double R[9], double t[3], double *X, double *y1, double *y2);
/** x = K y for n normalised points. */
void epi_calib_to_pixels(const double K[9], const double *y, double *x, size_t n);
/** The angle of A^T B, radians. */
double epi_calib_rot_err(const double A[9], const double B[9]);
/** |A - B| (Frobenius): the angle from the trace bottoms out at 2e-8. */
double epi_calib_rot_dist(const double A[9], const double B[9]);
/** The angle between two unit vectors, radians. */
double epi_calib_t_err(const double a[3], const double b[3]);

/** A scene of at most 1000 points: the pose, the normalised and pixel
 *  points (x: observed, X1t/X2t: true pixels) and the mismatch flags. */
typedef struct epi_calib_scene {
    size_t n;
    double R[9], t[3], y1[2000], y2[2000], x1[2000], x2[2000], X1t[2000], X2t[2000];
    unsigned char out[1000];
} epi_calib_scene;

/** n points of a random configuration in the cameras epi_calib_K1, K2, a
 *  fraction of them replaced by random mismatches in image 2, noise sigma. */
void epi_calib_make(epi_calib_scene *sc, size_t n, double outliers, double sigma, uint64_t seed);

#endif
