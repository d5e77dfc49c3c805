/* SPDX-License-Identifier: BSD-3-Clause */
/* The robust shared-focal search of epi_recon (src/recon/shared_focal_*.c):
 * one camera with an unknown focal length (f1 = f2), principal points
 * known, 30-50% mismatches. The focal length comes out within a few of its
 * reported sd of the truth, the inlier mask keeps the true
 * correspondences and drops the mismatches, the search is chosen as
 * EPI_RECON_ROBUST_FOCAL says, and bad input gets a status. Scene:
 * tests/support/synth.c's random box, camera 2 beside camera 1 and turned
 * towards the scene. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "epipolar.h"
#include "synth.h"

#define NMAX 512

static epi_synth_scene sc;
static double y1[2 * NMAX], y2[2 * NMAX];
static unsigned char bad[NMAX];

/* the random box seen with f1 = f2 = f, sigma px of noise, then nbad
 * random pairs in the 600 x 600 images appended; @return n */
static size_t scene(double f, double sigma, size_t nbad, uint64_t seed)
{
    const double rot[3] = { 0.12, 0.08, 0.05 }; /* axes far from meeting: f is well determined */
    double t[3];
    epi_synth_rng g;
    size_t i, n;
    epi_synth_make(&sc, EPI_SYNTH_RANDOM, f);
    memcpy(t, sc.t, sizeof t);
    epi_synth_project(&sc, rot, t);
    epi_synth_seed(&g, seed);
    epi_synth_noisy(&sc, &g, sigma, y1, y2);
    n = sc.n + nbad;
    ck_assert_uint_le(n, NMAX);
    memset(bad, 0, sizeof bad);
    for (i = sc.n; i < n; i++) {
        y1[2 * i] = 600.0 * epi_synth_uniform(&g);
        y1[2 * i + 1] = 600.0 * epi_synth_uniform(&g);
        y2[2 * i] = 600.0 * epi_synth_uniform(&g);
        y2[2 * i + 1] = 600.0 * epi_synth_uniform(&g);
        bad[i] = 1;
    }
    return n;
}

static double info(const epi_recon *r, epi_recon_info k)
{
    double v = NAN;
    ck_assert_int_eq(epi_recon_get_info(r, k, &v), EPI_OK);
    return v;
}

static epi_recon *recon(int method, int robust_focal)
{
    epi_recon *r = epi_recon_create();
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_principal_points(r, sc.pp1, sc.pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, method), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST, EPI_RECON_ROBUST_LO_RANSAC), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST_FOCAL, robust_focal), EPI_OK);
    /* the search draws min(10000, max_trials) samples at least; 2000 are
     * plenty for these scenes (0.999 confidence at 50% needs about 900)
     * and keep the test quick under emulation and sanitizers */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST_MAX_TRIALS, 2000), EPI_OK);
    return r;
}

static double rot_deg(const double A[9], const double B[9])
{
    double tr = 0.0, c;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            tr += A[3 * i + j] * B[3 * i + j];
    c = (tr - 1.0) / 2.0;
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c)) * 57.29577951308232;
}

START_TEST(mismatches_rejected_focal_within_its_sd)
{
    /* _i = 0..5: 30%, 40%, 50% of the correspondences mismatched, two seeds each */
    static const double share[3] = { 0.3, 0.4, 0.5 };
    const double p = share[_i % 3];
    size_t nbad = (size_t)floor(100.0 * p / (1.0 - p) + 0.5), n, i, kept = 0, wrong = 0;
    unsigned char mask[NMAX];
    double f, sd, R[9], t[3];
    epi_recon *r;
    epi_status st;
    n = scene(800.0, 0.5, nbad, 11 + (uint64_t)_i);
    r = recon(EPI_FOCAL_EQUALISED, 0);
    st = epi_recon_run(r, y1, y2, n);
    ck_assert_msg(st >= 0, "status %d: %s", st, epi_recon_last_message(r));
    ck_assert_int_eq(epi_recon_inliers(r, mask, n), EPI_OK);
    for (i = 0; i < n; i++) {
        kept += !bad[i] && mask[i];
        wrong += bad[i] && mask[i];
    }
    ck_assert_msg(kept >= 95, "%zu of 100 true correspondences kept", kept);
    ck_assert_msg(wrong <= nbad / 20 + 1, "%zu of %zu mismatches kept", wrong, nbad);
    f = info(r, EPI_RECON_INFO_F1);
    sd = info(r, EPI_RECON_INFO_F1_SD);
    ck_assert(f == info(r, EPI_RECON_INFO_F2));
    ck_assert_msg(sd > 0.0 && sd < 0.05 * f, "sd %g", sd);
    ck_assert_msg(fabs(f - 800.0) < 4.0 * sd, "f = %.2f +- %.2f, truth 800", f, sd);
    ck_assert(info(r, EPI_RECON_INFO_TRIALS) >= 2000); /* at least max_trials: fewer than the minimum */
    ck_assert(info(r, EPI_RECON_INFO_ROBUST_THRESHOLD) > 0.0);
    ck_assert_int_eq((int)info(r, EPI_RECON_INFO_MODEL), EPI_RECON_MODEL_FUNDAMENTAL);
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_OK);
    {
        /* as close to the truth as the plain fit of the true correspondences alone */
        epi_recon *plain = recon(EPI_FOCAL_EQUALISED, 0);
        double Rp[9], tp[3], fp;
        ck_assert_int_eq(epi_recon_set_param(plain, EPI_RECON_ROBUST, EPI_RECON_ROBUST_NONE), EPI_OK);
        ck_assert_int_ge(epi_recon_run(plain, y1, y2, sc.n), 0);
        ck_assert_int_eq(epi_recon_pose(plain, Rp, tp), EPI_OK);
        fp = info(plain, EPI_RECON_INFO_F1);
        ck_assert_msg(rot_deg(R, sc.R) < 1.5 * rot_deg(Rp, sc.R) + 0.05, "rotation error %g deg, plain %g",
                      rot_deg(R, sc.R), rot_deg(Rp, sc.R));
        ck_assert_msg(fabs(f - 800.0) < 1.5 * fabs(fp - 800.0) + 0.5 * sd, "f = %.2f, plain %.2f (sd %.2f)", f,
                      fp, sd);
        epi_recon_free(plain);
    }
    epi_recon_free(r);
}
END_TEST

START_TEST(the_search_follows_robust_focal)
{
    /* auto: shared for EQUALISED and FIXED, F for AUTO and FREE; the
     * choices that name a search give the same result as auto where they
     * agree, bit for bit */
    static const int methods[4] = { EPI_FOCAL_EQUALISED, EPI_FOCAL_FIXED, EPI_FOCAL_AUTO, EPI_FOCAL_FREE };
    const int method = methods[_i], shared = _i < 2;
    size_t n = scene(800.0, 0.5, 43, 5), i;
    unsigned char m0[NMAX], m1[NMAX], m2[NMAX];
    double f0, f1, f2;
    epi_recon *r0 = recon(method, 0), *r1 = recon(method, shared ? 2 : 1), *r2 = recon(method, shared ? 1 : 2);
    ck_assert_int_ge(epi_recon_run(r0, y1, y2, n), 0);
    ck_assert_int_ge(epi_recon_run(r1, y1, y2, n), 0);
    ck_assert_int_ge(epi_recon_run(r2, y1, y2, n), 0);
    epi_recon_inliers(r0, m0, n);
    epi_recon_inliers(r1, m1, n);
    epi_recon_inliers(r2, m2, n);
    ck_assert_mem_eq(m0, m1, n);
    f0 = info(r0, EPI_RECON_INFO_F1);
    f1 = info(r1, EPI_RECON_INFO_F1);
    f2 = info(r2, EPI_RECON_INFO_F1);
    ck_assert(f0 == f1);
    ck_assert(info(r0, EPI_RECON_INFO_ROBUST_THRESHOLD) == info(r1, EPI_RECON_INFO_ROBUST_THRESHOLD));
    /* the F search's default threshold is epi_fmat's 3 px; the shared one's is automatic */
    ck_assert((info(r0, EPI_RECON_INFO_ROBUST_THRESHOLD) == 3.0) == !shared);
    ck_assert((info(r2, EPI_RECON_INFO_ROBUST_THRESHOLD) == 3.0) == shared);
    {
        size_t kept = 0;
        for (i = 0; i < n; i++)
            kept += !bad[i] && m2[i];
        ck_assert_msg(kept >= 90, "the other search kept %zu of 100", kept);
    }
    ck_assert_msg(fabs(f2 / 800.0 - 1.0) < 0.05, "the other search: f = %g", f2);
    epi_recon_free(r0);
    epi_recon_free(r1);
    epi_recon_free(r2);
}
END_TEST

START_TEST(given_threshold_and_seed)
{
    size_t n = scene(1000.0, 0.5, 60, 9);
    epi_recon *r = recon(EPI_FOCAL_EQUALISED, 2), *q = recon(EPI_FOCAL_EQUALISED, 2);
    double f;
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST_THRESHOLD, 2.0), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(q, EPI_RECON_ROBUST_THRESHOLD, 2.0), EPI_OK);
    ck_assert_int_ge(epi_recon_run(r, y1, y2, n), 0);
    ck_assert_int_ge(epi_recon_run(q, y1, y2, n), 0);
    ck_assert(info(r, EPI_RECON_INFO_ROBUST_THRESHOLD) == 2.0);
    f = info(r, EPI_RECON_INFO_F1);
    ck_assert(f == info(q, EPI_RECON_INFO_F1)); /* same seed, same result */
    ck_assert_msg(fabs(f / 1000.0 - 1.0) < 0.05, "f = %g, truth 1000", f);
    /* another seed: another sequence of samples, the same answer to the noise */
    ck_assert_int_eq(epi_recon_set_param(q, EPI_RECON_SEED, 12345), EPI_OK);
    ck_assert_int_ge(epi_recon_run(q, y1, y2, n), 0);
    ck_assert_msg(fabs(info(q, EPI_RECON_INFO_F1) - f) < 2.0 * info(r, EPI_RECON_INFO_F1_SD), "%g against %g",
                  info(q, EPI_RECON_INFO_F1), f);
    epi_recon_free(r);
    epi_recon_free(q);
}
END_TEST

START_TEST(bad_input)
{
    size_t n = scene(800.0, 0.5, 43, 3), i;
    epi_recon *r = recon(EPI_FOCAL_EQUALISED, 2);
    double v = 0.0, R[9] = { 0.0 }, t[3] = { 0.0 }, z1[2 * 40], z2[2 * 40];
    epi_status st;
    /* out-of-range choices are refused and leave the parameter as it was */
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST_FOCAL, 3), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST_FOCAL, -1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST_FOCAL, 0.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_recon_get_param(r, EPI_RECON_ROBUST_FOCAL, &v), EPI_OK);
    ck_assert(v == 2.0);
    /* non-finite points and too few points */
    y1[7] = NAN;
    ck_assert_int_eq(epi_recon_run(r, y1, y2, n), EPI_E_NONFINITE);
    y1[7] = 300.0;
    ck_assert_int_eq(epi_recon_run(r, y1, y2, 7), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_recon_run(r, NULL, y2, n), EPI_E_INVALID_ARG);
    /* every point the same: no sample gives a focal length */
    for (i = 0; i < 40; i++) {
        z1[2 * i] = 100.0; z1[2 * i + 1] = 200.0;
        z2[2 * i] = 120.0; z2[2 * i + 1] = 210.0;
    }
    st = epi_recon_run(r, z1, z2, 40);
    ck_assert_msg(st < 0, "status %d", st);
    ck_assert_str_ne(epi_recon_last_message(r), "");
    ck_assert_int_eq(epi_recon_pose(r, R, t), EPI_E_NO_RESULT);
    ck_assert(R[0] == 0.0 && t[0] == 0.0);
    /* pure noise: a status, never a crash; if answered, finite */
    for (i = 0; i < 2 * 40; i++) {
        z1[i] = 600.0 * fmod(0.618034 * (double)(i * 7 + 1), 1.0);
        z2[i] = 600.0 * fmod(0.414214 * (double)(i * 13 + 5), 1.0);
    }
    st = epi_recon_run(r, z1, z2, 40);
    if (st >= 0)
        ck_assert(isfinite(info(r, EPI_RECON_INFO_F1)));
    epi_recon_free(r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("shared_focal");
    TCase *tc = tcase_create("core");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 300);
    tcase_add_loop_test(tc, mismatches_rejected_focal_within_its_sd, 0, 6);
    tcase_add_loop_test(tc, the_search_follows_robust_focal, 0, 4);
    tcase_add_test(tc, given_threshold_and_seed);
    tcase_add_test(tc, bad_input);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
