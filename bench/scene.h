/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Random two-view scenes of any size for bench/speed (tests/support/synth
 * holds at most 512 points). Public conventions: pixels, X2 = R X1 + t,
 * x2^T F x1 = 0, F row-major unit norm.
 */
#ifndef EPI_BENCH_SCENE_H
#define EPI_BENCH_SCENE_H

#include <stddef.h>
#include <stdint.h>

typedef struct epi_bench_rng {
    uint64_t s;
} epi_bench_rng;

void epi_bench_seed(epi_bench_rng *r, uint64_t seed);
double epi_bench_uniform(epi_bench_rng *r); /* [0, 1) */
double epi_bench_gauss(epi_bench_rng *r);   /* N(0, 1) */

typedef struct epi_bench_scene {
    size_t n;
    double *x1, *x2; /* true projections, 2n doubles each */
    double F[9];     /* true F */
    double R[9], t[3];
    double f, pp[2]; /* both cameras: focal length and principal point, px */
} epi_bench_scene;

/** n points uniform in a 3.2 x 3.2 x 4 box 8..12 in front of camera 1, seen by two
 *  600 x 600 px cameras of focal length 1200 px (principal point at the
 *  centre), camera 2 moved sideways and up and turned back towards the
 *  points, not fixating. All points lie inside both frames.
 *  @return 0, or -1 when out of memory. */
int epi_bench_scene_make(epi_bench_scene *s, size_t n, uint64_t seed);
void epi_bench_scene_free(epi_bench_scene *s);
/** x_out = true points + N(0, sigma^2) per coordinate (2n doubles each). */
void epi_bench_scene_noisy(const epi_bench_scene *s, epi_bench_rng *r, double sigma, double *x1_out,
                           double *x2_out);

#endif
