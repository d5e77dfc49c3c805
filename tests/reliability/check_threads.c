/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Threads: 8 threads, each with its own handles, solve the same 200
 * problems (every method, noisy scenes, some robust with outliers, some
 * full reconstructions) reading the same input arrays, and must get
 * bit-identical results to one thread solving them alone. Run under
 * ThreadSanitizer in CI (.ci/reliability.sh), where any data race - shared
 * mutable state in the library - is a failure even if the results agree.
 */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdlib.h>

#include "rel_util.h"

#define NPROB 200
#define NTHREADS 8
#define NRES 25 /* F (9), status, 14 info values or recon results, the inlier mask's fingerprint */

typedef struct problem {
    size_t n;
    double x1[2 * 512], x2[2 * 512];
    int method, robust, recon;
    double pp[4];
} problem;

typedef struct result {
    double v[NPROB][NRES];
} result;

static problem *probs;

static void make_problems(void)
{
    static epi_synth_scene sc;
    int i;
    probs = (problem *)calloc(NPROB, sizeof *probs);
    ck_assert_ptr_nonnull(probs);
    for (i = 0; i < NPROB; i++) {
        problem *p = &probs[i];
        epi_synth_rng r;
        size_t k;
        epi_synth_make(&sc, i % 3, 800.0 + 10.0 * i);
        epi_synth_seed(&r, 1000 + (uint64_t)i);
        p->n = sc.n;
        epi_synth_noisy(&sc, &r, 0.2 + 0.01 * (i % 50), p->x1, p->x2);
        p->method = i % 9;
        p->robust = (i % 20 == 7) ? 1 + (i / 20) % 4 : 0;
        p->recon = (i % 10 == 3);
        if (p->robust) /* every fifth correspondence an outlier */
            for (k = 0; k < p->n; k += 5) {
                p->x2[2 * k] += 40.0 + 30.0 * epi_synth_uniform(&r);
                p->x2[2 * k + 1] -= 25.0 + 30.0 * epi_synth_uniform(&r);
            }
        p->pp[0] = sc.pp1[0]; p->pp[1] = sc.pp1[1];
        p->pp[2] = sc.pp2[0]; p->pp[3] = sc.pp2[1];
    }
}

static void solve(const problem *p, double *out)
{
    int k;
    memset(out, 0, NRES * sizeof(double));
    if (p->recon) {
        epi_recon *r = epi_recon_create();
        if (r == NULL) {
            out[9] = EPI_E_NO_MEMORY;
            return;
        }
        epi_recon_set_principal_points(r, p->pp, p->pp + 2);
        epi_recon_set_param(r, EPI_RECON_FMAT_METHOD, p->method);
        out[9] = epi_recon_run(r, p->x1, p->x2, p->n);
        if (out[9] >= 0) {
            epi_recon_fundamental(r, out);
            epi_recon_pose(r, out + 10, out + 19);
            epi_recon_get_info(r, EPI_RECON_INFO_F1, out + 22);
            epi_recon_get_info(r, EPI_RECON_INFO_REPROJECTION_ERROR, out + 23);
        }
        epi_recon_free(r);
        return;
    }
    {
        epi_fmat *e = epi_fmat_create();
        if (e == NULL) {
            out[9] = EPI_E_NO_MEMORY;
            return;
        }
        epi_fmat_set_param(e, EPI_FMAT_METHOD, p->method);
        if (p->robust) {
            epi_fmat_set_param(e, EPI_FMAT_ROBUST, p->robust);
            epi_fmat_set_param(e, EPI_FMAT_SEED, 17);
        }
        out[9] = epi_fmat_estimate(e, p->x1, p->x2, p->n, out);
        if (out[9] >= 0)
            for (k = 0; k < 14 && 10 + k < NRES; k++)
                epi_fmat_get_info(e, (epi_fmat_info)(EPI_FMAT_INFO_RESIDUAL + k), out + 10 + k);
        if (out[9] >= 0 && p->robust) {
            /* the mask as sum (i + 1)^2 over the inliers: exact in a double
             * for n <= 512, and two masks that differ almost never agree */
            unsigned char mask[512];
            size_t i;
            if (epi_fmat_inliers(e, mask, p->n) != EPI_OK)
                out[24] = -1.0;
            else
                for (i = 0; i < p->n; i++)
                    out[24] += mask[i] ? (double)((i + 1) * (i + 1)) : 0.0;
        }
        epi_fmat_free(e);
    }
}

static void *worker(void *arg)
{
    result *res = (result *)arg;
    int i;
    for (i = 0; i < NPROB; i++)
        solve(&probs[i], res->v[i]);
    return NULL;
}

START_TEST(threads_bit_identical)
{
    static result ref, res[NTHREADS];
    pthread_t th[NTHREADS];
    int t, i, ok = 0;
    make_problems();
    worker(&ref);
    for (i = 0; i < NPROB; i++)
        ok += ref.v[i][9] >= 0;
    /* most problems are solvable: the comparison is not of failures only */
    ck_assert_msg(ok >= NPROB * 9 / 10, "only %d of %d problems solved", ok, NPROB);
    for (t = 0; t < NTHREADS; t++)
        ck_assert_int_eq(pthread_create(&th[t], NULL, worker, &res[t]), 0);
    for (t = 0; t < NTHREADS; t++)
        ck_assert_int_eq(pthread_join(th[t], NULL), 0);
    for (t = 0; t < NTHREADS; t++)
        for (i = 0; i < NPROB; i++)
            ck_assert_msg(memcmp(ref.v[i], res[t].v[i], sizeof ref.v[i]) == 0,
                          "thread %d, problem %d (method %d%s%s): results differ from one thread", t, i,
                          probs[i].method, probs[i].robust ? ", robust" : "", probs[i].recon ? ", recon" : "");
    free(probs);
}
END_TEST

/* The negative control of the TSan build: two threads write one int
 * without synchronisation. ThreadSanitizer must report it (the ctest
 * rel_threads_tsan_control expects this mode to fail), which shows that
 * the build really is instrumented and that rel_threads could fail. */
static int shared_counter;

static void *racer(void *arg)
{
    int k;
    (void)arg;
    for (k = 0; k < 100000; k++)
        shared_counter++;
    return NULL;
}

static int race_control(void)
{
    pthread_t a, b;
    pthread_create(&a, NULL, racer, NULL);
    pthread_create(&b, NULL, racer, NULL);
    pthread_join(a, NULL);
    pthread_join(b, NULL);
    return shared_counter > 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

int main(int argc, char **argv)
{
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    if (argc > 1 && strcmp(argv[1], "--race-control") == 0)
        return race_control();
    s = suite_create("threads");
    tc = tcase_create("threads");
    tcase_set_timeout(tc, 900);
    tcase_add_test(tc, threads_bit_identical);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
