/* SPDX-License-Identifier: BSD-3-Clause */
/* Estimate F and reconstruct two views from `x1 y1 x2 y2` lines on standard
 * input (e.g. the epipolar-demo.txt that `epipolar demo` writes):
 *
 *     cc estimate.c $(pkg-config --cflags --libs libepipolar) -o estimate
 *     ./estimate < epipolar-demo.txt
 *
 * Registered as the ctest example_c_estimate. */
#include <epipolar.h>
#include <stdio.h>

int main(void)
{
    static double x1[2 * 4096], x2[2 * 4096];
    double F[9], sigma, f1, f2, R[9], t[3];
    char line[256];
    size_t n = 0;
    epi_status st;
    epi_fmat *est;
    epi_recon *rec;

    while (n < 4096 && fgets(line, sizeof line, stdin)) /* skips lines that are not 4 numbers */
        if (sscanf(line, "%lf %lf %lf %lf", &x1[2 * n], &x1[2 * n + 1], &x2[2 * n], &x2[2 * n + 1]) == 4)
            n++;

    est = epi_fmat_create(); /* NULL only when out of memory */
    if (est == NULL)
        return 1;
    epi_fmat_set_param(est, EPI_FMAT_METHOD, EPI_FMAT_METHOD_EFNS);
    st = epi_fmat_estimate(est, x1, x2, n, F); /* x2^T F x1 = 0, unit norm */
    if (st < 0) {
        fprintf(stderr, "F: %s\n", epi_fmat_last_message(est));
        epi_fmat_free(est);
        return 1;
    }
    epi_fmat_get_info(est, EPI_FMAT_INFO_SIGMA, &sigma);
    printf("F = [%g %g %g; %g %g %g; %g %g %g], noise %.3f px\n", F[0], F[1], F[2], F[3], F[4], F[5], F[6], F[7],
           F[8], sigma);
    epi_fmat_free(est);

    rec = epi_recon_create();
    if (rec == NULL)
        return 1;
    epi_recon_set_image_size(rec, 600, 600); /* principal point at the centre */
    st = epi_recon_run(rec, x1, x2, n);
    if (st < 0) {
        fprintf(stderr, "reconstruction: %s\n", epi_recon_last_message(rec));
        epi_recon_free(rec);
        return 1;
    }
    epi_recon_get_info(rec, EPI_RECON_INFO_F1, &f1);
    epi_recon_get_info(rec, EPI_RECON_INFO_F2, &f2);
    epi_recon_pose(rec, R, t); /* X2 = R X1 + t, |t| = 1 */
    printf("f1 = %.1f px, f2 = %.1f px, t = (%.3f, %.3f, %.3f)%s\n", f1, f2, t[0], t[1], t[2],
           st > 0 ? " (with a warning)" : "");
    epi_recon_free(rec);
    return 0;
}
