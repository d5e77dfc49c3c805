/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Synthetic two-view scenes for tests, benchmarks and fuzz seeds: the
 * papers' two planar grids (000 Fig. 3) and spherical grid (Fig. 9), seen by
 * two pinhole cameras, with Gaussian noise from a seeded generator. Uses
 * the public conventions only: pixels, X2 = R X1 + t, x2^T F x1 = 0.
 */
#ifndef EPI_SYNTH_H
#define EPI_SYNTH_H

#include <stddef.h>
#include <stdint.h>

typedef struct epi_synth_rng {
    uint64_t s;
} epi_synth_rng;

void epi_synth_seed(epi_synth_rng *r, uint64_t seed);
double epi_synth_uniform(epi_synth_rng *r);  /* [0, 1) */
double epi_synth_gauss(epi_synth_rng *r);    /* N(0, 1) */

typedef struct epi_synth_scene {
    size_t n;
    double X[3 * 512];   /* points in camera-1 coordinates */
    double x1[2 * 512];  /* true projections, px */
    double x2[2 * 512];
    double R[9], t[3];   /* X2 = R X1 + t, |t| = 1 after scaling */
    double f1, f2;       /* focal lengths, px */
    double pp1[2], pp2[2]; /* principal points, px */
    double F[9];         /* true F, unit norm, x2^T F x1 = 0 */
    double E[9];         /* true essential matrix [t]x R */
} epi_synth_scene;

enum { EPI_SYNTH_TWO_PLANES = 0, EPI_SYNTH_SPHERE = 1, EPI_SYNTH_RANDOM = 2 };

/** R = exp([w]x): the rotation by |w| radians about w (Rodrigues' formula). */
void epi_synth_rotation(const double w[3], double R[9]);
/** Camera 2's rotation (angle-axis, radians) in epi_synth_make: turned
 *  left, towards the scene. */
extern const double epi_synth_rot2[3];
/** Build a scene: kind as above, 600 x 600 px images, focal length f. */
void epi_synth_make(epi_synth_scene *s, int kind, double f);
/** General camera set-up: camera 2 is rotated by the angle-axis vector
 *  rot (radians) and placed so that X2 = R X1 + t. Points are given in
 *  camera-1 coordinates; projections use f1, f2 and principal points. */
void epi_synth_project(epi_synth_scene *s, const double rot[3], const double t[3]);
/** Copy the true points with N(0, sigma^2) noise added to each coordinate. */
void epi_synth_noisy(const epi_synth_scene *s, epi_synth_rng *r, double sigma, double *x1_out, double *x2_out);

#endif
