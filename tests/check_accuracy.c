/* SPDX-License-Identifier: BSD-3-Clause */
/* The accuracy ordering of 000 section 6 (Figs. 8-12), on a small sample:
 * the RMS error D of eq. (70) over the KCR bound of eq. (12), both in the
 * paper's parametrisation, for the scenes of bench/accuracy (which prints
 * the full table with >= 2000 trials per sigma; this guards the ordering).
 *
 * With a fixed seed and 1500 trials (about 2 s) the ratios carry a standard
 * error of about 0.02 (the squared errors are heavy-tailed: 400 trials gave
 * 0.925 on the sphere where 2000 give 1.006), so the bands are wider than
 * the benchmark's [0.95, 1.07]; they still fail for a method that is not
 * optimal (LS sits near 1.4) or that is broken. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>

#include "../bench/paper_frame.h"
#include "../bench/paper_scene.h"
#include "epipolar.h"
#include "synth.h"

#define TRIALS 1500
#define SIGMA 1.0

enum { M_LS, M_ML_OPTIMAL, M_EFNS, M_HYBRID, M_GOLD, NM };
static const int method_id[NM] = { EPI_FMAT_METHOD_LS, EPI_FMAT_METHOD_ML_OPTIMAL, EPI_FMAT_METHOD_EFNS,
                                   EPI_FMAT_METHOD_HYBRID, EPI_FMAT_METHOD_GOLD_STANDARD };
static const char *const method_name[NM] = { "LS", "ML_OPTIMAL", "EFNS", "HYBRID", "GOLD_STANDARD" };

static epi_bench_pscene scene;

/* D / D_KCR of every method in the paper's parametrisation; each trial
 * gives every method the same noisy data */
static void ratios(int kind, unsigned seed, double out[NM], double se_out[NM])
{
    const epi_bench_frame fr = epi_bench_paper_frame();
    double C[81], Cu[81], u_true[9], sum2[NM] = { 0 }, sum4[NM] = { 0 }, dkcr;
    double x1[2 * EPI_BENCH_SCENE_MAX], x2[2 * EPI_BENCH_SCENE_MAX];
    epi_fmat *h[NM];
    epi_synth_rng rng;
    size_t i;
    int t, m;
    epi_bench_pscene_make(&scene, kind);
    ck_assert_int_eq(epi_kcr_bound(scene.x1, scene.x2, scene.n, scene.F, SIGMA, C), EPI_OK);
    epi_bench_paper_cov(&fr, scene.F, C, Cu);
    epi_bench_paper_u(&fr, scene.F, u_true);
    dkcr = sqrt(epi_bench_trace9(Cu));
    ck_assert(dkcr > 0.0 && isfinite(dkcr));
    for (m = 0; m < NM; m++) {
        h[m] = epi_fmat_create();
        ck_assert_ptr_nonnull(h[m]);
        ck_assert_int_eq(epi_fmat_set_param(h[m], EPI_FMAT_METHOD, method_id[m]), EPI_OK);
    }
    epi_synth_seed(&rng, seed);
    for (t = 0; t < TRIALS; t++) {
        for (i = 0; i < 2 * scene.n; i++) {
            x1[i] = scene.x1[i] + SIGMA * epi_synth_gauss(&rng);
            x2[i] = scene.x2[i] + SIGMA * epi_synth_gauss(&rng);
        }
        for (m = 0; m < NM; m++) {
            double F[9], uh[9], e2;
            epi_status st = epi_fmat_estimate(h[m], x1, x2, scene.n, F);
            ck_assert_msg(st >= 0, "%s failed in trial %d: %s", method_name[m], t, epi_fmat_last_message(h[m]));
            epi_bench_paper_u(&fr, F, uh);
            e2 = epi_bench_tangent_err2(u_true, uh);
            sum2[m] += e2;
            sum4[m] += e2 * e2;
        }
    }
    for (m = 0; m < NM; m++) {
        double m2 = sum2[m] / TRIALS, v2 = (sum4[m] / TRIALS - m2 * m2) / (TRIALS - 1);
        out[m] = sqrt(m2) / dkcr;
        se_out[m] = sqrt(v2) / (2.0 * sqrt(m2)) / dkcr; /* delta method */
        epi_fmat_free(h[m]);
    }
}

START_TEST(ordering)
{
    /* _i: 0 two planar grids (Fig. 3), 1 spherical grid (Fig. 9) */
    double r[NM], se[NM];
    int m;
    ratios(_i == 0 ? EPI_BENCH_PLANES : EPI_BENCH_SPHERE, 20080 + (unsigned)_i, r, se);
    for (m = 0; m < NM; m++)
        fprintf(stderr, "%s, sigma %.1f, %d trials: D/D_KCR(%s) = %.3f +- %.3f\n", _i == 0 ? "planes" : "sphere",
                SIGMA, TRIALS, method_name[m], r[m], se[m]);
    /* Hartley's 8-point is visibly above the bound (about 1.4 in the paper) */
    ck_assert_msg(r[M_LS] > 1.2, "D/D_KCR(LS) = %.3f, expected > 1.2", r[M_LS]);
    /* the optimal methods reach the bound */
    for (m = M_EFNS; m <= M_GOLD; m++)
        ck_assert_msg(r[m] >= 0.9 && r[m] <= 1.12, "D/D_KCR(%s) = %.3f, expected in [0.9, 1.12]", method_name[m],
                      r[m]);
    /* optimal correction is far better than LS, not worse */
    ck_assert_msg(r[M_ML_OPTIMAL] <= r[M_LS], "D/D_KCR(ML_OPTIMAL) = %.3f > D/D_KCR(LS) = %.3f", r[M_ML_OPTIMAL],
                  r[M_LS]);
    ck_assert_msg(r[M_ML_OPTIMAL] <= 1.12, "D/D_KCR(ML_OPTIMAL) = %.3f at sigma = 1, expected <= 1.12",
                  r[M_ML_OPTIMAL]);
}
END_TEST

START_TEST(measure_is_consistent)
{
    /* the measure itself: D of the true F is 0; the bound scales with
     * sigma^2; transformed to the paper's parametrisation it lies in the
     * tangent space at u (its null space holds u and the cofactor u+) */
    const epi_bench_frame fr = epi_bench_paper_frame();
    double C1[81], C2[81], Cu1[81], Cu2[81], u[9], c[9], Cu_u[9], Cu_c[9], tr;
    int i, j;
    epi_bench_pscene_make(&scene, EPI_BENCH_PLANES);
    epi_bench_paper_u(&fr, scene.F, u);
    ck_assert_double_le(epi_bench_tangent_err2(u, u), 1e-28);
    ck_assert_int_eq(epi_kcr_bound(scene.x1, scene.x2, scene.n, scene.F, 1.0, C1), EPI_OK);
    ck_assert_int_eq(epi_kcr_bound(scene.x1, scene.x2, scene.n, scene.F, 2.0, C2), EPI_OK);
    epi_bench_paper_cov(&fr, scene.F, C1, Cu1);
    epi_bench_paper_cov(&fr, scene.F, C2, Cu2);
    tr = epi_bench_trace9(Cu1);
    ck_assert(tr > 0.0);
    ck_assert_double_eq_tol(epi_bench_trace9(Cu2) / tr, 4.0, 1e-9);
    c[0] = u[4] * u[8] - u[7] * u[5];
    c[1] = u[5] * u[6] - u[8] * u[3];
    c[2] = u[3] * u[7] - u[6] * u[4];
    c[3] = u[7] * u[2] - u[1] * u[8];
    c[4] = u[8] * u[0] - u[2] * u[6];
    c[5] = u[6] * u[1] - u[0] * u[7];
    c[6] = u[1] * u[5] - u[4] * u[2];
    c[7] = u[2] * u[3] - u[5] * u[0];
    c[8] = u[0] * u[4] - u[3] * u[1];
    for (i = 0; i < 9; i++) {
        Cu_u[i] = Cu_c[i] = 0.0;
        for (j = 0; j < 9; j++) {
            Cu_u[i] += Cu1[9 * i + j] * u[j];
            Cu_c[i] += Cu1[9 * i + j] * c[j] / epi_bench_norm9(c);
        }
    }
    ck_assert_double_le(epi_bench_norm9(Cu_u), 1e-9 * tr);
    ck_assert_double_le(epi_bench_norm9(Cu_c), 1e-6 * tr);
}
END_TEST

static Suite *accuracy_suite(void)
{
    Suite *s = suite_create("accuracy");
    TCase *tc = tcase_create("kcr");
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, ordering, 0, 2);
    tcase_add_test(tc, measure_is_consistent);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(accuracy_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
