/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Public triangulation building blocks: optimal correction for a given F
 * (pixel wrapper of the kernel in src/kernels/optimal_correction.c, 001 eqs.
 * 4.43-4.52) and 3-D points by least squares on eq. (4.58).
 */
#include <stdint.h>

#include "recon.h"

/* Triangulation iterates per point; 100 steps is far beyond the two or
 * three it needs when it converges at all. */
#define EPI__TRI_MAX_ITER 100

epi_status epi_triangulate_optimal(const double F[9], const double *x1, const double *x2, size_t n,
                                   double *x1_out, double *x2_out, double *err_out, double *E_out)
{
    epi__data d;
    double u[9], E = 0.0, sx[4] = { 0 }, ss = 0.0;
    size_t i, b2, b1;
    int all_conv = 1, pass;
    if (F == NULL || x1 == NULL || x2 == NULL || n < 1)
        return EPI_E_INVALID_ARG;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(F, 9) || !epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n))
        return EPI_E_NONFINITE;
    if (epi__norm9(F) == 0.0)
        return EPI_E_INVALID_ARG;
    b2 = 2 * n * sizeof(double);
    b1 = n * sizeof(double);
    {
        /* every output against every input and against the other outputs */
        const void *out[4] = { x1_out, x2_out, err_out, E_out };
        size_t osz[4] = { b2, b2, b1, sizeof(double) };
        int a, c;
        for (a = 0; a < 4; a++) {
            if (out[a] == NULL)
                continue;
            if (epi__overlaps(out[a], osz[a], F, 9 * sizeof(double)) || epi__overlaps(out[a], osz[a], x1, b2) ||
                epi__overlaps(out[a], osz[a], x2, b2))
                return EPI_E_ALIASING;
            for (c = a + 1; c < 4; c++)
                if (out[c] != NULL && epi__overlaps(out[a], osz[a], out[c], osz[c]))
                    return EPI_E_ALIASING;
        }
    }
    /* frame: centroids, f0 = RMS distance from them (1 for a single point);
     * the correction does not depend on it, only its conditioning does */
    for (i = 0; i < n; i++) {
        sx[0] += x1[2 * i]; sx[1] += x1[2 * i + 1];
        sx[2] += x2[2 * i]; sx[3] += x2[2 * i + 1];
    }
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    d.fr.c1x = sx[0] / (double)n; d.fr.c1y = sx[1] / (double)n;
    d.fr.c2x = sx[2] / (double)n; d.fr.c2y = sx[3] / (double)n;
    for (i = 0; i < n; i++) {
        double a = x1[2 * i] - d.fr.c1x, b = x1[2 * i + 1] - d.fr.c1y;
        double c = x2[2 * i] - d.fr.c2x, e = x2[2 * i + 1] - d.fr.c2y;
        ss += a * a + b * b + c * c + e * e;
    }
    d.fr.f0 = sqrt(ss / (2.0 * (double)n));
    if (!(d.fr.f0 > 1e-6) || !isfinite(d.fr.f0))
        d.fr.f0 = 1.0;
    if (!isfinite(d.fr.c1x + d.fr.c1y + d.fr.c2x + d.fr.c2y))
        return EPI_E_NUMERICAL;
    epi__frame_F_to_u(&d.fr, F, u);
    if (!epi__all_finite(u, 9))
        return EPI_E_NUMERICAL;
    /* pass 0 checks that every correction is finite, pass 1 writes: the
     * outputs stay untouched on failure without an n-sized buffer */
    for (pass = 0; pass < 2; pass++) {
        E = 0.0;
        for (i = 0; i < n; i++) {
            double t[4], Ei;
            int conv = 1;
            Ei = epi__triangulate_one(&d, u, i, EPI__TRI_MAX_ITER, t, &conv);
            if (pass == 0) {
                if (!isfinite(Ei) || !epi__all_finite(t, 4))
                    return EPI_E_NUMERICAL;
                all_conv &= conv;
            } else {
                if (x1_out != NULL) {
                    x1_out[2 * i] = x1[2 * i] - t[0];
                    x1_out[2 * i + 1] = x1[2 * i + 1] - t[1];
                }
                if (x2_out != NULL) {
                    x2_out[2 * i] = x2[2 * i] - t[2];
                    x2_out[2 * i + 1] = x2[2 * i + 1] - t[3];
                }
                if (err_out != NULL)
                    err_out[i] = Ei;
            }
            E += Ei; /* eq. (4.52) */
        }
        if (pass == 0 && !isfinite(E))
            return EPI_E_NUMERICAL;
    }
    if (E_out != NULL)
        *E_out = E;
    return all_conv ? EPI_OK : EPI_W_NOT_CONVERGED;
}

epi_status epi_triangulate_points(const double R[9], const double t[3], const double f[2], const double pp1[2],
                                  const double pp2[2], const double *x1, const double *x2, size_t n, double *X_out,
                                  unsigned char *in_front_out)
{
    double K1[9], K2[9];
    size_t nfront, b2, i;
    if (R == NULL || t == NULL || f == NULL || pp1 == NULL || pp2 == NULL || x1 == NULL || x2 == NULL ||
        X_out == NULL || n < 1)
        return EPI_E_INVALID_ARG;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(R, 9) || !epi__all_finite(t, 3) || !epi__all_finite(f, 2) || !epi__all_finite(pp1, 2) ||
        !epi__all_finite(pp2, 2) || !epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n))
        return EPI_E_NONFINITE;
    if (!(f[0] > 0.0 && f[1] > 0.0) || !epi__is_rotation(R, 1e-6))
        return EPI_E_INVALID_ARG;
    b2 = 2 * n * sizeof(double);
    {
        const void *in[7] = { R, t, f, pp1, pp2, x1, x2 };
        size_t isz[7] = { 9 * sizeof(double), 3 * sizeof(double), 2 * sizeof(double), 2 * sizeof(double),
                          2 * sizeof(double), b2, b2 };
        int a;
        for (a = 0; a < 7; a++)
            if (epi__overlaps(X_out, 3 * n * sizeof(double), in[a], isz[a]) ||
                (in_front_out != NULL && epi__overlaps(in_front_out, n, in[a], isz[a])))
                return EPI_E_ALIASING;
        if (in_front_out != NULL && epi__overlaps(in_front_out, n, X_out, 3 * n * sizeof(double)))
            return EPI_E_ALIASING;
    }
    epi__camera_ideal(f[0], pp1, K1);
    epi__camera_ideal(f[1], pp2, K2);
    /* check pass: every solution finite (without writing), then write */
    for (i = 0; i < n; i++) {
        double X[3];
        epi__points_ls(R, t, K1, K2, x1 + 2 * i, x2 + 2 * i, 1, X, NULL, NULL);
        if (!epi__all_finite(X, 3))
            return EPI_E_NUMERICAL;
    }
    nfront = epi__points_ls(R, t, K1, K2, x1, x2, n, X_out, in_front_out, NULL);
    return nfront == n ? EPI_OK : EPI_W_POINTS_BEHIND;
}
