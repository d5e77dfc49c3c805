/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The bad-input matrix of epi_fmat_estimate_batch: NULL arguments, worker
 * counts out of range, offsets that do not start at 0, decrease (pairs
 * that would overlap) or overflow, and aliased outputs. Each cell asserts
 * the documented status, a message, and that no output was written.
 * Public API only, linked against the shared library.
 */
#include <stdint.h>
#include <stdlib.h>

#include "rel_util.h"

#define NP 3

static epi_synth_scene sc;
static double x1[2 * 1024], x2[2 * 1024];
static double F[9 * NP], res[NP];
static epi_status st[NP];
static unsigned char mask[1024];
static size_t off[NP + 1];
static epi_fmat *est;

static void setup(void)
{
    size_t k;
    est = epi_fmat_create();
    ck_assert_ptr_nonnull(est);
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    memcpy(x1, sc.x1, sizeof(double) * 2 * sc.n);
    memcpy(x2, sc.x2, sizeof(double) * 2 * sc.n);
    for (k = 0; k <= NP; k++)
        off[k] = k * (sc.n / NP);
    rel_fill(F, 9 * NP);
    rel_fill(res, NP);
    memset(st, 0x5A, sizeof st);
    memset(mask, 0x5A, sizeof mask);
}

static void teardown(void)
{
    epi_fmat_free(est);
    est = NULL;
}

static void expect_untouched(void)
{
    size_t i;
    const unsigned char *s = (const unsigned char *)st;
    ck_assert_msg(rel_untouched(F, 9 * NP), "F_out written on failure");
    ck_assert_msg(rel_untouched(res, NP), "residual_out written on failure");
    for (i = 0; i < sizeof st; i++)
        ck_assert_msg(s[i] == 0x5A, "status_out written on failure");
    for (i = 0; i < sizeof mask; i++)
        ck_assert_msg(mask[i] == 0x5A, "mask_out written on failure");
}

static void expect_fail(epi_status want, const double *a, const double *b, const size_t *o, size_t np, int threads,
                        double *Fo, epi_status *so, unsigned char *mo, double *ro)
{
    epi_status s = epi_fmat_estimate_batch(est, a, b, o, np, threads, Fo, so, mo, ro);
    ck_assert_msg(s == want, "status %d (%s), expected %d", s, epi_fmat_last_message(est), want);
    ck_assert_str_ne(epi_fmat_last_message(est), "");
    expect_untouched();
}

/* ================================================================ NULL */

START_TEST(null_handle)
{
    ck_assert_int_eq(epi_fmat_estimate_batch(NULL, x1, x2, off, NP, 1, F, st, mask, res), EPI_E_INVALID_ARG);
    expect_untouched();
}
END_TEST

START_TEST(null_offsets) { expect_fail(EPI_E_INVALID_ARG, x1, x2, NULL, NP, 1, F, st, mask, res); }
END_TEST

START_TEST(null_F_out) { expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, 1, NULL, st, mask, res); }
END_TEST

START_TEST(null_status_out) { expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, 1, F, NULL, mask, res); }
END_TEST

START_TEST(null_x1_with_points) { expect_fail(EPI_E_INVALID_ARG, NULL, x2, off, NP, 1, F, st, mask, res); }
END_TEST

START_TEST(null_x2_with_points) { expect_fail(EPI_E_INVALID_ARG, x1, NULL, off, NP, 1, F, st, mask, res); }
END_TEST

/* ================================================================ threads */

START_TEST(threads_negative) { expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, -1, F, st, mask, res); }
END_TEST

START_TEST(threads_too_many)
{
    expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, EPI_BATCH_MAX_THREADS + 1, F, st, mask, res);
}
END_TEST

/* ================================================================ offsets */

START_TEST(offsets_not_from_zero)
{
    off[0] = 1;
    expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, 1, F, st, mask, res);
}
END_TEST

START_TEST(offsets_decrease)
{
    /* pair 1 would end before it starts: pairs 1 and 2 would overlap */
    off[2] = off[1] - 1;
    expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, 2, F, st, mask, res);
}
END_TEST

START_TEST(offsets_decrease_at_end)
{
    off[NP] = 0;
    expect_fail(EPI_E_INVALID_ARG, x1, x2, off, NP, 2, F, st, mask, res);
}
END_TEST

START_TEST(offsets_overflow)
{
    /* more correspondences than 2 doubles each can address */
    off[NP] = SIZE_MAX / 8;
    expect_fail(EPI_E_OVERFLOW, x1, x2, off, NP, 1, F, st, mask, res);
    off[NP] = SIZE_MAX;
    expect_fail(EPI_E_OVERFLOW, x1, x2, off, NP, 1, F, st, mask, res);
}
END_TEST

START_TEST(npairs_overflow)
{
    /* refused before offsets[npairs] (beyond the array) is read */
    expect_fail(EPI_E_OVERFLOW, x1, x2, off, SIZE_MAX, 1, F, st, mask, res);
    expect_fail(EPI_E_OVERFLOW, x1, x2, off, SIZE_MAX / 72, 1, F, st, mask, res);
}
END_TEST

/* ================================================================ aliasing */

START_TEST(alias_F_is_x1) { expect_fail(EPI_E_ALIASING, x1, x2, off, NP, 1, x1 + 8, st, mask, res); }
END_TEST

START_TEST(alias_residual_in_F)
{
    expect_fail(EPI_E_ALIASING, x1, x2, off, NP, 1, F, st, mask, F + 9);
}
END_TEST

START_TEST(alias_mask_on_status)
{
    expect_fail(EPI_E_ALIASING, x1, x2, off, NP, 1, F, st, (unsigned char *)st, res);
}
END_TEST

START_TEST(alias_status_on_offsets)
{
    size_t o2[NP + 1 + 8];
    memcpy(o2, off, sizeof off);
    ck_assert_int_eq(epi_fmat_estimate_batch(est, x1, x2, o2, NP, 1, F, (epi_status *)o2, mask, res),
                     EPI_E_ALIASING);
    expect_untouched();
}
END_TEST

/* ================================================================ per pair */

START_TEST(bad_pair_is_per_pair)
{
    /* a NaN in pair 1 fails pair 1 only; the call succeeds */
    x2[2 * off[1]] = INFINITY;
    ck_assert_int_eq(epi_fmat_estimate_batch(est, x1, x2, off, NP, 2, F, st, mask, res), EPI_OK);
    ck_assert_int_eq(st[1], EPI_E_NONFINITE);
    ck_assert_int_ge(st[0], 0);
    ck_assert_int_ge(st[2], 0);
    ck_assert(rel_untouched(F + 9, 9));
    ck_assert(rel_untouched(res + 1, 1));
    ck_assert(!rel_untouched(F, 9) && !rel_untouched(F + 18, 9));
}
END_TEST

static Suite *batch_matrix_suite(void)
{
    Suite *s = suite_create("batch_matrix");
    TCase *tc = tcase_create("batch");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, null_handle);
    tcase_add_test(tc, null_offsets);
    tcase_add_test(tc, null_F_out);
    tcase_add_test(tc, null_status_out);
    tcase_add_test(tc, null_x1_with_points);
    tcase_add_test(tc, null_x2_with_points);
    tcase_add_test(tc, threads_negative);
    tcase_add_test(tc, threads_too_many);
    tcase_add_test(tc, offsets_not_from_zero);
    tcase_add_test(tc, offsets_decrease);
    tcase_add_test(tc, offsets_decrease_at_end);
    tcase_add_test(tc, offsets_overflow);
    tcase_add_test(tc, npairs_overflow);
    tcase_add_test(tc, alias_F_is_x1);
    tcase_add_test(tc, alias_residual_in_F);
    tcase_add_test(tc, alias_mask_on_status);
    tcase_add_test(tc, alias_status_on_offsets);
    tcase_add_test(tc, bad_pair_is_per_pair);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed;
    SRunner *sr = srunner_create(batch_matrix_suite());
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
