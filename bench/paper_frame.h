/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The accuracy measure of 000 eq. (70) and the KCR bound of eq. (12) in the
 * PAPER's parametrisation, computed from the public API's results.
 *
 * The library returns F with x2^T F x1 = 0 in pixels, unit norm, row-major
 * ("ours"). The papers plot D and D_KCR for u = (F11, ..., F33) of their F,
 * which is the transpose of ours in coordinates centred at (cx, cy) and
 * divided by f0 (000 eqs. 1-3):
 *     u = N[A f],   A f = vec(T1^-T F^T T2^-1),
 *     T = [1/f0 0 -cx/f0; 0 1/f0 -cy/f0; 0 0 1]  (the same T for both images).
 * The first-order Jacobian of f -> u at a unit f is J = (I - u u^T) A / |A f|,
 * so a covariance C of f becomes J C J^T.
 *
 * Header-only (static inline) so that bench/accuracy.c and the fast ctest
 * tests/check_accuracy.c share one copy. Public conventions only.
 */
#ifndef EPI_BENCH_PAPER_FRAME_H
#define EPI_BENCH_PAPER_FRAME_H

#include <math.h>
#include <string.h>

typedef struct epi_bench_frame {
    double cx, cy, f0; /* image origin and scale of the paper's coordinates, px */
} epi_bench_frame;

/* The papers' set-up: 600 x 600 images, origin at the frame centre, f0 = 600. */
static inline epi_bench_frame epi_bench_paper_frame(void)
{
    epi_bench_frame fr;
    fr.cx = 300.0;
    fr.cy = 300.0;
    fr.f0 = 600.0;
    return fr;
}

/* w = A f (no normalisation): u_ij = sum_kl Ti_ki F_lk Ti_lj with
 * Ti = T^-1 = [f0 0 cx; 0 f0 cy; 0 0 1]. */
static inline void epi_bench_paper_raw(const epi_bench_frame *fr, const double F[9], double w[9])
{
    const double Ti[9] = { fr->f0, 0.0, fr->cx, 0.0, fr->f0, fr->cy, 0.0, 0.0, 1.0 };
    int i, j, k, l;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++)
                    s += Ti[3 * k + i] * F[3 * l + k] * Ti[3 * l + j];
            w[3 * i + j] = s;
        }
}

static inline double epi_bench_norm9(const double v[9])
{
    double s = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

/* u = N[A F] (sign as it comes; align with epi_bench_tangent_err2). */
static inline void epi_bench_paper_u(const epi_bench_frame *fr, const double F[9], double u_out[9])
{
    double w[9], nrm;
    int i;
    epi_bench_paper_raw(fr, F, w);
    nrm = epi_bench_norm9(w);
    for (i = 0; i < 9; i++)
        u_out[i] = w[i] / nrm;
}

/* Covariance of the unit-norm F (ours, 81 doubles) -> covariance of u:
 * J C J^T with J = (I - u u^T) A / |A F| (F of unit norm). */
static inline void epi_bench_paper_cov(const epi_bench_frame *fr, const double F[9], const double C[81],
                                       double Cu_out[81])
{
    double A[81], J[81], JC[81], u[9], e[9], col[9], nrm;
    int i, j, k;
    for (k = 0; k < 9; k++) { /* A is linear: its columns are the images of the unit vectors */
        memset(e, 0, sizeof e);
        e[k] = 1.0;
        epi_bench_paper_raw(fr, e, col);
        for (i = 0; i < 9; i++)
            A[9 * i + k] = col[i];
    }
    epi_bench_paper_raw(fr, F, u);
    nrm = epi_bench_norm9(u);
    for (i = 0; i < 9; i++)
        u[i] /= nrm;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += ((i == k ? 1.0 : 0.0) - u[i] * u[k]) * A[9 * k + j];
            J[9 * i + j] = s / nrm;
        }
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += J[9 * i + k] * C[9 * k + j];
            JC[9 * i + j] = s;
        }
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += JC[9 * i + k] * J[9 * j + k];
            Cu_out[9 * i + j] = s;
        }
}

static inline double epi_bench_trace9(const double C[81])
{
    double s = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        s += C[10 * i];
    return s;
}

/* ||P_U u_hat||^2 with P_U = I - u u^T - u+ u+^T at the TRUE u (000 eq. 11),
 * u+ = N[cofactor of u] (eq. 9). Works for any row-major unit 9-vector
 * parametrisation (ours or the paper's): the cofactor matrix is the gradient
 * of det in both. u_hat is first flipped to the hemisphere of u. */
static inline double epi_bench_tangent_err2(const double u[9], const double u_hat[9])
{
    double c[9], v[9], pu = 0.0, pc = 0.0, nc, s = 0.0, sign = 0.0;
    int i;
    c[0] = u[4] * u[8] - u[7] * u[5];
    c[1] = u[5] * u[6] - u[8] * u[3];
    c[2] = u[3] * u[7] - u[6] * u[4];
    c[3] = u[7] * u[2] - u[1] * u[8];
    c[4] = u[8] * u[0] - u[2] * u[6];
    c[5] = u[6] * u[1] - u[0] * u[7];
    c[6] = u[1] * u[5] - u[4] * u[2];
    c[7] = u[2] * u[3] - u[5] * u[0];
    c[8] = u[0] * u[4] - u[3] * u[1];
    nc = epi_bench_norm9(c);
    for (i = 0; i < 9; i++) {
        c[i] /= nc;
        sign += u[i] * u_hat[i];
    }
    sign = sign < 0.0 ? -1.0 : 1.0;
    for (i = 0; i < 9; i++) {
        v[i] = sign * u_hat[i];
        pu += u[i] * v[i];
        pc += c[i] * v[i];
    }
    for (i = 0; i < 9; i++) {
        double r = v[i] - pu * u[i] - pc * c[i];
        s += r * r;
    }
    return s;
}

#endif /* EPI_BENCH_PAPER_FRAME_H */
