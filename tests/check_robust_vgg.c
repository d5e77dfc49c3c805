/* SPDX-License-Identifier: BSD-3-Clause */
/* Robust estimation on real data (Oxford VGG, ../shared/data): 30% of the
 * correspondences of each pair get the second point of another one (a
 * mismatch onto a real corner). The mask must recover at least 95% of the
 * intact correspondences with at most 2% mismatches among its inliers, and
 * F must match the outlier-free estimate (EFNS on the intact ones). Exits 77
 * (skipped) when the data are absent. The threshold is 1.5 px: these
 * corners have sigma = 0.1 .. 0.3 px (the default 3 px is for sigma = 1
 * px), but Model House's own tracks hold a few points up to 2 px off,
 * which 1 px would drop and the outlier-free estimate keeps (docs/robust.md:
 * F then 1.3-6 standard errors from it instead of 0.5-1.3). */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>

#include "testutil.h"
#include "vgg.h"

typedef struct pair_case {
    const char *set;
    int vi, vj;
} pair_case;

static const pair_case cases[] = {
    { "merton_college_1", 0, 1 }, { "merton_college_1", 0, 2 }, { "merton_college_1", 1, 2 },
    { "model_house", 0, 1 },      { "model_house", 2, 3 },      { "model_house", 3, 4 },
    { "model_house", 5, 6 },      { "model_house", 7, 8 },
};
#define NCASES (sizeof cases / sizeof cases[0])
#define REPS 20

static uint64_t rng_state;
static double uniform01(void)
{
    /* splitmix64, enough for choosing mismatches */
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

/* (P dF)^T C^+ (P dF) / 7 with C the first-order covariance of the estimate
 * Fc from the n correspondences at noise sigma: C^+ = P M P / sigma^2,
 * M = sum xi xi^T / (F, V0 F) with xi = x2 (x) x1 (the bound of
 * epi_kcr_bound, evaluated at Fc), so that 1 is one standard error. */
static double standard_errors(const double Fc[9], const double *x1, const double *x2, size_t n, double sigma,
                              const double F[9])
{
    double c[9], v[9], e[9], nc = 0, pu = 0, pc = 0, dot = 0, m = 0;
    size_t i;
    int k, a, b;
    c[0] = Fc[4] * Fc[8] - Fc[5] * Fc[7]; c[1] = Fc[5] * Fc[6] - Fc[3] * Fc[8]; c[2] = Fc[3] * Fc[7] - Fc[4] * Fc[6];
    c[3] = Fc[2] * Fc[7] - Fc[1] * Fc[8]; c[4] = Fc[0] * Fc[8] - Fc[2] * Fc[6]; c[5] = Fc[1] * Fc[6] - Fc[0] * Fc[7];
    c[6] = Fc[1] * Fc[5] - Fc[2] * Fc[4]; c[7] = Fc[2] * Fc[3] - Fc[0] * Fc[5]; c[8] = Fc[0] * Fc[4] - Fc[1] * Fc[3];
    for (k = 0; k < 9; k++) {
        nc += c[k] * c[k];
        dot += F[k] * Fc[k];
    }
    nc = sqrt(nc);
    for (k = 0; k < 9; k++) {
        c[k] /= nc;
        v[k] = (dot < 0 ? -F[k] : F[k]) - Fc[k];
        pu += Fc[k] * v[k];
        pc += c[k] * v[k];
    }
    for (k = 0; k < 9; k++)
        e[k] = v[k] - pu * Fc[k] - pc * c[k];
    for (i = 0; i < n; i++) {
        const double p1[3] = { x1[2 * i], x1[2 * i + 1], 1.0 }, p2[3] = { x2[2 * i], x2[2 * i + 1], 1.0 };
        double r = 0, l[2], q[2], w;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                r += p2[a] * p1[b] * e[3 * a + b];
        for (a = 0; a < 2; a++) {
            l[a] = Fc[3 * a] * p1[0] + Fc[3 * a + 1] * p1[1] + Fc[3 * a + 2];
            q[a] = Fc[a] * p2[0] + Fc[3 + a] * p2[1] + Fc[6 + a];
        }
        w = l[0] * l[0] + l[1] * l[1] + q[0] * q[0] + q[1] * q[1];
        m += r * r / w;
    }
    return sqrt(m / (7.0 * sigma * sigma));
}

START_TEST(mismatches_removed)
{
    const pair_case *c = &cases[_i];
    const int merton = c->set[0] == 'm' && c->set[1] == 'e';
    char dir[1024], err[512];
    epi_vgg_pair p;
    epi_fmat *rob = epi_fmat_create(), *clean = epi_fmat_create();
    double *y2, *c1, *c2, rec_sum = 0, false_sum = 0, se_sum = 0;
    unsigned char *bad, *mask;
    int rep;
    snprintf(dir, sizeof dir, "%s/%s", EPI_SHARED_DATA, c->set);
    ck_assert_int_eq(epi_vgg_load_pair(dir, c->vi, c->vj, &p, err, sizeof err), 0);
    ck_assert_uint_ge(p.n, 100);
    ck_assert_int_eq(epi_fmat_set_param(rob, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC), EPI_OK);
    ck_assert_int_eq(epi_fmat_set_param(rob, EPI_FMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    y2 = malloc(2 * p.n * sizeof(double));
    c1 = malloc(2 * p.n * sizeof(double));
    c2 = malloc(2 * p.n * sizeof(double));
    bad = malloc(p.n);
    mask = malloc(p.n);
    ck_assert(y2 && c1 && c2 && bad && mask);
    rng_state = 1234567 + 1000 * (uint64_t)_i;
    for (rep = 0; rep < REPS; rep++) {
        size_t nbad = 0, target = (size_t)floor(0.3 * (double)p.n + 0.5), i, m = 0, got = 0, wrong = 0, inl = 0;
        double F[9], Fc[9], sigma = 0, se;
        memcpy(y2, p.x2, 2 * p.n * sizeof(double));
        memset(bad, 0, p.n);
        while (nbad < target) {
            size_t a = (size_t)(uniform01() * (double)p.n), b = (size_t)(uniform01() * (double)p.n);
            if (bad[a] || a == b)
                continue;
            bad[a] = 1;
            y2[2 * a] = p.x2[2 * b];
            y2[2 * a + 1] = p.x2[2 * b + 1];
            nbad++;
        }
        for (i = 0; i < p.n; i++)
            if (!bad[i]) {
                memcpy(c1 + 2 * m, p.x1 + 2 * i, 2 * sizeof(double));
                memcpy(c2 + 2 * m, p.x2 + 2 * i, 2 * sizeof(double));
                m++;
            }
        ck_assert_int_ge(epi_fmat_estimate(clean, c1, c2, m, Fc), 0);
        ck_assert_int_eq(epi_fmat_get_info(clean, EPI_FMAT_INFO_SIGMA, &sigma), EPI_OK);
        epi_fmat_set_param(rob, EPI_FMAT_SEED, rep);
        ck_assert_int_ge(epi_fmat_estimate(rob, p.x1, y2, p.n, F), 0);
        ck_assert_int_eq(epi_fmat_inliers(rob, mask, p.n), EPI_OK);
        for (i = 0; i < p.n; i++) {
            got += mask[i] && !bad[i];
            wrong += mask[i] && bad[i];
            inl += mask[i];
        }
        rec_sum += (double)got / (double)m;
        false_sum += (double)wrong / (double)inl;
        se = standard_errors(Fc, c1, c2, m, sigma, F);
        printf("%s (%d,%d) rep %d: n %zu, recovered %zu of %zu, %zu of %zu inliers are mismatches, F %.3f standard "
               "errors from the outlier-free estimate\n",
               c->set, c->vi, c->vj, rep, p.n, got, m, wrong, inl, se);
        /* every repetition: no breakdown */
        ck_assert_msg((double)got >= 0.95 * (double)m, "rep %d: recovered %zu of %zu", rep, got, m);
        ck_assert_msg((double)wrong <= 0.04 * (double)inl, "rep %d: %zu mismatches among %zu", rep, wrong, inl);
        /* Merton's tracks are clean (max Sampson 0.55 px): F is that of the
         * intact correspondences to within a few standard errors. Model
         * House's hold a few bad tracks of their own (up to 2 px): a run
         * that drops one of them, or keeps one mismatch of high leverage,
         * lands further off, so the bound is on the mean */
        se_sum += se;
        ck_assert_msg(se <= (merton ? 3.0 : 25.0), "rep %d: F is %g standard errors off", rep, se);
    }
    /* measured (20 repetitions): Merton 0.09-0.32 on average, Model House
     * 0.7-1.2 but (5,6) 3.6, whose own bad tracks move even the robust
     * estimate on the intact correspondences alone (docs/robust.md) */
    ck_assert_msg(se_sum / REPS <= (merton ? 1.0 : 4.0), "F is %.3f standard errors off on average",
                  se_sum / REPS);
    ck_assert_msg(rec_sum / REPS >= 0.95, "recovered %.2f%% on average", 100 * rec_sum / REPS);
    ck_assert_msg(false_sum / REPS <= 0.02, "%.2f%% mismatches among the inliers on average", 100 * false_sum / REPS);
    free(y2);
    free(c1);
    free(c2);
    free(bad);
    free(mask);
    epi_vgg_free(&p);
    epi_fmat_free(rob);
    epi_fmat_free(clean);
}
END_TEST

int main(void)
{
    static const char *const need[] = { "model_house/2D/house.nview-corners", "merton_college_1/2D/nview-corners" };
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    if (!epi_t_have_data(EPI_SHARED_DATA, need, 2))
        return 77;
    s = suite_create("robust_vgg");
    tc = tcase_create("real");
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, mismatches_removed, 0, (int)NCASES);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
