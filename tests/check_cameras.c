/* SPDX-License-Identifier: BSD-3-Clause */
/* Camera matrices as input to the reconstruction (epi_recon_set_cameras):
 * exact recovery with non-square pixels and skew, the square-pixel camera
 * giving bit for bit the results of the focal-length API, the bias of the
 * square-pixel model removed under noise, the errors and corrected points
 * in the user's pixels, the interaction with the focal method and the
 * principal points, and bad cameras. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "synth.h"
#include "testutil.h"

#define SIG 0.2 /* px, noise of the bias test */

/* a sphere scene re-projected through real cameras: X2 = R X1 + t */
typedef struct kscene {
    epi_synth_scene s;
    double K1[9], K2[9];
    double x1[2 * 512], x2[2 * 512];
} kscene;

static void project(const double K[9], const double X[3], double *x)
{
    x[0] = (K[0] * X[0] + K[1] * X[1]) / X[2] + K[2];
    x[1] = K[4] * X[1] / X[2] + K[5];
}

static void make_kscene(kscene *k, double aspect2, double skew1, double skew2)
{
    const double K1[9] = { 610, skew1, 297, 0, 610 * 0.97, 305, 0, 0, 1 };
    const double K2[9] = { 590, skew2, 304, 0, 590 * aspect2, 296, 0, 0, 1 };
    size_t i;
    epi_synth_make(&k->s, EPI_SYNTH_SPHERE, 600);
    memcpy(k->K1, K1, sizeof K1);
    memcpy(k->K2, K2, sizeof K2);
    for (i = 0; i < k->s.n; i++) {
        const double *X = k->s.X + 3 * i;
        double Y[3];
        int a;
        for (a = 0; a < 3; a++)
            Y[a] = k->s.R[3 * a] * X[0] + k->s.R[3 * a + 1] * X[1] + k->s.R[3 * a + 2] * X[2] + k->s.t[a];
        project(K1, X, k->x1 + 2 * i);
        project(K2, Y, k->x2 + 2 * i);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

START_TEST(exact_recovery_with_skew_and_aspect)
{
    kscene k;
    epi_recon *r = epi_recon_create();
    double R[9], t[3], E = -1, f1 = 0, m = -1, X[3 * 512], c1[2 * 512], c2[2 * 512], p[2], worst = 0;
    size_t i, n;
    make_kscene(&k, 1.04, 3.0, -12.0);
    n = k.s.n;
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_cameras(r, k.K1, k.K2), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, k.x1, k.x2, n), 0); /* no principal points needed */
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
    ck_assert_double_lt(epi_t_rot_err_deg(R, k.s.R), 1e-6);
    ck_assert_double_lt(epi_t_dir_err_deg(t, k.s.t), 1e-6);
    ck_assert_int_eq(epi_recon_get_info(r, EPI_RECON_INFO_REPROJECTION_ERROR, &E), EPI_OK);
    ck_assert_double_lt(E, 1e-12);
    ck_assert_int_eq(epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_METHOD_USED, &m), EPI_OK);
    ck_assert_double_eq(m, EPI_FOCAL_KNOWN);
    ck_assert_int_eq(epi_recon_get_info(r, EPI_RECON_INFO_F1, &f1), EPI_OK);
    ck_assert_double_eq(f1, k.K1[0]);
    /* the 3-D points project through K1 onto the corrected points */
    ck_assert_int_eq(epi_recon_points(r, X, n), EPI_OK);
    ck_assert_int_eq(epi_recon_corrected_points(r, c1, c2, n), EPI_OK);
    for (i = 0; i < n; i++) {
        project(k.K1, X + 3 * i, p);
        worst = fmax(worst, fmax(fabs(p[0] - c1[2 * i]), fabs(p[1] - c1[2 * i + 1])));
    }
    ck_assert_double_lt(worst, 1e-6);
    epi_recon_free(r);
}
END_TEST

/* the square-pixel K is the focal-length API, bit for bit */
START_TEST(square_camera_is_the_focal_length_api)
{
    epi_synth_scene s;
    epi_synth_rng g;
    double x1[2 * 512], x2[2 * 512], K1[9] = { 0 }, K2[9] = { 0 };
    double R[2][9], t[2][3], X[2][3 * 512], c1[2][2 * 512], c2[2][2 * 512], e[2][512], info[2][14];
    epi_status st[2];
    int a, k;
    epi_synth_make(&s, _i == 0 ? EPI_SYNTH_SPHERE : EPI_SYNTH_TWO_PLANES, 600);
    epi_synth_seed(&g, 7 + (uint64_t)_i);
    epi_synth_noisy(&s, &g, 0.7, x1, x2);
    K1[0] = K1[4] = 640; K1[2] = s.pp1[0]; K1[5] = s.pp1[1]; K1[8] = 1;
    K2[0] = K2[4] = 575; K2[2] = s.pp2[0] + 3; K2[5] = s.pp2[1] - 2; K2[8] = 1;
    for (a = 0; a < 2; a++) {
        epi_recon *r = epi_recon_create();
        ck_assert_ptr_nonnull(r);
        if (a == 0) {
            double pp1[2] = { K1[2], K1[5] }, pp2[2] = { K2[2], K2[5] };
            ck_assert_int_eq(epi_recon_set_principal_points(r, pp1, pp2), EPI_OK);
            ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN), EPI_OK);
            ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F1, K1[0]), EPI_OK);
            ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F2, K2[0]), EPI_OK);
        } else {
            ck_assert_int_eq(epi_recon_set_cameras(r, K1, K2), EPI_OK);
        }
        st[a] = epi_recon_run(r, x1, x2, s.n);
        ck_assert_int_ge(st[a], 0);
        epi_recon_pose(r, R[a], t[a]);
        epi_recon_points(r, X[a], s.n);
        epi_recon_corrected_points(r, c1[a], c2[a], s.n);
        epi_recon_errors(r, e[a], s.n);
        for (k = 0; k < 14; k++)
            ck_assert_int_eq(epi_recon_get_info(r, (epi_recon_info)(EPI_RECON_INFO_F1 + k), &info[a][k]), EPI_OK);
        epi_recon_free(r);
    }
    ck_assert_int_eq(st[0], st[1]);
    ck_assert(memcmp(R[0], R[1], sizeof R[0]) == 0 && memcmp(t[0], t[1], sizeof t[0]) == 0);
    ck_assert(memcmp(X[0], X[1], 3 * s.n * sizeof(double)) == 0);
    ck_assert(memcmp(c1[0], c1[1], 2 * s.n * sizeof(double)) == 0 &&
              memcmp(c2[0], c2[1], 2 * s.n * sizeof(double)) == 0);
    ck_assert(memcmp(e[0], e[1], s.n * sizeof(double)) == 0);
    ck_assert(memcmp(info[0], info[1], sizeof info[0]) == 0);
}
END_TEST

/* Under noise the square-pixel model of the same cameras is biased; the
 * full K is not: median errors over 40 draws, raw points in both runs. */
START_TEST(full_camera_removes_the_square_pixel_bias)
{
    kscene k;
    epi_synth_rng g;
    double x1[2 * 512], x2[2 * 512], rk[40], tk[40], rs[40], ts[40], E_k = 0, E_s = 0;
    int d;
    make_kscene(&k, 0.94, 4.0, 17.0);
    epi_synth_seed(&g, 11);
    for (d = 0; d < 40; d++) {
        epi_recon *a = epi_recon_create(), *b = epi_recon_create();
        double R[9], t[3], pp1[2] = { k.K1[2], k.K1[5] }, pp2[2] = { k.K2[2], k.K2[5] }, e;
        size_t i;
        for (i = 0; i < 2 * k.s.n; i++) {
            x1[i] = k.x1[i] + SIG * epi_synth_gauss(&g);
            x2[i] = k.x2[i] + SIG * epi_synth_gauss(&g);
        }
        ck_assert_ptr_nonnull(a);
        ck_assert_ptr_nonnull(b);
        ck_assert_int_eq(epi_recon_set_cameras(a, k.K1, k.K2), EPI_OK);
        ck_assert_int_ge(epi_recon_run(a, x1, x2, k.s.n), 0);
        epi_recon_pose(a, R, t);
        rk[d] = epi_t_rot_err_deg(R, k.s.R);
        tk[d] = epi_t_dir_err_deg(t, k.s.t);
        epi_recon_get_info(a, EPI_RECON_INFO_REPROJECTION_ERROR, &e);
        E_k += e;
        ck_assert_int_eq(epi_recon_set_principal_points(b, pp1, pp2), EPI_OK);
        ck_assert_int_eq(epi_recon_set_param(b, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN), EPI_OK);
        ck_assert_int_eq(epi_recon_set_param(b, EPI_RECON_F1, sqrt(k.K1[0] * k.K1[4])), EPI_OK);
        ck_assert_int_eq(epi_recon_set_param(b, EPI_RECON_F2, sqrt(k.K2[0] * k.K2[4])), EPI_OK);
        ck_assert_int_ge(epi_recon_run(b, x1, x2, k.s.n), 0);
        epi_recon_pose(b, R, t);
        rs[d] = epi_t_rot_err_deg(R, k.s.R);
        ts[d] = epi_t_dir_err_deg(t, k.s.t);
        epi_recon_get_info(b, EPI_RECON_INFO_REPROJECTION_ERROR, &e);
        E_s += e;
        epi_recon_free(a);
        epi_recon_free(b);
    }
    qsort(rk, 40, sizeof(double), cmp_double);
    qsort(tk, 40, sizeof(double), cmp_double);
    qsort(rs, 40, sizeof(double), cmp_double);
    qsort(ts, 40, sizeof(double), cmp_double);
    printf("full K: median rotation %.4f deg, translation %.4f deg, mean E %.1f px^2; square-pixel model: %.4f deg, "
           "%.4f deg, mean E %.1f px^2\n", rk[20], tk[20], E_k / 40, rs[20], ts[20], E_s / 40);
    ck_assert_double_lt(rk[20], 0.5 * rs[20]);
    ck_assert_double_lt(tk[20], 0.5 * ts[20]);
    /* the model that holds fits better, E near its expectation (n - 5) sigma^2
     * (4 coordinates a point, 3 for the point, 5 for the pose) */
    ck_assert_double_lt(E_k, E_s);
    ck_assert_double_lt(E_k / 40, 1.2 * ((double)k.s.n - 5.0) * SIG * SIG);
    ck_assert_double_gt(E_k / 40, 0.8 * ((double)k.s.n - 5.0) * SIG * SIG);
}
END_TEST

START_TEST(cameras_override_and_unset)
{
    kscene k;
    epi_recon *r = epi_recon_create();
    double m = -1, f2 = 0, pp[2];
    make_kscene(&k, 1.02, 0.0, 5.0);
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_FREE), EPI_OK);
    ck_assert_int_eq(epi_recon_set_cameras(r, k.K1, k.K2), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, k.x1, k.x2, k.s.n), 0);
    epi_recon_get_info(r, EPI_RECON_INFO_FOCAL_METHOD_USED, &m);
    epi_recon_get_info(r, EPI_RECON_INFO_F2, &f2);
    ck_assert_double_eq(m, EPI_FOCAL_KNOWN);
    ck_assert_double_eq(f2, k.K2[0]);
    /* the focal method is kept and applies again once the cameras are unset */
    ck_assert_int_eq(epi_recon_get_param(r, EPI_RECON_FOCAL_METHOD, &m), EPI_OK);
    ck_assert_double_eq(m, EPI_FOCAL_FREE);
    ck_assert_int_eq(epi_recon_get_principal_points(r, pp, pp), EPI_E_NO_PRINCIPAL_POINT);
    ck_assert_int_eq(epi_recon_set_cameras(r, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_recon_run(r, k.x1, k.x2, k.s.n), EPI_E_NO_PRINCIPAL_POINT);
    epi_recon_free(r);
}
END_TEST

START_TEST(bad_cameras)
{
    kscene k;
    epi_recon *r = epi_recon_create();
    double bad[9], R[9], t[3];
    /* entry, value: non-finite, not upper triangular, last row, focal lengths */
    const struct { int i; double v; } cases[] = {
        { 0, NAN }, { 4, INFINITY }, { 2, -INFINITY }, { 1, NAN }, { 3, 1e-3 }, { 6, 0.5 }, { 7, -1 },
        { 8, 2 }, { 8, 0 }, { 0, 0 }, { 0, -600 }, { 4, 0 }, { 4, -1 }, { 0, 1e-320 }, { 4, 1e-320 },
    };
    size_t c;
    int which;
    make_kscene(&k, 1.0, 0.0, 0.0);
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_cameras(NULL, k.K1, k.K2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_cameras(r, k.K1, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_cameras(r, NULL, k.K2), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_cameras(r, k.K1, k.K2), EPI_OK);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (which = 0; which < 2; which++) {
            memcpy(bad, which == 0 ? k.K1 : k.K2, sizeof bad);
            bad[cases[c].i] = cases[c].v;
            ck_assert_int_eq(which == 0 ? epi_recon_set_cameras(r, bad, k.K2) : epi_recon_set_cameras(r, k.K1, bad),
                             EPI_E_INVALID_CAMERA);
            ck_assert_ptr_nonnull(strstr(epi_recon_last_message(r), which == 0 ? "K1" : "K2"));
        }
    /* the old cameras are kept: the run is calibrated and exact */
    ck_assert_int_ge(epi_recon_run(r, k.x1, k.x2, k.s.n), 0);
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
    ck_assert_double_lt(epi_t_rot_err_deg(R, k.s.R), 1e-6);
    epi_recon_free(r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cameras");
    TCase *tc = tcase_create("cameras");
    SRunner *sr;
    int failed;
    tcase_add_test(tc, exact_recovery_with_skew_and_aspect);
    tcase_add_loop_test(tc, square_camera_is_the_focal_length_api, 0, 2);
    tcase_add_test(tc, full_camera_removes_the_square_pixel_bias);
    tcase_add_test(tc, cameras_override_and_unset);
    tcase_add_test(tc, bad_cameras);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
