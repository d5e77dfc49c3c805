/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Check suite of epi_emat's reprojection-error Gold Standard
 * (EPI_EMAT_GOLD_STANDARD): the reported reprojection error is that of the
 * optimal correction (epi_triangulate_optimal) for the returned pose, it is
 * a local minimum over the essential manifold, and it is at most the
 * Sampson refit's; the parameter's bounds and its effect on the results.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <epipolar.h>

#include "synth.h"

/* a skewed, non-square camera: A K of the synthetic scene's square one */
static const double A_skew[9] = { 1.0, 0.012, 0.0, 0.0, 0.965, 0.0, 0.0, 0.0, 1.0 };

typedef struct gs_scene {
    size_t n;
    double K1[9], K2[9], x1[1024], x2[1024], R[9], t[3];
} gs_scene;

static void apply_affine(const double A[9], const double *x, double *y, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const double u = x[2 * i], v = x[2 * i + 1];
        y[2 * i] = A[0] * u + A[1] * v + A[2];
        y[2 * i + 1] = A[4] * v + A[5];
    }
}

static void camera(double f, const double pp[2], double K[9])
{
    const double S[9] = { f, 0.0, pp[0], 0.0, f, pp[1], 0.0, 0.0, 1.0 };
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            K[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                K[3 * i + j] += A_skew[3 * i + k] * S[3 * k + j];
        }
}

/* the sphere scene seen by skewed cameras, sigma px of noise */
static void make_gs_scene(gs_scene *g, double sigma, uint64_t seed)
{
    static epi_synth_scene s;
    static double y1[1024], y2[1024];
    const double rot[3] = { 0.05, -0.2, 0.03 }, tr[3] = { -0.8, 0.1, 0.15 };
    epi_synth_rng r;
    epi_synth_make(&s, EPI_SYNTH_SPHERE, 600.0);
    epi_synth_project(&s, rot, tr);
    epi_synth_seed(&r, seed);
    epi_synth_noisy(&s, &r, sigma, y1, y2);
    g->n = s.n;
    apply_affine(A_skew, y1, g->x1, s.n);
    apply_affine(A_skew, y2, g->x2, s.n);
    camera(s.f1, s.pp1, g->K1);
    camera(s.f2, s.pp2, g->K2);
    memcpy(g->R, s.R, sizeof g->R);
    memcpy(g->t, s.t, sizeof g->t);
}

/* inverse of an upper-triangular K with last row (0, 0, 1) */
static void kinv(const double K[9], double Ki[9])
{
    memset(Ki, 0, 9 * sizeof(double));
    Ki[0] = 1.0 / K[0];
    Ki[1] = -K[1] / (K[0] * K[4]);
    Ki[2] = (K[1] * K[5] - K[2] * K[4]) / (K[0] * K[4]);
    Ki[4] = 1.0 / K[4];
    Ki[5] = -K[5] / K[4];
    Ki[8] = 1.0;
}

/* reprojection error of the pose: optimal correction for F = K2^-T [t]x R K1^-1 */
static double reprojection(const gs_scene *g, const double R[9], const double t[3])
{
    const double T[9] = { 0.0, -t[2], t[1], t[2], 0.0, -t[0], -t[1], t[0], 0.0 };
    double E[9], Ki1[9], Ki2[9], M[9], F[9], err = -1.0;
    int i, j, k;
    kinv(g->K1, Ki1);
    kinv(g->K2, Ki2);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            E[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                E[3 * i + j] += T[3 * i + k] * R[3 * k + j];
        }
    for (i = 0; i < 3; i++) /* M = E K1^-1 */
        for (j = 0; j < 3; j++) {
            M[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                M[3 * i + j] += E[3 * i + k] * Ki1[3 * k + j];
        }
    for (i = 0; i < 3; i++) /* F = K2^-T M */
        for (j = 0; j < 3; j++) {
            F[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                F[3 * i + j] += Ki2[3 * k + i] * M[3 * k + j];
        }
    ck_assert_int_ge(epi_triangulate_optimal(F, g->x1, g->x2, g->n, NULL, NULL, NULL, &err), 0);
    return err;
}

/* R rotated by the small rotation vector w (first order, re-orthonormalised
 * by Gram-Schmidt: a rotation to 1e-16) */
static void perturb(const double R[9], const double w[3], double Rp[9])
{
    const double W[9] = { 1.0, -w[2], w[1], w[2], 1.0, -w[0], -w[1], w[0], 1.0 };
    double *r0 = Rp, *r1 = Rp + 3, *r2 = Rp + 6, d, nn;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            Rp[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                Rp[3 * i + j] += W[3 * i + k] * R[3 * k + j];
        }
    nn = sqrt(r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2]);
    for (k = 0; k < 3; k++)
        r0[k] /= nn;
    d = r0[0] * r1[0] + r0[1] * r1[1] + r0[2] * r1[2];
    for (k = 0; k < 3; k++)
        r1[k] -= d * r0[k];
    nn = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
    for (k = 0; k < 3; k++)
        r1[k] /= nn;
    r2[0] = r0[1] * r1[2] - r0[2] * r1[1];
    r2[1] = r0[2] * r1[0] - r0[0] * r1[2];
    r2[2] = r0[0] * r1[1] - r0[1] * r1[0];
}

static epi_emat *est;
static void setup(void)
{
    est = epi_emat_create();
    ck_assert_ptr_nonnull(est);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, EPI_EMAT_ROBUST_NONE), EPI_OK);
    /* every point in the refit, so that its cost is over all of them */
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_DROP_BEHIND, 0.0), EPI_OK);
}
static void teardown(void) { epi_emat_free(est); }

/* the reported reprojection error is the optimal correction's at the
 * returned pose; no small rotation or translation of the pose lowers it;
 * the Sampson refit's pose has at least that reprojection error */
START_TEST(minimises_reprojection)
{
    static gs_scene g;
    double E[9], R[9], t[3], Rs[9], ts[3], rep, e_gs, e_s, v;
    int a, sgn;
    make_gs_scene(&g, 2.0, 40 + (uint64_t)_i);
    ck_assert_int_eq(epi_emat_get_param(est, EPI_EMAT_GOLD_STANDARD, &v), EPI_OK);
    ck_assert(v == 1.0); /* the default */
    {
        const epi_status st = epi_emat_estimate(est, g.x1, g.x2, g.n, g.K1, g.K2, E);
        ck_assert_msg(st == EPI_OK, "status %d: %s", (int)st, epi_emat_last_message(est));
    }
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_REPROJECTION, &rep), EPI_OK);
    e_gs = reprojection(&g, R, t);
    ck_assert_msg(rep > 0.0 && fabs(rep - e_gs) <= 1e-6 * e_gs, "reported %.12g, optimal correction %.12g", rep,
                  e_gs);
    for (a = 0; a < 5; a++)
        for (sgn = -1; sgn <= 1; sgn += 2) {
            double w[3] = { 0.0, 0.0, 0.0 }, Rp[9], tp[3], nt;
            int k;
            memcpy(Rp, R, sizeof Rp);
            memcpy(tp, t, sizeof tp);
            if (a < 3) {
                w[a] = sgn * 2e-4;
                perturb(R, w, Rp);
            } else {
                tp[a - 3] += sgn * 2e-4;
                nt = sqrt(tp[0] * tp[0] + tp[1] * tp[1] + tp[2] * tp[2]);
                for (k = 0; k < 3; k++)
                    tp[k] /= nt;
            }
            ck_assert_msg(reprojection(&g, Rp, tp) >= e_gs, "direction %d%+d lowers %.12g", a, sgn, e_gs);
        }
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_GOLD_STANDARD, 0.0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, g.x1, g.x2, g.n, g.K1, g.K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, Rs, ts), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_REPROJECTION, &v), EPI_OK);
    ck_assert(v == 0.0); /* no Gold Standard, no reprojection error reported */
    e_s = reprojection(&g, Rs, ts);
    ck_assert_msg(e_gs <= e_s * (1.0 + 1e-12), "Gold Standard %.12g, Sampson refit %.12g", e_gs, e_s);
    /* the two differ: the Gold Standard moved the pose */
    ck_assert_msg(memcmp(R, Rs, sizeof R) != 0 || memcmp(t, ts, sizeof t) != 0, "the pose did not move");
}
END_TEST

/* noise-free: both refits give the true pose, the reprojection error ~ 0 */
START_TEST(exact_data)
{
    static gs_scene g;
    double E[9], R[9], t[3], rep, d = 0.0;
    int k;
    make_gs_scene(&g, 0.0, 1);
    ck_assert_int_eq(epi_emat_estimate(est, g.x1, g.x2, g.n, g.K1, g.K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_REPROJECTION, &rep), EPI_OK);
    for (k = 0; k < 9; k++)
        d += (R[k] - g.R[k]) * (R[k] - g.R[k]);
    ck_assert_msg(sqrt(d) < 1e-9, "rotation off by %.3g", sqrt(d));
    ck_assert_msg(rep >= 0.0 && rep < 1e-12, "reprojection error %.3g", rep);
}
END_TEST

/* with mismatches (robust default) the Gold Standard runs on the inliers:
 * the reported error matches the optimal correction over them */
START_TEST(robust_inliers)
{
    static gs_scene g, in;
    static unsigned char mask[512];
    double E[9], R[9], t[3], rep, e;
    epi_synth_rng r;
    size_t i, m = 0;
    make_gs_scene(&g, 1.0, 9);
    epi_synth_seed(&r, 77);
    for (i = 0; i < g.n; i += 3) { /* a third of the matches replaced */
        g.x2[2 * i] = 600.0 * epi_synth_uniform(&r);
        g.x2[2 * i + 1] = 600.0 * epi_synth_uniform(&r);
    }
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, EPI_EMAT_ROBUST_LO_RANSAC), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_DROP_BEHIND, 1.0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, g.x1, g.x2, g.n, g.K1, g.K2, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_int_eq(epi_emat_inliers(est, mask, g.n), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_REPROJECTION, &rep), EPI_OK);
    in = g;
    for (i = 0; i < g.n; i++)
        if (mask[i]) {
            memcpy(in.x1 + 2 * m, g.x1 + 2 * i, 2 * sizeof(double));
            memcpy(in.x2 + 2 * m, g.x2 + 2 * i, 2 * sizeof(double));
            m++;
        }
    in.n = m;
    ck_assert(m > g.n / 2);
    e = reprojection(&in, R, t);
    ck_assert_msg(fabs(rep - e) <= 1e-6 * e, "reported %.12g, optimal correction %.12g", rep, e);
}
END_TEST

START_TEST(parameter)
{
    double v, lo, hi;
    ck_assert_int_eq(epi_emat_param_bounds(EPI_EMAT_GOLD_STANDARD, &lo, &hi), EPI_OK);
    ck_assert(lo == 0.0 && hi == 1.0);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_GOLD_STANDARD, 2.0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_GOLD_STANDARD, 0.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_GOLD_STANDARD, NAN), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_get_param(est, EPI_EMAT_GOLD_STANDARD, &v), EPI_OK);
    ck_assert(v == 1.0); /* unchanged by the refusals */
    ck_assert_int_eq(epi_emat_get_info(NULL, EPI_EMAT_INFO_REPROJECTION, &v), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_get_info(est, (epi_emat_info)(EPI_EMAT_INFO_REPROJECTION + 1), &v),
                     EPI_E_INVALID_ARG);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("emat_gs");
    TCase *tc = tcase_create("gold_standard");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 120);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_loop_test(tc, minimises_reprojection, 0, 3);
    tcase_add_test(tc, exact_data);
    tcase_add_test(tc, robust_inliers);
    tcase_add_test(tc, parameter);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
