/* SPDX-License-Identifier: BSD-3-Clause */
/* Comparing unit 9-vectors u, which stand for F up to sign: the iterations
 * of every method measure their update and keep their iterate's sign with
 * these. */
#include "kernels.h"

double epi__u_distance(const double a[9], const double b[9])
{
    double dp = 0.0, dm = 0.0;
    int i;
    for (i = 0; i < 9; i++) {
        dp += (a[i] - b[i]) * (a[i] - b[i]);
        dm += (a[i] + b[i]) * (a[i] + b[i]);
    }
    return sqrt(dp < dm ? dp : dm);
}

int epi__u_accept(double u[9], double un[9], double tol)
{
    int converged;
    epi__u_align(un, u);
    converged = epi__u_distance(un, u) < tol;
    memcpy(u, un, 9 * sizeof(double));
    return converged;
}

void epi__u_align(double u[9], const double ref[9])
{
    int i;
    if (epi__dot9(u, ref) < 0.0)
        for (i = 0; i < 9; i++)
            u[i] = -u[i];
}
