/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The bad-input matrix of epi_recon_set_cameras and of runs with cameras:
 * one Check test per cell, one ctest per row (rel_cameras_<row>), the
 * statuses of docs/reliability.md, outputs untouched and the old cameras
 * kept on failure. Public API, shared library.
 */
#include <float.h>
#include <stdlib.h>

#include "rel_util.h"

static epi_synth_scene sc;
static double x1[2 * 1024], x2[2 * 1024], out[4096], K1[9], K2[9];
static epi_recon *rec;

static void setup(void)
{
    epi_synth_rng r;
    rec = epi_recon_create();
    ck_assert_ptr_nonnull(rec);
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    epi_synth_seed(&r, 41);
    epi_synth_noisy(&sc, &r, 0.3, x1, x2);
    memset(K1, 0, sizeof K1);
    memset(K2, 0, sizeof K2);
    K1[0] = K1[4] = sc.f1; K1[2] = sc.pp1[0]; K1[5] = sc.pp1[1]; K1[8] = 1;
    K2[0] = K2[4] = sc.f2; K2[2] = sc.pp2[0]; K2[5] = sc.pp2[1]; K2[8] = 1;
    ck_assert_int_eq(epi_recon_set_cameras(rec, K1, K2), EPI_OK);
    rel_fill(out, REL_COUNT(out));
}

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static void teardown(void)
{
    epi_recon_free(rec);
    rec = NULL;
}

/* the cameras in force are still K1, K2: the run gives the reference pose */
static void expect_cameras_kept(void)
{
    epi_recon *ref = epi_recon_create();
    double R[9], t[3], Rr[9], tr[3];
    ck_assert_ptr_nonnull(ref);
    ck_assert_int_eq(epi_recon_set_cameras(ref, K1, K2), EPI_OK);
    ck_assert_int_ge(epi_recon_run(ref, x1, x2, sc.n), 0);
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    epi_recon_pose(ref, Rr, tr);
    epi_recon_pose(rec, R, t);
    ck_assert(memcmp(R, Rr, sizeof R) == 0 && memcmp(t, tr, sizeof t) == 0);
    epi_recon_free(ref);
}

static void expect_run_fail(epi_status want, const double *a, const double *b, size_t n)
{
    double v = REL_SENTINEL;
    epi_status st = epi_recon_run(rec, a, b, n);
    ck_assert_msg(st == want, "status %d (%s), expected %d", st, epi_recon_last_message(rec), want);
    ck_assert_str_ne(epi_recon_last_message(rec), "");
    ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_F1, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_pose(rec, out, out + 9), EPI_E_NO_RESULT);
    ck_assert(rel_untouched(&v, 1) && rel_untouched(out, REL_COUNT(out)));
}

/* ================================================================ null */

START_TEST(null_handle_and_matrices)
{
    ck_assert_int_eq(epi_recon_set_cameras(NULL, K1, K2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_cameras(NULL, NULL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_cameras(rec, NULL, K2), EPI_E_INVALID_ARG);
    ck_assert_str_ne(epi_recon_last_message(rec), "");
    ck_assert_int_eq(epi_recon_set_cameras(rec, K1, NULL), EPI_E_INVALID_ARG);
    expect_cameras_kept();
    /* both NULL unsets: the principal points are needed again */
    ck_assert_int_eq(epi_recon_set_cameras(rec, NULL, NULL), EPI_OK);
    ck_assert_str_eq(epi_recon_last_message(rec), "");
    expect_run_fail(EPI_E_NO_PRINCIPAL_POINT, x1, x2, sc.n);
}
END_TEST

/* ================================================================ nonfinite */

START_TEST(nonfinite_entry)
{
    /* cell _i: entry _i % 9 of K1 (or K2 for _i >= 27) is NaN, +Inf, -Inf */
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    double K[9];
    int which = _i / 27, e = _i % 9;
    memcpy(K, which ? K2 : K1, sizeof K);
    K[e] = bad[(_i / 9) % 3];
    ck_assert_int_eq(which ? epi_recon_set_cameras(rec, K1, K) : epi_recon_set_cameras(rec, K, K2),
                     EPI_E_INVALID_CAMERA);
    ck_assert_ptr_nonnull(strstr(epi_recon_last_message(rec), which ? "K2" : "K1"));
    expect_cameras_kept();
}
END_TEST

START_TEST(nonfinite_points)
{
    x1[5] = NAN;
    expect_run_fail(EPI_E_NONFINITE, x1, x2, sc.n);
    x1[5] = sc.x1[5];
    x2[0] = INFINITY;
    expect_run_fail(EPI_E_NONFINITE, x1, x2, sc.n);
}
END_TEST

/* ================================================================ invalid */

START_TEST(invalid_camera)
{
    /* entry, value: focal lengths not positive, not upper triangular, last
     * row not (0, 0, 1), an inverse that overflows */
    static const struct { int e; double v; } cells[] = {
        { 0, 0.0 }, { 0, -1200.0 }, { 0, -0.0 }, { 4, 0.0 }, { 4, -1.0 }, { 3, 1e-9 }, { 3, -5.0 }, { 6, 1e-3 },
        { 7, -2.0 }, { 8, 0.0 }, { 8, 2.0 }, { 8, -1.0 }, { 8, 1.0 + DBL_EPSILON }, { 0, 1e-310 }, { 4, 4e-320 },
    };
    double K[9];
    int which = _i % 2;
    memcpy(K, which ? K2 : K1, sizeof K);
    K[cells[_i / 2].e] = cells[_i / 2].v;
    ck_assert_int_eq(which ? epi_recon_set_cameras(rec, K1, K) : epi_recon_set_cameras(rec, K, K2),
                     EPI_E_INVALID_CAMERA);
    expect_cameras_kept();
}
END_TEST

START_TEST(extreme_but_valid)
{
    /* accepted matrices at the edges: the run gives a documented status,
     * never NaN as success */
    static const epi_status doc[] = { EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_POINTS_BEHIND, EPI_E_NUMERICAL,
                                      EPI_E_DEGENERATE, EPI_E_PLANAR_SCENE, EPI_E_PURE_ROTATION };
    double K[9], R[9], t[3];
    epi_status st;
    memcpy(K, K1, sizeof K);
    switch (_i) {
    case 0: K[0] = K[4] = 1e-150; break;  /* tiny focal lengths */
    case 1: K[0] = K[4] = 1e150; break;   /* huge ones */
    case 2: K[1] = 1e6; break;            /* huge skew */
    case 3: K[2] = K[5] = 1e15; break;    /* principal point far outside */
    case 4: K[4] = K[0] * 1e-6; break;    /* aspect 1e-6 */
    default: K[1] = -0.0; break;          /* negative zero skew: the ideal camera */
    }
    ck_assert_int_eq(epi_recon_set_cameras(rec, K, K2), EPI_OK);
    st = epi_recon_run(rec, x1, x2, sc.n);
    ck_assert_msg(rel_is_documented(st, doc, REL_COUNT(doc)), "cell %d: status %d (%s)", _i, st,
                  epi_recon_last_message(rec));
    if (st >= 0) {
        ck_assert_int_eq(epi_recon_pose(rec, R, t), EPI_OK);
        ck_assert(all_finite(R, 9) && all_finite(t, 3));
    }
}
END_TEST

/* ================================================================ data */

START_TEST(too_few_and_degenerate)
{
    size_t i;
    expect_run_fail(EPI_E_TOO_FEW_POINTS, x1, x2, 7);
    for (i = 0; i < sc.n; i++) {
        x1[2 * i] = 10; x1[2 * i + 1] = 20;
        x2[2 * i] = 30; x2[2 * i + 1] = 40;
    }
    expect_run_fail(EPI_E_DEGENERATE, x1, x2, sc.n);
}
END_TEST

START_TEST(planar_and_rotation)
{
    const double rot[3] = { 0.02, 0.2, -0.03 }, t0[3] = { 0, 0, 0 };
    size_t n, i;
    epi_synth_rng r;
    epi_synth_project(&sc, rot, t0);
    epi_synth_seed(&r, 42);
    epi_synth_noisy(&sc, &r, 0.3, x1, x2);
    /* answered through the homography (the default), refused without it */
    ck_assert_int_eq(epi_recon_run(rec, x1, x2, sc.n), EPI_W_PURE_ROTATION);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_HOMOGRAPHY_ANSWER, 0), EPI_OK);
    expect_run_fail(EPI_E_PURE_ROTATION, x1, x2, sc.n);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_HOMOGRAPHY_ANSWER, 1), EPI_OK);
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    rel_planar(&sc, x1, x2, &n);
    for (i = 0; i < 2 * n; i++) {
        x1[i] += 0.3 * epi_synth_gauss(&r);
        x2[i] += 0.3 * epi_synth_gauss(&r);
    }
    ck_assert_int_eq(epi_recon_run(rec, x1, x2, n), EPI_W_PLANAR_SCENE);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_HOMOGRAPHY_ANSWER, 0), EPI_OK);
    expect_run_fail(EPI_E_PLANAR_SCENE, x1, x2, n);
}
END_TEST

/* ================================================================ state */

START_TEST(failure_keeps_result_and_cameras)
{
    double bad[9], F[9], F2[9];
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    ck_assert_int_eq(epi_recon_fundamental(rec, F), EPI_OK);
    memcpy(bad, K1, sizeof bad);
    bad[8] = 3;
    ck_assert_int_eq(epi_recon_set_cameras(rec, bad, K2), EPI_E_INVALID_CAMERA);
    /* a refused setter leaves the last result readable */
    ck_assert_int_eq(epi_recon_fundamental(rec, F2), EPI_OK);
    ck_assert(memcmp(F, F2, sizeof F) == 0);
    expect_cameras_kept();
}
END_TEST

START_TEST(overrides_and_restores)
{
    /* the focal method, F1, F2 and the principal points are ignored while
     * cameras are set, and apply again once they are unset */
    double m = -1, pp[4];
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN), EPI_OK); /* no F1, F2 */
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_FOCAL_METHOD_USED, &m), EPI_OK);
    ck_assert(m == EPI_FOCAL_KNOWN);
    ck_assert_int_eq(epi_recon_get_principal_points(rec, pp, pp + 2), EPI_E_NO_PRINCIPAL_POINT);
    ck_assert_int_eq(epi_recon_set_cameras(rec, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_recon_set_principal_points(rec, sc.pp1, sc.pp2), EPI_OK);
    expect_run_fail(EPI_E_INVALID_ARG, x1, x2, sc.n); /* KNOWN without F1, F2 */
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_AUTO), EPI_OK);
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_FOCAL_METHOD_USED, &m), EPI_OK);
    ck_assert(m != EPI_FOCAL_KNOWN);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cameras_matrix");
    SRunner *sr;
    TCase *tc;
    int failed;
    tc = tcase_create("null");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, null_handle_and_matrices);
    suite_add_tcase(s, tc);
    tc = tcase_create("nonfinite");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, nonfinite_entry, 0, 54);
    tcase_add_test(tc, nonfinite_points);
    suite_add_tcase(s, tc);
    tc = tcase_create("invalid");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, invalid_camera, 0, 30);
    tcase_add_loop_test(tc, extreme_but_valid, 0, 6);
    suite_add_tcase(s, tc);
    tc = tcase_create("data");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, too_few_and_degenerate);
    tcase_add_test(tc, planar_and_rotation);
    suite_add_tcase(s, tc);
    tc = tcase_create("state");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, failure_keeps_result_and_cameras);
    tcase_add_test(tc, overrides_and_restores);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
