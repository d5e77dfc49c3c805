/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Iteration caps: no method runs past EPI_FMAT_MAX_ITER (INFO_ITERATIONS
 * <= MAX_ITER), a robust search never draws more than MAX_TRIALS samples,
 * and a run stopped by its limit is reported as EPI_W_NOT_CONVERGED (F
 * written, CONVERGED = 0), never as EPI_OK. Conversely EPI_OK always
 * comes with CONVERGED = 1. Public API, shared library.
 */
#include <stdlib.h>

#include "rel_util.h"

static epi_synth_scene sc;
static double x1[1024], x2[1024];

static void noisy(int kind, double sigma, unsigned seed)
{
    epi_synth_rng r;
    epi_synth_make(&sc, kind, 1200.0);
    epi_synth_seed(&r, seed);
    epi_synth_noisy(&sc, &r, sigma, x1, x2);
}

static const int iterative[7] = { EPI_FMAT_METHOD_ML_SVD, EPI_FMAT_METHOD_ML_OPTIMAL, EPI_FMAT_METHOD_LM7,
                                  EPI_FMAT_METHOD_CFNS, EPI_FMAT_METHOD_EFNS, EPI_FMAT_METHOD_HYBRID,
                                  EPI_FMAT_METHOD_GOLD_STANDARD };
static const int caps[5] = { 1, 2, 3, 5, 8 };

/* _i = (method, solver, cap) */
START_TEST(cap_respected)
{
    int method = iterative[_i / 15], solver = (_i / 5) % 3, cap = caps[_i % 5];
    double F[9], it = -1, conv = -1;
    epi_status st;
    epi_fmat *e = epi_fmat_create();
    noisy(EPI_SYNTH_SPHERE, 1.0, 3);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, method), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ML_SOLVER, solver), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_MAX_ITER, cap), EPI_OK);
    st = epi_fmat_estimate(e, x1, x2, sc.n, F);
    ck_assert_msg(st == EPI_OK || st == EPI_W_NOT_CONVERGED, "method %d solver %d cap %d: %d (%s)", method, solver,
                  cap, st, epi_fmat_last_message(e));
    rel_check_F(F);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_ITERATIONS, &it), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_CONVERGED, &conv), EPI_OK);
    ck_assert_msg(it >= 0 && it <= cap, "method %d solver %d: %g iterations with MAX_ITER = %d", method, solver, it,
                  cap);
    ck_assert_msg((st == EPI_OK) == (conv == 1.0), "method %d: status %d with CONVERGED = %g", method, st, conv);
    if (cap == 1) /* one step cannot meet a tolerance of 1e-10 on 1 px noise */
        ck_assert_msg(st == EPI_W_NOT_CONVERGED, "method %d solver %d converged in one iteration", method, solver);
    if (st == EPI_W_NOT_CONVERGED)
        ck_assert_str_ne(epi_fmat_last_message(e), "");
    epi_fmat_free(e);
}
END_TEST

START_TEST(default_cap_converges)
{
    /* the same data with the default limit: every method converges */
    double F[9], it = -1, conv = -1, lim = 0;
    epi_fmat *e = epi_fmat_create();
    noisy(EPI_SYNTH_SPHERE, 1.0, 3);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, _i), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, sc.n, F), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_ITERATIONS, &it);
    epi_fmat_get_info(e, EPI_FMAT_INFO_CONVERGED, &conv);
    epi_fmat_get_param(e, EPI_FMAT_MAX_ITER, &lim);
    ck_assert(conv == 1.0 && it <= lim);
    epi_fmat_free(e);
}
END_TEST

START_TEST(closed_form_zero_iterations)
{
    /* LS and Taubin do not iterate: 0 iterations, converged, at any cap */
    double F[9], it = -1, conv = -1;
    epi_fmat *e = epi_fmat_create();
    noisy(EPI_SYNTH_TWO_PLANES, 1.0, 4);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, _i), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_MAX_ITER, 1), EPI_OK);
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, sc.n, F), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_ITERATIONS, &it);
    epi_fmat_get_info(e, EPI_FMAT_INFO_CONVERGED, &conv);
    ck_assert(it == 0 && conv == 1);
    epi_fmat_free(e);
}
END_TEST

START_TEST(robust_trials_capped)
{
    /* _i: robust mode 1..4; 30% outliers; MAX_TRIALS 1..50, not adaptive */
    const double trials[3] = { 1, 7, 50 };
    int t;
    for (t = 0; t < 3; t++) {
        double F[9], drawn = -1;
        epi_status st;
        size_t k;
        epi_fmat *e = epi_fmat_create();
        noisy(EPI_SYNTH_SPHERE, 0.5, 5);
        for (k = 0; k < sc.n; k += 3)
            x2[2 * k] += 50.0;
        ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST, 1 + _i), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, trials[t]), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_ROBUST_ADAPTIVE, 0), EPI_OK);
        st = epi_fmat_estimate(e, x1, x2, sc.n, F);
        ck_assert_msg(st >= 0 || st == EPI_E_DEGENERATE, "robust %d, %g trials: %d (%s)", 1 + _i, trials[t], st,
                      epi_fmat_last_message(e));
        if (st >= 0) {
            rel_check_F(F);
            ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_TRIALS, &drawn), EPI_OK);
            ck_assert_msg(drawn >= 1 && drawn <= trials[t], "robust %d: %g samples, MAX_TRIALS = %g", 1 + _i, drawn,
                          trials[t]);
        }
        epi_fmat_free(e);
    }
}
END_TEST

START_TEST(recon_cap)
{
    /* the reconstruction's F step with MAX_ITER = 1: a warning, results written */
    epi_recon *r = epi_recon_create();
    double R[9], t[3], it = 0;
    epi_status st;
    noisy(EPI_SYNTH_SPHERE, 1.0, 6);
    ck_assert_int_eq(epi_recon_set_principal_points(r, sc.pp1, sc.pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_MAX_ITER, 1), EPI_OK);
    /* the synthetic cameras fixate symmetrically: focal lengths are given */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F1, sc.f1), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F2, sc.f2), EPI_OK);
    st = epi_recon_run(r, x1, x2, sc.n);
    ck_assert_msg(st == EPI_W_NOT_CONVERGED, "status %d (%s)", st, epi_recon_last_message(r));
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
    ck_assert_int_eq(epi_recon_get_info(r, EPI_RECON_INFO_WARNINGS, &it), EPI_OK);
    ck_assert_msg(((int)it >> (EPI_W_NOT_CONVERGED - 1)) & 1, "WARNINGS = %g lacks NOT_CONVERGED", it);
    epi_recon_free(r);
}
END_TEST

START_TEST(triangulation_converges)
{
    /* optimal triangulation stops by itself: warning-free on noisy data */
    double E = -1, err[512];
    epi_status st;
    noisy(EPI_SYNTH_TWO_PLANES, 1.0, 8);
    st = epi_triangulate_optimal(sc.F, x1, x2, sc.n, NULL, NULL, err, &E);
    ck_assert_msg(st == EPI_OK, "status %d", st);
    ck_assert(E >= 0 && isfinite(E));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("limits");
    TCase *tc = tcase_create("limits");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, cap_respected, 0, 7 * 15);
    tcase_add_loop_test(tc, default_cap_converges, 0, 9);
    tcase_add_loop_test(tc, closed_form_zero_iterations, 0, 2);
    tcase_add_loop_test(tc, robust_trials_capped, 0, 4);
    tcase_add_test(tc, recon_cap);
    tcase_add_test(tc, triangulation_converges);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
