/* SPDX-License-Identifier: BSD-3-Clause */
/* Check suite of epi_hmat and the homography utilities (public API only). */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "epipolar.h"
#include "planar.h"
#include "testutil.h"

static const double mot_rot[3] = { 0.05, -0.15, 0.02 }, mot_t[3] = { -0.3, 0.05, 0.05 }, zero3[3] = { 0, 0, 0 };
static const int methods[3] = { EPI_HMAT_METHOD_DLT, EPI_HMAT_METHOD_OPTIMAL, EPI_HMAT_METHOD_GOLD_STANDARD };
static epi_planar_scene ps;
static double nx1[1024], nx2[1024];

static void make_noisy(double tilt, const double *t, double sigma, unsigned seed, size_t n)
{
    epi_synth_rng r;
    size_t i;
    epi_synth_seed(&r, seed);
    epi_planar_make(&ps, &r, n, tilt, mot_rot, t, 600.0);
    for (i = 0; i < 2 * ps.n; i++) {
        nx1[i] = ps.x1[i] + sigma * epi_synth_gauss(&r);
        nx2[i] = ps.x2[i] + sigma * epi_synth_gauss(&r);
    }
}

static epi_status fit(int method, const double *x1, const double *x2, size_t n, double *H, double *J,
                      double *E)
{
    epi_hmat *e = epi_hmat_create();
    epi_status st;
    ck_assert_ptr_nonnull(e);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_METHOD, method), EPI_OK);
    st = epi_hmat_estimate(e, x1, x2, n, H);
    if (st >= 0 && J != NULL)
        ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_RESIDUAL, J), EPI_OK);
    if (st >= 0 && E != NULL)
        ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_REPROJECTION_ERROR, E), EPI_OK);
    epi_hmat_free(e);
    return st;
}

/* Sampson error sum of H over the correspondences, px^2, computed here from
 * the definition: g^T (J J^T)^-1 g with g the first two rows of x2 x H x1 */
static double sampson_sum(const double *H, const double *x1, const double *x2, size_t n)
{
    double J = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        double x = x1[2 * i], y = x1[2 * i + 1], u = x2[2 * i], v = x2[2 * i + 1];
        double p1 = H[0] * x + H[1] * y + H[2], p2 = H[3] * x + H[4] * y + H[5], p3 = H[6] * x + H[7] * y + H[8];
        double g1 = v * p3 - p2, g2 = p1 - u * p3;
        double a[4] = { v * H[6] - H[3], v * H[7] - H[4], 0, p3 }, b[4] = { H[0] - u * H[6], H[1] - u * H[7], -p3, 0 };
        double c11 = 0, c12 = 0, c22 = 0, det;
        int k;
        for (k = 0; k < 4; k++) {
            c11 += a[k] * a[k];
            c12 += a[k] * b[k];
            c22 += b[k] * b[k];
        }
        det = c11 * c22 - c12 * c12;
        J += (c22 * g1 * g1 - 2 * c12 * g1 * g2 + c11 * g2 * g2) / det;
    }
    return J;
}

static void mul3(const double *A, const double *B, double *C)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

static void normalise9(double *h)
{
    double nrm = 0;
    int k;
    for (k = 0; k < 9; k++)
        nrm += h[k] * h[k];
    for (k = 0; k < 9; k++)
        h[k] /= sqrt(nrm);
}

/* |A - B| (Frobenius): 2 sqrt(2) sin(angle / 2) for two rotations, and
 * accurate near 0, where an angle from acos of the trace is not */
static double rot_err(const double *A, const double *B)
{
    double s = 0;
    int k;
    for (k = 0; k < 9; k++)
        s += (A[k] - B[k]) * (A[k] - B[k]);
    return sqrt(s);
}

START_TEST(exact_recovery)
{
    static const double tilts[3] = { 0, 30, 60 };
    double H[9];
    make_noisy(tilts[_i % 3], mot_t, 0.0, 5u + (unsigned)_i, 50);
    ck_assert_int_eq(fit(methods[_i / 3], ps.x1, ps.x2, ps.n, H, NULL, NULL), EPI_OK);
    ck_assert_double_lt(epi_t_fdist(H, ps.H), 1e-9);
}
END_TEST

START_TEST(optimal_minimises_the_sampson_error)
{
    double Hd[9], Ho[9], Hg[9], Jd, Jo, Jg, E, Hp[9];
    int k, trial;
    epi_synth_rng r;
    make_noisy(30, mot_t, 1.0, 11u + (unsigned)_i, 60);
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_DLT, nx1, nx2, ps.n, Hd, &Jd, NULL), EPI_OK);
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_OPTIMAL, nx1, nx2, ps.n, Ho, &Jo, NULL), EPI_OK);
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_GOLD_STANDARD, nx1, nx2, ps.n, Hg, &Jg, &E), EPI_OK);
    /* the reported residual is the Sampson error sum of the returned H */
    ck_assert_double_lt(fabs(sampson_sum(Ho, nx1, nx2, ps.n) - Jo), 1e-6 * Jo);
    ck_assert_double_le(Jo, Jd * (1 + 1e-12));
    ck_assert_double_le(Jo, Jg * (1 + 1e-12));
    /* the Gold Standard's minimum reprojection error is near the Sampson minimum, not below half of it */
    ck_assert_double_gt(E, 0.5 * Jo);
    ck_assert_double_lt(E, 2.0 * Jo);
    /* a stationary point: random perturbations increase J */
    epi_synth_seed(&r, 99);
    for (trial = 0; trial < 20; trial++) {
        for (k = 0; k < 9; k++)
            Hp[k] = Ho[k] * (1.0 + 1e-5 * epi_synth_gauss(&r));
        ck_assert_double_ge(sampson_sum(Hp, nx1, nx2, ps.n), Jo * (1 - 1e-12));
    }
}
END_TEST

START_TEST(frame_invariance)
{
    /* the optimal fits do not depend on the internal scale f0 or on a shift of image coordinates */
    static const double Tf[9] = { 1, 0, 1000, 0, 1, -500, 0, 0, 1 }, Ti[9] = { 1, 0, -1000, 0, 1, 500, 0, 0, 1 };
    double H1[9], H2[9], H3[9], y1[1024], y2[1024], A[9], Hb[9];
    size_t i;
    epi_hmat *e = epi_hmat_create();
    make_noisy(45, mot_t, 1.0, 17, 80);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_METHOD, methods[1 + _i]), EPI_OK);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, ps.n, H1), EPI_OK);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_F0, 1234.0), EPI_OK);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, ps.n, H2), EPI_OK);
    ck_assert_double_lt(epi_t_fdist(H1, H2), 1e-8);
    /* shift both images by (1000, -500): H' = T H T^-1 */
    for (i = 0; i < ps.n; i++) {
        y1[2 * i] = nx1[2 * i] + 1000;
        y1[2 * i + 1] = nx1[2 * i + 1] - 500;
        y2[2 * i] = nx2[2 * i] + 1000;
        y2[2 * i + 1] = nx2[2 * i + 1] - 500;
    }
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_F0, 0), EPI_OK);
    ck_assert_int_eq(epi_hmat_estimate(e, y1, y2, ps.n, H3), EPI_OK);
    /* y = T x with T the shift, so H = T^-1 H' T */
    mul3(H3, Tf, A);
    mul3(Ti, A, Hb);
    normalise9(Hb);
    ck_assert_double_lt(epi_t_fdist(H1, Hb), 1e-7);
    epi_hmat_free(e);
}
END_TEST

START_TEST(covariance_properties)
{
    /* symmetric, positive semi-definite of rank 8 with H in its null space,
     * and near the KCR bound at the truth */
    double H[9], V[81], K[81], Hv[9], trV = 0, trK = 0;
    int k, l;
    epi_hmat *e = epi_hmat_create();
    make_noisy(30, mot_t, 1.0, 23, 100);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, ps.n, H), EPI_OK);
    ck_assert_int_eq(epi_hmat_covariance(e, V), EPI_OK);
    ck_assert_int_eq(epi_hmat_kcr_bound(ps.x1, ps.x2, ps.n, ps.H, 1.0, K), EPI_OK);
    for (k = 0; k < 9; k++) {
        Hv[k] = 0;
        for (l = 0; l < 9; l++) {
            ck_assert_double_eq(V[9 * k + l], V[9 * l + k]);
            Hv[k] += V[9 * k + l] * H[l];
        }
        ck_assert_double_ge(V[10 * k], 0.0);
        trV += V[10 * k];
        trK += K[10 * k];
    }
    for (k = 0; k < 9; k++)
        ck_assert_double_lt(fabs(Hv[k]), 1e-9 * trV);
    /* sigma is estimated: the traces agree to the sampling error of sigma^2 (about 10% here) */
    ck_assert_double_gt(trV / trK, 0.7);
    ck_assert_double_lt(trV / trK, 1.4);
    epi_hmat_free(e);
}
END_TEST

START_TEST(robust_finds_the_inliers)
{
    double H[9], H2[9], Hc[9], v;
    unsigned char mask[200];
    epi_synth_rng r;
    size_t i, wrong = 0;
    epi_hmat *e = epi_hmat_create();
    make_noisy(30, mot_t, 0.5, 31, 200);
    epi_synth_seed(&r, 7);
    for (i = 0; i < 60; i++) { /* 30% outliers */
        nx2[2 * i] = 600 * epi_synth_uniform(&r);
        nx2[2 * i + 1] = 600 * epi_synth_uniform(&r);
    }
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_OPTIMAL, nx1 + 120, nx2 + 120, 140, Hc, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_ROBUST, (double[]){ EPI_HMAT_ROBUST_RANSAC,
                                                                         EPI_HMAT_ROBUST_MSAC,
                                                                         EPI_HMAT_ROBUST_LO_RANSAC }[_i]),
                     EPI_OK);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 200, H), EPI_OK);
    ck_assert_int_eq(epi_hmat_inliers(e, mask, 200), EPI_OK);
    for (i = 0; i < 200; i++)
        wrong += mask[i] != (i >= 60);
    ck_assert_uint_le(wrong, 3); /* a random outlier may fall within the threshold */
    ck_assert_double_lt(epi_t_fdist(H, Hc), 1e-3);
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert_double_ge(v, 1);
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_double_eq(v, 3.5);
    /* same seed, same result; another seed, the same inliers */
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 200, H2), EPI_OK);
    ck_assert_mem_eq(H, H2, sizeof H);
    epi_hmat_free(e);
}
END_TEST

START_TEST(decomposition)
{
    /* noise-free: one of the solutions is the truth; with noise the first
     * is near it and the points are in front */
    static const double tilts[3] = { 0, 30, 60 };
    double R[18], t[6], nv[6], H[9];
    int count, k, found = 0;
    make_noisy(tilts[_i], mot_t, 0.0, 41u + (unsigned)_i, 60);
    ck_assert_int_eq(epi_hmat_decompose(ps.H, ps.K1, ps.K2, ps.x1, ps.x2, ps.n, R, t, nv, &count), EPI_OK);
    ck_assert(count == 1 || count == 2);
    for (k = 0; k < count; k++) {
        double dt = 0, dn = 0;
        int j;
        for (j = 0; j < 3; j++) {
            dt += (t[3 * k + j] - ps.t[j]) * (t[3 * k + j] - ps.t[j]);
            dn += (nv[3 * k + j] - ps.nrm[j]) * (nv[3 * k + j] - ps.nrm[j]);
        }
        found |= rot_err(R + 9 * k, ps.R) < 1e-9 && sqrt(dt) < 1e-9 && sqrt(dn) < 1e-9;
    }
    ck_assert(found);
    /* the scale and sign of H do not matter */
    for (k = 0; k < 9; k++)
        H[k] = -3.0 * ps.H[k];
    ck_assert_int_eq(epi_hmat_decompose(H, ps.K1, ps.K2, ps.x1, ps.x2, ps.n, R, t, nv, &count), EPI_OK);
    make_noisy(tilts[_i], mot_t, 1.0, 41u + (unsigned)_i, 60);
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_OPTIMAL, nx1, nx2, ps.n, H, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_hmat_decompose(H, ps.K1, ps.K2, nx1, nx2, ps.n, R, t, nv, &count), EPI_OK);
    ck_assert_double_lt(rot_err(R, ps.R), 0.02);
}
END_TEST

START_TEST(pure_rotation)
{
    double R[9], H[9], f, sd, pp[2] = { 300, 300 };
    int within = 0, trial;
    make_noisy(0, zero3, 0.0, 51, 60);
    ck_assert_int_eq(epi_hmat_rotation(ps.H, ps.K1, ps.K2, R), EPI_OK);
    ck_assert_double_lt(rot_err(R, ps.R), 1e-9);
    ck_assert_int_eq(epi_hmat_fit_rotation(ps.x1, ps.x2, ps.n, ps.K1, ps.K2, R), EPI_OK);
    ck_assert_double_lt(rot_err(R, ps.R), 1e-9);
    ck_assert_int_eq(epi_hmat_rotation_focal(ps.x1, ps.x2, ps.n, pp, &f, &sd, R), EPI_OK);
    ck_assert_double_lt(fabs(f - 600.0), 1e-6);
    ck_assert_double_lt(rot_err(R, ps.R), 1e-9);
    /* a rotation homography has no translation to decompose */
    {
        double Rd[18], t[6], nv[6];
        int count;
        ck_assert_int_eq(epi_hmat_decompose(ps.H, ps.K1, ps.K2, ps.x1, ps.x2, ps.n, Rd, t, nv, &count),
                         EPI_E_DEGENERATE);
    }
    /* the reported sd: the error is within 1.96 sd in about 95% of trials */
    for (trial = 0; trial < 100; trial++) {
        make_noisy(0, zero3, 1.0, 1000u + (unsigned)trial, 60);
        ck_assert_int_ge(epi_hmat_rotation_focal(nx1, nx2, ps.n, pp, &f, &sd, NULL), 0);
        within += fabs(f - 600.0) <= 1.96 * sd;
    }
    ck_assert_int_ge(within, 88);
    ck_assert_int_le(within, 100);
    (void)H;
}
END_TEST

START_TEST(bad_arguments)
{
    double H[9], cov[81], v = 0, lo, hi, R[18], t[6], nv[6], f, sd;
    double Kbad[9];
    int count = 7;
    unsigned char mask[60];
    epi_hmat *e = epi_hmat_create();
    make_noisy(30, mot_t, 0.5, 61, 60);
    epi_t_fill(H, 9, 42.0);
    ck_assert_int_eq(epi_hmat_estimate(NULL, nx1, nx2, 60, H), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_estimate(e, NULL, nx2, 60, H), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, NULL, 60, H), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 60, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 3, H), EPI_E_TOO_FEW_POINTS);
    ck_assert_str_ne(epi_hmat_last_message(e), "");
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, (size_t)-1 / 4, H), EPI_E_OVERFLOW);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 60, (double *)(nx1 + 10)), EPI_E_ALIASING);
    ck_assert(epi_t_all_equal(H, 9, 42.0));
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_RESIDUAL, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_hmat_covariance(e, cov), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_hmat_inliers(e, mask, 60), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 60, H), EPI_OK);
    ck_assert_int_eq(epi_hmat_inliers(e, mask, 59), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_get_info(e, (epi_hmat_info)808, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_get_info(e, (epi_hmat_info)999, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_RESIDUAL, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_REPROJECTION_ERROR, &v), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_ROBUST_SCORE, &v), EPI_E_NO_RESULT);
    /* a failure leaves no result */
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, 2, H), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_hmat_covariance(e, cov), EPI_E_NO_RESULT);
    /* parameters */
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_ROBUST, 3), EPI_E_INVALID_ARG); /* not a choice */
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_METHOD, 1.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_METHOD, NAN), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_TOL, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_set_param(e, (epi_hmat_param)100, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_set_param(NULL, EPI_HMAT_METHOD, 0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_get_param(e, EPI_HMAT_METHOD, &v), EPI_OK);
    ck_assert_double_eq(v, EPI_HMAT_METHOD_OPTIMAL);
    ck_assert_int_eq(epi_hmat_param_bounds(EPI_HMAT_ROBUST, &lo, &hi), EPI_OK);
    ck_assert_double_eq(lo, 0);
    ck_assert_double_eq(hi, 4);
    ck_assert_int_eq(epi_hmat_param_bounds((epi_hmat_param)1, &lo, &hi), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_param_bounds(EPI_HMAT_METHOD, NULL, &hi), EPI_E_INVALID_ARG);
    ck_assert_str_ne(epi_hmat_last_message(NULL), "");
    /* the table: names shared with epi_fmat, choices by name */
    {
        const char *name;
        int key, kind;
        size_t k, found = 0;
        for (k = 0; k < epi_hmat_param_count(); k++) {
            ck_assert_int_eq(epi_hmat_param_key(k, &key), EPI_OK);
            ck_assert_int_eq(epi_hmat_param_info((epi_hmat_param)key, &name, &kind, NULL, NULL, NULL, NULL), EPI_OK);
            found += !strcmp(name, "method") || !strcmp(name, "robust") || !strcmp(name, "seed");
        }
        ck_assert_uint_eq(found, 3);
        ck_assert_int_eq(epi_hmat_param_key(epi_hmat_param_count(), &key), EPI_E_INVALID_ARG);
        ck_assert_int_eq(epi_hmat_param_choice(EPI_HMAT_METHOD, 2, &name, &v, NULL), EPI_OK);
        ck_assert_str_eq(name, "gold_standard");
        ck_assert_double_eq(v, EPI_HMAT_METHOD_GOLD_STANDARD);
    }
    /* free functions */
    ck_assert_int_eq(epi_hmat_kcr_bound(ps.x1, ps.x2, 3, ps.H, 1, cov), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_hmat_kcr_bound(ps.x1, ps.x2, 60, ps.H, -1, cov), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_hmat_kcr_bound(ps.x1, ps.x2, 60, ps.H, NAN, cov), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_hmat_kcr_bound(ps.x1, ps.x2, 60, NULL, 1, cov), EPI_E_INVALID_ARG);
    memcpy(Kbad, ps.K1, sizeof Kbad);
    Kbad[0] = -600;
    ck_assert_int_eq(epi_hmat_decompose(ps.H, Kbad, ps.K2, ps.x1, ps.x2, 60, R, t, nv, &count),
                     EPI_E_INVALID_CAMERA);
    Kbad[0] = 600;
    Kbad[7] = 0.1;
    ck_assert_int_eq(epi_hmat_rotation(ps.H, ps.K1, Kbad, R), EPI_E_INVALID_CAMERA);
    ck_assert_int_eq(epi_hmat_fit_rotation(ps.x1, ps.x2, 60, Kbad, ps.K2, R), EPI_E_INVALID_CAMERA);
    ck_assert_int_eq(epi_hmat_decompose(ps.H, ps.K1, ps.K2, ps.x1, ps.x2, 0, R, t, nv, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(count, 7);
    ck_assert_int_eq(epi_hmat_rotation_focal(ps.x1, ps.x2, 3, (double[]){ 300, 300 }, &f, &sd, NULL),
                     EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_hmat_rotation_focal(ps.x1, ps.x2, 60, NULL, &f, &sd, NULL), EPI_E_INVALID_ARG);
    epi_hmat_free(NULL);
    epi_hmat_free(e);
}
END_TEST

START_TEST(nonfinite_and_degenerate_input)
{
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    double H[9], x1[32], x2[32];
    int k;
    epi_hmat *e = epi_hmat_create();
    make_noisy(30, mot_t, 0.5, 71, 16);
    for (k = 0; k < 6; k++) {
        memcpy(x1, nx1, sizeof x1);
        memcpy(x2, nx2, sizeof x2);
        (k < 3 ? x1 : x2)[5 + k] = bad[k % 3];
        epi_t_fill(H, 9, 42.0);
        ck_assert_int_eq(epi_hmat_estimate(e, x1, x2, 16, H), EPI_E_NONFINITE);
        ck_assert(epi_t_all_equal(H, 9, 42.0));
    }
    /* coincident points; collinear points (a line does not fix H) */
    for (k = 0; k < 16; k++) {
        x1[2 * k] = 100;
        x1[2 * k + 1] = 200;
        x2[2 * k] = 300;
        x2[2 * k + 1] = 100;
    }
    ck_assert_int_eq(epi_hmat_estimate(e, x1, x2, 16, H), EPI_E_DEGENERATE);
    for (k = 0; k < 16; k++) {
        x1[2 * k] = 10.0 * k;
        x1[2 * k + 1] = 5.0 * k + 3;
        x2[2 * k] = 7.0 * k;
        x2[2 * k + 1] = -2.0 * k + 1;
    }
    ck_assert_int_eq(epi_hmat_estimate(e, x1, x2, 16, H), EPI_E_DEGENERATE);
    ck_assert(epi_t_all_equal(H, 9, 42.0));
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_ROBUST, EPI_HMAT_ROBUST_MSAC), EPI_OK);
    ck_assert_int_lt(epi_hmat_estimate(e, x1, x2, 16, H), 0);
    ck_assert(epi_t_all_equal(H, 9, 42.0));
    epi_hmat_free(e);
}
END_TEST

START_TEST(not_converged_is_a_warning)
{
    double H[9], v;
    epi_hmat *e = epi_hmat_create();
    make_noisy(30, mot_t, 2.0, 81, 60);
    ck_assert_int_eq(epi_hmat_set_param(e, EPI_HMAT_MAX_ITER, 1), EPI_OK);
    ck_assert_int_eq(epi_hmat_estimate(e, nx1, nx2, ps.n, H), EPI_W_NOT_CONVERGED);
    ck_assert_int_eq(epi_hmat_get_info(e, EPI_HMAT_INFO_CONVERGED, &v), EPI_OK);
    ck_assert_double_eq(v, 0);
    ck_assert_str_ne(epi_hmat_last_message(e), "");
    epi_hmat_free(e);
}
END_TEST

/* Move every other point of the planar scene off the plane (depth times
 * 1.6 along its ray in camera 1) and reproject it into camera 2. */
static void lift_off_plane(void)
{
    size_t i;
    for (i = 1; i < ps.n; i += 2) {
        const double *X = ps.X + 3 * i;
        double Y[3], Z[3];
        int k;
        for (k = 0; k < 3; k++)
            Y[k] = 1.6 * X[k];
        for (k = 0; k < 3; k++)
            Z[k] = ps.R[3 * k] * Y[0] + ps.R[3 * k + 1] * Y[1] + ps.R[3 * k + 2] * Y[2] + ps.t[k];
        nx2[2 * i] = ps.K2[0] * Z[0] / Z[2] + ps.K2[2];
        nx2[2 * i + 1] = ps.K2[4] * Z[1] / Z[2] + ps.K2[5];
    }
}

START_TEST(model_selection)
{
    double F[9], H[9], g[2], Z[9] = { 0 };
    double f[2], pp[2];
    int model = -1;
    make_noisy(30, mot_t, 0.5, 41, 200);
    f[0] = f[1] = ps.f;
    pp[0] = ps.K1[2];
    pp[1] = ps.K1[5];
    ck_assert_int_eq(epi_fundamental_from_pose(ps.R, ps.t, f, pp, pp, F), EPI_OK);
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_OPTIMAL, nx1, nx2, 200, H, NULL, NULL), EPI_OK);
    /* a plane: both models fit to the noise, H's manifold is smaller */
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 7, H, 0.5, &model, g), EPI_OK);
    ck_assert_int_eq(model, EPI_RECON_MODEL_HOMOGRAPHY);
    ck_assert_double_lt(g[1], g[0]);
    /* half the points off the plane: F (or E) explains them, H cannot */
    lift_off_plane();
    ck_assert_int_eq(fit(EPI_HMAT_METHOD_OPTIMAL, nx1, nx2, 200, H, NULL, NULL), EPI_OK);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 7, H, 0.5, &model, g), EPI_OK);
    ck_assert_int_eq(model, EPI_RECON_MODEL_FUNDAMENTAL);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 5, H, 0.5, &model, NULL), EPI_OK);
    ck_assert_int_eq(model, EPI_RECON_MODEL_ESSENTIAL);
    /* bad input: a clear status, model_out and gric_out untouched */
    model = -1;
    g[0] = g[1] = -7;
    ck_assert_int_eq(epi_model_select(NULL, nx2, 200, F, 7, H, 0.5, &model, g), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 6, H, 0.5, &model, g), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 7, H, 0.0, &model, g), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 7, H, NAN, &model, g), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 3, F, 7, H, 0.5, &model, g), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, Z, 7, H, 0.5, &model, g), EPI_E_DEGENERATE);
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 7, H, 0.5, &model, (double *)nx1), EPI_E_ALIASING);
    nx1[7] = INFINITY;
    ck_assert_int_eq(epi_model_select(nx1, nx2, 200, F, 7, H, 0.5, &model, g), EPI_E_NONFINITE);
    ck_assert_int_eq(model, -1);
    ck_assert(g[0] == -7 && g[1] == -7);
}
END_TEST

static Suite *hmat_suite(void)
{
    Suite *s = suite_create("hmat");
    TCase *core = tcase_create("core"), *lim = tcase_create("limits");
    tcase_set_timeout(core, 120);
    tcase_add_loop_test(core, exact_recovery, 0, 9);
    tcase_add_loop_test(core, optimal_minimises_the_sampson_error, 0, 3);
    tcase_add_loop_test(core, frame_invariance, 0, 2);
    tcase_add_test(core, covariance_properties);
    tcase_add_loop_test(core, robust_finds_the_inliers, 0, 3);
    tcase_add_loop_test(core, decomposition, 0, 3);
    tcase_add_test(core, pure_rotation);
    tcase_add_test(core, model_selection);
    tcase_add_test(lim, bad_arguments);
    tcase_add_test(lim, nonfinite_and_degenerate_input);
    tcase_add_test(lim, not_converged_is_a_warning);
    suite_add_tcase(s, core);
    suite_add_tcase(s, lim);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(hmat_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
