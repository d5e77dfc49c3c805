/* SPDX-License-Identifier: BSD-3-Clause */
/* Real data (Oxford VGG, ../shared/data): the optimal methods reach the same
 * minimum of J (000 Table 1), the Gold Standard error coincides with the
 * Sampson error, LS is above it, and F agrees with the ground-truth cameras.
 * Exits 77 (skipped) when the data are absent. */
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
    { "model_house", 0, 1 },      { "model_house", 3, 4 },      { "model_house", 7, 8 },
};
#define NCASES (sizeof cases / sizeof cases[0])

static int load(const pair_case *c, epi_vgg_pair *p)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/%s", EPI_SHARED_DATA, c->set);
    return epi_vgg_load_pair(dir, c->vi, c->vj, p, err, sizeof err);
}

static double residual_of(int method, int init, const epi_vgg_pair *p, double *E_out, double *F)
{
    double J = -1;
    epi_fmat *e = epi_fmat_create();
    epi_fmat_set_param(e, EPI_FMAT_METHOD, method);
    epi_fmat_set_param(e, EPI_FMAT_INIT, init);
    ck_assert_int_eq(epi_fmat_estimate(e, p->x1, p->x2, p->n, F), EPI_OK);
    epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &J);
    if (E_out != NULL)
        ck_assert_int_eq(epi_fmat_get_info(e, EPI_FMAT_INFO_REPROJECTION_ERROR, E_out), EPI_OK);
    epi_fmat_free(e);
    return J;
}

START_TEST(same_minimum)
{
    const pair_case *c = &cases[_i];
    epi_vgg_pair p;
    double F[9], J_ls, J_mlo, J_lm, J_efns, J_gs, E_gs;
    ck_assert_int_eq(load(c, &p), 0);
    ck_assert_int_ge(p.n, 8);
    J_ls = residual_of(EPI_FMAT_METHOD_LS, EPI_FMAT_INIT_TAUBIN, &p, NULL, F);
    J_mlo = residual_of(EPI_FMAT_METHOD_ML_OPTIMAL, EPI_FMAT_INIT_TAUBIN, &p, NULL, F);
    J_lm = residual_of(EPI_FMAT_METHOD_LM7, EPI_FMAT_INIT_ML_OPTIMAL, &p, NULL, F);
    J_efns = residual_of(EPI_FMAT_METHOD_EFNS, EPI_FMAT_INIT_TAUBIN, &p, NULL, F);
    J_gs = residual_of(EPI_FMAT_METHOD_GOLD_STANDARD, EPI_FMAT_INIT_TAUBIN, &p, &E_gs, F);
    printf("%s (%d,%d) n=%zu: J LS %.6f  ML_OPT %.6f  LM7 %.6f  EFNS %.6f  GS %.6f  E_GS %.6f\n", c->set, c->vi,
           c->vj, p.n, J_ls, J_mlo, J_lm, J_efns, J_gs, E_gs);
    /* the optimal correction is a first-order step: on Merton it lands on the
     * constrained minimum to 5 digits as in 000 Table 1; on Model House the
     * unconstrained solution is farther from det F = 0 and it stays within 1e-3 */
    ck_assert_msg(fabs(J_mlo - J_efns) <= (c->set[1] == 'e' ? 1e-5 : 1e-3) * J_efns, "ML_OPTIMAL %.8g vs EFNS %.8g",
                  J_mlo, J_efns);
    ck_assert_msg(fabs(J_lm - J_efns) <= 1e-5 * J_efns, "LM7 %.8g vs EFNS %.8g", J_lm, J_efns);
    ck_assert_msg(fabs(J_gs - J_efns) <= 1e-5 * J_efns, "GS %.8g vs EFNS %.8g", J_gs, J_efns);
    ck_assert_msg(fabs(E_gs - J_efns) <= 1e-5 * J_efns, "E_GS %.8g vs Sampson %.8g", E_gs, J_efns);
    ck_assert_msg(J_ls > J_efns, "LS %.8g not above the optimum %.8g", J_ls, J_efns);
    {
        /* the Gold Standard error is below the Sampson reprojection error: the
         * exact triangulation error of the Sampson (EFNS) solution (000 section 8) */
        double Fe[9], E_tri = 0;
        residual_of(EPI_FMAT_METHOD_EFNS, EPI_FMAT_INIT_TAUBIN, &p, NULL, Fe);
        ck_assert_int_ge(epi_triangulate_optimal(Fe, p.x1, p.x2, p.n, NULL, NULL, NULL, &E_tri), 0);
        ck_assert_msg(E_gs <= E_tri * (1 + 1e-12), "E_GS %.10g > Sampson reprojection error %.10g", E_gs, E_tri);
        ck_assert(E_tri - E_gs <= 1e-5 * E_gs);
    }
    epi_vgg_free(&p);
}
END_TEST

START_TEST(ground_truth_epipolar_geometry)
{
    /* F from the ground-truth cameras, F = [e2]x P2 P1^+, and the Sampson
     * error of the data under it: our J must not exceed it (we minimise J) */
    const pair_case *c = &cases[_i];
    epi_vgg_pair p;
    double F[9], J, err[2048], Jgt = 0;
    size_t i;
    ck_assert_int_eq(load(c, &p), 0);
    if (!p.has_P || p.n > 2048) {
        epi_vgg_free(&p);
        return;
    }
    J = residual_of(EPI_FMAT_METHOD_EFNS, EPI_FMAT_INIT_TAUBIN, &p, NULL, F);
    {
        /* camera centre C1 = null vector of P1 (4-vector), by cofactors */
        const double *P = p.P1;
        double C[4], e2[3], Ppinv_dummy = 0;
        double Fg[9], A[9], M[12];
        int a, b, k;
        (void)Ppinv_dummy;
        for (k = 0; k < 4; k++) { /* C_k = (-1)^k det of P without column k */
            int cols[3], m = 0, q;
            for (q = 0; q < 4; q++)
                if (q != k)
                    cols[m++] = q;
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++)
                    A[3 * a + b] = P[4 * a + cols[b]];
            C[k] = ((k % 2) ? -1.0 : 1.0) *
                   (A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]));
        }
        for (a = 0; a < 3; a++) {
            e2[a] = 0;
            for (k = 0; k < 4; k++)
                e2[a] += p.P2[4 * a + k] * C[k];
        }
        /* F = [e2]x P2 P1^+ with P1^+ = P1^T (P1 P1^T)^-1 */
        {
            double PPt[9], inv[9], det, Pp[12], B[9];
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++) {
                    PPt[3 * a + b] = 0;
                    for (k = 0; k < 4; k++)
                        PPt[3 * a + b] += P[4 * a + k] * P[4 * b + k];
                }
            det = PPt[0] * (PPt[4] * PPt[8] - PPt[5] * PPt[7]) - PPt[1] * (PPt[3] * PPt[8] - PPt[5] * PPt[6]) +
                  PPt[2] * (PPt[3] * PPt[7] - PPt[4] * PPt[6]);
            inv[0] = (PPt[4] * PPt[8] - PPt[5] * PPt[7]) / det;
            inv[1] = (PPt[2] * PPt[7] - PPt[1] * PPt[8]) / det;
            inv[2] = (PPt[1] * PPt[5] - PPt[2] * PPt[4]) / det;
            inv[3] = (PPt[5] * PPt[6] - PPt[3] * PPt[8]) / det;
            inv[4] = (PPt[0] * PPt[8] - PPt[2] * PPt[6]) / det;
            inv[5] = (PPt[2] * PPt[3] - PPt[0] * PPt[5]) / det;
            inv[6] = (PPt[3] * PPt[7] - PPt[4] * PPt[6]) / det;
            inv[7] = (PPt[1] * PPt[6] - PPt[0] * PPt[7]) / det;
            inv[8] = (PPt[0] * PPt[4] - PPt[1] * PPt[3]) / det;
            for (k = 0; k < 4; k++) /* Pp = P1^T inv, 4x3 */
                for (b = 0; b < 3; b++) {
                    Pp[3 * k + b] = 0;
                    for (a = 0; a < 3; a++)
                        Pp[3 * k + b] += P[4 * a + k] * inv[3 * a + b];
                }
            for (a = 0; a < 3; a++) /* B = P2 Pp, 3x3 */
                for (b = 0; b < 3; b++) {
                    B[3 * a + b] = 0;
                    for (k = 0; k < 4; k++)
                        B[3 * a + b] += p.P2[4 * a + k] * Pp[3 * k + b];
                }
            M[0] = 0; M[1] = -e2[2]; M[2] = e2[1];
            M[3] = e2[2]; M[4] = 0; M[5] = -e2[0];
            M[6] = -e2[1]; M[7] = e2[0]; M[8] = 0;
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++) {
                    Fg[3 * a + b] = 0;
                    for (k = 0; k < 3; k++)
                        Fg[3 * a + b] += M[3 * a + k] * B[3 * k + b];
                }
        }
        ck_assert_int_eq(epi_sampson_errors(Fg, p.x1, p.x2, p.n, err), EPI_OK);
        for (i = 0; i < p.n; i++)
            Jgt += err[i];
    }
    printf("%s (%d,%d): J(EFNS) %.4f <= J(ground truth F) %.4f\n", c->set, c->vi, c->vj, J, Jgt);
    ck_assert(J <= Jgt * (1 + 1e-9));
    ck_assert(Jgt < 3.0 * J); /* and the truth is not far from the optimum */
    epi_vgg_free(&p);
}
END_TEST

int main(void)
{
    static const char *const need[] = { "merton_college_1/2D/nview-corners" };
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    if (!epi_t_have_data(EPI_SHARED_DATA, need, 1))
        return 77;
    s = suite_create("fmat_vgg");
    tc = tcase_create("real");
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, same_minimum, 0, (int)NCASES);
    tcase_add_loop_test(tc, ground_truth_epipolar_geometry, 0, (int)NCASES);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
