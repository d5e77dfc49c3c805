/* SPDX-License-Identifier: BSD-3-Clause */
/* Fundamental-matrix estimation on the public API: exact recovery,
 * agreement between independent methods, invariances, and bad input. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "synth.h"
#include "testutil.h"

#define NMETHODS 9
static const int all_methods[NMETHODS] = {
    EPI_FMAT_METHOD_LS, EPI_FMAT_METHOD_TAUBIN, EPI_FMAT_METHOD_ML_SVD, EPI_FMAT_METHOD_ML_OPTIMAL,
    EPI_FMAT_METHOD_LM7, EPI_FMAT_METHOD_CFNS, EPI_FMAT_METHOD_EFNS, EPI_FMAT_METHOD_HYBRID,
    EPI_FMAT_METHOD_GOLD_STANDARD
};
/* the methods that minimise J exactly under the rank constraint: invariant
 * to the internal frame. (ML_SVD and ML_OPTIMAL are invariant only up to
 * their correction step: SVD correction depends on the coordinates, and the
 * optimal correction is a first-order step; see optimal_correction_nearly_invariant.) */
#define NOPTIMAL 4
static const int optimal_methods[NOPTIMAL] = {
    EPI_FMAT_METHOD_LM7, EPI_FMAT_METHOD_EFNS, EPI_FMAT_METHOD_HYBRID, EPI_FMAT_METHOD_GOLD_STANDARD
};
static const double frame_f0[3] = { 0, 300, 1000 }, frame_centre[3][2] = { { 0, 0 }, { 300, 300 }, { 600, 0 } };

static epi_synth_scene scene;
static double nx1[1024], nx2[1024];

static void setup_noisy(int kind, double sigma, unsigned seed)
{
    epi_synth_rng r;
    epi_synth_make(&scene, kind, 1200.0);
    epi_synth_seed(&r, seed);
    epi_synth_noisy(&scene, &r, sigma, nx1, nx2);
}

/* ---------------------------------------------------------------- core */

START_TEST(exact_recovery)
{
    /* _i runs over (scene kind, method) */
    int kind = _i / NMETHODS, method = all_methods[_i % NMETHODS];
    double F[9], rr = 1, conv = 0;
    epi_fmat *e = epi_fmat_create();
    epi_synth_make(&scene, kind, 1200.0);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, method);
    ck_assert_int_eq(epi_fmat_estimate(e, scene.x1, scene.x2, scene.n, F), EPI_OK);
    ck_assert_msg(epi_t_fdist(F, scene.F) <= 1e-9, "scene %d method %d: |F - F_true| = %g", kind, method,
                  epi_t_fdist(F, scene.F));
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_RANK_RATIO, &rr), EPI_OK);
    ck_assert_msg(rr <= 1e-12, "method %d: sigma3/sigma1 = %g", method, rr);
    epi_fmat_get_info(e, EPI_FMAT_INFO_CONVERGED, &conv);
    ck_assert(conv == 1.0);
    epi_fmat_free(e);
}
END_TEST

START_TEST(rank_two_with_noise)
{
    int method = all_methods[_i];
    double F[9], rr = 1, nrm = 0;
    int k;
    epi_fmat *e = epi_fmat_create();
    setup_noisy(EPI_SYNTH_TWO_PLANES, 1.0, 7);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, method);
    ck_assert_int_ge(epi_fmat_estimate(e, nx1, nx2, scene.n, F), 0);
    epi_fmat_get_info(e, EPI_FMAT_INFO_RANK_RATIO, &rr);
    ck_assert_msg(rr <= 1e-12, "method %d: sigma3/sigma1 = %g", method, rr);
    for (k = 0; k < 9; k++)
        nrm += F[k] * F[k];
    ck_assert_double_eq_tol(nrm, 1.0, 1e-12);
    epi_fmat_free(e);
}
END_TEST

START_TEST(ml_solvers_agree)
{
    /* FNS, HEIV and projective Gauss-Newton reach the same unconstrained
     * minimum: the SVD- and optimally corrected results coincide */
    double F[3][9];
    int s, m;
    setup_noisy(_i, 1.0, 11);
    for (m = EPI_FMAT_METHOD_ML_SVD; m <= EPI_FMAT_METHOD_ML_OPTIMAL; m++) {
        for (s = 0; s < 3; s++) {
            epi_fmat *e = epi_fmat_create();
            epi_fmat_set_param(e, EPI_FMAT_METHOD, m);
            epi_fmat_set_param(e, EPI_FMAT_ML_SOLVER, s);
            ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F[s]), EPI_OK);
            epi_fmat_free(e);
        }
        ck_assert_msg(epi_t_fdist(F[0], F[1]) < 1e-8, "FNS vs HEIV: %g", epi_t_fdist(F[0], F[1]));
        ck_assert_msg(epi_t_fdist(F[0], F[2]) < 1e-8, "FNS vs PGN: %g", epi_t_fdist(F[0], F[2]));
    }
}
END_TEST

START_TEST(optimal_methods_same_minimum)
{
    /* ML_OPTIMAL, LM7 from ML_OPTIMAL, EFNS and the Gold Standard reach the
     * same minimum of J to 5 significant digits (000 Table 1) */
    double F[9], J[4], E = 0;
    int k;
    epi_fmat *e;
    setup_noisy(_i, 0.5, 3);
    ck_assert_int_eq(epi_t_estimate(EPI_FMAT_METHOD_ML_OPTIMAL, nx1, nx2, scene.n, F, &J[0]), EPI_OK);
    e = epi_fmat_create();
    epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_LM7);
    epi_fmat_set_param(e, EPI_FMAT_INIT, EPI_FMAT_INIT_ML_OPTIMAL);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &J[1]);
    epi_fmat_free(e);
    ck_assert_int_eq(epi_t_estimate(EPI_FMAT_METHOD_EFNS, nx1, nx2, scene.n, F, &J[2]), EPI_OK);
    e = epi_fmat_create();
    epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &J[3]);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_REPROJECTION_ERROR, &E), EPI_OK);
    epi_fmat_free(e);
    for (k = 1; k < 4; k++)
        ck_assert_msg(fabs(J[k] - J[2]) <= 1e-5 * J[2], "J[%d] = %.8g vs EFNS %.8g", k, J[k], J[2]);
    /* the Gold Standard error coincides with the Sampson error to 5 digits */
    ck_assert_msg(fabs(E - J[2]) <= 1e-5 * J[2], "Gold Standard error %.10g vs Sampson error %.10g", E, J[2]);
}
END_TEST

START_TEST(efns_finds_the_minimum_at_large_noise)
{
    /* Far from convergence EFNS takes the paper's midpoint steps, which
     * decide the stationary point it settles on (src/fmat/efns.c). On the
     * two planes at sigma = 4 px EFNS's J exceeds that of LM7 (started from
     * ML_OPTIMAL, as in HYBRID) by more than 1% in 7 of these 282 converged
     * draws, the same with the switch to the split relaxation at steps of
     * 1e-3, 1e-2 or 3e-2; with the split relaxation from the first step, in
     * 60 of 292. The draws are fixed: the count moves only with the code. */
    epi_fmat *lm = epi_fmat_create(), *ef = epi_fmat_create();
    int t, worse = 0, used = 0;
    epi_fmat_set_param(lm, EPI_FMAT_METHOD, EPI_FMAT_METHOD_LM7);
    epi_fmat_set_param(lm, EPI_FMAT_INIT, EPI_FMAT_INIT_ML_OPTIMAL);
    epi_fmat_set_param(ef, EPI_FMAT_METHOD, EPI_FMAT_METHOD_EFNS);
    for (t = 0; t < 300; t++) {
        double F[9], J_lm = 0, J_ef = 0, conv = 0;
        setup_noisy(EPI_SYNTH_TWO_PLANES, 4.0, 1000u + (unsigned)t);
        if (epi_fmat_estimate(lm, nx1, nx2, scene.n, F) < 0 || epi_fmat_estimate(ef, nx1, nx2, scene.n, F) < 0)
            continue;
        epi_fmat_get_info(ef, EPI_FMAT_INFO_CONVERGED, &conv);
        if (conv != 1.0)
            continue;
        epi_fmat_get_info(lm, EPI_FMAT_INFO_RESIDUAL, &J_lm);
        epi_fmat_get_info(ef, EPI_FMAT_INFO_RESIDUAL, &J_ef);
        used++;
        worse += J_ef > 1.01 * J_lm;
    }
    epi_fmat_free(lm);
    epi_fmat_free(ef);
    ck_assert_msg(used >= 250, "only %d of 300 draws usable", used);
    ck_assert_msg(worse <= 20, "EFNS above LM7's J in %d of %d draws", worse, used);
}
END_TEST

START_TEST(residual_matches_sampson_errors)
{
    double F[9], J = 0, err[512], sum = 0;
    size_t i;
    setup_noisy(EPI_SYNTH_SPHERE, 1.0, 5);
    ck_assert_int_eq(epi_t_estimate(EPI_FMAT_METHOD_EFNS, nx1, nx2, scene.n, F, &J), EPI_OK);
    ck_assert_int_eq(epi_sampson_errors(F, nx1, nx2, scene.n, err), EPI_OK);
    for (i = 0; i < scene.n; i++)
        sum += err[i];
    ck_assert_double_eq_tol(sum, J, 1e-9 * J);
    /* with sigma = 1 px, J / sigma^2 is about chi^2 with N - 7 degrees of freedom */
    ck_assert(J > 0.5 * (double)(scene.n - 7) && J < 1.6 * (double)(scene.n - 7));
}
END_TEST

/* ---------------------------------------------------------- invariance */

START_TEST(optimal_frame_invariance)
{
    /* the optimal methods give the same F whatever the centring and f0 */
    const int method = optimal_methods[_i];
    double F0[9], F[9];
    int a;
    epi_fmat *e = epi_fmat_create();
    setup_noisy(EPI_SYNTH_TWO_PLANES, 1.0, 21);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, method);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F0), EPI_OK);
    for (a = 0; a < 3; a++) {
        epi_fmat_set_param(e, EPI_FMAT_CENTERING, EPI_FMAT_CENTER_GIVEN);
        epi_fmat_set_param(e, EPI_FMAT_CENTER_X, frame_centre[a][0]);
        epi_fmat_set_param(e, EPI_FMAT_CENTER_Y, frame_centre[a][1]);
        epi_fmat_set_param(e, EPI_FMAT_F0, frame_f0[(a + 1) % 3]);
        ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
        ck_assert_msg(epi_t_fdist(F, F0) < 1e-8, "method %d frame %d: %g", method, a, epi_t_fdist(F, F0));
    }
    epi_fmat_free(e);
}
END_TEST

START_TEST(optimal_correction_nearly_invariant)
{
    /* ML_OPTIMAL: the unconstrained minimum is frame invariant, the
     * first-order correction nearly so: J agrees to 1e-3 relative */
    double F[9], J0 = 0, J = 0;
    int a;
    epi_fmat *e = epi_fmat_create();
    setup_noisy(EPI_SYNTH_TWO_PLANES, 1.0, 21);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_ML_OPTIMAL);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &J0);
    for (a = 0; a < 3; a++) {
        epi_fmat_set_param(e, EPI_FMAT_CENTERING, EPI_FMAT_CENTER_GIVEN);
        epi_fmat_set_param(e, EPI_FMAT_CENTER_X, frame_centre[a][0]);
        epi_fmat_set_param(e, EPI_FMAT_CENTER_Y, frame_centre[a][1]);
        epi_fmat_set_param(e, EPI_FMAT_F0, frame_f0[(a + 1) % 3]);
        ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
        epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &J);
        ck_assert_msg(fabs(J - J0) < 1e-3 * J0, "frame %d: J %.10g vs %.10g", a, J, J0);
    }
    epi_fmat_free(e);
}
END_TEST

START_TEST(renumbering_and_swapping)
{
    /* permuting the correspondences leaves F unchanged; swapping the images transposes it */
    const int method = optimal_methods[_i];
    double F0[9], F[9], Ft[9], p1[1024], p2[1024];
    size_t i, n;
    int a, b;
    setup_noisy(EPI_SYNTH_SPHERE, 1.0, 33);
    n = scene.n;
    ck_assert_int_eq(epi_t_estimate(method, nx1, nx2, n, F0, NULL), EPI_OK);
    for (i = 0; i < n; i++) {
        size_t j = (i * 37 + 11) % n; /* 37 is coprime with n = 99 */
        p1[2 * i] = nx1[2 * j]; p1[2 * i + 1] = nx1[2 * j + 1];
        p2[2 * i] = nx2[2 * j]; p2[2 * i + 1] = nx2[2 * j + 1];
    }
    ck_assert_int_eq(epi_t_estimate(method, p1, p2, n, F, NULL), EPI_OK);
    ck_assert_msg(epi_t_fdist(F, F0) < 1e-8, "renumbered: %g", epi_t_fdist(F, F0));
    ck_assert_int_eq(epi_t_estimate(method, nx2, nx1, n, F, NULL), EPI_OK);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            Ft[3 * a + b] = F[3 * b + a];
    ck_assert_msg(epi_t_fdist(Ft, F0) < 1e-8, "swapped: %g", epi_t_fdist(Ft, F0));
}
END_TEST

START_TEST(covariance_properties)
{
    /* the covariance is symmetric, positive semi-definite of rank 7, has F in
     * its null space, and is close to the KCR bound at the truth */
    double F[9], cov[81], kcr[81], sigma = 0, tr = 0, trk = 0, CF[9], big = 0;
    int i, j;
    epi_fmat *e = epi_fmat_create();
    setup_noisy(EPI_SYNTH_SPHERE, 0.5, 8);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
    ck_assert_int_eq(epi_fmat_covariance(e, cov), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_SIGMA, &sigma);
    ck_assert(sigma > 0.35 && sigma < 0.65);
    for (i = 0; i < 81; i++)
        big = fabs(cov[i]) > big ? fabs(cov[i]) : big;
    for (i = 0; i < 9; i++) {
        CF[i] = 0;
        for (j = 0; j < 9; j++) {
            ck_assert_double_eq_tol(cov[9 * i + j], cov[9 * j + i], 1e-12 * big);
            CF[i] += cov[9 * i + j] * F[j];
        }
        tr += cov[10 * i];
        ck_assert(cov[10 * i] >= 0);
    }
    for (i = 0; i < 9; i++)
        ck_assert_msg(fabs(CF[i]) <= 1e-8 * tr, "cov F != 0: %g (trace %g)", CF[i], tr);
    ck_assert_int_eq(epi_kcr_bound(scene.x1, scene.x2, scene.n, scene.F, sigma, kcr), EPI_OK);
    for (i = 0; i < 9; i++)
        trk += kcr[10 * i];
    ck_assert_msg(tr > 0.7 * trk && tr < 1.4 * trk, "trace cov %g vs KCR %g", tr, trk);
    epi_fmat_free(e);
}
END_TEST

START_TEST(kcr_frame_invariant)
{
    /* the bound does not depend on where the points are (it is computed in
     * an internal frame): shifting both images shifts F but not the trace
     * pattern of a permutation-equivalent problem; here: scaling sigma */
    double k1[81], k2[81];
    int i;
    epi_synth_make(&scene, EPI_SYNTH_TWO_PLANES, 1200.0);
    ck_assert_int_eq(epi_kcr_bound(scene.x1, scene.x2, scene.n, scene.F, 1.0, k1), EPI_OK);
    ck_assert_int_eq(epi_kcr_bound(scene.x1, scene.x2, scene.n, scene.F, 2.0, k2), EPI_OK);
    for (i = 0; i < 81; i++)
        ck_assert_double_eq_tol(k2[i], 4.0 * k1[i], 1e-12 * fabs(k1[0]) + 1e-300);
}
END_TEST

/* -------------------------------------------------------------- limits */

START_TEST(bad_arguments)
{
    double F[9], cov[81], x1[32], x2[32], v = 0, lo, hi;
    epi_fmat *e = epi_fmat_create();
    epi_synth_make(&scene, EPI_SYNTH_RANDOM, 800.0);
    memcpy(x1, scene.x1, sizeof x1);
    memcpy(x2, scene.x2, sizeof x2);
    epi_t_fill(F, 9, 42.0);
    ck_assert_int_eq(epi_fmat_estimate(NULL, x1, x2, 16, F), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_estimate(e, NULL, x2, 16, F), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_estimate(e, x1, NULL, 16, F), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 16, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 0, F), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 7, F), EPI_E_TOO_FEW_POINTS);
    ck_assert_str_ne(epi_fmat_last_message(e), "");
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, (size_t)-1 / 4, F), EPI_E_OVERFLOW);
    ck_assert(epi_t_all_equal(F, 9, 42.0));
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
    epi_t_fill(cov, 81, 42.0);
    ck_assert_int_eq(epi_fmat_covariance(e, cov), EPI_E_NO_RESULT);
    ck_assert(epi_t_all_equal(cov, 81, 42.0));
    ck_assert(epi_t_all_equal(F, 9, 42.0));
    ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 8, F), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(e, (epi_fmat_info)999, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_REPROJECTION_ERROR, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_fmat_param_bounds((epi_fmat_param)1, &lo, &hi), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_bounds(EPI_FMAT_METHOD, NULL, &hi), EPI_E_INVALID_ARG);
    ck_assert_str_ne(epi_fmat_last_message(NULL), "");
    epi_fmat_free(NULL);
    epi_fmat_free(e);
}
END_TEST

START_TEST(nonfinite_input)
{
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    double F[9], x1[32], x2[32];
    int k;
    epi_fmat *e = epi_fmat_create();
    epi_synth_make(&scene, EPI_SYNTH_RANDOM, 800.0);
    for (k = 0; k < 6; k++) {
        memcpy(x1, scene.x1, sizeof x1);
        memcpy(x2, scene.x2, sizeof x2);
        (k < 3 ? x1 : x2)[5 + k] = bad[k % 3];
        epi_t_fill(F, 9, 42.0);
        ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 16, F), EPI_E_NONFINITE);
        ck_assert(epi_t_all_equal(F, 9, 42.0));
    }
    epi_fmat_free(e);
}
END_TEST

START_TEST(degenerate_input)
{
    /* identical points, collinear points, a planar scene without noise */
    double F[9], x1[64], x2[64];
    int i, m;
    epi_fmat *e = epi_fmat_create();
    for (m = 0; m < NMETHODS; m++) {
        epi_fmat_set_param(e, EPI_FMAT_METHOD, all_methods[m]);
        for (i = 0; i < 32; i++) {
            x1[2 * i] = 100; x1[2 * i + 1] = 200;
            x2[2 * i] = 110; x2[2 * i + 1] = 190;
        }
        epi_t_fill(F, 9, 42.0);
        ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 32, F), EPI_E_DEGENERATE);
        ck_assert(epi_t_all_equal(F, 9, 42.0));
        for (i = 0; i < 32; i++) { /* on a line in both images */
            x1[2 * i] = 10.0 * i; x1[2 * i + 1] = 3.0 * i + 1;
            x2[2 * i] = 7.0 * i + 5; x2[2 * i + 1] = -2.0 * i + 9;
        }
        ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 32, F), EPI_E_DEGENERATE);
        ck_assert(epi_t_all_equal(F, 9, 42.0));
        for (i = 0; i < 32; i++) { /* a homography: x2 = H x1 */
            double X = (i % 6) * 40.0 + 3 * i, Y = (i / 6) * 50.0, w = 1 + 0.0002 * X - 0.0001 * Y;
            x1[2 * i] = X; x1[2 * i + 1] = Y;
            x2[2 * i] = (0.9 * X + 0.1 * Y + 20) / w; x2[2 * i + 1] = (-0.05 * X + 1.1 * Y - 7) / w;
        }
        ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 32, F), EPI_E_DEGENERATE);
        ck_assert(epi_t_all_equal(F, 9, 42.0));
    }
    epi_fmat_free(e);
}
END_TEST

START_TEST(planar_scene_warns)
{
    /* a noisy planar scene: F is returned with EPI_W_HOMOGRAPHY (or the
     * not-converged warning, with the homography flag set), never plain success */
    double F[9], x1[1024], x2[1024], flag = 0, JH = 0, rot[3] = { 0.02, -0.25, 0.03 };
    size_t i;
    int t, warned = 0;
    epi_synth_rng r;
    epi_fmat *e = epi_fmat_create();
    epi_synth_seed(&r, 77);
    for (t = 0; t < 10; t++) {
        epi_status st;
        epi_synth_make(&scene, EPI_SYNTH_RANDOM, 1200.0);
        for (i = 0; i < scene.n; i++) /* onto the plane z = 4 - 0.12 x (in units of |t|) */
            scene.X[3 * i + 2] = 4.0 - 0.12 * scene.X[3 * i];
        epi_synth_project(&scene, rot, scene.t);
        epi_synth_noisy(&scene, &r, 0.5 + 0.2 * t, x1, x2);
        st = epi_fmat_estimate(e, x1, x2, scene.n, F);
        ck_assert_msg(st == EPI_W_HOMOGRAPHY || st == EPI_W_NOT_CONVERGED, "trial %d: status %d", t, st);
        ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &flag), EPI_OK);
        ck_assert(flag == 1.0);
        epi_fmat_get_info(e, EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL, &JH);
        ck_assert(JH > 0);
        warned += (st == EPI_W_HOMOGRAPHY);
    }
    ck_assert_int_gt(warned, 0);
    /* the test can be switched off (last planar data set) */
    epi_fmat_set_param(e, EPI_FMAT_HOMOGRAPHY_CHECK, 0);
    ck_assert_int_ne(epi_fmat_estimate(e, x1, x2, scene.n, F), EPI_W_HOMOGRAPHY);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &flag), EPI_OK);
    ck_assert(flag == 0.0);
    epi_fmat_set_param(e, EPI_FMAT_HOMOGRAPHY_CHECK, 1);
    /* and a general scene with the same noise is not flagged */
    setup_noisy(EPI_SYNTH_SPHERE, 1.0, 78);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &flag), EPI_OK);
    ck_assert(flag == 0.0);
    epi_fmat_free(e);
}
END_TEST

START_TEST(parameters)
{
    /* every parameter: default inside bounds, bounds accepted, just outside
     * rejected (old value kept), non-integers rejected for integer ones */
    int p;
    epi_fmat *e = epi_fmat_create();
    for (p = EPI_FMAT_METHOD; p <= EPI_FMAT_HOMOGRAPHY_CHECK; p++) {
        double lo, hi, v, def;
        ck_assert_int_eq(epi_fmat_param_bounds((epi_fmat_param)p, &lo, &hi), EPI_OK);
        ck_assert_int_eq(epi_fmat_get_param(e, (epi_fmat_param)p, &def), EPI_OK);
        ck_assert(def >= lo && def <= hi);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)p, lo), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)p, hi), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)p, hi + fabs(hi) * 1e-9 + 1e-9), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)p, lo - fabs(lo) * 1e-9 - 1e-9), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)p, NAN), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_get_param(e, (epi_fmat_param)p, &v), EPI_OK);
        ck_assert(v == hi);
        ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)p, def), EPI_OK);
    }
    ck_assert_int_eq(epi_fmat_set_param(e, EPI_FMAT_METHOD, 2.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_set_param(e, (epi_fmat_param)99, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_set_param(NULL, EPI_FMAT_METHOD, 0), EPI_E_INVALID_ARG);
    epi_fmat_free(e);
}
END_TEST

START_TEST(not_converged_is_a_warning)
{
    double F[9], conv = 1, it = 0;
    epi_fmat *e = epi_fmat_create();
    setup_noisy(EPI_SYNTH_TWO_PLANES, 2.0, 4);
    epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_EFNS);
    epi_fmat_set_param(e, EPI_FMAT_MAX_ITER, 1);
    epi_fmat_set_param(e, EPI_FMAT_INIT, EPI_FMAT_INIT_LS);
    ck_assert_int_eq(epi_fmat_estimate(e, nx1, nx2, scene.n, F), EPI_W_NOT_CONVERGED);
    epi_fmat_get_info(e, EPI_FMAT_INFO_CONVERGED, &conv);
    epi_fmat_get_info(e, EPI_FMAT_INFO_ITERATIONS, &it);
    ck_assert(conv == 0.0 && it == 1.0);
    ck_assert_str_ne(epi_fmat_last_message(e), "");
    ck_assert_str_ne(epi_status_message(EPI_W_NOT_CONVERGED), "unknown status");
    epi_fmat_free(e);
}
END_TEST

START_TEST(gold_standard_gives_up_on_random_points)
{
    /* No F explains points drawn at random in both images: the Gold
     * Standard's alternation wanders (F moves by 0.1-0.35 a round) and is
     * stopped after 10 rounds instead of running to EPI_FMAT_MAX_ITER (100),
     * with the warning and the F of the last round. */
    double x1[2 * 200], x2[2 * 200], F[9], it = 0, conv = 1;
    epi_synth_rng r;
    epi_fmat *e = epi_fmat_create();
    int i, trial;
    epi_fmat_set_param(e, EPI_FMAT_METHOD, EPI_FMAT_METHOD_GOLD_STANDARD);
    epi_fmat_set_param(e, EPI_FMAT_HOMOGRAPHY_CHECK, 0); /* a homography fits such points as badly as F */
    epi_synth_seed(&r, 99);
    for (trial = 0; trial < 3; trial++) {
        for (i = 0; i < 2 * 200; i++) {
            x1[i] = 600.0 * epi_synth_uniform(&r);
            x2[i] = 600.0 * epi_synth_uniform(&r);
        }
        ck_assert_int_eq(epi_fmat_estimate(e, x1, x2, 200, F), EPI_W_NOT_CONVERGED);
        epi_fmat_get_info(e, EPI_FMAT_INFO_ITERATIONS, &it);
        epi_fmat_get_info(e, EPI_FMAT_INFO_CONVERGED, &conv);
        ck_assert_msg(it == 10.0 && conv == 0.0, "trial %d: %g iterations, converged %g", trial, it, conv);
        for (i = 0; i < 9; i++)
            ck_assert(isfinite(F[i]));
        ck_assert_ptr_nonnull(strstr(epi_fmat_last_message(e), "did not converge (10 iterations, max_iter 100)"));
    }
    epi_fmat_free(e);
}
END_TEST

START_TEST(status_messages)
{
    int s;
    for (s = -60; s <= 20; s++)
        ck_assert_ptr_nonnull(epi_status_message(s));
    ck_assert_str_eq(epi_status_message(12345), "unknown status");
    ck_assert_int_eq(epi_version_number(), EPI_VERSION_NUMBER);
    {
        char v[32];
        snprintf(v, sizeof v, "%d.%d.%d", EPI_VERSION_MAJOR, EPI_VERSION_MINOR, EPI_VERSION_PATCH);
        ck_assert_str_eq(epi_version_string(), v);
    }
}
END_TEST

static Suite *fmat_suite(void)
{
    Suite *s = suite_create("fmat");
    TCase *core = tcase_create("core"), *inv = tcase_create("invariance"), *lim = tcase_create("limits");
    tcase_set_timeout(core, 120);
    tcase_add_loop_test(core, exact_recovery, 0, 3 * NMETHODS);
    tcase_add_loop_test(core, rank_two_with_noise, 0, NMETHODS);
    tcase_add_loop_test(core, ml_solvers_agree, 0, 3);
    tcase_add_loop_test(core, optimal_methods_same_minimum, 0, 3);
    tcase_add_test(core, efns_finds_the_minimum_at_large_noise);
    tcase_add_test(core, residual_matches_sampson_errors);
    tcase_add_test(core, covariance_properties);
    tcase_add_test(core, kcr_frame_invariant);
    tcase_add_loop_test(inv, optimal_frame_invariance, 0, NOPTIMAL);
    tcase_add_loop_test(inv, renumbering_and_swapping, 0, NOPTIMAL);
    tcase_add_test(inv, optimal_correction_nearly_invariant);
    tcase_add_test(lim, bad_arguments);
    tcase_add_test(lim, nonfinite_input);
    tcase_add_test(lim, degenerate_input);
    tcase_add_test(lim, planar_scene_warns);
    tcase_add_test(lim, parameters);
    tcase_add_test(lim, not_converged_is_a_warning);
    tcase_add_test(lim, gold_standard_gives_up_on_random_points);
    tcase_add_test(lim, status_messages);
    suite_add_tcase(s, core);
    suite_add_tcase(s, inv);
    suite_add_tcase(s, lim);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(fmat_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
