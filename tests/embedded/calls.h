/* SPDX-License-Identifier: BSD-3-Clause */
/* The scenes and the calls of every public entry point that
 * tests/check_embedded.c runs on its counting arena (calls.c). */
#ifndef EPI_EMBEDDED_CALLS_H
#define EPI_EMBEDDED_CALLS_H

#include <stddef.h>
#include <stdio.h>

#include "epipolar.h"

/* Check's own asserts allocate (they record the location), so the watched
 * windows record failures here and the tests assert after the window. */
extern char emb_fail_msg[512];
extern int emb_fail_count;
#define REQUIRE(cond, ...) \
    do { \
        if (!(cond) && emb_fail_count++ == 0) \
            snprintf(emb_fail_msg, sizeof emb_fail_msg, __VA_ARGS__); \
    } while (0)
#define OK(expr) REQUIRE((expr) == EPI_OK, "line %d: %s", __LINE__, #expr)
#define NONNEG(expr) REQUIRE((expr) >= 0, "line %d: %s", __LINE__, #expr)

#define EMB_NMAX 1000

/* The scenes of n <= EMB_NMAX points (one call sets all three up):
 * general: T* true, X* with 0.5 px noise and 10% outliers;
 * planar:  Q* true, P* with noise and outliers, H the true homography;
 * pure rotation: W* true, x2 ~ K R K^-1 x1 with K of camera 1. */
extern double emb_X1[], emb_X2[], emb_T1[], emb_T2[];
void emb_make_scenes(size_t n);

/* One call of each public entry point of the handle with the given
 * settings (outputs go to static buffers). */
void emb_fmat_calls(epi_fmat *e, size_t n, int method, int robust);
void emb_recon_calls(epi_recon *r, size_t n, int focal, int fmethod);
/* robust reconstruction (per-run allocations: not in the steady state) */
void emb_recon_robust_calls(epi_recon *r, size_t n);
void emb_emat_calls(epi_emat *e, size_t n, int robust);
void emb_hmat_calls(epi_hmat *h, size_t n, int method, int robust);
/* every function without a handle, of every module */
void emb_utility_calls(size_t n);

/* Every setting of the handle that check_embedded measures at n points
 * (a subset of the fmat methods at n > 100). */
void emb_fmat_all(epi_fmat *e, size_t n);
void emb_recon_all(epi_recon *r, size_t n);
void emb_emat_all(epi_emat *e, size_t n);
void emb_hmat_all(epi_hmat *h, size_t n);

#endif
