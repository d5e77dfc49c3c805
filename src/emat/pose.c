/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Cameras and poses of the essential-matrix module: inverse camera
 * matrices, F = K2^-T E K1^-1, E = [t]x R, and the decomposition of E
 * into the four poses (Hartley & Zisserman, Result 9.19) with the
 * cheirality test (a point is kept when its two depths are positive).
 */
#include <math.h>
#include <string.h>

#include "emat.h"

int epi__emat_kinv(const double K[9], double Kinv[9])
{
    const double d = K[0] * K[4] - K[1] * K[3];
    double a[4];
    if (!(fabs(d) > 0.0) || !isfinite(d))
        return -1;
    a[0] = K[4] / d; a[1] = -K[1] / d; a[2] = -K[3] / d; a[3] = K[0] / d;
    Kinv[0] = a[0]; Kinv[1] = a[1]; Kinv[2] = -(a[0] * K[2] + a[1] * K[5]);
    Kinv[3] = a[2]; Kinv[4] = a[3]; Kinv[5] = -(a[2] * K[2] + a[3] * K[5]);
    Kinv[6] = 0.0;  Kinv[7] = 0.0;  Kinv[8] = 1.0;
    return isfinite(Kinv[2]) && isfinite(Kinv[5]) ? 0 : -1;
}

void epi__emat_f_from_e(const double E[9], const double Ki1[9], const double Ki2[9], double F[9])
{
    double T[9], Kt[9];
    epi__mat3_mul(E, Ki1, T);
    epi__mat3_transpose(Ki2, Kt);
    epi__mat3_mul(Kt, T, F);
}

void epi__emat_e_from_pose(const double R[9], const double t[3], double E[9])
{
    const double S[9] = { 0.0, -t[2], t[1], t[2], 0.0, -t[0], -t[1], t[0], 0.0 };
    epi__mat3_mul(S, R, E);
}

int epi__emat_in_front(const double R[9], const double t[3], const double *y1, const double *y2)
{
    const double b[3] = { y2[0], y2[1], 1.0 };
    double a[3], aa, bb, ab, at, bt, det;
    a[0] = R[0] * y1[0] + R[1] * y1[1] + R[2];
    a[1] = R[3] * y1[0] + R[4] * y1[1] + R[5];
    a[2] = R[6] * y1[0] + R[7] * y1[1] + R[8];
    /* lambda2 b = lambda1 a + t in the least-squares sense */
    aa = epi__dot3(a, a); bb = epi__dot3(b, b); ab = epi__dot3(a, b);
    at = epi__dot3(a, t); bt = epi__dot3(b, t);
    det = aa * bb - ab * ab;
    if (!(det > 1e-14 * aa * bb))
        return 0; /* parallel rays: no depth */
    return (-at * bb + ab * bt) / det > 0.0 && (aa * bt - ab * at) / det > 0.0;
}

int epi__emat_pose_select(const double E[9], const double *y1, const double *y2, size_t n,
                          const unsigned char *mask, double R_out[9], double t_out[3], size_t *front_out)
{
    static const double W[9] = { 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0 };
    double U[9], s[3], V[9], Vt[9], T[9], R[2][9], t[3];
    size_t best = 0, i;
    int k, kbest = 0, first = 1;
    if (epi__la_svd3(E, U, s, V) != EPI_OK || !(s[1] > 0.0))
        return -1;
    if (epi__det3(U) < 0.0)
        for (k = 0; k < 9; k++)
            U[k] = -U[k];
    if (epi__det3(V) < 0.0)
        for (k = 0; k < 9; k++)
            V[k] = -V[k];
    epi__mat3_transpose(V, Vt);
    epi__mat3_mul(U, W, T);
    epi__mat3_mul(T, Vt, R[0]);
    {
        double Wt[9];
        epi__mat3_transpose(W, Wt);
        epi__mat3_mul(U, Wt, T);
        epi__mat3_mul(T, Vt, R[1]);
    }
    t[0] = U[2]; t[1] = U[5]; t[2] = U[8];
    for (k = 0; k < 4; k++) {
        const double sg = (k & 1) ? -1.0 : 1.0, tk[3] = { sg * t[0], sg * t[1], sg * t[2] };
        size_t c = 0;
        for (i = 0; i < n; i++)
            if (mask == NULL || mask[i])
                c += (size_t)epi__emat_in_front(R[k >> 1], tk, y1 + 2 * i, y2 + 2 * i);
        if (first || c > best) {
            best = c;
            kbest = k;
            first = 0;
        }
    }
    memcpy(R_out, R[kbest >> 1], 9 * sizeof(double));
    for (k = 0; k < 3; k++)
        t_out[k] = ((kbest & 1) ? -1.0 : 1.0) * t[k];
    *front_out = best;
    return 0;
}
