/* SPDX-License-Identifier: BSD-3-Clause */
/* A small program that uses the installed library: estimate F from exact
 * correspondences of a known F and check the epipolar constraint. */
#include <epipolar.h>
#include <math.h>
#include <stdio.h>

int main(void)
{
    /* F of a pure translation along x (x2^T F x1 = 0 means y1 = y2 for rectified views) */
    double x1[2 * 12], x2[2 * 12], F[9];
    int i;
    epi_fmat *est = epi_fmat_create();
    for (i = 0; i < 12; i++) {
        double X = -1.0 + 0.37 * i, Y = -0.8 + 0.29 * ((i * 7) % 12), Z = 4.0 + 0.5 * ((i * 5) % 7);
        x1[2 * i] = 320 + 500 * X / Z;
        x1[2 * i + 1] = 240 + 500 * Y / Z;
        x2[2 * i] = 320 + 500 * (X - 0.5) / Z;
        x2[2 * i + 1] = 240 + 500 * Y / Z;
    }
    if (est == NULL || epi_fmat_estimate(est, x1, x2, 12, F) != EPI_OK) {
        fprintf(stderr, "estimate failed: %s\n", epi_fmat_last_message(est));
        return 1;
    }
    for (i = 0; i < 12; i++) {
        double p1[3] = { x1[2 * i], x1[2 * i + 1], 1 }, p2[3] = { x2[2 * i], x2[2 * i + 1], 1 }, r = 0;
        int a, b;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                r += p2[a] * F[3 * a + b] * p1[b];
        if (fabs(r) > 1e-9) {
            fprintf(stderr, "epipolar residual %g\n", r);
            return 1;
        }
    }
    printf("libepipolar %s: ok\n", epi_version_string());
    epi_fmat_free(est);
    return 0;
}
