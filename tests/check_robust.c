/* SPDX-License-Identifier: BSD-3-Clause */
/* Robust estimation (EPI_FMAT_ROBUST) and the 7-point solver on the public
 * API: exact recovery of F and of the inlier set among mismatches, the
 * refit being the plain estimate on the inliers, threshold semantics, the
 * info keys, determinism, the degeneracy guard, and bad input. */
#include <check.h>
#include <stdlib.h>

#include "synth.h"
#include "testutil.h"

#define NMAX 512
static const int robust_kinds[4] = { EPI_FMAT_ROBUST_RANSAC, EPI_FMAT_ROBUST_MSAC, EPI_FMAT_ROBUST_LMEDS,
                                     EPI_FMAT_ROBUST_LO_RANSAC };

static epi_synth_scene scene;
static double ox1[2 * NMAX], ox2[2 * NMAX];
static unsigned char truth[NMAX];
static size_t n_obs;

/* Sampson distance of (p1, p2) for F, px */
static double sampson_dist(const double F[9], const double *p1, const double *p2)
{
    double e;
    ck_assert_int_eq(epi_sampson_errors(F, p1, p2, 1, &e), EPI_OK);
    return sqrt(e);
}

/* The scene's correspondences (noise sigma) with n_out mismatches mixed in
 * at random positions: uniform points of the two 600 x 600 images, at
 * least min_dist px (Sampson) from the true F. */
static void make_data(int kind, double sigma, size_t n_out, double min_dist, uint64_t seed)
{
    epi_synth_rng r;
    double nx1[2 * NMAX], nx2[2 * NMAX];
    size_t i, k = 0, j = 0, n;
    epi_synth_make(&scene, kind, 1200.0);
    epi_synth_seed(&r, seed);
    epi_synth_noisy(&scene, &r, sigma, nx1, nx2);
    n = scene.n + n_out;
    ck_assert_uint_le(n, NMAX);
    for (i = 0; i < n; i++) /* which positions hold the mismatches: a random n_out-subset */
        truth[i] = 1;
    while (k < n_out) {
        size_t p = (size_t)(epi_synth_uniform(&r) * (double)n);
        if (truth[p]) {
            truth[p] = 0;
            k++;
        }
    }
    for (i = 0; i < n; i++) {
        if (truth[i]) {
            ox1[2 * i] = nx1[2 * j];
            ox1[2 * i + 1] = nx1[2 * j + 1];
            ox2[2 * i] = nx2[2 * j];
            ox2[2 * i + 1] = nx2[2 * j + 1];
            j++;
        } else {
            do {
                ox1[2 * i] = 600.0 * epi_synth_uniform(&r);
                ox1[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
                ox2[2 * i] = 600.0 * epi_synth_uniform(&r);
                ox2[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
            } while (sampson_dist(scene.F, ox1 + 2 * i, ox2 + 2 * i) < min_dist);
        }
    }
    n_obs = n;
}

static epi_fmat *robust_handle(int kind, double seed)
{
    epi_fmat *e = epi_fmat_create();
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST, kind), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_SEED, seed), EPI_OK);
    return e;
}

/* ---------------------------------------------------------------- 7-point */

START_TEST(seven_point_exact)
{
    /* seven true correspondences of each scene: one of the 1 or 3
     * solutions is the true F, and every solution passes through all seven
     * points with det F = 0 and unit norm */
    int kind = _i % 2 ? EPI_SYNTH_RANDOM : EPI_SYNTH_SPHERE, rep = _i / 2, t;
    epi_synth_rng r;
    epi_synth_make(&scene, kind, 1200.0);
    epi_synth_seed(&r, 100 + (uint64_t)_i);
    for (t = 0; t < 20; t++) {
        double x1[14], x2[14], F[27], best = 1.0;
        int count = -1, k, s;
        size_t idx[7];
        for (k = 0; k < 7; k++) {
            int dup;
            do {
                idx[k] = (size_t)(epi_synth_uniform(&r) * (double)scene.n);
                dup = 0;
                for (s = 0; s < k; s++)
                    dup |= idx[s] == idx[k];
            } while (dup);
            memcpy(x1 + 2 * k, scene.x1 + 2 * idx[k], 2 * sizeof(double));
            memcpy(x2 + 2 * k, scene.x2 + 2 * idx[k], 2 * sizeof(double));
        }
        if (epi_seven_point(x1, x2, F, &count) == EPI_E_DEGENERATE)
            continue; /* near-collinear */
        ck_assert_msg(count == 1 || count == 3, "count %d", count);
        for (k = 0; k < count; k++) {
            const double *f = F + 9 * k;
            double nrm = 0, det, err[7];
            int c;
            for (c = 0; c < 9; c++)
                nrm += f[c] * f[c];
            ck_assert_double_eq_tol(nrm, 1.0, 1e-12);
            det = f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) +
                  f[2] * (f[3] * f[7] - f[4] * f[6]);
            ck_assert_msg(fabs(det) <= 1e-10, "det %g", det);
            ck_assert_int_eq(epi_sampson_errors(f, x1, x2, 7, err), EPI_OK);
            for (c = 0; c < 7; c++)
                ck_assert_msg(sqrt(err[c]) <= 1e-6, "solution %d point %d: %g px", k, c, sqrt(err[c]));
            if (epi_t_fdist(f, scene.F) < best)
                best = epi_t_fdist(f, scene.F);
        }
        ck_assert_msg(best <= 1e-8, "scene %d rep %d: best %g", kind, rep, best);
    }
}
END_TEST

START_TEST(seven_point_bad_input)
{
    double x1[14], x2[14], F[27], Fs[27];
    int count = 42, k;
    epi_synth_make(&scene, EPI_SYNTH_SPHERE, 1200.0);
    memcpy(x1, scene.x1, sizeof x1);
    memcpy(x2, scene.x2, sizeof x2);
    epi_t_fill(F, 27, -7.0);
    memcpy(Fs, F, sizeof F);
    ck_assert_int_eq(epi_seven_point(NULL, x2, F, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_seven_point(x1, NULL, F, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_seven_point(x1, x2, NULL, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_seven_point(x1, x2, F, NULL), EPI_E_INVALID_ARG);
    x1[5] = NAN;
    ck_assert_int_eq(epi_seven_point(x1, x2, F, &count), EPI_E_NONFINITE);
    x1[5] = INFINITY;
    ck_assert_int_eq(epi_seven_point(x1, x2, F, &count), EPI_E_NONFINITE);
    memcpy(x1, scene.x1, sizeof x1);
    {
        double buf[27 + 14];
        memcpy(buf + 20, x1, sizeof x1);
        ck_assert_int_eq(epi_seven_point(buf + 20, x2, buf, &count), EPI_E_ALIASING);
    }
    /* coincident points: fewer than 7 independent equations */
    for (k = 1; k < 7; k++) {
        memcpy(x1 + 2 * k, x1, 2 * sizeof(double));
        memcpy(x2 + 2 * k, x2, 2 * sizeof(double));
    }
    ck_assert_int_eq(epi_seven_point(x1, x2, F, &count), EPI_E_DEGENERATE);
    /* three pairs repeated: rank 4 */
    memcpy(x1, scene.x1, sizeof x1);
    memcpy(x2, scene.x2, sizeof x2);
    for (k = 4; k < 7; k++) {
        memcpy(x1 + 2 * k, x1 + 2 * (k - 4), 2 * sizeof(double));
        memcpy(x2 + 2 * k, x2 + 2 * (k - 4), 2 * sizeof(double));
    }
    ck_assert_int_eq(epi_seven_point(x1, x2, F, &count), EPI_E_DEGENERATE);
    ck_assert(memcmp(F, Fs, sizeof F) == 0);
    ck_assert_int_eq(count, 42);
}
END_TEST

/* ---------------------------------------------------------------- recovery */

START_TEST(exact_recovery_with_outliers)
{
    /* noise-free inliers and mismatches at least 20 px off: every robust
     * kind returns the true F and exactly the true inlier set. _i runs over
     * (scene, kind, outlier level) */
    const int kind = robust_kinds[_i % 4], sc = (_i / 4) % 2 ? EPI_SYNTH_RANDOM : EPI_SYNTH_SPHERE;
    const int heavy = _i / 8; /* 0: 30%, 1: 50% of the correspondences are mismatches */
    epi_fmat *e = robust_handle(kind, 1000 + _i);
    double F[9], v;
    unsigned char mask[NMAX];
    size_t i, n_in;
    if (kind == EPI_FMAT_ROBUST_LMEDS && heavy) {
        epi_fmat_free(e);
        return; /* LMedS needs fewer than 50% outliers */
    }
    epi_synth_make(&scene, sc, 1200.0);
    n_in = scene.n;
    make_data(sc, 0.0, heavy ? n_in : (size_t)(0.43 * (double)n_in), 20.0, 7 + (uint64_t)_i);
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, n_obs, F), EPI_OK);
    ck_assert_msg(epi_t_fdist(F, scene.F) <= 1e-8, "kind %d scene %d: |F - F_true| = %g", kind, sc,
                  epi_t_fdist(F, scene.F));
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_OK);
    for (i = 0; i < n_obs; i++)
        ck_assert_msg(mask[i] == truth[i], "kind %d: point %zu mask %d truth %d", kind, i, mask[i], truth[i]);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &v), EPI_OK);
    ck_assert(v == (double)n_in);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_N, &v), EPI_OK);
    ck_assert(v == (double)n_obs);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert(v >= 1.0 && v <= 100000.0);
    epi_fmat_free(e);
}
END_TEST

START_TEST(refit_is_the_plain_estimate_on_the_inliers)
{
    /* noisy data with 30% mismatches: F, J, sigma and the covariance are
     * bit for bit those of a plain estimate on the masked points, for the
     * default method and for another one */
    const int method = _i == 0 ? EPI_FMAT_METHOD_EFNS : EPI_FMAT_METHOD_LM7;
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 3), *p = epi_fmat_create();
    double F[9], Fp[9], y1[2 * NMAX], y2[2 * NMAX], a, b, C[81], Cp[81];
    unsigned char mask[NMAX];
    size_t i, m = 0;
    make_data(EPI_SYNTH_SPHERE, 0.5, 40, 10.0, 11);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, method);
    epi_fmat_set_param(p, EPI_FMAT_METHOD, method);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_OK);
    for (i = 0; i < n_obs; i++)
        if (mask[i]) {
            memcpy(y1 + 2 * m, ox1 + 2 * i, 2 * sizeof(double));
            memcpy(y2 + 2 * m, ox2 + 2 * i, 2 * sizeof(double));
            m++;
        }
    ck_assert_int_ge(epi_fmat_estimate(p, y1, y2, m, Fp), 0);
    ck_assert(memcmp(F, Fp, sizeof F) == 0);
    epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &a);
    epi_fmat_get_info(p, EPI_FMAT_INFO_RESIDUAL, &b);
    ck_assert(a == b);
    epi_fmat_get_info(e, EPI_FMAT_INFO_SIGMA, &a);
    epi_fmat_get_info(p, EPI_FMAT_INFO_SIGMA, &b);
    ck_assert(a == b);
    epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &a);
    ck_assert(a == (double)m);
    ck_assert_int_eq(epi_fmat_covariance(e, C), EPI_OK);
    ck_assert_int_eq(epi_fmat_covariance(p, Cp), EPI_OK);
    ck_assert(memcmp(C, Cp, sizeof C) == 0);
    epi_fmat_free(e);
    epi_fmat_free(p);
}
END_TEST

START_TEST(threshold_semantics)
{
    /* every inlier is within the threshold of the returned F, every point
     * beyond it is an outlier, and nearly all points within it are inliers;
     * the threshold used is reported */
    static const double thr[3] = { 1.5, 3.0, 6.0 };
    const int kind = robust_kinds[_i % 4];
    const double t = thr[_i / 4];
    epi_fmat *e = robust_handle(kind, 5);
    double F[9], err[NMAX], v = 0, tu = -1;
    unsigned char mask[NMAX];
    size_t i, within = 0, kept = 0;
    make_data(EPI_SYNTH_RANDOM, 1.0, 40, 0.0, 21 + (uint64_t)_i);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST_THRESHOLD, t), EPI_OK);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_OK);
    ck_assert_int_eq(epi_sampson_errors(F, ox1, ox2, n_obs, err), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_THRESHOLD, &tu), EPI_OK);
    if (kind != EPI_FMAT_ROBUST_LMEDS)
        ck_assert(tu == t);
    else
        ck_assert(tu > 0.0 && tu < 30.0); /* 2.5 sigma from the median, sigma = 1 px */
    for (i = 0; i < n_obs; i++) {
        double d = sqrt(err[i]);
        if (mask[i])
            ck_assert_msg(d <= tu * (1 + 1e-9), "inlier %zu at %g px > %g", i, d, tu);
        if (d > tu * (1 + 1e-9))
            ck_assert_msg(!mask[i], "point %zu at %g px is an inlier", i, d);
        within += d <= tu;
        kept += mask[i];
    }
    ck_assert_msg((double)kept >= 0.9 * (double)within, "%zu of %zu points within %g px kept", kept, within, tu);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &v), EPI_OK);
    ck_assert(v == (double)kept);
    epi_fmat_free(e);
}
END_TEST

START_TEST(robust_score_definition)
{
    /* the score is computed from the returned F over all points as
     * documented: RANSAC inlier count, MSAC / LO sum min(d^2, t^2),
     * LMedS the median of d^2 */
    const int kind = robust_kinds[_i];
    epi_fmat *e = robust_handle(kind, 9);
    double F[9], err[NMAX], score = -1, t = 0, expect = 0;
    size_t i;
    make_data(EPI_SYNTH_SPHERE, 1.0, 30, 0.0, 31);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_SCORE, &score), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_THRESHOLD, &t), EPI_OK);
    ck_assert_int_eq(epi_sampson_errors(F, ox1, ox2, n_obs, err), EPI_OK);
    if (kind == EPI_FMAT_ROBUST_RANSAC) {
        for (i = 0; i < n_obs; i++)
            expect += err[i] <= t * t;
        ck_assert_double_eq_tol(score, expect, 1.0); /* points at t may round either way */
    } else if (kind == EPI_FMAT_ROBUST_LMEDS) {
        /* the h-th smallest, h = floor((n + 8) / 2) */
        const size_t h = (n_obs + 8) / 2;
        size_t below = 0;
        for (i = 0; i < n_obs; i++)
            below += err[i] < score * (1 - 1e-9);
        ck_assert_uint_le(below, h - 1);
        below = 0;
        for (i = 0; i < n_obs; i++)
            below += err[i] <= score * (1 + 1e-9);
        ck_assert_uint_ge(below, h);
    } else {
        for (i = 0; i < n_obs; i++)
            expect += err[i] < t * t ? err[i] : t * t;
        ck_assert_double_eq_tol(score, expect, 1e-9 * expect);
    }
    epi_fmat_free(e);
}
END_TEST

START_TEST(noisy_recovery)
{
    /* sigma = 1 px, 30% and 50% mismatches: the mask finds nearly all
     * inliers and F is close to the outlier-free estimate */
    const int heavy = _i % 2, sc = _i / 2 ? EPI_SYNTH_RANDOM : EPI_SYNTH_SPHERE;
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 17), *p = epi_fmat_create();
    double F[9], Fc[9], nx1[2 * NMAX], nx2[2 * NMAX], C[81], tr = 0;
    unsigned char mask[NMAX];
    size_t i, j = 0, found = 0, wrong = 0, n_in;
    epi_synth_make(&scene, sc, 1200.0);
    n_in = scene.n;
    make_data(sc, 1.0, heavy ? n_in : (size_t)(0.43 * (double)n_in), 10.0, 41 + (uint64_t)_i);
    for (i = 0; i < n_obs; i++)
        if (truth[i]) {
            memcpy(nx1 + 2 * j, ox1 + 2 * i, 2 * sizeof(double));
            memcpy(nx2 + 2 * j, ox2 + 2 * i, 2 * sizeof(double));
            j++;
        }
    ck_assert_int_ge(epi_fmat_estimate(p, nx1, nx2, n_in, Fc), 0);
    ck_assert_int_eq(epi_fmat_covariance(p, C), EPI_OK);
    for (i = 0; i < 9; i++)
        tr += C[10 * i];
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_OK);
    for (i = 0; i < n_obs; i++) {
        found += mask[i] && truth[i];
        wrong += mask[i] && !truth[i];
    }
    ck_assert_msg((double)found >= 0.95 * (double)n_in, "%zu of %zu inliers found", found, n_in);
    ck_assert_uint_eq(wrong, 0); /* every mismatch is 10 px off */
    ck_assert_msg(epi_t_fdist(F, Fc) <= 0.5 * sqrt(tr), "|F - F_clean| %g vs standard deviation %g",
                  epi_t_fdist(F, Fc), sqrt(tr));
    epi_fmat_free(e);
    epi_fmat_free(p);
}
END_TEST

START_TEST(no_self_confirming_misses)
{
    /* An inlier whose noise puts it near t must not be pushed out by a fit
     * that leaves it out and so moves further away from it. Over 200 noise
     * draws with sigma = 1 px, as many uniform mismatches as inliers and
     * t = 3 px (_i: the scene), count the inliers ours misses that the
     * outlier-free EFNS puts within 0.9 t: missing those is ours, not the
     * threshold's. The first version, which judged every point of the fit
     * by its deleted residual, missed 11 (sphere) and 8 (random scene) of
     * them in the 200 calls; the current one 0 and 1. */
    const int sc = _i ? EPI_SYNTH_RANDOM : EPI_SYNTH_SPHERE;
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 5), *p = epi_fmat_create();
    double F[9], Fc[9], nx1[2 * NMAX], nx2[2 * NMAX];
    unsigned char mask[NMAX];
    size_t i, j, n_in, missed_near = 0;
    int rep;
    const int reps = 200;
    for (rep = 0; rep < reps; rep++) {
        epi_synth_make(&scene, sc, 1200.0);
        n_in = scene.n;
        make_data(sc, 1.0, n_in, 0.0, 900 + (uint64_t)rep);
        for (i = 0, j = 0; i < n_obs; i++)
            if (truth[i]) {
                memcpy(nx1 + 2 * j, ox1 + 2 * i, 2 * sizeof(double));
                memcpy(nx2 + 2 * j, ox2 + 2 * i, 2 * sizeof(double));
                j++;
            }
        ck_assert_int_ge(epi_fmat_estimate(p, nx1, nx2, n_in, Fc), 0);
        ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
        ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_OK);
        for (i = 0; i < n_obs; i++) {
            if (truth[i] && !mask[i] && sampson_dist(Fc, ox1 + 2 * i, ox2 + 2 * i) <= 0.9 * 3.0)
                missed_near++;
            if (mask[i]) /* and every inlier within t */
                ck_assert_double_le(sampson_dist(F, ox1 + 2 * i, ox2 + 2 * i), 3.0 * (1.0 + 1e-9));
        }
    }
    ck_assert_msg(missed_near <= 3, "scene %d: %zu inliers within 0.9 t of the outlier-free F missed in %d calls",
                  sc, missed_near, reps);
    epi_fmat_free(e);
    epi_fmat_free(p);
}
END_TEST

/* ---------------------------------------------------------------- determinism */

START_TEST(same_seed_same_result)
{
    /* the generator is reset from EPI_FMAT_SEED at every estimate: repeated
     * and interleaved calls on two handles give bit-identical F and masks */
    epi_fmat *a = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 77), *b = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 77);
    double F1[9], F2[9], F3[9], dummy[9], t1, t2;
    unsigned char m1[NMAX], m2[NMAX], m3[NMAX];
    make_data(EPI_SYNTH_RANDOM, 1.0, 100, 0.0, 51);
    ck_assert_int_ge(epi_fmat_estimate(a, ox1, ox2, n_obs, F1), 0);
    epi_fmat_inliers(a, m1, n_obs);
    epi_fmat_get_info(a, EPI_FMAT_INFO_TRIALS, &t1);
    /* other work on a in between */
    epi_fmat_set_param(a, EPI_FMAT_SEED, 5);
    ck_assert_int_ge(epi_fmat_estimate(a, ox1, ox2, n_obs, dummy), 0);
    epi_fmat_set_param(a, EPI_FMAT_SEED, 77);
    ck_assert_int_ge(epi_fmat_estimate(b, ox1, ox2, n_obs, F2), 0);
    epi_fmat_inliers(b, m2, n_obs);
    ck_assert_int_ge(epi_fmat_estimate(a, ox1, ox2, n_obs, F3), 0);
    epi_fmat_inliers(a, m3, n_obs);
    epi_fmat_get_info(a, EPI_FMAT_INFO_TRIALS, &t2);
    ck_assert(memcmp(F1, F2, sizeof F1) == 0 && memcmp(F1, F3, sizeof F1) == 0);
    ck_assert(memcmp(m1, m2, n_obs) == 0 && memcmp(m1, m3, n_obs) == 0);
    ck_assert(t1 == t2);
    epi_fmat_free(a);
    epi_fmat_free(b);
}
END_TEST

START_TEST(seeds_differ)
{
    /* different seeds draw different samples: the trial counts of the
     * adaptive stop differ for some of eight seeds */
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_RANSAC, 0);
    double F[9], trials[8];
    int k, distinct = 0;
    make_data(EPI_SYNTH_RANDOM, 1.0, 100, 0.0, 61);
    for (k = 0; k < 8; k++) {
        int j, dup = 0;
        epi_fmat_set_param(e, EPI_FMAT_SEED, k + 1);
        ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
        epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &trials[k]);
        for (j = 0; j < k; j++)
            dup |= trials[j] == trials[k];
        distinct += !dup;
    }
    ck_assert_int_ge(distinct, 2);
    epi_fmat_free(e);
}
END_TEST

START_TEST(trial_budget)
{
    /* without adaptive stopping exactly MAX_TRIALS samples are drawn; with
     * it, no more */
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_MSAC, 1);
    double F[9], v;
    make_data(EPI_SYNTH_SPHERE, 0.5, 20, 10.0, 71);
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, 37);
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_ADAPTIVE, 0);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &v);
    ck_assert(v == 37.0);
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_ADAPTIVE, 1);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &v);
    ck_assert(v >= 1.0 && v <= 37.0);
    /* the confidence drives the adaptive count */
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, 100000);
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_CONFIDENCE, 0.5);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &v);
    {
        double v2;
        epi_fmat_set_param(e, EPI_FMAT_ROBUST_CONFIDENCE, 0.999999);
        ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
        epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &v2);
        ck_assert_msg(v2 > v, "confidence 0.999999: %g trials, 0.5: %g", v2, v);
    }
    epi_fmat_free(e);
}
END_TEST

/* ---------------------------------------------------------------- degeneracy */

START_TEST(dominant_plane)
{
    /* 85% of the inliers on one plane, 30% mismatches: with the check, the
     * samples found H-degenerate are counted, the points off the plane are
     * kept and F is close to the truth; without it nothing is counted */
    epi_synth_rng r;
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 3);
    double rot[3] = { 0.02, -0.25, 0.03 }, t[3], C2[3] = { 2.5, 0.2, 0.4 }, F[9], dg = -1, Fc[9], C[81], tr = 0;
    double nx1[2 * NMAX], nx2[2 * NMAX];
    unsigned char mask[NMAX];
    size_t i, n_in = 200, off_kept = 0, off_total = 0, j = 0;
    epi_fmat *p = epi_fmat_create();
    epi_synth_make(&scene, EPI_SYNTH_RANDOM, 1200.0);
    epi_synth_seed(&r, 81);
    for (i = 0; i < n_in; i++) {
        double *X = scene.X + 3 * i;
        X[0] = -2.0 + 4.0 * epi_synth_uniform(&r);
        X[1] = -2.0 + 4.0 * epi_synth_uniform(&r);
        X[2] = i < 170 ? 10.0 + 0.2 * X[0] : 8.0 + 4.0 * epi_synth_uniform(&r);
    }
    scene.n = n_in;
    {
        /* camera 2 at C2, t = -R C2 (as epi_synth_make does) */
        double th = sqrt(rot[0] * rot[0] + rot[1] * rot[1] + rot[2] * rot[2]), k[3], R[9], c, s, v, tn = 0;
        int a;
        for (a = 0; a < 3; a++)
            k[a] = rot[a] / th;
        c = cos(th); s = sin(th); v = 1 - c;
        R[0] = c + k[0] * k[0] * v; R[1] = k[0] * k[1] * v - k[2] * s; R[2] = k[0] * k[2] * v + k[1] * s;
        R[3] = k[1] * k[0] * v + k[2] * s; R[4] = c + k[1] * k[1] * v; R[5] = k[1] * k[2] * v - k[0] * s;
        R[6] = k[2] * k[0] * v - k[1] * s; R[7] = k[2] * k[1] * v + k[0] * s; R[8] = c + k[2] * k[2] * v;
        for (a = 0; a < 3; a++) {
            t[a] = -(R[3 * a] * C2[0] + R[3 * a + 1] * C2[1] + R[3 * a + 2] * C2[2]);
            tn += t[a] * t[a];
        }
        for (a = 0; a < 3; a++)
            t[a] /= sqrt(tn);
        for (i = 0; i < 3 * n_in; i++)
            scene.X[i] /= sqrt(tn);
    }
    epi_synth_project(&scene, rot, t);
    epi_synth_noisy(&scene, &r, 0.5, nx1, nx2);
    ck_assert_int_ge(epi_fmat_estimate(p, nx1, nx2, n_in, Fc), 0); /* the outlier-free estimate */
    ck_assert_int_eq(epi_fmat_covariance(p, C), EPI_OK);
    for (i = 0; i < 9; i++)
        tr += C[10 * i];
    /* mix in 86 mismatches (30%) at every fourth position up to the end */
    n_obs = n_in + 86;
    for (i = 0; i < n_obs; i++) {
        truth[i] = !(i % 3 == 1 && i / 3 < 86);
        if (truth[i]) {
            memcpy(ox1 + 2 * i, nx1 + 2 * j, 2 * sizeof(double));
            memcpy(ox2 + 2 * i, nx2 + 2 * j, 2 * sizeof(double));
            j++;
        } else {
            do {
                ox1[2 * i] = 600.0 * epi_synth_uniform(&r);
                ox1[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
                ox2[2 * i] = 600.0 * epi_synth_uniform(&r);
                ox2[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
            } while (sampson_dist(scene.F, ox1 + 2 * i, ox2 + 2 * i) < 10.0);
        }
    }
    ck_assert_uint_eq(j, n_in);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_DEGENERATE_SAMPLES, &dg), EPI_OK);
    ck_assert_msg(dg >= 1.0, "no H-degenerate sample found");
    epi_fmat_inliers(e, mask, n_obs);
    for (i = 0, j = 0; i < n_obs; i++)
        if (truth[i]) {
            if (j >= 170) {
                off_total++;
                off_kept += mask[i];
            }
            j++;
        }
    ck_assert_msg(off_kept >= off_total - 2, "%zu of %zu points off the plane kept", off_kept, off_total);
    ck_assert_msg(epi_t_fdist(F, Fc) <= sqrt(tr), "|F - F_clean| %g, sd %g", epi_t_fdist(F, Fc), sqrt(tr));
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_DEGENERACY_CHECK, 0);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_DEGENERATE_SAMPLES, &dg), EPI_OK);
    ck_assert(dg == 0.0);
    epi_fmat_free(e);
    epi_fmat_free(p);
}
END_TEST

START_TEST(planar_inliers_warn)
{
    /* all inliers on one plane (noisy), mismatches around: the homography
     * test on the inliers warns */
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 4);
    double F[9], pref = 0;
    epi_synth_rng r;
    size_t i;
    epi_synth_make(&scene, EPI_SYNTH_TWO_PLANES, 1200.0);
    scene.n = 50; /* one plane: the grid columns u < 0 come first */
    epi_synth_seed(&r, 91);
    epi_synth_noisy(&scene, &r, 0.5, ox1, ox2);
    for (i = 50; i < 70; i++) {
        ox1[2 * i] = 600.0 * epi_synth_uniform(&r);
        ox1[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
        ox2[2 * i] = 600.0 * epi_synth_uniform(&r);
        ox2[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
    }
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, 70, F), EPI_W_HOMOGRAPHY);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &pref), EPI_OK);
    ck_assert(pref == 1.0);
    epi_fmat_free(e);
}
END_TEST

/* ---------------------------------------------------------------- limits */

START_TEST(robust_off_defaults)
{
    /* EPI_FMAT_ROBUST = NONE: all inliers, no trials, no robust score */
    epi_fmat *e = epi_fmat_create();
    double F[9], v = -1;
    unsigned char mask[NMAX];
    size_t i;
    ck_assert_int_eq(epi_fmat_get_param(e, EPI_FMAT_ROBUST, &v), EPI_OK);
    ck_assert(v == EPI_FMAT_ROBUST_NONE);
    make_data(EPI_SYNTH_SPHERE, 0.5, 0, 0.0, 101);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, n_obs, F), EPI_OK);
    memset(mask, 7, sizeof mask);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_OK);
    for (i = 0; i < n_obs; i++)
        ck_assert_int_eq(mask[i], 1);
    ck_assert_int_eq(mask[n_obs], 7);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &v), EPI_OK);
    ck_assert(v == (double)n_obs);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert(v == 0.0);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_DEGENERATE_SAMPLES, &v), EPI_OK);
    ck_assert(v == 0.0);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_SCORE, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_ROBUST_THRESHOLD, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_fmat_get_info(e, (epi_fmat_info)216, &v), EPI_E_INVALID_ARG);
    epi_fmat_free(e);
}
END_TEST

START_TEST(robust_parameters)
{
    /* bounds, defaults, and rejected values that keep the old one */
    static const struct {
        int key;
        double def, bad[4];
    } spec[] = {
        { EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_NONE, { -1, 5, 1.5, NAN } },
        { EPI_FMAT_ROBUST_THRESHOLD, 3.0, { 0, -1, NAN, INFINITY } },
        { EPI_FMAT_ROBUST_CONFIDENCE, 0.999, { -0.1, 1.5, NAN, INFINITY } },
        { EPI_FMAT_ROBUST_MAX_TRIALS, 100000, { 0, 1.5, -3, 2e9 } },
        { EPI_FMAT_ROBUST_ADAPTIVE, 1, { 2, 0.5, -1, NAN } },
        { EPI_FMAT_SEED, 0, { -1, 0.5, 9007199254740992.0, NAN } },
        { EPI_FMAT_ROBUST_DEGENERACY_CHECK, 1, { 2, 0.5, -1, NAN } },
    };
    epi_fmat *e = epi_fmat_create();
    size_t k;
    int b;
    for (k = 0; k < sizeof spec / sizeof spec[0]; k++) {
        double lo, hi, v;
        ck_assert_int_eq(epi_fmat_param_bounds((epi_fmat_param)spec[k].key, &lo, &hi), EPI_OK);
        ck_assert_int_eq(epi_fmat_get_param(e, (epi_fmat_param)spec[k].key, &v), EPI_OK);
        ck_assert_msg(v == spec[k].def, "key %d default %g", spec[k].key, v);
        ck_assert(lo <= v && v <= hi);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)spec[k].key, lo), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)spec[k].key, hi), EPI_OK);
        for (b = 0; b < 4; b++)
            ck_assert_msg(epi_fmat_set_param(e, (epi_fmat_param)spec[k].key, spec[k].bad[b]) == EPI_E_INVALID_ARG,
                          "key %d accepted %g", spec[k].key, spec[k].bad[b]);
        ck_assert_int_eq(epi_fmat_get_param(e, (epi_fmat_param)spec[k].key, &v), EPI_OK);
        ck_assert(v == hi);
    }
    for (b = 110; b < 120; b++)
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)b, 0), EPI_E_INVALID_ARG);
    for (b = 127; b < 150; b++)
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)b, 0), EPI_E_INVALID_ARG);
    epi_fmat_free(e);
}
END_TEST

START_TEST(inliers_bad_arguments)
{
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 1);
    double F[9];
    unsigned char mask[NMAX];
    make_data(EPI_SYNTH_SPHERE, 0.5, 20, 10.0, 111);
    ck_assert_int_eq(epi_fmat_inliers(NULL, mask, n_obs), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_E_NO_RESULT);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, n_obs, F), 0);
    ck_assert_int_eq(epi_fmat_inliers(e, NULL, n_obs), EPI_E_INVALID_ARG);
    memset(mask, 9, sizeof mask);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs - 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs + 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(mask[0], 9);
    /* a failed estimate leaves no result */
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, 7, F), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, n_obs), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, 7), EPI_E_NO_RESULT);
    epi_fmat_free(e);
}
END_TEST

START_TEST(eight_points)
{
    /* the minimum n = 8 works with every robust kind on clean data: all 8
     * are inliers (with so few points no deletion test applies) */
    const int kind = robust_kinds[_i];
    epi_fmat *e = robust_handle(kind, 1);
    double F[9], v;
    unsigned char mask[8];
    size_t i;
    make_data(EPI_SYNTH_SPHERE, 0.5, 0, 0.0, 141);
    ck_assert_int_ge(epi_fmat_estimate(e, ox1, ox2, 8, F), 0);
    ck_assert_int_eq(epi_fmat_inliers(e, mask, 8), EPI_OK);
    for (i = 0; i < 8; i++)
        ck_assert_int_eq(mask[i], 1);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &v), EPI_OK);
    ck_assert(v == 8.0);
    epi_fmat_free(e);
}
END_TEST

START_TEST(too_few_inliers)
{
    /* random points only: no F has 8 inliers within 0.01 px, so the
     * estimate fails with EPI_E_DEGENERATE and leaves F_out untouched */
    epi_fmat *e = robust_handle(_i == 0 ? EPI_FMAT_ROBUST_LO_RANSAC : EPI_FMAT_ROBUST_RANSAC, 1);
    epi_synth_rng r;
    double F[9], v;
    size_t i;
    epi_synth_seed(&r, 121);
    for (i = 0; i < 60; i++) {
        ox1[2 * i] = 600.0 * epi_synth_uniform(&r);
        ox1[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
        ox2[2 * i] = 600.0 * epi_synth_uniform(&r);
        ox2[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
    }
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_THRESHOLD, 0.01);
    epi_fmat_set_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, 200);
    epi_t_fill(F, 9, -3.0);
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, 60, F), EPI_E_DEGENERATE);
    ck_assert(epi_t_all_equal(F, 9, -3.0));
    ck_assert_str_ne(epi_fmat_last_message(e), "");
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_INLIERS, &v), EPI_E_NO_RESULT);
    /* the bad-input checks of epi_fmat_estimate still come first */
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, 7, F), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_fmat_estimate(e, NULL, ox2, 60, F), EPI_E_INVALID_ARG);
    ox1[3] = NAN;
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, 60, F), EPI_E_NONFINITE);
    ck_assert(epi_t_all_equal(F, 9, -3.0));
    epi_fmat_free(e);
}
END_TEST

START_TEST(robust_with_every_method)
{
    /* robust estimation works with every refit method; the method used is
     * reported as without it */
    static const int methods[9] = { EPI_FMAT_METHOD_LS, EPI_FMAT_METHOD_TAUBIN, EPI_FMAT_METHOD_ML_SVD,
                                    EPI_FMAT_METHOD_ML_OPTIMAL, EPI_FMAT_METHOD_LM7, EPI_FMAT_METHOD_CFNS,
                                    EPI_FMAT_METHOD_EFNS, EPI_FMAT_METHOD_HYBRID, EPI_FMAT_METHOD_GOLD_STANDARD };
    epi_fmat *e = robust_handle(EPI_FMAT_ROBUST_LO_RANSAC, 2);
    double F[9], v;
    unsigned char mask[NMAX];
    size_t i;
    make_data(EPI_SYNTH_SPHERE, 0.0, 40, 20.0, 131);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, methods[_i]);
    ck_assert_int_eq(epi_fmat_estimate(e, ox1, ox2, n_obs, F), EPI_OK);
    ck_assert_msg(epi_t_fdist(F, scene.F) <= 1e-8, "method %d: %g", methods[_i], epi_t_fdist(F, scene.F));
    epi_fmat_inliers(e, mask, n_obs);
    for (i = 0; i < n_obs; i++)
        ck_assert_int_eq(mask[i], truth[i]);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_METHOD_USED, &v), EPI_OK);
    if (methods[_i] != EPI_FMAT_METHOD_HYBRID && methods[_i] != EPI_FMAT_METHOD_GOLD_STANDARD)
        ck_assert(v == methods[_i]);
    if (methods[_i] == EPI_FMAT_METHOD_GOLD_STANDARD)
        ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_REPROJECTION_ERROR, &v), EPI_OK);
    epi_fmat_free(e);
}
END_TEST

static Suite *robust_suite(void)
{
    Suite *s = suite_create("robust");
    TCase *core = tcase_create("core"), *det = tcase_create("determinism"), *deg = tcase_create("degeneracy"),
          *lim = tcase_create("limits");
    tcase_set_timeout(core, 120);
    tcase_set_timeout(deg, 120);
    tcase_add_loop_test(core, seven_point_exact, 0, 6);
    tcase_add_test(core, seven_point_bad_input);
    tcase_add_loop_test(core, exact_recovery_with_outliers, 0, 16);
    tcase_add_loop_test(core, refit_is_the_plain_estimate_on_the_inliers, 0, 2);
    tcase_add_loop_test(core, threshold_semantics, 0, 12);
    tcase_add_loop_test(core, robust_score_definition, 0, 4);
    tcase_add_loop_test(core, noisy_recovery, 0, 4);
    tcase_add_loop_test(core, no_self_confirming_misses, 0, 2);
    tcase_add_loop_test(core, robust_with_every_method, 0, 9);
    tcase_add_test(det, same_seed_same_result);
    tcase_add_test(det, seeds_differ);
    tcase_add_test(det, trial_budget);
    tcase_add_test(deg, dominant_plane);
    tcase_add_test(deg, planar_inliers_warn);
    tcase_add_test(lim, robust_off_defaults);
    tcase_add_test(lim, robust_parameters);
    tcase_add_test(lim, inliers_bad_arguments);
    tcase_add_loop_test(lim, too_few_inliers, 0, 2);
    tcase_add_loop_test(lim, eight_points, 0, 4);
    suite_add_tcase(s, core);
    suite_add_tcase(s, det);
    suite_add_tcase(s, deg);
    suite_add_tcase(s, lim);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(robust_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
