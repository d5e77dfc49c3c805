/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The bad-input matrix of the reconstruction API: one Check test per cell,
 * the status documented in docs/reliability.md, outputs untouched on
 * failure. Public API, shared library. See check_matrix.c for epi_fmat.
 */
#include <stdlib.h>

#include "param_query.h"
#include "rel_util.h"

static epi_synth_scene sc;
static double x1[2 * 1024], x2[2 * 1024], out[4096];
static epi_recon *rec;

static void setup(void)
{
    epi_synth_rng r;
    rec = epi_recon_create();
    ck_assert_ptr_nonnull(rec);
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    epi_synth_seed(&r, 31);
    epi_synth_noisy(&sc, &r, 0.3, x1, x2);
    ck_assert_int_eq(epi_recon_set_principal_points(rec, sc.pp1, sc.pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FMAT_METHOD, EPI_FMAT_METHOD_EFNS), EPI_OK);
    rel_fill(out, REL_COUNT(out));
}

static void teardown(void)
{
    epi_recon_free(rec);
    rec = NULL;
}

/* no result can be read, nothing written */
static void expect_no_result(void)
{
    unsigned char mask[4] = { 0xAA, 0xAA, 0xAA, 0xAA };
    double v = REL_SENTINEL;
    ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_F1, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_fundamental(rec, out), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_recon_pose(rec, out, out + 9), EPI_E_NO_RESULT);
    ck_assert(epi_recon_points(rec, out, sc.n) < 0);
    ck_assert(epi_recon_errors(rec, out, sc.n) < 0);
    ck_assert(epi_recon_corrected_points(rec, out, out + 2 * sc.n, sc.n) < 0);
    ck_assert(epi_recon_in_front(rec, mask, 4) < 0);
    ck_assert(epi_recon_inliers(rec, mask, 4) < 0);
    ck_assert(rel_untouched(&v, 1) && rel_untouched(out, REL_COUNT(out)));
    ck_assert(mask[0] == 0xAA && mask[3] == 0xAA);
}

static void expect_run_fail(epi_status want, const double *a, const double *b, size_t n)
{
    epi_status st = epi_recon_run(rec, a, b, n);
    ck_assert_msg(st == want, "status %d (%s), expected %d", st, epi_recon_last_message(rec), want);
    ck_assert_str_ne(epi_recon_last_message(rec), "");
    expect_no_result();
}

/* ================================================================ NULL */

START_TEST(null_run)
{
    ck_assert_int_eq(epi_recon_run(NULL, x1, x2, sc.n), EPI_E_INVALID_ARG);
    expect_run_fail(EPI_E_INVALID_ARG, NULL, x2, sc.n);
    expect_run_fail(EPI_E_INVALID_ARG, x1, NULL, sc.n);
}
END_TEST

START_TEST(null_setters)
{
    const double Rc[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, tc[3] = { 0, 0, 0 };
    double pp[4];
    ck_assert_int_eq(epi_recon_set_principal_points(NULL, sc.pp1, sc.pp2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_principal_points(rec, NULL, sc.pp2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_principal_points(rec, sc.pp1, NULL), EPI_E_INVALID_ARG);
    /* the old values are kept */
    ck_assert_int_eq(epi_recon_get_principal_points(rec, pp, pp + 2), EPI_OK);
    ck_assert(pp[0] == sc.pp1[0] && pp[3] == sc.pp2[1]);
    ck_assert_int_eq(epi_recon_set_image_size(NULL, 640, 480), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_world_frame(NULL, Rc, tc), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_world_frame(rec, Rc, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_world_frame(rec, NULL, tc), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_world_frame(rec, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(NULL, EPI_RECON_F1, 1), EPI_E_INVALID_ARG);
    ck_assert_ptr_nonnull(epi_recon_last_message(NULL));
    epi_recon_free(NULL);
}
END_TEST

START_TEST(null_getters)
{
    unsigned char mask[1];
    double v;
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    ck_assert_int_eq(epi_recon_get_info(NULL, EPI_RECON_INFO_F1, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_F1, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_fundamental(rec, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_pose(rec, NULL, out), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_pose(rec, out, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_points(rec, NULL, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_errors(NULL, out, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_in_front(rec, NULL, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_inliers(rec, NULL, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_inliers(NULL, mask, 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_inliers(rec, mask, sc.n + 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_corrected_points(rec, NULL, out, sc.n), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_principal_points(rec, NULL, out), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_principal_points(rec, out, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_principal_points(NULL, out, out + 2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_corrected_points(rec, out, NULL, sc.n), EPI_E_INVALID_ARG);
    /* two outputs on one buffer */
    ck_assert(epi_recon_pose(rec, out, out + 6) < 0);
    ck_assert(epi_recon_corrected_points(rec, out, out + 1, sc.n) < 0);
    ck_assert_int_eq(epi_recon_get_param(rec, EPI_RECON_F1, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_bounds(EPI_RECON_F1, NULL, out), EPI_E_INVALID_ARG);
    (void)mask;
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

START_TEST(null_blocks)
{
    const double f[2] = { sc.f1, sc.f2 };
    ck_assert_int_eq(epi_focal_free(NULL, sc.pp1, sc.pp2, NULL, out, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_free(sc.F, NULL, sc.pp2, NULL, out, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_free(sc.F, sc.pp1, sc.pp2, NULL, NULL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_equalised(sc.F, sc.pp1, NULL, NULL, out, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_focal_fixed(sc.F, sc.pp1, sc.pp2, NULL, NULL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_motion_from_fmat(NULL, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, out + 9), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, x1, x2, sc.n, NULL, out + 9), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_optimal(NULL, x1, x2, sc.n, NULL, NULL, NULL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_optimal(sc.F, NULL, x2, sc.n, NULL, NULL, NULL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, x1, x2, sc.n, NULL, NULL),
                     EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_points(NULL, sc.t, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, NULL),
                     EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fundamental_from_pose(sc.R, sc.t, f, sc.pp1, sc.pp2, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fundamental_from_pose(sc.R, NULL, f, sc.pp1, sc.pp2, out), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

/* ================================================================ n */

START_TEST(n_small)
{
    expect_run_fail(EPI_E_TOO_FEW_POINTS, x1, x2, 0);
    expect_run_fail(EPI_E_TOO_FEW_POINTS, x1, x2, 7);
}
END_TEST

START_TEST(n_overflow)
{
    const double f[2] = { sc.f1, sc.f2 };
    const size_t big = SIZE_MAX / (2 * sizeof(double)) + 1;
    expect_run_fail(EPI_E_OVERFLOW, x1, x2, big);
    ck_assert_int_eq(epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, x1, x2, big, out, out + 9), EPI_E_OVERFLOW);
    ck_assert_int_eq(epi_triangulate_optimal(sc.F, x1, x2, big, NULL, NULL, NULL, out), EPI_E_OVERFLOW);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, x1, x2, big, out, NULL), EPI_E_OVERFLOW);
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

START_TEST(n_mismatch)
{
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    ck_assert_int_eq(epi_recon_points(rec, out, sc.n - 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_errors(rec, out, sc.n + 1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_corrected_points(rec, out, out + 2048, 0), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

START_TEST(n_blocks_zero)
{
    const double f[2] = { sc.f1, sc.f2 };
    ck_assert_int_eq(epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, x1, x2, 0, out, out + 9), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_optimal(sc.F, x1, x2, 0, NULL, NULL, NULL, out), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

/* ================================================================ non-finite */

START_TEST(nonfinite_points)
{
    x1[7] = NAN;
    expect_run_fail(EPI_E_NONFINITE, x1, x2, sc.n);
    x1[7] = sc.x1[7];
    x2[2 * sc.n - 1] = -INFINITY;
    expect_run_fail(EPI_E_NONFINITE, x1, x2, sc.n);
}
END_TEST

START_TEST(nonfinite_setters)
{
    const double bad[2] = { NAN, 1 }, Rc[9] = { 1, 0, 0, 0, 1, 0, 0, 0, INFINITY }, tc[3] = { 0, 0, 0 };
    double pp[4];
    ck_assert_int_eq(epi_recon_set_principal_points(rec, bad, sc.pp2), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_recon_get_principal_points(rec, pp, pp + 2), EPI_OK);
    ck_assert(pp[0] == sc.pp1[0]); /* kept */
    ck_assert_int_eq(epi_recon_set_image_size(rec, NAN, 480), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(rec, 640, INFINITY), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(rec, 0, 480), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(rec, -640, 480), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(rec, 640, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(rec, INFINITY, 480), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_image_size(rec, 640, NAN), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_principal_points(rec, pp, pp + 2), EPI_OK);
    ck_assert(pp[0] == sc.pp1[0]); /* still the old ones */
    ck_assert_int_eq(epi_recon_set_world_frame(rec, Rc, tc), EPI_E_NONFINITE);
}
END_TEST

START_TEST(nonfinite_blocks)
{
    double Fb[9];
    const double f[2] = { sc.f1, sc.f2 };
    memcpy(Fb, sc.F, sizeof Fb);
    Fb[2] = NAN;
    ck_assert_int_eq(epi_focal_free(Fb, sc.pp1, sc.pp2, NULL, out, NULL), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_focal_fixed(Fb, sc.pp1, sc.pp2, NULL, out, NULL), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_motion_from_fmat(Fb, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, out + 9), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_triangulate_optimal(Fb, x1, x2, sc.n, NULL, NULL, NULL, out), EPI_E_NONFINITE);
    x1[0] = INFINITY;
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, NULL), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, out + 9), EPI_E_NONFINITE);
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

/* ================================================================ degenerate */

START_TEST(no_principal_point)
{
    epi_recon_free(rec);
    rec = epi_recon_create();
    expect_run_fail(EPI_E_NO_PRINCIPAL_POINT, x1, x2, sc.n);
    ck_assert_int_eq(epi_recon_get_principal_points(rec, out, out + 2), EPI_E_NO_PRINCIPAL_POINT);
    /* unset again after setting */
    ck_assert_int_eq(epi_recon_set_principal_points(rec, sc.pp1, sc.pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_principal_points(rec, NULL, NULL), EPI_OK);
    expect_run_fail(EPI_E_NO_PRINCIPAL_POINT, x1, x2, sc.n);
}
END_TEST

START_TEST(identical_points)
{
    size_t i;
    for (i = 0; i < sc.n; i++) {
        x1[2 * i] = 10; x1[2 * i + 1] = 20;
        x2[2 * i] = 30; x2[2 * i + 1] = 40;
    }
    expect_run_fail(EPI_E_DEGENERATE, x1, x2, sc.n);
}
END_TEST

START_TEST(planar_scene)
{
    size_t n, i;
    epi_synth_rng r;
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    rel_planar(&sc, x1, x2, &n);
    epi_synth_seed(&r, 32);
    for (i = 0; i < 2 * n; i++) {
        x1[i] += 0.3 * epi_synth_gauss(&r);
        x2[i] += 0.3 * epi_synth_gauss(&r);
    }
    expect_run_fail(EPI_E_PLANAR_SCENE, x1, x2, n);
}
END_TEST

START_TEST(planar_scene_test_off)
{
    /* without the homography test, noisy planar data give a warning */
    size_t n, i;
    epi_synth_rng r;
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    rel_planar(&sc, x1, x2, &n);
    epi_synth_seed(&r, 33);
    for (i = 0; i < 2 * n; i++) {
        x1[i] += 0.3 * epi_synth_gauss(&r);
        x2[i] += 0.3 * epi_synth_gauss(&r);
    }
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_HOMOGRAPHY_TEST, 0), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_F1, sc.f1), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_F2, sc.f2), EPI_OK);
    {
        epi_status st = epi_recon_run(rec, x1, x2, n);
        double w = 0;
        ck_assert_msg(st > 0, "status %d (%s)", st, epi_recon_last_message(rec));
        ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_WARNINGS, &w), EPI_OK);
        ck_assert_msg(((int)w >> (EPI_W_HOMOGRAPHY - 1)) & 1, "WARNINGS = %g", w);
    }
}
END_TEST

START_TEST(pure_rotation)
{
    const double rot[3] = { 0.02, 0.2, -0.03 }, t0[3] = { 0, 0, 0 };
    epi_synth_rng r;
    epi_synth_project(&sc, rot, t0);
    epi_synth_seed(&r, 34);
    epi_synth_noisy(&sc, &r, 0.3, x1, x2);
    /* refused when asked to; by default answered through the rotation homography */
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_HOMOGRAPHY_ANSWER, 0), EPI_OK);
    expect_run_fail(EPI_E_PURE_ROTATION, x1, x2, sc.n);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_HOMOGRAPHY_ANSWER, 1), EPI_OK);
    ck_assert_int_eq(epi_recon_run(rec, x1, x2, sc.n), EPI_W_PURE_ROTATION);
}
END_TEST

START_TEST(pure_translation)
{
    /* parallel optical axes, sideways motion: F is skew-symmetric */
    const double rot[3] = { 0, 0, 0 }, t[3] = { -1, 0, 0 };
    epi_synth_project(&sc, rot, t);
    expect_run_fail(EPI_E_PURE_TRANSLATION, sc.x1, sc.x2, sc.n);
}
END_TEST

START_TEST(scale_points_coincide)
{
    /* the two points that fix the scale are one point: no distance */
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_SCALE, EPI_SCALE_DISTANCE), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_POINT_I, 2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_POINT_J, 5), EPI_OK);
    memcpy(x1 + 10, x1 + 4, 2 * sizeof(double));
    memcpy(x2 + 10, x2 + 4, 2 * sizeof(double));
    expect_run_fail(EPI_E_DEGENERATE, x1, x2, sc.n);
}
END_TEST

START_TEST(focal_uncertain_warning)
{
    /* a warning threshold of 0: any uncertainty of f is reported */
    double w = 0, R[9], t[3];
    epi_status st;
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FOCAL_SD_WARN, 0), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_FREE), EPI_OK);
    {
        const double rot[3] = { 0.1, -0.3, 0.05 }, t0[3] = { -1, 0.3, 0.4 };
        epi_synth_rng r;
        epi_synth_project(&sc, rot, t0);
        epi_synth_seed(&r, 35);
        epi_synth_noisy(&sc, &r, 0.5, x1, x2);
    }
    st = epi_recon_run(rec, x1, x2, sc.n);
    ck_assert_msg(st == EPI_W_FOCAL_UNCERTAIN, "status %d (%s)", st, epi_recon_last_message(rec));
    ck_assert_int_eq(epi_recon_get_info(rec, EPI_RECON_INFO_WARNINGS, &w), EPI_OK);
    ck_assert(((int)w >> (EPI_W_FOCAL_UNCERTAIN - 1)) & 1);
    ck_assert_int_eq(epi_recon_pose(rec, R, t), EPI_OK); /* a warning writes the results */
}
END_TEST

START_TEST(known_without_focal)
{
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN), EPI_OK);
    expect_run_fail(EPI_E_INVALID_ARG, x1, x2, sc.n);
}
END_TEST

START_TEST(scale_points_out_of_range)
{
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_SCALE, EPI_SCALE_DISTANCE), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_POINT_I, (double)sc.n), EPI_OK);
    expect_run_fail(EPI_E_INVALID_ARG, x1, x2, sc.n);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_POINT_I, 3), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(rec, EPI_RECON_POINT_J, 3), EPI_OK);
    expect_run_fail(EPI_E_INVALID_ARG, x1, x2, sc.n);
}
END_TEST

START_TEST(degenerate_blocks)
{
    const double Z[9] = { 0 }, f[2] = { sc.f1, sc.f2 }, f0[2] = { 0, sc.f2 }, t0[3] = { 0, 0, 0 };
    const double rank1[9] = { 1, 2, 0, 2, 4, 0, 0, 0, 0 };
    const double notR[9] = { 1, 0, 0, 0, 2, 0, 0, 0, 1 };
    ck_assert_int_eq(epi_focal_free(Z, sc.pp1, sc.pp2, NULL, out, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fundamental_from_pose(sc.R, t0, f, sc.pp1, sc.pp2, out), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fundamental_from_pose(sc.R, sc.t, f0, sc.pp1, sc.pp2, out), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_points(notR, sc.t, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, NULL),
                     EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f0, sc.pp1, sc.pp2, x1, x2, sc.n, out, NULL),
                     EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_motion_from_fmat(Z, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, out + 9), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_motion_from_fmat(rank1, f, sc.pp1, sc.pp2, x1, x2, sc.n, out, out + 9), EPI_E_DEGENERATE);
    ck_assert(rel_untouched(out, REL_COUNT(out)));
}
END_TEST

START_TEST(extreme_blocks)
{
    /* coordinates near DBL_MAX: the centroid overflows; a few nanopixels:
     * still solved; an F whose essential matrix underflows to zero */
    const double Fs[9] = { 0, 0, 0, 0, 0, -1, 0, 1, 0 }, f[2] = { 1e-10, 1e-10 }, pp0[2] = { 0, 0 };
    const double Ft[9] = { 0, 0, 0, 0, 0, -1e-160, 0, 1e-160, 1e-161 };
    double a[16], b[16], E = REL_SENTINEL, R[9], t[3];
    int i;
    for (i = 0; i < 16; i++) {
        a[i] = (i % 2 ? 1.0 : -1.0) * 1.48e308;
        b[i] = 1.7e308;
    }
    ck_assert_int_eq(epi_triangulate_optimal(Fs, a, b, 8, NULL, NULL, NULL, &E), EPI_E_NUMERICAL);
    ck_assert(rel_untouched(&E, 1));
    for (i = 0; i < 16; i++) {
        a[i] = 1e-9 * (i % 5);
        b[i] = 1e-9 * (i % 3);
    }
    ck_assert_int_eq(epi_triangulate_optimal(Fs, a, b, 8, NULL, NULL, NULL, &E), EPI_OK);
    ck_assert(isfinite(E) && E >= 0);
    for (i = 0; i < 16; i++) {
        a[i] = i % 5;
        b[i] = i % 3;
    }
    rel_fill(R, 9);
    rel_fill(t, 3);
    ck_assert_int_eq(epi_motion_from_fmat(Ft, f, pp0, pp0, a, b, 8, R, t), EPI_E_DEGENERATE);
    ck_assert(rel_untouched(R, 9) && rel_untouched(t, 3));
}
END_TEST

START_TEST(alias_blocks)
{
    double Fc[9], pts[2 * 1024];
    const double f[2] = { sc.f1, sc.f2 };
    memcpy(Fc, sc.F, sizeof Fc);
    memcpy(pts, x1, sizeof(double) * 2 * sc.n);
    ck_assert_int_eq(epi_focal_free(Fc, sc.pp1, sc.pp2, NULL, Fc + 1, NULL), EPI_E_ALIASING);
    ck_assert_int_eq(epi_motion_from_fmat(Fc, f, sc.pp1, sc.pp2, x1, x2, sc.n, Fc, out), EPI_E_ALIASING);
    ck_assert_int_eq(epi_triangulate_optimal(Fc, pts, x2, sc.n, pts, NULL, NULL, NULL), EPI_E_ALIASING);
    ck_assert_int_eq(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, pts, x2, sc.n, pts, NULL), EPI_E_ALIASING);
    ck_assert_int_eq(epi_fundamental_from_pose(Fc, sc.t, f, sc.pp1, sc.pp2, Fc), EPI_E_ALIASING);
    ck_assert(memcmp(Fc, sc.F, sizeof Fc) == 0 && memcmp(pts, x1, sizeof(double) * 2 * sc.n) == 0);
}
END_TEST

/* ================================================================ configurations */

/* camera 2 at C (camera-1 frame) looking at P: X2 = R X1 + t */
static void look_at(const double *C, const double *P, double *R, double *t)
{
    double z[3] = { P[0] - C[0], P[1] - C[1], P[2] - C[2] }, x[3], y[3], n;
    int i;
    n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (i = 0; i < 3; i++)
        z[i] /= n;
    x[0] = z[2]; x[1] = 0; x[2] = -z[0]; /* (0, 1, 0) x z */
    n = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= n;
    x[2] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (i = 0; i < 3; i++) {
        R[i] = x[i];
        R[3 + i] = y[i];
        R[6 + i] = z[i];
    }
    for (i = 0; i < 3; i++)
        t[i] = -(R[3 * i] * C[0] + R[3 * i + 1] * C[1] + R[3 * i + 2] * C[2]);
}

/* _i: 0 general, 1 fixating, 2 symmetric, 3 advancing, 4 pure translation.
 * Exact F of the configuration; the documented status of each method. */
START_TEST(focal_configurations)
{
    static const double C[5][3] = { { 2, 0.5, 0.3 }, { 2, 0, 0 }, { 2, 0, 0.2540333075527 }, { 0, 0, -1.5 },
                                    { -1, 0, 0 } };
    static const double P[5][3] = { { 0.5, 0.8, 9 }, { 0, 0, 8 }, { 0, 0, 8 }, { 0.8, 0, 6 }, { -1, 0, 5 } };
    static const double fs[5][2] = { { 1000, 1100 }, { 1000, 1000 }, { 1000, 1000 }, { 1000, 1000 },
                                     { 1000, 1000 } };
    /* free, equalised, fixed */
    static const epi_status want[5][3] = {
        { EPI_OK, EPI_OK, EPI_E_FOCAL_IMAGINARY },
        { EPI_E_FIXATING, EPI_E_FIXATING, EPI_OK },
        { EPI_E_SYMMETRIC, EPI_E_SYMMETRIC, EPI_E_SYMMETRIC },
        { EPI_E_ADVANCING_CAMERA, EPI_E_ADVANCING_CAMERA, EPI_OK },
        { EPI_E_PURE_TRANSLATION, EPI_E_PURE_TRANSLATION, EPI_E_PURE_TRANSLATION },
    };
    const double pp[2] = { 320, 240 };
    double R[9], t[3], Fp[9], fo[2], g = REL_SENTINEL;
    epi_status st;
    if (_i == 3) { /* on camera 1's optical axis, turned towards P */
        double Cc[3] = { 0, 0, -1.5 };
        look_at(Cc, P[3], R, t);
    } else {
        look_at(C[_i], P[_i], R, t);
    }
    ck_assert_int_eq(epi_fundamental_from_pose(R, t, fs[_i], pp, pp, Fp), EPI_OK);
    rel_fill(fo, 2);
    st = epi_focal_free(Fp, pp, pp, NULL, fo, NULL);
    ck_assert_msg(st == want[_i][0], "configuration %d, free: %d", _i, st);
    if (st == EPI_OK)
        ck_assert(fabs(fo[0] - fs[_i][0]) < 1e-6 * fs[_i][0] && fabs(fo[1] - fs[_i][1]) < 1e-6 * fs[_i][1]);
    else
        ck_assert(rel_untouched(fo, 2));
    st = epi_focal_equalised(Fp, pp, pp, NULL, &g, NULL);
    ck_assert_msg(st == want[_i][1], "configuration %d, equalised: %d", _i, st);
    g = REL_SENTINEL;
    st = epi_focal_fixed(Fp, pp, pp, NULL, &g, NULL);
    ck_assert_msg(st == want[_i][2], "configuration %d, fixed: %d", _i, st);
    if (st == EPI_OK)
        ck_assert_msg(fabs(g - fs[_i][0]) < 1e-6 * fs[_i][0], "configuration %d: f = %.17g", _i, g);
    else
        ck_assert(rel_untouched(&g, 1));
}
END_TEST

/* ================================================================ state */

START_TEST(no_result_before_run) { expect_no_result(); }
END_TEST

START_TEST(failure_clears_result)
{
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    x2[4] = NAN;
    expect_run_fail(EPI_E_NONFINITE, x1, x2, sc.n);
}
END_TEST

START_TEST(unknown_keys)
{
    static const int bad[] = { 0, -1, 299, 350, 399, 418, 500, 1000, INT32_MIN, INT32_MAX };
    double v = REL_SENTINEL, lo = REL_SENTINEL, hi = REL_SENTINEL;
    const char *name = NULL;
    int kind = -12345, key = -12345;
    size_t k;
    ck_assert_int_ge(epi_recon_run(rec, x1, x2, sc.n), 0);
    for (k = 0; k < REL_COUNT(bad); k++) {
        ck_assert_int_eq(epi_recon_set_param(rec, (epi_recon_param)bad[k], 1.0), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_get_param(rec, (epi_recon_param)bad[k], &v), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_param_bounds((epi_recon_param)bad[k], &lo, &hi), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_get_info(rec, (epi_recon_info)bad[k], &v), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_param_info((epi_recon_param)bad[k], &name, &kind, &v, &lo, &hi, &name),
                         EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_recon_param_choice((epi_recon_param)bad[k], 0, &name, &v, &name), EPI_E_INVALID_ARG);
    }
    ck_assert_int_eq(epi_recon_param_key(epi_recon_param_count(), &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_key((size_t)-1, &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_key(0, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_choice(EPI_RECON_F1, 0, &name, &v, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_param_choice(EPI_RECON_SCALE, 1000, &name, &v, NULL), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(&v, 1) && rel_untouched(&lo, 1) && rel_untouched(&hi, 1));
    ck_assert(name == NULL && kind == -12345 && key == -12345);
    ck_assert_int_eq(epi_recon_param_info(EPI_RECON_SCALE, NULL, NULL, NULL, NULL, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_recon_param_choice(EPI_RECON_SCALE, 0, NULL, NULL, NULL), EPI_OK);
}
END_TEST

START_TEST(every_key_documented)
{
    /* the library accepts exactly the keys the header documents */
    double lo, hi;
    int key;
    for (key = 300; key < 400; key++) {
        int known = epi_recon_param_bounds((epi_recon_param)key, &lo, &hi) == EPI_OK, listed = 0;
        size_t k;
        for (k = 0; k < EPI_NRECON_PARAMS; k++)
            listed |= epi_recon_param_spec[k].key == key;
        ck_assert_msg(known == listed, "recon key %d: param_bounds %s it, the query %s it", key,
                      known ? "accepts" : "rejects", listed ? "lists" : "does not list");
    }
    for (key = 100; key < 200; key++) {
        int known = epi_fmat_param_bounds((epi_fmat_param)key, &lo, &hi) == EPI_OK, listed = 0;
        size_t k;
        for (k = 0; k < EPI_NFMAT_PARAMS; k++)
            listed |= epi_fmat_param_spec[k].key == key;
        ck_assert_msg(known == listed, "fmat key %d: param_bounds %s it, the query %s it", key,
                      known ? "accepts" : "rejects", listed ? "lists" : "does not list");
    }
}
END_TEST

/* ================================================================ params */

/* _i = 8 * spec index + form, forms as in check_matrix.c */
START_TEST(param_bounds_cell)
{
    const epi_param_spec *ps = &epi_recon_param_spec[_i / 8];
    int form = _i % 8, integer = ps->integer;
    double lo, hi, v, before, after;
    epi_status st;
    static const epi_status run_statuses[] = {
        EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_FOCAL_UNCERTAIN, EPI_W_POINTS_BEHIND, EPI_W_HOMOGRAPHY,
        EPI_E_INVALID_ARG, EPI_E_NUMERICAL, EPI_E_DEGENERATE, EPI_E_FOCAL_IMAGINARY, EPI_E_FIXATING,
        EPI_E_SYMMETRIC, EPI_E_PURE_ROTATION, EPI_E_PLANAR_SCENE, EPI_E_PURE_TRANSLATION, EPI_E_ADVANCING_CAMERA,
        EPI_W_PLANAR_SCENE, EPI_W_PURE_ROTATION, EPI_W_FOCAL_AMBIGUOUS, EPI_W_FOCAL_MODEL_REJECTED
    };
    ck_assert_int_eq(epi_recon_param_bounds((epi_recon_param)ps->key, &lo, &hi), EPI_OK);
    switch (form) {
    case 0: v = lo; break;
    case 1: v = hi; break;
    case 2: v = integer ? lo + 1 : nextafter(lo, hi); break;
    case 3: v = integer ? hi - 1 : nextafter(hi, lo); break;
    case 4: v = integer ? lo - 1 : nextafter(lo, -INFINITY); break;
    case 5: v = integer ? hi + 1 : nextafter(hi, INFINITY); break;
    case 6: v = NAN; break;
    default: v = integer ? lo + 0.5 : INFINITY; break;
    }
    if (integer && (form == 2 || form == 3) && hi - lo < 1)
        v = form == 2 ? lo : hi;
    epi_recon_get_param(rec, (epi_recon_param)ps->key, &before);
    st = epi_recon_set_param(rec, (epi_recon_param)ps->key, v);
    epi_recon_get_param(rec, (epi_recon_param)ps->key, &after);
    if (form < 4) {
        ck_assert_msg(st == EPI_OK, "%s = %.17g in [%g, %g]: %d", ps->name, v, lo, hi, st);
        ck_assert(after == v);
    } else {
        ck_assert_msg(st == EPI_E_INVALID_ARG, "%s = %.17g outside [%g, %g]: %d", ps->name, v, lo, hi, st);
        ck_assert(memcmp(&before, &after, sizeof before) == 0);
    }
    if (ps->key == EPI_RECON_MAX_ITER && v > 1000)
        epi_recon_set_param(rec, EPI_RECON_TOL, 1e-6);
    st = epi_recon_run(rec, x1, x2, sc.n);
    ck_assert_msg(rel_is_documented(st, run_statuses, REL_COUNT(run_statuses)), "%s = %.17g: run gave %d (%s)",
                  ps->name, v, st, epi_recon_last_message(rec));
    if (st < 0)
        expect_no_result();
}
END_TEST

static Suite *recon_suite(void)
{
    Suite *s = suite_create("recon_matrix");
    TCase *tc;

    tc = tcase_create("null");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, null_run);
    tcase_add_test(tc, null_setters);
    tcase_add_test(tc, null_getters);
    tcase_add_test(tc, null_blocks);
    suite_add_tcase(s, tc);

    tc = tcase_create("count");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, n_small);
    tcase_add_test(tc, n_overflow);
    tcase_add_test(tc, n_mismatch);
    tcase_add_test(tc, n_blocks_zero);
    suite_add_tcase(s, tc);

    tc = tcase_create("nonfinite");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, nonfinite_points);
    tcase_add_test(tc, nonfinite_setters);
    tcase_add_test(tc, nonfinite_blocks);
    suite_add_tcase(s, tc);

    tc = tcase_create("degenerate");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, no_principal_point);
    tcase_add_test(tc, identical_points);
    tcase_add_test(tc, planar_scene);
    tcase_add_test(tc, planar_scene_test_off);
    tcase_add_test(tc, pure_rotation);
    tcase_add_test(tc, pure_translation);
    tcase_add_test(tc, known_without_focal);
    tcase_add_test(tc, scale_points_out_of_range);
    tcase_add_test(tc, scale_points_coincide);
    tcase_add_test(tc, focal_uncertain_warning);
    suite_add_tcase(s, tc);

    tc = tcase_create("blocks");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, focal_configurations, 0, 5);
    tcase_add_test(tc, degenerate_blocks);
    tcase_add_test(tc, alias_blocks);
    tcase_add_test(tc, extreme_blocks);
    suite_add_tcase(s, tc);

    tc = tcase_create("state");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, no_result_before_run);
    tcase_add_test(tc, failure_clears_result);
    tcase_add_test(tc, unknown_keys);
    tcase_add_test(tc, every_key_documented);
    suite_add_tcase(s, tc);

    tc = tcase_create("params");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, param_bounds_cell, 0, 8 * (int)EPI_NRECON_PARAMS);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(recon_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
