/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The bad-input matrix: one Check test per cell (function x bad input),
 * each asserting the status documented in docs/reliability.md and that
 * outputs stay untouched (sentinel-filled) on failure. Each TCase (a row
 * group) is also its own ctest (CK_RUN_CASE), see CMakeLists.txt.
 * Public API only, linked against the shared library.
 */
#include <float.h>
#include <stdlib.h>

#include "param_query.h"
#include "rel_util.h"

static epi_synth_scene sc;
static double x1[2 * 1024], x2[2 * 1024], F[9];
static epi_fmat *est;

static void setup(void)
{
    est = epi_fmat_create();
    ck_assert_ptr_nonnull(est);
    epi_synth_make(&sc, EPI_SYNTH_SPHERE, 1200.0);
    memcpy(x1, sc.x1, sizeof(double) * 2 * sc.n);
    memcpy(x2, sc.x2, sizeof(double) * 2 * sc.n);
    rel_fill(F, 9);
}

static void teardown(void)
{
    epi_fmat_free(est);
    est = NULL;
}

/* estimate must fail with `want`, leave F and the inputs untouched, and
 * leave no result in the handle */
static void expect_fail(epi_status want, const double *a, const double *b, size_t n)
{
    double v = REL_SENTINEL, cov[81];
    epi_status st = epi_fmat_estimate(est, a, b, n, F);
    ck_assert_msg(st == want, "status %d (%s), expected %d", st, epi_fmat_last_message(est), want);
    ck_assert_msg(rel_untouched(F, 9), "F_out written on failure");
    ck_assert_str_ne(epi_fmat_last_message(est), "");
    ck_assert_int_eq(epi_fmat_get_info(est, EPI_FMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
    ck_assert(rel_untouched(&v, 1));
    rel_fill(cov, 81);
    ck_assert_int_eq(epi_fmat_covariance(est, cov), EPI_E_NO_RESULT);
    ck_assert(rel_untouched(cov, 81));
}

/* estimate must succeed with `want` and a valid F */
static void expect_ok(epi_status want, const double *a, const double *b, size_t n)
{
    epi_status st = epi_fmat_estimate(est, a, b, n, F);
    ck_assert_msg(st == want, "status %d (%s), expected %d", st, epi_fmat_last_message(est), want);
    rel_check_F(F);
}

/* ================================================================ NULL */

START_TEST(null_handle)
{
    ck_assert_int_eq(epi_fmat_estimate(NULL, x1, x2, sc.n, F), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(F, 9));
}
END_TEST

START_TEST(null_x1) { expect_fail(EPI_E_INVALID_ARG, NULL, x2, sc.n); }
END_TEST

START_TEST(null_x2) { expect_fail(EPI_E_INVALID_ARG, x1, NULL, sc.n); }
END_TEST

START_TEST(null_both_n0) { expect_fail(EPI_E_INVALID_ARG, NULL, NULL, 0); }
END_TEST

START_TEST(null_F_out)
{
    ck_assert_int_eq(epi_fmat_estimate(est, x1, x2, sc.n, NULL), EPI_E_INVALID_ARG);
    ck_assert_str_ne(epi_fmat_last_message(est), "");
}
END_TEST

START_TEST(null_getters)
{
    double v = REL_SENTINEL, lo = REL_SENTINEL, hi = REL_SENTINEL;
    ck_assert_int_eq(epi_fmat_estimate(est, x1, x2, sc.n, F), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(NULL, EPI_FMAT_INFO_RESIDUAL, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_get_info(est, EPI_FMAT_INFO_RESIDUAL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_covariance(NULL, x1), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_covariance(est, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_get_param(NULL, EPI_FMAT_METHOD, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_get_param(est, EPI_FMAT_METHOD, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_set_param(NULL, EPI_FMAT_METHOD, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_bounds(EPI_FMAT_METHOD, NULL, &hi), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_bounds(EPI_FMAT_METHOD, &lo, NULL), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(&v, 1) && rel_untouched(&lo, 1) && rel_untouched(&hi, 1));
    ck_assert_ptr_nonnull(epi_fmat_last_message(NULL));
    ck_assert_str_ne(epi_fmat_last_message(NULL), "");
    epi_fmat_free(NULL); /* a no-op */
}
END_TEST

START_TEST(null_utilities)
{
    double cov[81], err[1024];
    rel_fill(cov, 81);
    rel_fill(err, sc.n);
    ck_assert_int_eq(epi_kcr_bound(NULL, x2, sc.n, sc.F, 1, cov), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_kcr_bound(x1, NULL, sc.n, sc.F, 1, cov), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, NULL, 1, cov), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, sc.F, 1, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_sampson_errors(NULL, x1, x2, sc.n, err), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_sampson_errors(sc.F, NULL, x2, sc.n, err), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, NULL, sc.n, err), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, x2, sc.n, NULL), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(cov, 81) && rel_untouched(err, sc.n));
}
END_TEST

/* ================================================================ n */

START_TEST(n_0) { expect_fail(EPI_E_TOO_FEW_POINTS, x1, x2, 0); }
END_TEST

START_TEST(n_7) { expect_fail(EPI_E_TOO_FEW_POINTS, x1, x2, 7); }
END_TEST

START_TEST(n_8_every_method)
{
    /* 8 points in general position determine F exactly, for every method
     * (LS and Taubin solve the normal equations, whose condition number is
     * the square of the data's: about 1e-8 here) */
    double a[16], b[16];
    rel_eight_points(&sc, a, b);
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_METHOD, _i), EPI_OK);
    expect_ok(EPI_OK, a, b, 8);
    ck_assert_msg(rel_fdist(F, sc.F) <= 1e-6, "method %d: |F - F_true| = %g", _i, rel_fdist(F, sc.F));
}
END_TEST

START_TEST(n_8_degenerate)
{
    /* the first 8 points of the two-planes scene lie on one line of the grid */
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    expect_fail(EPI_E_DEGENERATE, sc.x1, sc.x2, 8);
}
END_TEST

START_TEST(n_0_utilities)
{
    double cov[81], err[1];
    rel_fill(cov, 81);
    rel_fill(err, 1);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, 7, sc.F, 1, cov), EPI_E_TOO_FEW_POINTS);
    ck_assert(rel_untouched(cov, 81));
    /* Sampson errors are defined for any n; n = 0 writes nothing */
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, x2, 0, err), EPI_OK);
    ck_assert(rel_untouched(err, 1));
}
END_TEST

/* ================================================================ non-finite */

static const double nonfinite_values[4] = { NAN, INFINITY, -INFINITY, -NAN };

START_TEST(nonfinite_x1)
{
    /* _i: which value, at the first, a middle and the last coordinate */
    size_t at[3] = { 0, sc.n, 2 * sc.n - 1 };
    int k;
    for (k = 0; k < 3; k++) {
        memcpy(x1, sc.x1, sizeof(double) * 2 * sc.n);
        x1[at[k]] = nonfinite_values[_i];
        expect_fail(EPI_E_NONFINITE, x1, x2, sc.n);
    }
}
END_TEST

START_TEST(nonfinite_x2)
{
    size_t at[3] = { 0, sc.n + 1, 2 * sc.n - 1 };
    int k;
    for (k = 0; k < 3; k++) {
        memcpy(x2, sc.x2, sizeof(double) * 2 * sc.n);
        x2[at[k]] = nonfinite_values[_i];
        expect_fail(EPI_E_NONFINITE, x1, x2, sc.n);
    }
}
END_TEST

START_TEST(nonfinite_utilities)
{
    double cov[81], err[1024], Fb[9];
    rel_fill(cov, 81);
    rel_fill(err, sc.n);
    x1[3] = NAN;
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, sc.F, 1, cov), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, x2, sc.n, err), EPI_E_NONFINITE);
    x1[3] = sc.x1[3];
    memcpy(Fb, sc.F, sizeof Fb);
    Fb[4] = INFINITY;
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, Fb, 1, cov), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_sampson_errors(Fb, x1, x2, sc.n, err), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, sc.F, INFINITY, cov), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, sc.F, NAN, cov), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, sc.F, -1.0, cov), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(cov, 81) && rel_untouched(err, sc.n));
}
END_TEST

/* ================================================================ degenerate scenes */

START_TEST(identical_points)
{
    size_t i;
    for (i = 0; i < sc.n; i++) {
        x1[2 * i] = 123.25; x1[2 * i + 1] = -7.5;
        x2[2 * i] = 300.0; x2[2 * i + 1] = 301.0;
    }
    expect_fail(EPI_E_DEGENERATE, x1, x2, sc.n);
}
END_TEST

START_TEST(identical_images)
{
    /* x1 == x2 (the same array): any skew-symmetric F fits */
    expect_fail(EPI_E_DEGENERATE, x1, x1, sc.n);
}
END_TEST

START_TEST(collinear_points)
{
    size_t i;
    for (i = 0; i < sc.n; i++) {
        double s = (double)i / (double)sc.n;
        x1[2 * i] = 10 + 500 * s; x1[2 * i + 1] = 40 + 300 * s;
        x2[2 * i] = 590 - 400 * s * s; x2[2 * i + 1] = 20 + 100 * s * s;
    }
    expect_fail(EPI_E_DEGENERATE, x1, x2, sc.n);
}
END_TEST

START_TEST(collinear_in_one_image)
{
    /* image 1 collinear, image 2 general: still no unique F */
    size_t i;
    for (i = 0; i < sc.n; i++) {
        double s = (double)i / (double)sc.n;
        x1[2 * i] = 10 + 500 * s; x1[2 * i + 1] = 40 + 300 * s;
    }
    expect_fail(EPI_E_DEGENERATE, x1, x2, sc.n);
}
END_TEST

START_TEST(planar_exact)
{
    size_t n;
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    rel_planar(&sc, x1, x2, &n);
    expect_fail(EPI_E_DEGENERATE, x1, x2, n);
}
END_TEST

START_TEST(planar_noisy)
{
    /* noisy planar data: F is computed but a homography fits as well */
    epi_synth_rng r;
    size_t n, i;
    epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
    rel_planar(&sc, x1, x2, &n);
    epi_synth_seed(&r, 11);
    for (i = 0; i < 2 * n; i++) {
        x1[i] += 0.5 * epi_synth_gauss(&r);
        x2[i] += 0.5 * epi_synth_gauss(&r);
    }
    expect_ok(EPI_W_HOMOGRAPHY, x1, x2, n);
}
END_TEST

START_TEST(pure_rotation_exact)
{
    const double rot[3] = { 0.02, 0.2, -0.03 }, t0[3] = { 0, 0, 0 };
    epi_synth_project(&sc, rot, t0);
    expect_fail(EPI_E_DEGENERATE, sc.x1, sc.x2, sc.n);
}
END_TEST

START_TEST(pure_rotation_noisy)
{
    const double rot[3] = { 0.02, 0.2, -0.03 }, t0[3] = { 0, 0, 0 };
    epi_synth_rng r;
    epi_synth_project(&sc, rot, t0);
    epi_synth_seed(&r, 12);
    epi_synth_noisy(&sc, &r, 0.5, x1, x2);
    expect_ok(EPI_W_HOMOGRAPHY, x1, x2, sc.n);
}
END_TEST

START_TEST(seven_point_degenerate)
{
    /* seven coincident points, and seven on a line */
    double a[14], b[14], G[27];
    int count = -1, i;
    for (i = 0; i < 14; i++) {
        a[i] = 3.0;
        b[i] = 4.0;
    }
    rel_fill(G, 27);
    ck_assert_int_eq(epi_seven_point(a, b, G, &count), EPI_E_DEGENERATE);
    for (i = 0; i < 7; i++) {
        a[2 * i] = i; a[2 * i + 1] = 2 * i;
        b[2 * i] = 5 + i; b[2 * i + 1] = 1 - i;
    }
    ck_assert_int_eq(epi_seven_point(a, b, G, &count), EPI_E_DEGENERATE);
    ck_assert(rel_untouched(G, 27) && count == -1);
}
END_TEST

START_TEST(degenerate_utilities)
{
    /* F = 0 carries no epipolar geometry */
    const double Z[9] = { 0 };
    double cov[81], err[1024];
    rel_fill(cov, 81);
    rel_fill(err, sc.n);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, Z, 1, cov), EPI_E_DEGENERATE);
    ck_assert_int_eq(epi_sampson_errors(Z, x1, x2, sc.n, err), EPI_E_DEGENERATE);
    ck_assert(rel_untouched(cov, 81) && rel_untouched(err, sc.n));
}
END_TEST

START_TEST(sampson_fails_untouched)
{
    /* Point 0 has a finite Sampson error, point 1 none (its epipolar lines
     * vanish while x2^T F x1 != 0): the call fails, and must not have
     * written err_out[0] first. */
    const double Fd[9] = { 1, 0, 0, 0, 0, 0, 0, 0, 1 };
    const double a[4] = { 1, 0, 0, 0 }, b[4] = { 1, 0, 0, 0 };
    double err[2];
    rel_fill(err, 2);
    ck_assert_int_eq(epi_sampson_errors(Fd, a, b, 2, err), EPI_E_DEGENERATE);
    ck_assert_msg(rel_untouched(err, 2), "err_out written by a failing call: %g %g", err[0], err[1]);
}
END_TEST

START_TEST(sampson_overflow_untouched)
{
    /* huge but finite F: the error of point 1 overflows, point 0's does not */
    const double Fd[9] = { 0, 0, 0, 0, 0, 1e200, 0, -1e200, 0 };
    const double a[4] = { 0, 0, 0, 1e150 }, b[4] = { 0, 0, 0, 0 };
    double err[2];
    epi_status st;
    rel_fill(err, 2);
    st = epi_sampson_errors(Fd, a, b, 2, err);
    if (st < 0)
        ck_assert_msg(rel_untouched(err, 2), "err_out written by a failing call (status %d)", st);
    else
        ck_assert(isfinite(err[0]) && isfinite(err[1]));
}
END_TEST

/* ================================================================ scale and offset */

static void check_transformed(int method, double s, double ox, double oy, double tol)
{
    double Ft[9];
    size_t i;
    for (i = 0; i < sc.n; i++) {
        x1[2 * i] = s * sc.x1[2 * i] + ox; x1[2 * i + 1] = s * sc.x1[2 * i + 1] + oy;
        x2[2 * i] = s * sc.x2[2 * i] + ox; x2[2 * i + 1] = s * sc.x2[2 * i + 1] + oy;
    }
    rel_transform_F(sc.F, s, ox, oy, Ft);
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_METHOD, method), EPI_OK);
    expect_ok(EPI_OK, x1, x2, sc.n);
    ck_assert_msg(rel_fdist(F, Ft) <= tol, "method %d, scale %g offset %g: |F - F_true| = %g", method, s, ox,
                  rel_fdist(F, Ft));
}

/* CFNS weighs J in px^2 against det F, as 000 does (src/fmat/cfns.c): at
 * 1e8 px its fixed point is defined only to about 1e-7 (1e-14 on some
 * noise-free scenes, 1e-7 on others, whatever the order of the sums), so it
 * gets the 1e-6 that its step 4 accepts */
START_TEST(coordinates_1e8)
{
    check_transformed(_i, 1e8 / 600.0, 0, 0, _i == EPI_FMAT_METHOD_CFNS ? 1e-6 : 1e-8);
}
END_TEST

START_TEST(coordinates_1e_8) { check_transformed(_i, 1e-8 / 600.0, 0, 0, 1e-8); }
END_TEST

START_TEST(offset_1e6_subpixel)
{
    /* the whole 600 px scene shrunk into one pixel at (1e6, 1e6): only
     * sub-pixel detail, carried in the last 30 bits of each coordinate */
    check_transformed(_i, 1.0 / 600.0, 1e6, 1e6, 1e-4);
}
END_TEST

START_TEST(offset_1e6)
{
    check_transformed(_i, 1.0, 1e6, -1e6, 1e-7);
}
END_TEST

/* ================================================================ duplicates */

START_TEST(duplicated_all)
{
    /* every correspondence twice: the same F as without duplicates */
    double Fa[9];
    size_t i;
    epi_synth_rng r;
    epi_synth_seed(&r, 5);
    epi_synth_noisy(&sc, &r, 0.5, x1, x2);
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_METHOD, _i), EPI_OK);
    expect_ok(EPI_OK, x1, x2, sc.n);
    memcpy(Fa, F, sizeof Fa);
    for (i = sc.n; i < 2 * sc.n; i++) {
        memcpy(x1 + 2 * i, x1 + 2 * (i - sc.n), 2 * sizeof(double));
        memcpy(x2 + 2 * i, x2 + 2 * (i - sc.n), 2 * sizeof(double));
    }
    expect_ok(EPI_OK, x1, x2, 2 * sc.n);
    ck_assert_msg(rel_fdist(F, Fa) <= 1e-6, "method %d: duplicates moved F by %g", _i, rel_fdist(F, Fa));
}
END_TEST

START_TEST(duplicated_few_distinct)
{
    /* 40 correspondences, but only 5 distinct ones */
    size_t i;
    for (i = 0; i < 40; i++) {
        memcpy(x1 + 2 * i, sc.x1 + 2 * (7 * (i % 5)), 2 * sizeof(double));
        memcpy(x2 + 2 * i, sc.x2 + 2 * (7 * (i % 5)), 2 * sizeof(double));
    }
    expect_fail(EPI_E_DEGENERATE, x1, x2, 40);
}
END_TEST

/* ================================================================ aliasing */

START_TEST(alias_F_is_x1)
{
    double copy[2 * 1024];
    memcpy(copy, x1, sizeof(double) * 2 * sc.n);
    ck_assert_int_eq(epi_fmat_estimate(est, x1, x2, sc.n, x1), EPI_E_ALIASING);
    ck_assert(memcmp(copy, x1, sizeof(double) * 2 * sc.n) == 0);
}
END_TEST

START_TEST(alias_F_overlaps_x2_end)
{
    /* F_out's first 4 doubles are x2's last 4 */
    static double buf[2 * 1024 + 9];
    double copy[2 * 1024];
    memcpy(buf, sc.x2, sizeof(double) * 2 * sc.n);
    memcpy(copy, buf, sizeof(double) * 2 * sc.n);
    ck_assert_int_eq(epi_fmat_estimate(est, x1, buf, sc.n, buf + 2 * sc.n - 4), EPI_E_ALIASING);
    ck_assert(memcmp(copy, buf, sizeof(double) * 2 * sc.n) == 0);
}
END_TEST

START_TEST(alias_F_adjacent_ok)
{
    /* directly after x2 is not an overlap */
    static double buf[2 * 1024 + 9];
    memcpy(buf, sc.x2, sizeof(double) * 2 * sc.n);
    ck_assert_int_eq(epi_fmat_estimate(est, x1, buf, sc.n, buf + 2 * sc.n), EPI_OK);
    rel_check_F(buf + 2 * sc.n);
}
END_TEST

START_TEST(alias_utilities)
{
    double copy[2 * 1024], Fc[9];
    memcpy(copy, x1, sizeof(double) * 2 * sc.n);
    memcpy(Fc, sc.F, sizeof Fc);
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, x2, sc.n, x1), EPI_E_ALIASING);
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, x2, sc.n, x2 + 1), EPI_E_ALIASING);
    ck_assert_int_eq(epi_sampson_errors(Fc, x1, x2, 8, Fc), EPI_E_ALIASING);
    ck_assert(memcmp(copy, x1, sizeof(double) * 2 * sc.n) == 0);
    ck_assert(memcmp(Fc, sc.F, sizeof Fc) == 0);
    /* cov_out over the points: the bound would overwrite its own input */
    ck_assert_int_eq(epi_kcr_bound(x1, x2, sc.n, sc.F, 1, x1), EPI_E_ALIASING);
    ck_assert(memcmp(copy, x1, sizeof(double) * 2 * sc.n) == 0);
}
END_TEST

/* ================================================================ overflow */

START_TEST(overflow_n)
{
    /* _i: n whose 2n doubles overflow size_t, the largest n, and n whose
     * internal 4n-double buffers overflow. The arrays are small: the call
     * must refuse before reading them. */
    const size_t ns[3] = { SIZE_MAX / (2 * sizeof(double)) + 1, SIZE_MAX, SIZE_MAX / (4 * sizeof(double)) + 1 };
    double cov[81], err[8];
    expect_fail(EPI_E_OVERFLOW, x1, x2, ns[_i]);
    rel_fill(cov, 81);
    rel_fill(err, 8);
    ck_assert_int_eq(epi_kcr_bound(x1, x2, ns[_i], sc.F, 1, cov), EPI_E_OVERFLOW);
    ck_assert_int_eq(epi_sampson_errors(sc.F, x1, x2, ns[_i], err), EPI_E_OVERFLOW);
    ck_assert(rel_untouched(cov, 81) && rel_untouched(err, 8));
}
END_TEST

/* ================================================================ result state */

START_TEST(no_result_before_estimate)
{
    double v = REL_SENTINEL, cov[81];
    int k;
    rel_fill(cov, 81);
    for (k = EPI_FMAT_INFO_RESIDUAL; k <= EPI_FMAT_INFO_DEGENERATE_SAMPLES; k++)
        ck_assert_int_eq(epi_fmat_get_info(est, (epi_fmat_info)k, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_fmat_covariance(est, cov), EPI_E_NO_RESULT);
    ck_assert(rel_untouched(&v, 1) && rel_untouched(cov, 81));
}
END_TEST

START_TEST(failure_clears_result)
{
    double v = 0;
    ck_assert_int_eq(epi_fmat_estimate(est, x1, x2, sc.n, F), EPI_OK);
    ck_assert_int_eq(epi_fmat_get_info(est, EPI_FMAT_INFO_RESIDUAL, &v), EPI_OK);
    rel_fill(F, 9);
    x2[0] = NAN;
    expect_fail(EPI_E_NONFINITE, x1, x2, sc.n);
}
END_TEST

START_TEST(unknown_keys)
{
    static const int bad[] = { 0, -1, 99, 110, 119, 127, 199, 300, 1000, INT32_MIN, INT32_MAX };
    double v = REL_SENTINEL, lo = REL_SENTINEL, hi = REL_SENTINEL;
    const char *name = NULL;
    int kind = -12345, key = -12345;
    size_t k;
    ck_assert_int_eq(epi_fmat_estimate(est, x1, x2, sc.n, F), EPI_OK);
    for (k = 0; k < REL_COUNT(bad); k++) {
        ck_assert_int_eq(epi_fmat_set_param(est, (epi_fmat_param)bad[k], 1.0), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_get_param(est, (epi_fmat_param)bad[k], &v), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_param_bounds((epi_fmat_param)bad[k], &lo, &hi), EPI_E_INVALID_ARG);
        if (bad[k] < 200 || bad[k] > 299)
            ck_assert_int_eq(epi_fmat_get_info(est, (epi_fmat_info)bad[k], &v), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_param_info((epi_fmat_param)bad[k], &name, &kind, &v, &lo, &hi, &name),
                         EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_fmat_param_choice((epi_fmat_param)bad[k], 0, &name, &v, &name), EPI_E_INVALID_ARG);
    }
    /* an index past the end, a NULL key_out, a choice of a non-ENUM */
    ck_assert_int_eq(epi_fmat_param_key(epi_fmat_param_count(), &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_key((size_t)-1, &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_key(0, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_choice(EPI_FMAT_TOL, 0, &name, &v, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_fmat_param_choice(EPI_FMAT_METHOD, 1000, &name, &v, NULL), EPI_E_INVALID_ARG);
    ck_assert(rel_untouched(&v, 1) && rel_untouched(&lo, 1) && rel_untouched(&hi, 1));
    ck_assert(name == NULL && kind == -12345 && key == -12345);
    /* every output of the queries may be NULL */
    ck_assert_int_eq(epi_fmat_param_info(EPI_FMAT_METHOD, NULL, NULL, NULL, NULL, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_fmat_param_choice(EPI_FMAT_METHOD, 0, NULL, NULL, NULL), EPI_OK);
}
END_TEST

START_TEST(status_messages)
{
    static const int codes[] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, -1, -2, -3, -4, -5, -6, -7, -20, -21,
                                 -40, -41, -42, -43, -44, -45, -46, -47, -48 };
    size_t i, j;
    for (i = 0; i < REL_COUNT(codes); i++) {
        const char *m = epi_status_message(codes[i]);
        ck_assert_ptr_nonnull(m);
        ck_assert_str_ne(m, "unknown status");
        ck_assert_str_ne(epi_status_name(codes[i]), codes[i] > 0 ? "EPI_W_UNKNOWN" : "EPI_E_UNKNOWN");
        for (j = 0; j < i; j++) {
            ck_assert_str_ne(m, epi_status_message(codes[j]));
            ck_assert_str_ne(epi_status_name(codes[i]), epi_status_name(codes[j]));
        }
    }
    ck_assert_str_eq(epi_status_name(10), "EPI_W_UNKNOWN");
    ck_assert_str_eq(epi_status_name(-8), "EPI_E_UNKNOWN");
    ck_assert_str_eq(epi_status_name(INT32_MIN), "EPI_E_UNKNOWN");
    ck_assert_str_eq(epi_status_name(INT32_MAX), "EPI_W_UNKNOWN");
    ck_assert_str_eq(epi_status_message(10), "unknown status");
    ck_assert_str_eq(epi_status_message(-8), "unknown status");
    ck_assert_str_eq(epi_status_message(INT32_MIN), "unknown status");
    ck_assert_str_eq(epi_status_message(INT32_MAX), "unknown status");
    ck_assert_int_eq(epi_version_number(), EPI_VERSION_NUMBER);
    ck_assert_ptr_nonnull(epi_version_string());
}
END_TEST

/* ================================================================ parameter bounds */

/* cell _i = 8 * parameter + form; forms 0..3 are accepted (at lo, at hi,
 * just inside lo, just inside hi), 4..7 rejected (just outside lo, just
 * outside hi, NaN, and a non-integer / +Inf) */
static double bound_value(int integer, int form, double lo, double hi)
{
    switch (form) {
    case 0: return lo;
    case 1: return hi;
    case 2: return integer ? lo + 1 : nextafter(lo, hi);
    case 3: return integer ? hi - 1 : nextafter(hi, lo);
    case 4: return integer ? lo - 1 : nextafter(lo, -INFINITY);
    case 5: return integer ? hi + 1 : nextafter(hi, INFINITY);
    case 6: return NAN;
    default: return integer ? lo + 0.5 : INFINITY;
    }
}

static const epi_status estimate_statuses[] = {
    EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_HOMOGRAPHY, EPI_E_INVALID_ARG, EPI_E_DEGENERATE, EPI_E_NUMERICAL
};

START_TEST(param_bounds_cell)
{
    const epi_param_spec *ps = &epi_fmat_param_spec[_i / 8];
    int key = ps->key, form = _i % 8;
    double lo, hi, v, before, after;
    epi_status st;
    epi_synth_rng r;
    ck_assert_int_eq(epi_fmat_param_bounds((epi_fmat_param)key, &lo, &hi), EPI_OK);
    ck_assert(lo <= hi);
    v = bound_value(ps->integer, form, lo, hi);
    ck_assert_int_eq(epi_fmat_get_param(est, (epi_fmat_param)key, &before), EPI_OK);
    st = epi_fmat_set_param(est, (epi_fmat_param)key, v);
    ck_assert_int_eq(epi_fmat_get_param(est, (epi_fmat_param)key, &after), EPI_OK);
    if (form < 4) {
        ck_assert_msg(st == EPI_OK, "%s = %.17g in [%g, %g]: %d", ps->name, v, lo, hi, st);
        ck_assert(after == v);
    } else {
        ck_assert_msg(st == EPI_E_INVALID_ARG, "%s = %.17g outside [%g, %g]: %d", ps->name, v, lo, hi, st);
        ck_assert(memcmp(&before, &after, sizeof before) == 0);
        ck_assert_str_ne(epi_fmat_last_message(est), "");
    }
    /* the estimator works (or fails with a documented status) at every
     * accepted value; noisy data so that the iterations have work to do */
    epi_synth_seed(&r, 9);
    epi_synth_noisy(&sc, &r, 0.5, x1, x2);
    if (key == EPI_FMAT_MAX_ITER && form < 4 && v > 1000)
        ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_TOL, 1e-6), EPI_OK); /* keep it short */
    if (key == EPI_FMAT_ROBUST_MAX_TRIALS && form < 4 && v > 1000)
        ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC), EPI_OK);
    if (key == EPI_FMAT_ROBUST_ADAPTIVE && form < 4 && v == 0) /* all MAX_TRIALS samples: fewer of them */
        ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST_MAX_TRIALS, 500), EPI_OK);
    st = epi_fmat_estimate(est, x1, x2, sc.n, F);
    ck_assert_msg(rel_is_documented(st, estimate_statuses, REL_COUNT(estimate_statuses)),
                  "%s = %.17g: estimate gave %d (%s)", ps->name, v, st, epi_fmat_last_message(est));
    if (st >= 0)
        rel_check_F(F);
    else
        ck_assert(rel_untouched(F, 9));
    if (key == EPI_FMAT_MAX_ITER && form == 0 && st >= 0) {
        /* one iteration never converges on noisy data */
        double it = 0, conv = 1;
        epi_fmat_get_info(est, EPI_FMAT_INFO_ITERATIONS, &it);
        epi_fmat_get_info(est, EPI_FMAT_INFO_CONVERGED, &conv);
        ck_assert_int_eq(st, EPI_W_NOT_CONVERGED);
        ck_assert(it <= 1 && conv == 0);
    }
}
END_TEST

/* ================================================================ robust */

/* _i = 5 * case + robust mode - 1; cases: 0 clean, 1 30% outliers,
 * 2 90% outliers, 3 a dominant plane with 30% outliers (DEGENSAC),
 * 4 n = 8, 5 degeneracy check off and not adaptive */
START_TEST(robust_cells)
{
    int mode = 1 + _i % 4, kase = _i / 4;
    double inl = -1, mask_sum = 0;
    unsigned char mask[1024];
    epi_synth_rng r;
    epi_status st;
    size_t n = sc.n, k;
    epi_synth_seed(&r, 50 + (uint64_t)_i);
    if (kase == 3) {
        epi_synth_make(&sc, EPI_SYNTH_TWO_PLANES, 1200.0);
        n = sc.n;
    }
    epi_synth_noisy(&sc, &r, 0.5, x1, x2);
    if (kase == 1 || kase == 3)
        for (k = 0; k < n; k += 3)
            x2[2 * k] += 30 + 100 * epi_synth_uniform(&r);
    if (kase == 2)
        for (k = 0; k < n; k++)
            if (k % 10)
                x2[2 * k + 1] += 30 + 200 * epi_synth_uniform(&r);
    if (kase == 4) {
        rel_eight_points(&sc, x1, x2);
        n = 8;
    }
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST, mode), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_SEED, 3), EPI_OK);
    if (kase == 5) {
        ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST_DEGENERACY_CHECK, 0), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST_ADAPTIVE, 0), EPI_OK);
        ck_assert_int_eq(epi_fmat_set_param(est, EPI_FMAT_ROBUST_MAX_TRIALS, 300), EPI_OK);
    }
    st = epi_fmat_estimate(est, x1, x2, n, F);
    if (kase == 2) { /* nine points in ten are outliers: no consensus, or a warning */
        ck_assert_msg(st == EPI_E_DEGENERATE || st >= 0, "mode %d, 90%% outliers: %d", mode, st);
        if (st < 0) {
            ck_assert(rel_untouched(F, 9));
            return;
        }
    } else {
        ck_assert_msg(st >= 0, "mode %d case %d: %d (%s)", mode, kase, st, epi_fmat_last_message(est));
    }
    rel_check_F(F);
    ck_assert_int_eq(epi_fmat_get_info(est, EPI_FMAT_INFO_INLIERS, &inl), EPI_OK);
    ck_assert_int_eq(epi_fmat_inliers(est, mask, n), EPI_OK);
    ck_assert_int_eq(epi_fmat_inliers(est, mask, n + 1), EPI_E_INVALID_ARG);
    for (k = 0; k < n; k++) {
        ck_assert(mask[k] <= 1);
        mask_sum += mask[k];
    }
    ck_assert_msg(mask_sum == inl, "mask %g, INFO_INLIERS %g", mask_sum, inl);
    ck_assert(inl >= 7 && inl <= (double)n);
    if (kase == 0 || kase == 4)
        ck_assert_msg(inl >= 0.9 * (double)n, "mode %d, clean data: %g of %zu inliers", mode, inl, n);
}
END_TEST

/* ================================================================ suite */

static Suite *matrix_suite(void)
{
    Suite *s = suite_create("matrix");
    TCase *tc;

    tc = tcase_create("null");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, null_handle);
    tcase_add_test(tc, null_x1);
    tcase_add_test(tc, null_x2);
    tcase_add_test(tc, null_both_n0);
    tcase_add_test(tc, null_F_out);
    tcase_add_test(tc, null_getters);
    tcase_add_test(tc, null_utilities);
    suite_add_tcase(s, tc);

    tc = tcase_create("count");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, n_0);
    tcase_add_test(tc, n_7);
    tcase_add_loop_test(tc, n_8_every_method, 0, 9);
    tcase_add_test(tc, n_8_degenerate);
    tcase_add_test(tc, n_0_utilities);
    suite_add_tcase(s, tc);

    tc = tcase_create("nonfinite");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, nonfinite_x1, 0, 4);
    tcase_add_loop_test(tc, nonfinite_x2, 0, 4);
    tcase_add_test(tc, nonfinite_utilities);
    suite_add_tcase(s, tc);

    tc = tcase_create("degenerate");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, identical_points);
    tcase_add_test(tc, identical_images);
    tcase_add_test(tc, collinear_points);
    tcase_add_test(tc, collinear_in_one_image);
    tcase_add_test(tc, planar_exact);
    tcase_add_test(tc, planar_noisy);
    tcase_add_test(tc, pure_rotation_exact);
    tcase_add_test(tc, pure_rotation_noisy);
    tcase_add_test(tc, degenerate_utilities);
    tcase_add_test(tc, seven_point_degenerate);
    tcase_add_test(tc, sampson_fails_untouched);
    tcase_add_test(tc, sampson_overflow_untouched);
    suite_add_tcase(s, tc);

    tc = tcase_create("scale");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, coordinates_1e8, 0, 9);
    tcase_add_loop_test(tc, coordinates_1e_8, 0, 9);
    tcase_add_loop_test(tc, offset_1e6_subpixel, 0, 9);
    tcase_add_loop_test(tc, offset_1e6, 0, 9);
    suite_add_tcase(s, tc);

    tc = tcase_create("duplicates");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, duplicated_all, 0, 9);
    tcase_add_test(tc, duplicated_few_distinct);
    suite_add_tcase(s, tc);

    tc = tcase_create("aliasing");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, alias_F_is_x1);
    tcase_add_test(tc, alias_F_overlaps_x2_end);
    tcase_add_test(tc, alias_F_adjacent_ok);
    tcase_add_test(tc, alias_utilities);
    suite_add_tcase(s, tc);

    tc = tcase_create("overflow");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, overflow_n, 0, 3);
    suite_add_tcase(s, tc);

    tc = tcase_create("state");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, no_result_before_estimate);
    tcase_add_test(tc, failure_clears_result);
    tcase_add_test(tc, unknown_keys);
    tcase_add_test(tc, status_messages);
    suite_add_tcase(s, tc);

    tc = tcase_create("robust");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_loop_test(tc, robust_cells, 0, 4 * 6);
    suite_add_tcase(s, tc);

    tc = tcase_create("params");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_loop_test(tc, param_bounds_cell, 0, 8 * (int)EPI_NFMAT_PARAMS);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(matrix_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
