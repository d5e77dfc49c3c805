/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/batch: throughput of geometric verification (docs/scale.md).
 *
 * P pairs (default 10,000) of N = 500 correspondences, 30% mismatches,
 * sigma = 1 px (the scenes of bench/robust, one seed per pair). Each is
 * verified with LO-RANSAC and the EFNS refit, in four ways, on the same
 * data in the same run:
 *   - a loop of epi_fmat_estimate calls (seed + k per pair: the batch's rule),
 *   - epi_fmat_estimate_batch on 1 thread and on 2 threads,
 *   - OpenCV's findFundamentalMat(USAC_ACCURATE) in a loop (when built with
 *     OpenCV; sequential, same threshold and confidence).
 * It prints pairs per second (wall clock) and the ratios, and checks that
 * the batch's F, statuses, masks and residuals are bit-identical between 1
 * and 2 threads and to the loop (exit 1 if not).
 *
 *     bench/batch/batch [--pairs P] [--n N] [--opencv-pairs Q] [--threads T]
 *
 * Timings on a shared machine are noisy: the ratios within one run count.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#include "robust_scene.h"
#ifdef EPI_BENCH_OPENCV
#  include "opencv_robust.h"
#endif

#define THRESHOLD 3.0
#define CONFIDENCE 0.999

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct outputs {
    double *F, *res;
    epi_status *st;
    unsigned char *mask;
} outputs;

static int outputs_alloc(outputs *o, size_t npairs, size_t total)
{
    o->F = (double *)calloc(9 * npairs, sizeof(double));
    o->res = (double *)calloc(npairs, sizeof(double));
    o->st = (epi_status *)calloc(npairs, sizeof(epi_status));
    o->mask = (unsigned char *)calloc(total, 1);
    return o->F && o->res && o->st && o->mask ? 0 : -1;
}

static void outputs_free(outputs *o)
{
    free(o->F);
    free(o->res);
    free(o->st);
    free(o->mask);
}

static int outputs_equal(const outputs *a, const outputs *b, size_t npairs, size_t total)
{
    return memcmp(a->F, b->F, 9 * npairs * sizeof(double)) == 0 &&
           memcmp(a->res, b->res, npairs * sizeof(double)) == 0 &&
           memcmp(a->st, b->st, npairs * sizeof(epi_status)) == 0 && memcmp(a->mask, b->mask, total) == 0;
}

static uint64_t fnv(const void *p, size_t len, uint64_t h)
{
    const unsigned char *c = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < len; i++)
        h = (h ^ c[i]) * 1099511628211ull;
    return h;
}

static epi_fmat *make_handle(void)
{
    epi_fmat *est = epi_fmat_create();
    if (est == NULL || epi_fmat_set_param(est, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC) != EPI_OK ||
        epi_fmat_set_param(est, EPI_FMAT_ROBUST_THRESHOLD, THRESHOLD) != EPI_OK ||
        epi_fmat_set_param(est, EPI_FMAT_ROBUST_CONFIDENCE, CONFIDENCE) != EPI_OK) {
        fprintf(stderr, "batch: cannot set up the estimator\n");
        exit(2);
    }
    return est;
}

/* the loop of single calls, with the batch's seeds */
static double run_loop(const double *x1, const double *x2, const size_t *off, size_t npairs, outputs *o)
{
    epi_fmat *est = make_handle();
    size_t k;
    double t0 = now();
    for (k = 0; k < npairs; k++) {
        const size_t m = off[k + 1] - off[k];
        epi_fmat_set_param(est, EPI_FMAT_SEED, (double)k);
        o->st[k] = epi_fmat_estimate(est, x1 + 2 * off[k], x2 + 2 * off[k], m, o->F + 9 * k);
        if (o->st[k] >= 0) {
            epi_fmat_inliers(est, o->mask + off[k], m);
            epi_fmat_get_info(est, EPI_FMAT_INFO_RESIDUAL, &o->res[k]);
        }
    }
    t0 = now() - t0;
    epi_fmat_free(est);
    return t0;
}

static double run_batch(const double *x1, const double *x2, const size_t *off, size_t npairs, int threads,
                        outputs *o)
{
    epi_fmat *est = make_handle();
    double t0 = now();
    epi_status st = epi_fmat_estimate_batch(est, x1, x2, off, npairs, threads, o->F, o->st, o->mask, o->res);
    t0 = now() - t0;
    if (st != EPI_OK) {
        fprintf(stderr, "batch: epi_fmat_estimate_batch: %s\n", epi_fmat_last_message(est));
        exit(2);
    }
    epi_fmat_free(est);
    return t0;
}

#ifdef EPI_BENCH_OPENCV
static double run_opencv(const double *x1, const double *x2, const size_t *off, size_t npairs, size_t *failed)
{
    int k, method = -1;
    size_t p;
    double F[9], t0;
    for (k = 0; k < epi_rb_cv_count(); k++)
        if (strcmp(epi_rb_cv_name(k), "OpenCV USAC_ACCURATE") == 0)
            method = k;
    epi_rb_cv_setup(0);
    *failed = 0;
    t0 = now();
    for (p = 0; p < npairs; p++)
        if (epi_rb_cv_find(method, x1 + 2 * off[p], x2 + 2 * off[p], off[p + 1] - off[p], THRESHOLD, CONFIDENCE,
                           100000, F, NULL) != 0)
            ++*failed;
    return now() - t0;
}
#endif

static size_t arg_size(int argc, char **argv, const char *name, size_t def)
{
    int i;
    for (i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return (size_t)strtoull(argv[i + 1], NULL, 10);
    return def;
}

int main(int argc, char **argv)
{
    const size_t npairs = arg_size(argc, argv, "--pairs", 10000), n = arg_size(argc, argv, "--n", 500);
    const int threads = (int)arg_size(argc, argv, "--threads", 2);
    size_t k, total = npairs * n, nfail = 0, cv_pairs = arg_size(argc, argv, "--opencv-pairs", npairs);
    double *x1 = (double *)malloc(2 * total * sizeof(double)), *x2 = (double *)malloc(2 * total * sizeof(double));
    size_t *off = (size_t *)malloc((npairs + 1) * sizeof(size_t));
    outputs loop, one, two;
    double t_loop, t_one, t_two;
    epi_rs_data d;
    int ok;
    if (x1 == NULL || x2 == NULL || off == NULL || outputs_alloc(&loop, npairs, total) ||
        outputs_alloc(&one, npairs, total) || outputs_alloc(&two, npairs, total) || epi_rs_alloc(&d, n)) {
        fprintf(stderr, "batch: out of memory\n");
        return 2;
    }
    for (k = 0; k < npairs; k++) {
        epi_rs_rng r;
        epi_rs_seed(&r, 7000 + k);
        epi_rs_make(&d, 0.3, 1.0, 0.0, &r);
        memcpy(x1 + 2 * n * k, d.x1, 2 * n * sizeof(double));
        memcpy(x2 + 2 * n * k, d.x2, 2 * n * sizeof(double));
        off[k] = n * k;
    }
    off[npairs] = total;
    epi_rs_free(&d);
    if (cv_pairs > npairs)
        cv_pairs = npairs;

    printf("bench/batch: %zu pairs, N = %zu, 30%% mismatches, sigma 1 px; LO-RANSAC + EFNS, threshold %g px, "
           "confidence %g; libepipolar %s\n", npairs, n, THRESHOLD, CONFIDENCE, epi_version_string());
    t_loop = run_loop(x1, x2, off, npairs, &loop);
    t_one = run_batch(x1, x2, off, npairs, 1, &one);
    t_two = run_batch(x1, x2, off, npairs, threads, &two);
    for (k = 0; k < npairs; k++)
        nfail += one.st[k] < 0;
    printf("  %-44s %10.1f pairs/s  (%.2f s)\n", "loop of epi_fmat_estimate", npairs / t_loop, t_loop);
    printf("  %-44s %10.1f pairs/s  (%.2f s)  x%.2f vs the loop\n", "epi_fmat_estimate_batch, 1 thread",
           npairs / t_one, t_one, t_loop / t_one);
    printf("  %-41s %2d %10.1f pairs/s  (%.2f s)  x%.2f vs 1 thread\n", "epi_fmat_estimate_batch, threads =", threads,
           npairs / t_two, t_two, t_one / t_two);
#ifdef EPI_BENCH_OPENCV
    {
        size_t cv_fail;
        double t_cv = run_opencv(x1, x2, off, cv_pairs, &cv_fail);
        printf("  %-44s %10.1f pairs/s  (%.2f s, %zu pairs, %zu failed)  ours on 1 thread x%.2f\n",
               "OpenCV USAC_ACCURATE loop (sequential)", cv_pairs / t_cv, t_cv, cv_pairs, cv_fail,
               (npairs / t_one) / (cv_pairs / t_cv));
        printf("  OpenCV %s\n", epi_rb_cv_version());
    }
#else
    (void)cv_pairs;
    printf("  OpenCV: not built (libopencv-dev not found)\n");
#endif
    ok = outputs_equal(&one, &two, npairs, total) && outputs_equal(&one, &loop, npairs, total);
    printf("  failed pairs: %zu; results hash %016llx; 1 thread = %d threads = loop, bit for bit: %s\n", nfail,
           (unsigned long long)fnv(one.mask, total, fnv(one.F, 9 * npairs * sizeof(double), 1469598103934665603ull)),
           threads, ok ? "yes" : "NO");
    outputs_free(&loop);
    outputs_free(&one);
    outputs_free(&two);
    free(x1);
    free(x2);
    free(off);
    return ok ? 0 : 1;
}
