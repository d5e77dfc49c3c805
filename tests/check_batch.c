/* SPDX-License-Identifier: BSD-3-Clause */
/* epi_fmat_estimate_batch on the public API: every pair equals the single
 * estimate with the documented per-pair seed, results are bit-identical for
 * any worker count, a bad pair fails alone (its outputs untouched, the
 * handle's message names it), and the handle holds no result afterwards. */
#include <check.h>
#include <stdlib.h>
#include <string.h>

#include "synth.h"
#include "testutil.h"

#define NPAIRS 48
#define NMAX 512

static double *bx1, *bx2;
static size_t offsets[NPAIRS + 1];

/* pair k: a sphere scene with its own noise, the first m points, 30% of
 * x2 replaced by uniform points of the 600 x 600 image */
static void make_batch(void)
{
    epi_synth_scene sc;
    epi_synth_rng r;
    double nx1[2 * NMAX], nx2[2 * NMAX];
    size_t k, i;
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    bx1 = (double *)malloc(sizeof(double) * 2 * NMAX * NPAIRS);
    bx2 = (double *)malloc(sizeof(double) * 2 * NMAX * NPAIRS);
    ck_assert(bx1 != NULL && bx2 != NULL);
    offsets[0] = 0;
    for (k = 0; k < NPAIRS; k++) {
        size_t m = 40 + (k * 37) % (sc.n - 40), o = offsets[k];
        epi_synth_seed(&r, 1000 + k);
        epi_synth_noisy(&sc, &r, 1.0, nx1, nx2);
        for (i = 0; i < m; i++) {
            bx1[2 * (o + i)] = nx1[2 * i];
            bx1[2 * (o + i) + 1] = nx1[2 * i + 1];
            if (epi_synth_uniform(&r) < 0.3) {
                bx2[2 * (o + i)] = 600.0 * epi_synth_uniform(&r);
                bx2[2 * (o + i) + 1] = 600.0 * epi_synth_uniform(&r);
            } else {
                bx2[2 * (o + i)] = nx2[2 * i];
                bx2[2 * (o + i) + 1] = nx2[2 * i + 1];
            }
        }
        offsets[k + 1] = o + m;
    }
}

static epi_fmat *robust_handle(double seed)
{
    epi_fmat *est = epi_fmat_create();
    ck_assert_ptr_nonnull(est);
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_SEED, seed), EPI_OK);
    return est;
}

typedef struct batch_out {
    double F[9 * NPAIRS];
    epi_status st[NPAIRS];
    unsigned char mask[NMAX * NPAIRS];
    double res[NPAIRS];
} batch_out;

static void run_batch(epi_fmat *est, int threads, batch_out *o)
{
    memset(o, 0xA5, sizeof *o);
    ck_assert_int_eq(epi_fmat_estimate_batch(est, bx1, bx2, offsets, NPAIRS, threads, o->F, o->st, o->mask, o->res),
                     EPI_OK);
}

START_TEST(pairs_equal_single_calls)
{
    const double seed = 9007199254740991.0 - 5.0; /* seed + k wraps around 2^53 within the batch */
    epi_fmat *est = robust_handle(seed), *one = robust_handle(0);
    static batch_out o;
    size_t k;
    make_batch();
    run_batch(est, 1, &o);
    for (k = 0; k < NPAIRS; k++) {
        const size_t off = offsets[k], m = offsets[k + 1] - off;
        double F[9], res;
        unsigned char mask[NMAX];
        const double sk = (double)(((uint64_t)seed + k) & ((((uint64_t)1) << 53) - 1));
        epi_status st;
        ck_assert_int_eq(epi_fmat_set_param(one, EPI_FMAT_SEED, sk), EPI_OK);
        st = epi_fmat_estimate(one, bx1 + 2 * off, bx2 + 2 * off, m, F);
        ck_assert_int_eq(o.st[k], st);
        ck_assert_int_ge(st, 0);
        ck_assert_int_eq(epi_fmat_inliers(one, mask, m), EPI_OK);
        ck_assert_int_eq(epi_fmat_get_info(one, EPI_FMAT_INFO_RESIDUAL, &res), EPI_OK);
        ck_assert_msg(memcmp(F, o.F + 9 * k, sizeof F) == 0, "pair %zu: F differs from the single call", k);
        ck_assert_msg(memcmp(mask, o.mask + off, m) == 0, "pair %zu: mask differs", k);
        ck_assert_msg(memcmp(&res, &o.res[k], sizeof res) == 0, "pair %zu: residual differs", k);
    }
    /* the handle holds no result and has nothing to say */
    {
        double v;
        ck_assert_int_eq(epi_fmat_get_info(est, EPI_FMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
        ck_assert_str_eq(epi_fmat_last_message(est), "");
    }
    epi_fmat_free(est);
    epi_fmat_free(one);
    free(bx1);
    free(bx2);
}
END_TEST

START_TEST(threads_bit_identical)
{
    static batch_out a, b;
    static const int counts[] = { 0, 2, 3, 8, EPI_BATCH_MAX_THREADS };
    epi_fmat *est = robust_handle(42);
    size_t c;
    make_batch();
    run_batch(est, 1, &a);
    for (c = 0; c < sizeof counts / sizeof counts[0]; c++) {
        run_batch(est, counts[c], &b);
        ck_assert_msg(memcmp(a.F, b.F, sizeof a.F) == 0, "F differs with %d threads", counts[c]);
        ck_assert_msg(memcmp(a.st, b.st, sizeof a.st) == 0, "statuses differ with %d threads", counts[c]);
        ck_assert_msg(memcmp(a.mask, b.mask, offsets[NPAIRS]) == 0, "masks differ with %d threads", counts[c]);
        ck_assert_msg(memcmp(a.res, b.res, sizeof a.res) == 0, "residuals differ with %d threads", counts[c]);
    }
    /* the seed matters: another seed changes some pair's result */
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_SEED, 43), EPI_OK);
    run_batch(est, 2, &b);
    ck_assert(memcmp(a.F, b.F, sizeof a.F) != 0);
    epi_fmat_free(est);
    free(bx1);
    free(bx2);
}
END_TEST

START_TEST(bad_pairs_fail_alone)
{
    static batch_out good, o;
    epi_fmat *est = robust_handle(7);
    const size_t nan_pair = 9, empty_pair = 5, short_pair = 20;
    size_t k;
    make_batch();
    run_batch(est, 2, &good);
    /* pair 9 gets a NaN; pair 5 loses all its points, pair 20 all but 7 */
    bx1[2 * offsets[nan_pair] + 1] = NAN;
    /* the data stay in place: pair 6 (21) starts where pair 5 (20) now ends */
    offsets[empty_pair + 1] = offsets[empty_pair];
    offsets[short_pair + 1] = offsets[short_pair] + 7;
    memset(&o, 0xA5, sizeof o);
    ck_assert_int_eq(epi_fmat_estimate_batch(est, bx1, bx2, offsets, NPAIRS, 2, o.F, o.st, o.mask, o.res), EPI_OK);
    ck_assert_int_eq(o.st[nan_pair], EPI_E_NONFINITE);
    ck_assert_int_eq(o.st[empty_pair], EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(o.st[short_pair], EPI_E_TOO_FEW_POINTS);
    for (k = 0; k < NPAIRS; k++) {
        const unsigned char *fb = (const unsigned char *)(o.F + 9 * k);
        size_t i;
        if (o.st[k] >= 0)
            continue;
        for (i = 0; i < 9 * sizeof(double); i++)
            ck_assert_msg(fb[i] == 0xA5, "pair %zu: F written on failure", k);
    }
    /* pairs whose data did not change give what they gave before */
    for (k = 0; k < NPAIRS; k++)
        if (k != nan_pair && k != empty_pair && k != empty_pair + 1 && k != short_pair && k != short_pair + 1) {
            ck_assert_int_eq(o.st[k], good.st[k]);
            ck_assert(memcmp(o.F + 9 * k, good.F + 9 * k, 9 * sizeof(double)) == 0);
        }
    /* the message counts the failures and names the first */
    ck_assert_msg(strstr(epi_fmat_last_message(est), "pair 5 ") != NULL, "message: %s", epi_fmat_last_message(est));
    ck_assert_msg(strstr(epi_fmat_last_message(est), "failed") != NULL, "message: %s", epi_fmat_last_message(est));
    epi_fmat_free(est);
    free(bx1);
    free(bx2);
}
END_TEST

START_TEST(optional_outputs_and_empty_batch)
{
    static batch_out a, b;
    epi_fmat *est = robust_handle(3);
    size_t zero = 0;
    make_batch();
    run_batch(est, 1, &a);
    memset(&b, 0xA5, sizeof b);
    ck_assert_int_eq(epi_fmat_estimate_batch(est, bx1, bx2, offsets, NPAIRS, 2, b.F, b.st, NULL, NULL), EPI_OK);
    ck_assert(memcmp(a.F, b.F, sizeof a.F) == 0);
    /* no pairs: valid, nothing written */
    ck_assert_int_eq(epi_fmat_estimate_batch(est, NULL, NULL, &zero, 0, 2, b.F, b.st, NULL, NULL), EPI_OK);
    /* without robust estimation every point is an inlier */
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_NONE), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate_batch(est, bx1, bx2, offsets, 3, 2, b.F, b.st, b.mask, NULL), EPI_OK);
    ck_assert_int_ge(b.st[0], 0);
    ck_assert_uint_eq(b.mask[0], 1);
    ck_assert_uint_eq(b.mask[offsets[3] - 1], 1);
    epi_fmat_free(est);
    free(bx1);
    free(bx2);
}
END_TEST

static Suite *batch_suite(void)
{
    Suite *s = suite_create("batch");
    TCase *tc = tcase_create("batch");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, pairs_equal_single_calls);
    tcase_add_test(tc, threads_bit_identical);
    tcase_add_test(tc, bad_pairs_fail_alone);
    tcase_add_test(tc, optional_outputs_and_empty_batch);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed;
    SRunner *sr = srunner_create(batch_suite());
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
