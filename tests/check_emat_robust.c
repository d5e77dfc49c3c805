/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Check suite of epi_emat's robust estimation: noise and mismatches, the
 * noise level and the automatic threshold, repeated points, and the
 * bounded influence of the refit's inlier set.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <epipolar.h>

#include "calib_scene.h"
#include "synth.h"

static epi_emat *est;
static void setup(void) { est = epi_emat_create(); ck_assert_ptr_nonnull(est); }
static void teardown(void) { epi_emat_free(est); }

/* sigma = 1 px, 50% mismatches: pose near the truth, inliers found,
 * sigma estimated, covariance consistent with the KCR bound */
START_TEST(noisy_robust)
{
    static epi_calib_scene sc;
    double E[9], R[9], t[3], sig, cov[36], kcr[36];
    epi_calib_make(&sc, 300, 0.5, 1.0, 7 + (uint64_t)_i);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 3.0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_SIGMA, &sig), EPI_OK);
    ck_assert_msg(sig > 0.8 && sig < 1.2, "sigma %.3f", sig);
    ck_assert_int_eq(epi_emat_covariance(est, cov), EPI_OK);
    {
        /* the KCR bound over the true inliers only */
        static double a[2000], b[2000];
        size_t i, m = 0;
        double tr_c = 0.0, tr_k = 0.0;
        for (i = 0; i < sc.n; i++)
            if (!sc.out[i]) {
                a[2 * m] = sc.X1t[2 * i]; a[2 * m + 1] = sc.X1t[2 * i + 1];
                b[2 * m] = sc.X2t[2 * i]; b[2 * m + 1] = sc.X2t[2 * i + 1];
                m++;
            }
        ck_assert_int_eq(epi_emat_kcr_bound(a, b, m, epi_calib_K1, epi_calib_K2, sc.R, sc.t, 1.0, kcr), EPI_OK);
        for (i = 0; i < 6; i++) {
            tr_c += cov[7 * i];
            tr_k += kcr[7 * i];
        }
        ck_assert_msg(tr_c > 0.6 * tr_k && tr_c < 1.6 * tr_k, "trace %.3g vs bound %.3g", tr_c, tr_k);
        /* the error within 5 standard deviations of the bound */
        ck_assert_msg(epi_calib_rot_err(R, sc.R) < 5.0 * sqrt(kcr[0] + kcr[7] + kcr[14]), "rotation error %.3g",
                      epi_calib_rot_err(R, sc.R));
    }
}
END_TEST

/* many-to-one matches (one pair repeated 150 times, as SIFT gives when
 * points repeat): a pose near the truth, a finite sigma, no failure */
START_TEST(repeated_points)
{
    static epi_calib_scene sc;
    static double a[2000], b[2000];
    double E[9], R[9], t[3], sig;
    size_t i, n = 0;
    epi_calib_make(&sc, 250, 0.2, 0.5, 31);
    for (i = 0; i < 250; i++) {
        a[2 * n] = sc.x1[2 * i]; a[2 * n + 1] = sc.x1[2 * i + 1];
        b[2 * n] = sc.x2[2 * i]; b[2 * n + 1] = sc.x2[2 * i + 1];
        n++;
    }
    for (i = 0; i < 150; i++) { /* a mismatch, repeated */
        a[2 * n] = 100.0; a[2 * n + 1] = 200.0;
        b[2 * n] = 500.0; b[2 * n + 1] = 50.0;
        n++;
    }
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, a, b, n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(epi_calib_rot_err(R, sc.R) < 0.01 && epi_calib_t_err(t, sc.t) < 0.05, "%.3g %.3g", epi_calib_rot_err(R, sc.R), epi_calib_t_err(t, sc.t));
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_SIGMA, &sig), EPI_OK);
    ck_assert_msg(sig > 0.3 && sig < 0.8, "sigma %.3g", sig);
}
END_TEST

/* the automatic threshold (the default) lands near 3 sigma for sigma
 * from 0.3 to 3 px with 40% mismatches, within its bounds, and the pose
 * is within 4 x the KCR bound as with the threshold set to 3 sigma */
START_TEST(auto_threshold)
{
    static const double sig[4] = { 0.3, 0.7, 1.5, 3.0 };
    static epi_calib_scene sc;
    static double a[2000], b[2000];
    double E[9], R[9], t[3], v, er_auto, kcr[36], bound;
    size_t i, m = 0;
    epi_calib_make(&sc, 400, 0.4, sig[_i], 900 + (uint64_t)_i);
    for (i = 0; i < sc.n; i++)
        if (!sc.out[i]) {
            a[2 * m] = sc.X1t[2 * i]; a[2 * m + 1] = sc.X1t[2 * i + 1];
            b[2 * m] = sc.X2t[2 * i]; b[2 * m + 1] = sc.X2t[2 * i + 1];
            m++;
        }
    ck_assert_int_eq(epi_emat_kcr_bound(a, b, m, epi_calib_K1, epi_calib_K2, sc.R, sc.t, sig[_i], kcr), EPI_OK);
    bound = sqrt(kcr[0] + kcr[7] + kcr[14]);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_msg(fabs(v / (3.0 * sig[_i]) - 1.0) < 0.15, "sigma %g px: threshold %g px", sig[_i], v);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    er_auto = epi_calib_rot_err(R, sc.R);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 3.0 * sig[_i]), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(er_auto < 4.0 * bound && epi_calib_rot_err(R, sc.R) < 4.0 * bound,
                  "rotation error %g (automatic), %g (3 sigma), bound %g", er_auto, epi_calib_rot_err(R, sc.R), bound);
    /* the bounds hold */
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 0.0), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD_MAX, 0.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_msg(v <= 0.5 && (sig[_i] < 0.2 || v == 0.5), "threshold %g above its maximum", v);
}
END_TEST

/* Bounded influence: three inliers of image 2 moved at least 200 px along
 * their epipolar lines, away from the image of their point at infinity (a
 * depth unlike the scene's: a large parallax), then 2.7 px (Sampson) off
 * them, to either side, within the 3 px threshold. By distance they are
 * inliers, but most have a leverage far above the mean 5 / m: at most one
 * of the three stays in the inlier set (with the points behind the cameras
 * kept, so that only the leverage can take them out; without the test two
 * or three stay in each of these scenes, and the translation is 1.2-12
 * times further off), the scene's inliers stay in, and the translation is
 * within 0.005 rad. A planted point left in is one the fit of the inliers
 * alone explains to within T sqrt(5 (5 / m) / h). */
START_TEST(bounded_influence)
{
    enum { PLANTED = 3 };
    static epi_calib_scene sc;
    double E[9], Et[9], R[9], t[3];
    unsigned char mask[1000];
    size_t i, planted[PLANTED], kept = 0, inliers = 0;
    epi_synth_rng r;
    int k = 0, tries;
    epi_calib_make(&sc, 300, 0.0, 0.5, 4242 + (uint64_t)_i);
    epi_calib_essential(sc.R, sc.t, Et);
    epi_synth_seed(&r, 77 + (uint64_t)_i);
    for (tries = 0, i = 0; k < PLANTED && tries < 1000; tries++, i = (i + 37) % sc.n) {
        const double *y1 = sc.y1 + 2 * i;
        double l[3], L[2], M[2], y2[2], yinf[3], x2[2], xinf[2], u[2], nl, nm, shift, delta;
        int j;
        /* the epipolar line of y1 in image 2's pixels, L = K2^-T E y1 (its first two entries) */
        for (j = 0; j < 3; j++)
            l[j] = Et[3 * j] * y1[0] + Et[3 * j + 1] * y1[1] + Et[3 * j + 2];
        L[0] = l[0] / epi_calib_K2[0];
        L[1] = (l[1] - epi_calib_K2[1] * L[0]) / epi_calib_K2[4];
        nl = sqrt(L[0] * L[0] + L[1] * L[1]);
        u[0] = -L[1] / nl; /* the line's direction */
        u[1] = L[0] / nl;
        for (j = 0; j < 3; j++) /* the point at infinity, R y1, in pixels */
            yinf[j] = sc.R[3 * j] * y1[0] + sc.R[3 * j + 1] * y1[1] + sc.R[3 * j + 2];
        if (!(yinf[2] > 0.0))
            continue;
        yinf[0] /= yinf[2];
        yinf[1] /= yinf[2];
        epi_calib_to_pixels(epi_calib_K2, yinf, xinf, 1);
        if (u[0] * (sc.X2t[2 * i] - xinf[0]) + u[1] * (sc.X2t[2 * i + 1] - xinf[1]) < 0.0) {
            u[0] = -u[0]; /* away from the point at infinity */
            u[1] = -u[1];
        }
        /* to 90% of the way to the image's border (10 px in), at least 200 px */
        shift = HUGE_VAL;
        for (j = 0; j < 2; j++) {
            const double lo = 10.0, hi = j == 0 ? 630.0 : 470.0, c = sc.X2t[2 * i + j];
            if (u[j] > 1e-12 && (hi - c) / u[j] < shift)
                shift = (hi - c) / u[j];
            if (u[j] < -1e-12 && (lo - c) / u[j] < shift)
                shift = (lo - c) / u[j];
        }
        shift *= 0.9;
        if (!(shift >= 200.0))
            continue;
        x2[0] = sc.X2t[2 * i] + shift * u[0];
        x2[1] = sc.X2t[2 * i + 1] + shift * u[1];
        /* image 1's gradient of x2^T F x1, M = K1^-T E^T y2: Sampson = delta |L| / sqrt(|L|^2 + |M|^2) */
        y2[1] = (x2[1] - epi_calib_K2[5]) / epi_calib_K2[4];
        y2[0] = (x2[0] - epi_calib_K2[2] - epi_calib_K2[1] * y2[1]) / epi_calib_K2[0];
        for (j = 0; j < 2; j++)
            l[j] = Et[j] * y2[0] + Et[3 + j] * y2[1] + Et[6 + j];
        M[0] = l[0] / epi_calib_K1[0];
        M[1] = (l[1] - epi_calib_K1[1] * M[0]) / epi_calib_K1[4];
        nm = sqrt(M[0] * M[0] + M[1] * M[1]);
        delta = 2.7 * sqrt(nl * nl + nm * nm) / nl * (epi_synth_uniform(&r) < 0.5 ? -1.0 : 1.0);
        memcpy(sc.x1 + 2 * i, sc.X1t + 2 * i, 2 * sizeof(double));
        sc.x2[2 * i] = x2[0] + delta * L[0] / nl;
        sc.x2[2 * i + 1] = x2[1] + delta * L[1] / nl;
        sc.out[i] = 1;
        planted[k++] = i;
    }
    ck_assert_int_eq(k, PLANTED);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 3.0), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_DROP_BEHIND, 0.0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, epi_calib_K1, epi_calib_K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_inliers(est, mask, sc.n), EPI_OK);
    for (k = 0, i = 0; k < PLANTED; k++)
        i += mask[planted[k]];
    ck_assert_msg(i <= 1, "%zu of the %d planted points kept", i, PLANTED);
    for (i = 0; i < sc.n; i++)
        if (!sc.out[i]) {
            inliers++;
            kept += mask[i];
        }
    ck_assert_msg(kept >= inliers - inliers / 50, "%zu of %zu inliers kept", kept, inliers);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(epi_calib_t_err(t, sc.t) < 0.005, "translation %.3g rad off", epi_calib_t_err(t, sc.t));
}
END_TEST

static Suite *emat_robust_suite(void)
{
    Suite *s = suite_create("emat_robust");
    TCase *e = tcase_create("robust");
    tcase_set_timeout(e, 120);
    tcase_add_checked_fixture(e, setup, teardown);
    tcase_add_loop_test(e, noisy_robust, 0, 4);
    tcase_add_loop_test(e, auto_threshold, 0, 4);
    tcase_add_test(e, repeated_points);
    tcase_add_loop_test(e, bounded_influence, 0, 4);
    suite_add_tcase(s, e);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(emat_robust_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
