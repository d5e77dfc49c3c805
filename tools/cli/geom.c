/* SPDX-License-Identifier: BSD-3-Clause */
/* Small 3x3 helpers: axis-angle, angles between rotations and vectors, the
 * error of F against the truth, and the clock. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"

static const double epi_cli_pi = 3.14159265358979323846;

void epi_cli_axis_angle(const double R[9], double axis_out[3], double *deg_out)
{
    /* angle from the trace, axis from the antisymmetric part; near pi the
     * antisymmetric part vanishes and the axis comes from R + I instead */
    double c = 0.5 * (R[0] + R[4] + R[8] - 1.0), a[3], s, th;
    if (c > 1.0)
        c = 1.0;
    if (c < -1.0)
        c = -1.0;
    th = acos(c);
    a[0] = R[7] - R[5];
    a[1] = R[2] - R[6];
    a[2] = R[3] - R[1];
    s = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (s < 1e-9 && th > 3.0) {
        int k, best = 0;
        double d[3] = { R[0], R[4], R[8] };
        for (k = 1; k < 3; k++)
            if (d[k] > d[best])
                best = k;
        /* at pi, R = 2 n n^T - I: column "best" of R + I is 2 n_best n */
        for (k = 0; k < 3; k++)
            a[k] = 0.5 * (R[3 * best + k] + R[3 * k + best]) + (k == best ? 1.0 : 0.0);
        s = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    }
    if (s < 1e-300) {
        axis_out[0] = 0.0;
        axis_out[1] = 0.0;
        axis_out[2] = 1.0;
        *deg_out = 0.0;
        return;
    }
    axis_out[0] = a[0] / s;
    axis_out[1] = a[1] / s;
    axis_out[2] = a[2] / s;
    *deg_out = th * 180.0 / epi_cli_pi;
}

void epi_cli_rotation(const double axis[3], double rad, double R[9])
{
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]), k[3], c, s, v;
    if (n == 0.0) {
        memset(R, 0, 9 * sizeof(double));
        R[0] = R[4] = R[8] = 1.0;
        return;
    }
    k[0] = axis[0] / n;
    k[1] = axis[1] / n;
    k[2] = axis[2] / n;
    c = cos(rad);
    s = sin(rad);
    v = 1.0 - c;
    /* Rodrigues' formula */
    R[0] = c + k[0] * k[0] * v;
    R[1] = k[0] * k[1] * v - k[2] * s;
    R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s;
    R[4] = c + k[1] * k[1] * v;
    R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s;
    R[7] = k[2] * k[1] * v + k[0] * s;
    R[8] = c + k[2] * k[2] * v;
}

double epi_cli_rotation_angle_between(const double Ra[9], const double Rb[9])
{
    /* angle of Ra Rb^T from its trace */
    double tr = 0.0, c;
    int i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            tr += Ra[3 * i + k] * Rb[3 * i + k];
    c = 0.5 * (tr - 1.0);
    if (c > 1.0)
        c = 1.0;
    if (c < -1.0)
        c = -1.0;
    return acos(c) * 180.0 / epi_cli_pi;
}

double epi_cli_angle_between(const double a[3], const double b[3])
{
    double cr[3], d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    cr[0] = a[1] * b[2] - a[2] * b[1];
    cr[1] = a[2] * b[0] - a[0] * b[2];
    cr[2] = a[0] * b[1] - a[1] * b[0];
    return atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), d) * 180.0 / epi_cli_pi;
}

double epi_cli_fmat_error(const double F[9], const double Ft[9])
{
    double d[9], c[9], dot = 0.0, nc = 0.0, pf = 0.0, pc = 0.0, e = 0.0, sgn;
    int k;
    for (k = 0; k < 9; k++)
        dot += F[k] * Ft[k];
    sgn = dot < 0 ? -1.0 : 1.0;
    for (k = 0; k < 9; k++)
        d[k] = sgn * F[k] - Ft[k];
    /* cofactor matrix of the truth = gradient of det F, normal to det F = 0 */
    c[0] = Ft[4] * Ft[8] - Ft[5] * Ft[7];
    c[1] = Ft[5] * Ft[6] - Ft[3] * Ft[8];
    c[2] = Ft[3] * Ft[7] - Ft[4] * Ft[6];
    c[3] = Ft[2] * Ft[7] - Ft[1] * Ft[8];
    c[4] = Ft[0] * Ft[8] - Ft[2] * Ft[6];
    c[5] = Ft[1] * Ft[6] - Ft[0] * Ft[7];
    c[6] = Ft[1] * Ft[5] - Ft[2] * Ft[4];
    c[7] = Ft[2] * Ft[3] - Ft[0] * Ft[5];
    c[8] = Ft[0] * Ft[4] - Ft[1] * Ft[3];
    for (k = 0; k < 9; k++) {
        nc += c[k] * c[k];
        pf += d[k] * Ft[k];
    }
    nc = sqrt(nc);
    for (k = 0; k < 9; k++) {
        c[k] /= nc;
        pc += d[k] * c[k];
    }
    /* P_U of eq. (11): the truth and its cofactor are orthogonal for rank 2 */
    for (k = 0; k < 9; k++) {
        double p = d[k] - pf * Ft[k] - pc * c[k];
        e += p * p;
    }
    return sqrt(e);
}

double epi_cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void epi_cli_error(const char *fmt, ...)
{
    va_list ap;
    epi_cli_progress_stop();
    fputs("epipolar: error: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void epi_cli_warn(const char *fmt, ...)
{
    va_list ap;
    epi_cli_progress_stop();
    fputs("epipolar: warning: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int epi_cli_decompose_P(const double P[12], double K[9], double R[9], double t[3])
{
    /* P = K [R | t] with K upper triangular, positive diagonal (RQ by
     * Gram-Schmidt on the rows of M = P[:, :3], last row first). P has an
     * arbitrary sign: choose it so that det M > 0, making R a rotation. */
    double M[9], p4[3], s, r1[3], r2[3], r3[3], k12, k13, k23, n;
    int a;
    for (a = 0; a < 3; a++) {
        M[3 * a] = P[4 * a];
        M[3 * a + 1] = P[4 * a + 1];
        M[3 * a + 2] = P[4 * a + 2];
        p4[a] = P[4 * a + 3];
    }
    s = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) + M[2] * (M[3] * M[7] - M[4] * M[6]);
    if (!(fabs(s) > 0) || !isfinite(s))
        return -1;
    if (s < 0) {
        for (a = 0; a < 9; a++)
            M[a] = -M[a];
        for (a = 0; a < 3; a++)
            p4[a] = -p4[a];
    }
    n = sqrt(M[6] * M[6] + M[7] * M[7] + M[8] * M[8]);
    for (a = 0; a < 3; a++)
        r3[a] = M[6 + a] / n;
    memset(K, 0, 9 * sizeof(double));
    K[8] = n;
    k23 = M[3] * r3[0] + M[4] * r3[1] + M[5] * r3[2];
    for (a = 0; a < 3; a++)
        r2[a] = M[3 + a] - k23 * r3[a];
    n = sqrt(r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]);
    for (a = 0; a < 3; a++)
        r2[a] /= n;
    K[4] = n;
    K[5] = k23;
    k13 = M[0] * r3[0] + M[1] * r3[1] + M[2] * r3[2];
    k12 = M[0] * r2[0] + M[1] * r2[1] + M[2] * r2[2];
    for (a = 0; a < 3; a++)
        r1[a] = M[a] - k12 * r2[a] - k13 * r3[a];
    n = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
    for (a = 0; a < 3; a++)
        r1[a] /= n;
    K[0] = n;
    K[1] = k12;
    K[2] = k13;
    for (a = 0; a < 3; a++) {
        R[a] = r1[a];
        R[3 + a] = r2[a];
        R[6 + a] = r3[a];
    }
    /* t = K^-1 p4 by back substitution */
    t[2] = p4[2] / K[8];
    t[1] = (p4[1] - K[5] * t[2]) / K[4];
    t[0] = (p4[0] - K[1] * t[1] - K[2] * t[2]) / K[0];
    /* normalise K so that K33 = 1 (P's scale is arbitrary; t does not
     * depend on it) */
    s = K[8];
    for (a = 0; a < 9; a++)
        K[a] /= s;
    return 0;
}
