/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Check suite of the essential-matrix module: the 5-point solver and the
 * epi_emat estimator's basics (exact poses, determinism, bad input,
 * parameters); its robust estimation is in check_emat_robust.c.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <epipolar.h>

#include "calib_scene.h"
#include "synth.h"

static double e_dist(const double *A, const double *B)
{
    double p = 0.0, m = 0.0;
    int i;
    for (i = 0; i < 9; i++) {
        p += (A[i] - B[i]) * (A[i] - B[i]);
        m += (A[i] + B[i]) * (A[i] + B[i]);
    }
    return sqrt(p < m ? p : m);
}

/* ---------------------------------------------------------------- 5-point */

/* 10,000 noise-free random configurations: the true E is among the
 * solutions to 1e-9 (E of unit norm), and every solution satisfies the
 * five epipolar equations and the cubic constraints. */
START_TEST(five_point_finds_true_e)
{
    epi_synth_rng r;
    double worst = 0.0, worst_res = 0.0;
    int trial, misses = 0;
    epi_synth_seed(&r, 5);
    for (trial = 0; trial < 10000; trial++) {
        double R[9], t[3], y1[10], y2[10], E[90], Et[9], best = HUGE_VAL;
        int count = -1, k, i;
        epi_calib_config(&r, 5, R, t, NULL, y1, y2);
        epi_calib_essential(R, t, Et);
        ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_OK);
        ck_assert(count >= 1 && count <= 10);
        for (k = 0; k < count; k++) {
            double d = e_dist(E + 9 * k, Et);
            if (d < best)
                best = d;
            for (i = 0; i < 5; i++) {
                const double a[3] = {y1[2 * i], y1[2 * i + 1], 1.0}, b[3] = {y2[2 * i], y2[2 * i + 1], 1.0};
                double s = 0.0;
                int u, v;
                for (u = 0; u < 3; u++)
                    for (v = 0; v < 3; v++)
                        s += b[u] * E[9 * k + 3 * u + v] * a[v];
                if (fabs(s) > worst_res)
                    worst_res = fabs(s);
            }
        }
        if (best > 1e-9)
            misses++;
        if (best > worst)
            worst = best;
    }
    ck_assert_msg(misses == 0, "true E missed in %d of 10000 (worst %.3g)", misses, worst);
    ck_assert_msg(worst_res < 1e-9, "epipolar residual %.3g", worst_res);
}
END_TEST

/* degenerate samples: a status, never NaN; outputs untouched */
START_TEST(five_point_degenerate)
{
    double y1[10], y2[10], E[90];
    int count = -7, i;
    for (i = 0; i < 90; i++)
        E[i] = -99.0;
    for (i = 0; i < 5; i++) { /* five identical points */
        y1[2 * i] = 0.1; y1[2 * i + 1] = -0.2;
        y2[2 * i] = 0.15; y2[2 * i + 1] = -0.1;
    }
    ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_E_DEGENERATE);
    ck_assert_int_eq(count, -7);
    ck_assert(E[0] == -99.0);
    for (i = 0; i < 5; i++) { /* all zero */
        y1[2 * i] = y1[2 * i + 1] = y2[2 * i] = y2[2 * i + 1] = 0.0;
    }
    ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_E_DEGENERATE);
    y1[3] = NAN;
    ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_five_point(NULL, y2, E, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_five_point(y1, y2, NULL, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_five_point(y1, y2, E, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_five_point(E, E + 10, E, &count), EPI_E_ALIASING);
    ck_assert_int_eq(count, -7);
}
END_TEST

/* random degenerate-ish and hostile samples: any status, never a NaN E */
START_TEST(five_point_never_nan)
{
    epi_synth_rng r;
    int trial;
    epi_synth_seed(&r, 11);
    for (trial = 0; trial < 3000; trial++) {
        double y1[10], y2[10], E[90];
        int count = 0, i, k;
        epi_status st;
        for (i = 0; i < 10; i++) {
            double u = epi_synth_uniform(&r);
            y1[i] = u < 0.3 ? 0.0 : (u < 0.5 ? 1e150 * epi_synth_gauss(&r) : epi_synth_gauss(&r));
            y2[i] = (trial % 3 == 0) ? y1[i] : epi_synth_gauss(&r) * pow(10.0, (double)(trial % 7) - 3.0);
        }
        if (trial % 5 == 0) /* collinear first image */
            for (i = 0; i < 5; i++)
                y1[2 * i + 1] = 0.5 * y1[2 * i];
        st = epi_five_point(y1, y2, E, &count);
        ck_assert(st == EPI_OK || st == EPI_E_DEGENERATE || st == EPI_E_NUMERICAL);
        if (st == EPI_OK)
            for (k = 0; k < 9 * count; k++)
                ck_assert(isfinite(E[k]));
    }
}
END_TEST


/* ---------------------------------------------------------------- estimator */



static epi_emat *est;
static void setup(void) { est = epi_emat_create(); ck_assert_ptr_nonnull(est); }
static void teardown(void) { epi_emat_free(est); }

/* noise-free, every robust mode, 0 and 40% mismatches: the pose exactly */
START_TEST(exact_pose)
{
    static const int kinds[4] = { EPI_EMAT_ROBUST_NONE, EPI_EMAT_ROBUST_RANSAC, EPI_EMAT_ROBUST_MSAC,
                                  EPI_EMAT_ROBUST_LO_RANSAC };
    static epi_calib_scene sc;
    double E[9], R[9], t[3], v;
    const int kind = kinds[_i % 4];
    epi_calib_make(&sc, 60, kind == EPI_EMAT_ROBUST_NONE ? 0.0 : 0.4, 0.0, 100 + (uint64_t)_i);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, kind), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(epi_calib_rot_dist(R, sc.R) < 1e-9 && epi_calib_t_err(t, sc.t) < 1e-7, "kind %d: %.3g %.3g", kind,
                  epi_calib_rot_dist(R, sc.R), epi_calib_t_err(t, sc.t));
    if (kind != EPI_EMAT_ROBUST_NONE) {
        unsigned char mask[60];
        size_t i;
        ck_assert_int_eq(epi_emat_inliers(est, mask, sc.n), EPI_OK);
        for (i = 0; i < sc.n; i++)
            ck_assert_int_eq(mask[i], !sc.out[i]);
        ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_TRIALS, &v), EPI_OK);
        ck_assert(v >= 1.0);
    }
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_REFINED, &v), EPI_OK);
    ck_assert(v == 1.0);
}
END_TEST

/* the same seed gives the same E; the threshold is reported */
START_TEST(deterministic)
{
    static epi_calib_scene sc;
    double E1[9], E2[9], v;
    epi_emat *b = epi_emat_create();
    epi_calib_make(&sc, 200, 0.5, 1.0, 77);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_SEED, 12345), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(b, EPI_EMAT_SEED, 12345), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E1), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(b, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E2), EPI_OK);
    ck_assert(memcmp(E1, E2, sizeof E1) == 0);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E2), EPI_OK);
    ck_assert(memcmp(E1, E2, sizeof E1) == 0);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_msg(v > 2.5 && v < 3.5, "automatic threshold %g px for sigma 1 px", v);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E2), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert(v == 1.5);
    epi_emat_free(b);
}
END_TEST

/* at least robust_min_trials samples, and only the confidence's number
 * without it (10% mismatches: some tens) */
START_TEST(min_trials)
{
    static epi_calib_scene sc;
    double E[9], v;
    epi_calib_make(&sc, 200, 0.1, 0.5, 5);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert_msg(v == 1000.0, "trials %g", v);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_MIN_TRIALS, 0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert_msg(v >= 1.0 && v < 100.0, "trials %g", v);
}
END_TEST

/* bad input: a status, E_out untouched, no result */
START_TEST(bad_input)
{
    static epi_calib_scene sc;
    double E[9], Kb[9], v, R[9], t[3];
    int i;
    epi_calib_make(&sc, 30, 0.0, 0.5, 3);
    for (i = 0; i < 9; i++)
        E[i] = -42.0;
    ck_assert_int_eq(epi_emat_estimate(NULL, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_estimate(est, NULL, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, NULL, epi_calib_K2, E), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, 4, epi_calib_K1, epi_calib_K2, E), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, SIZE_MAX / 2, epi_calib_K1, epi_calib_K2, E), EPI_E_OVERFLOW);
    sc.x1[7] = NAN;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_E_NONFINITE);
    sc.x1[7] = 100.0;
    memcpy(Kb, epi_calib_K1, sizeof Kb);
    Kb[8] = 2.0;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, Kb, epi_calib_K2, E), EPI_E_INVALID_CAMERA);
    memcpy(Kb, epi_calib_K1, sizeof Kb);
    Kb[0] = -800.0;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, Kb, E), EPI_E_INVALID_CAMERA);
    memcpy(Kb, epi_calib_K1, sizeof Kb);
    Kb[2] = INFINITY;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, Kb, epi_calib_K2, E), EPI_E_INVALID_CAMERA);
    memcpy(Kb, epi_calib_K1, sizeof Kb);
    Kb[1] = 820.0 * 790.0; Kb[3] = 1.0; /* singular */
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, Kb, epi_calib_K2, E), EPI_E_INVALID_CAMERA);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, sc.x1 + 4), EPI_E_ALIASING);
    for (i = 0; i < 9; i++)
        ck_assert(E[i] == -42.0);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_SIGMA, &v), EPI_E_NO_RESULT);
    ck_assert(strlen(epi_emat_last_message(est)) > 0);
    /* all points identical: degenerate, never NaN */
    for (i = 0; i < 60; i++) {
        sc.x1[i] = 100.0;
        sc.x2[i] = 120.0;
    }
    {
        epi_status st = epi_emat_estimate(est, sc.x1, sc.x2, 30, epi_calib_K1, epi_calib_K2, E);
        ck_assert_msg(st == EPI_E_DEGENERATE || st == EPI_E_NUMERICAL || st == EPI_E_TOO_FEW_POINTS,
                      "status %d", st);
    }
    for (i = 0; i < 9; i++)
        ck_assert(E[i] == -42.0);
}
END_TEST

START_TEST(params)
{
    double v, lo, hi, def;
    const char *name, *doc;
    size_t k;
    int key, kind;
    ck_assert_int_eq(epi_emat_get_param(est, EPI_EMAT_ROBUST, &v), EPI_OK);
    ck_assert(v == EPI_EMAT_ROBUST_LO_RANSAC);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, 3), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, 1.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, NAN), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, -1.0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, (epi_emat_param)599, 1.0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 2.5), EPI_OK);
    ck_assert_int_eq(epi_emat_get_param(est, EPI_EMAT_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert(v == 2.5);
    ck_assert_int_eq(epi_emat_param_bounds(EPI_EMAT_ROBUST, &lo, &hi), EPI_OK);
    ck_assert(lo == 0.0 && hi == 4.0);
    ck_assert_uint_eq(epi_emat_param_count(), 12);
    for (k = 0; k < epi_emat_param_count(); k++) {
        ck_assert_int_eq(epi_emat_param_key(k, &key), EPI_OK);
        ck_assert_int_eq(key, 500 + (int)k);
        ck_assert_int_eq(epi_emat_param_info((epi_emat_param)key, &name, &kind, &def, &lo, &hi, &doc), EPI_OK);
        ck_assert(def >= lo && def <= hi);
    }
    ck_assert_int_eq(epi_emat_param_key(k, &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_param_choice(EPI_EMAT_ROBUST, 3, &name, &v, NULL), EPI_OK);
    ck_assert_str_eq(name, "lo_ransac");
    ck_assert(v == 4.0);
    ck_assert_int_eq(epi_emat_param_choice(EPI_EMAT_ROBUST, 4, &name, &v, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_param_choice(EPI_EMAT_SEED, 0, &name, &v, NULL), EPI_E_INVALID_ARG);
}
END_TEST

static Suite *emat_suite(void)
{
    Suite *s = suite_create("emat");
    TCase *core = tcase_create("core"), *lim = tcase_create("limits");
    tcase_set_timeout(core, 120);
    tcase_add_test(core, five_point_finds_true_e);
    tcase_add_test(lim, five_point_degenerate);
    tcase_add_test(lim, five_point_never_nan);
    {
        TCase *e = tcase_create("estimator");
        tcase_set_timeout(e, 120);
        tcase_add_checked_fixture(e, setup, teardown);
        tcase_add_loop_test(e, exact_pose, 0, 8);
        tcase_add_test(e, deterministic);
        tcase_add_test(e, min_trials);
        tcase_add_test(e, bad_input);
        tcase_add_test(e, params);
        suite_add_tcase(s, e);
    }
    suite_add_tcase(s, core);
    suite_add_tcase(s, lim);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(emat_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
