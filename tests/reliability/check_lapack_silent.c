/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * LAPACK's error handlers print to stdout/stderr (xerbla_ of LAPACK,
 * LAPACKE_xerbla of LAPACKE; xerbla_ may even stop the program). The
 * library must never reach them: src/linalg validates every argument and
 * calls only the LAPACKE_*_work routines with workspace on the stack.
 *
 * This executable exports its own xerbla_ and LAPACKE_xerbla (they
 * interpose the libraries' ones, which is checked first by provoking each
 * on purpose), then drives every public entry point through good, bad and
 * extreme inputs and requires that neither handler was called.
 */
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>

#include "rel_util.h"

static int xerbla_calls, lapacke_xerbla_calls;
static char last_name[32];

/* gfortran's calling convention: hidden length of the string */
void xerbla_(const char *srname, const int *info, size_t len);
void xerbla_(const char *srname, const int *info, size_t len)
{
    size_t k;
    (void)info;
    for (k = 0; k < len && k + 1 < sizeof last_name; k++)
        last_name[k] = srname[k];
    last_name[k] = '\0';
    xerbla_calls++;
}

void LAPACKE_xerbla(const char *name, lapack_int info); /* lapacke_utils.h, not installed */
void LAPACKE_xerbla(const char *name, lapack_int info)
{
    (void)info;
    snprintf(last_name, sizeof last_name, "%s", name);
    lapacke_xerbla_calls++;
}

START_TEST(interposition_works)
{
    /* without this the main test could not fail */
    double a[4] = { 1, 0, 0, 1 }, w[2], work[16];
    xerbla_calls = lapacke_xerbla_calls = 0;
    LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'U', -1, a, 2, w, work, 16); /* n < 0: LAPACK's xerbla_ */
    ck_assert_msg(xerbla_calls == 1, "xerbla_ not interposed (%d calls)", xerbla_calls);
    LAPACKE_dsyev(12345, 'V', 'U', 2, a, 2, w); /* bad layout: LAPACKE_xerbla */
    ck_assert_msg(lapacke_xerbla_calls == 1, "LAPACKE_xerbla not interposed (%d calls)", lapacke_xerbla_calls);
}
END_TEST

static void workload_fmat(const double *a, const double *b, size_t n)
{
    double F[9], cov[81], err[1024];
    int m, init;
    for (m = 0; m <= 8; m++)
        for (init = 0; init <= 2; init++) {
            epi_fmat *e = epi_fmat_create();
            epi_fmat_set_param(e, EPI_FMAT_METHOD, m);
            epi_fmat_set_param(e, EPI_FMAT_INIT, init);
            epi_fmat_set_param(e, EPI_FMAT_ML_SOLVER, init);
            if (epi_fmat_estimate(e, a, b, n, F) >= 0) {
                epi_fmat_covariance(e, cov);
                epi_kcr_bound(a, b, n, F, 1.0, cov);
                epi_sampson_errors(F, a, b, n, err);
            }
            epi_fmat_free(e);
        }
}

static void workload_recon(const double *a, const double *b, size_t n, const epi_synth_scene *s)
{
    int fm;
    for (fm = 0; fm <= 4; fm++) {
        epi_recon *r = epi_recon_create();
        epi_recon_set_principal_points(r, s->pp1, s->pp2);
        epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, fm);
        epi_recon_set_param(r, EPI_RECON_F1, s->f1);
        epi_recon_set_param(r, EPI_RECON_F2, s->f2);
        epi_recon_set_param(r, EPI_RECON_FMAT_METHOD, EPI_FMAT_METHOD_EFNS);
        epi_recon_run(r, a, b, n);
        epi_recon_free(r);
    }
}

START_TEST(never_reached)
{
    static epi_synth_scene sc;
    static double a[1024], b[1024];
    double f[2], f1, R[9], t[3], X[1536], Fs[27];
    int kind, count;
    size_t i;
    epi_synth_rng r;
    xerbla_calls = lapacke_xerbla_calls = 0;
    for (kind = 0; kind < 3; kind++) {
        epi_synth_make(&sc, kind, 1200.0);
        epi_synth_seed(&r, (uint64_t)kind);
        epi_synth_noisy(&sc, &r, 1.0, a, b);
        workload_fmat(sc.x1, sc.x2, sc.n);   /* exact */
        workload_fmat(a, b, sc.n);           /* noisy */
        workload_recon(a, b, sc.n, &sc);
        epi_focal_free(sc.F, sc.pp1, sc.pp2, NULL, f, NULL);
        epi_focal_equalised(sc.F, sc.pp1, sc.pp2, NULL, &f1, NULL);
        epi_focal_fixed(sc.F, sc.pp1, sc.pp2, NULL, &f1, NULL);
        f[0] = sc.f1;
        f[1] = sc.f2;
        epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, a, b, sc.n, R, t);
        epi_triangulate_optimal(sc.F, a, b, sc.n, NULL, NULL, NULL, NULL);
        epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, a, b, sc.n, X, NULL);
        epi_seven_point(a, b, Fs, &count);
    }
    /* degenerate and extreme inputs */
    for (i = 0; i < 2 * sc.n; i++) {
        a[i] = 5.0;
        b[i] = (double)(i % 7);
    }
    workload_fmat(a, b, sc.n);                  /* identical points in image 1 */
    for (i = 0; i < 2 * sc.n; i++) {
        a[i] = 1e150 * (double)(i % 5) + 1e140 * (double)i;
        b[i] = 1e-150 * (double)(i % 3);
    }
    workload_fmat(a, b, sc.n);                  /* huge and tiny */
    a[3] = NAN;
    workload_fmat(a, b, sc.n);                  /* non-finite */
    workload_recon(a, b, sc.n, &sc);
    for (i = 0; i < 9; i++)
        Fs[i] = (i == 4) ? 1e300 : 1e-300;
    epi_focal_free(Fs, sc.pp1, sc.pp2, NULL, f, NULL);
    epi_motion_from_fmat(Fs, f, sc.pp1, sc.pp2, sc.x1, sc.x2, sc.n, R, t);
    ck_assert_msg(xerbla_calls == 0 && lapacke_xerbla_calls == 0, "LAPACK error handler reached %d + %d times (%s)",
                  xerbla_calls, lapacke_xerbla_calls, last_name);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("lapack_silent");
    TCase *tc = tcase_create("lapack_silent");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, interposition_works);
    tcase_add_test(tc, never_reached);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    /* no fork: the counters live in this process */
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
