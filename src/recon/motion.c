/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Motion parameters from F and the focal lengths (001 section 4.5.1, eqs.
 * 4.40-4.42), 3-D points by least squares on eq. (4.58) and the cheirality
 * vote (4.59) (section 4.5.3), and F from a pose.
 */
#include <stdint.h>

#include "recon.h"

epi_status epi__closest_rotation(const double A[9], double R_out[9])
{
    double U[9], s[3], V[9], Vt[9], D[9] = { 0 }, UD[9], d;
    EPI_TRY(epi__la_svd3(A, U, s, V));
    epi__mat3_transpose(V, Vt);
    d = epi__det3(U) * epi__det3(V); /* det(U V^T) */
    D[0] = D[4] = 1.0;
    D[8] = d < 0.0 ? -1.0 : 1.0;
    epi__mat3_mul(U, D, UD);
    epi__mat3_mul(UD, Vt, R_out); /* eq. (4.42) */
    return EPI_OK;
}

int epi__is_rotation(const double R[9], double tol)
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += R[3 * i + k] * R[3 * j + k];
            if (!(fabs(s - (i == j ? 1.0 : 0.0)) <= tol))
                return 0;
        }
    return fabs(epi__det3(R) - 1.0) <= tol;
}

void epi__camera_ideal(double f, const double pp[2], double K_out[9])
{
    memset(K_out, 0, 9 * sizeof(double));
    K_out[0] = K_out[4] = f;
    K_out[2] = pp[0];
    K_out[5] = pp[1];
    K_out[8] = 1.0;
}

int epi__camera_valid(const double K[9])
{
    double det;
    if (!epi__all_finite(K, 9) || K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0)
        return 0;
    if (!(K[0] > 0.0 && K[4] > 0.0))
        return 0;
    det = K[0] * K[4];
    /* K^-1 = [1/fx, -s/(fx fy), (s cy - cx fy)/(fx fy); 0, 1/fy, -cy/fy; 0 0 1] must be finite */
    return isfinite(1.0 / det) && isfinite(1.0 / K[0]) && isfinite(1.0 / K[4]) && isfinite(K[1] / det) &&
           isfinite((K[1] * K[5] - K[2] * K[4]) / det) && isfinite(K[5] / K[4]);
}

/* Row i of B^T A (A 3x3) for B = [1, b01, 0; 0, b11, 0; 0, 0, b22], the
 * map from the scaled line of sight to the frame's point (recon.h);
 * ideal cameras (b01 = 0, b11 = 1) give exactly the chapter's scaling. */
static void epi__btb(const double A[9], double b01, double b11, double b22, int left, double out[9])
{
    int k;
    for (k = 0; k < 3; k++) {
        if (left) { /* B^T A: rows */
            out[k] = A[k];
            out[3 + k] = b01 != 0.0 ? b01 * A[k] + b11 * A[3 + k] : A[3 + k] * b11;
            out[6 + k] = A[6 + k] * b22;
        } else { /* A B: columns */
            out[3 * k] = A[3 * k];
            out[3 * k + 1] = b01 != 0.0 ? b01 * A[3 * k] + b11 * A[3 * k + 1] : A[3 * k + 1] * b11;
            out[3 * k + 2] = A[3 * k + 2] * b22;
        }
    }
}

/* m = (fx/f0) K^-1 x for a point (dx, dy) px from the principal point:
 * (dx/f0 - (s/fy) dy/f0, (fx/fy) dy/f0, fx/f0); (x, y, f)/f0 for ideal K */
static void epi__camera_ray(const double K[9], double f0, double dx, double dy, double m[3])
{
    double yf = dy / f0;
    m[0] = K[1] != 0.0 ? dx / f0 - (K[1] / K[4]) * yf : dx / f0;
    m[1] = (K[0] / K[4]) * yf;
    m[2] = K[0] / f0;
}

epi_status epi__motion_u(const epi__frame *fr, const double u[9], const double K1[9], const double K2[9],
                         const double *x1, const double *x2, size_t n, double Rp_out[9], double tp_out[3])
{
    const double f0 = fr->f0;
    double E[9], N[9], U[9], s[3], V[9], t[3], M[9], tx[9], vote = 0.0;
    size_t i;
    int r;
    /* step (1): E = diag(1, 1, f0/f) F diag(1, 1, f0/f'), eq. (4.23); for
     * K = [fx s cx; 0 fy cy; 0 0 1] the frame's point is B m with
     * m = (fx/f0) K^-1 x and B = [1, s/fx, 0; 0, fy/fx, 0; 0, 0, f0/fx] */
    epi__btb(u, K1[1] / K1[0], K1[4] / K1[0], f0 / K1[0], 1, N);
    epi__btb(N, K2[1] / K2[0], K2[4] / K2[0], f0 / K2[0], 0, E);
    if (!epi__all_finite(E, 9) || epi__normalize9(E) == 0.0)
        return EPI_E_NUMERICAL;
    /* step (2): t = unit eigenvector of E E^T for the smallest eigenvalue */
    EPI_TRY(epi__la_svd3(E, U, s, V));
    if (!(s[1] > 1e-12 * s[0]))
        return EPI_E_DEGENERATE;
    t[0] = U[2]; t[1] = U[5]; t[2] = U[8];
    /* step (3), eq. (4.40): sum |t, m, E m'| over the lines of sight
     * m = (x, y, f) / f0, m' = (x', y', f') / f0 (m = B^-1 of the point) */
    for (i = 0; i < n; i++) {
        double m[3], mp[3], Emp[3], cr[3];
        epi__camera_ray(K1, f0, x1[2 * i] - fr->c1x, x1[2 * i + 1] - fr->c1y, m);
        epi__camera_ray(K2, f0, x2[2 * i] - fr->c2x, x2[2 * i + 1] - fr->c2y, mp);
        epi__matvec(3, E, mp, Emp);
        epi__cross3(m, Emp, cr);
        vote += epi__dot3(t, cr);
    }
    if (vote < 0.0) {
        t[0] = -t[0]; t[1] = -t[1]; t[2] = -t[2];
    }
    /* step (4), eq. (4.41): -t x E = U diag V^T; step (5), eq. (4.42) */
    memset(tx, 0, sizeof tx);
    tx[1] = -t[2]; tx[2] = t[1];
    tx[3] = t[2];  tx[5] = -t[0];
    tx[6] = -t[1]; tx[7] = t[0];
    epi__mat3_mul(tx, E, M);
    for (r = 0; r < 9; r++)
        M[r] = -M[r];
    EPI_TRY(epi__closest_rotation(M, Rp_out));
    memcpy(tp_out, t, sizeof t);
    return EPI_OK;
}

void epi__pose_from_chapter(const double Rp[9], const double tp[3], double R_out[9], double t_out[3])
{
    double R[9], t[3];
    epi__mat3_transpose(Rp, R);
    epi__matvec(3, R, tp, t);
    t[0] = -t[0]; t[1] = -t[1]; t[2] = -t[2];
    memcpy(R_out, R, sizeof R);
    memcpy(t_out, t, sizeof t);
}

/* One point of eq. (4.58), written for the lines of sight n = K^-1 x:
 * camera 1 ([I | 0]) gives X - n_x Z = 0, Y - n_y Z = 0, camera 2 gives
 * (R_1 - n'_x R_3) X = n'_x t_3 - t_1 and likewise for y. (Eq. 4.58 in
 * pixels is the same system with every row multiplied by f0.) Solved by
 * least squares through the 3x3 normal equations (appendix F); rank < 3
 * (the point on the baseline) gives the minimum-norm solution and 0. */
static void epi__sight(const double K[9], const double *p, double *nx, double *ny)
{
    *ny = (p[1] - K[5]) / K[4];
    *nx = K[1] != 0.0 ? (p[0] - K[2] - K[1] * *ny) / K[0] : (p[0] - K[2]) / K[0];
}

static int epi__point_ls(const double R[9], const double t[3], const double K1[9], const double K2[9],
                         const double *p1, const double *p2, double X[3])
{
    double n1x, n1y, n2x, n2y;
    double A[4][3], b[4], N[9] = { 0 }, rhs[3] = { 0 }, det, tr, C[9];
    int r, i, j;
    epi__sight(K1, p1, &n1x, &n1y);
    epi__sight(K2, p2, &n2x, &n2y);
    A[0][0] = 1.0; A[0][1] = 0.0; A[0][2] = -n1x; b[0] = 0.0;
    A[1][0] = 0.0; A[1][1] = 1.0; A[1][2] = -n1y; b[1] = 0.0;
    for (j = 0; j < 3; j++) {
        A[2][j] = R[j] - n2x * R[6 + j];
        A[3][j] = R[3 + j] - n2y * R[6 + j];
    }
    b[2] = n2x * t[2] - t[0];
    b[3] = n2y * t[2] - t[1];
    for (r = 0; r < 4; r++)
        for (i = 0; i < 3; i++) {
            rhs[i] += A[r][i] * b[r];
            for (j = 0; j < 3; j++)
                N[3 * i + j] += A[r][i] * A[r][j];
        }
    /* cofactors: N^-1 = C^T / det (N symmetric) */
    epi__cofactor(N, C);
    det = N[0] * C[0] + N[1] * C[1] + N[2] * C[2];
    tr = N[0] + N[4] + N[8];
    if (det > 1e-12 * tr * tr * tr) {
        for (i = 0; i < 3; i++)
            X[i] = (C[i] * rhs[0] + C[3 + i] * rhs[1] + C[6 + i] * rhs[2]) / det;
        return 1;
    } else {
        /* rank-deficient: pseudo-inverse of rank 2 (appendix F, 4.101) */
        double ev[3], vec[9], y;
        if (epi__la_sym_eig(3, N, ev, vec) != EPI_OK) {
            X[0] = X[1] = X[2] = 0.0;
            return 0;
        }
        X[0] = X[1] = X[2] = 0.0;
        for (r = 0; r < 3; r++) {
            if (!(ev[r] > 1e-12 * ev[2]))
                continue;
            y = (vec[3 * r] * rhs[0] + vec[3 * r + 1] * rhs[1] + vec[3 * r + 2] * rhs[2]) / ev[r];
            for (i = 0; i < 3; i++)
                X[i] += y * vec[3 * r + i];
        }
        return 0;
    }
}

size_t epi__points_ls(const double R[9], const double t[3], const double K1[9], const double K2[9],
                      const double *x1, const double *x2, size_t n, double *X_out,
                      unsigned char *front_out, long *vote_out)
{
    size_t i, nfront = 0;
    long vote = 0;
    for (i = 0; i < n; i++) {
        double X[3];
        int full = epi__point_ls(R, t, K1, K2, x1 + 2 * i, x2 + 2 * i, X);
        double Z2 = R[6] * X[0] + R[7] * X[1] + R[8] * X[2] + t[2];
        int front = full && X[2] > 0.0 && Z2 > 0.0;
        vote += (X[2] > 0.0) - (X[2] < 0.0); /* sgn(Z) of eq. (4.59) */
        nfront += (size_t)front;
        if (X_out != NULL)
            memcpy(X_out + 3 * i, X, sizeof X);
        if (front_out != NULL)
            front_out[i] = (unsigned char)front;
    }
    if (vote_out != NULL)
        *vote_out = vote;
    return nfront;
}

/* K^-1 = [1/fx, -s/(fx fy), -(cx - s cy/fy)/fx; 0, 1/fy, -cy/fy; 0, 0, 1],
 * written so that s = 0 gives exactly [1/f, 0, -cx/f; 0, 1/f, -cy/f; 0 0 1] */
static void epi__camera_inverse(const double K[9], double Ki[9])
{
    memset(Ki, 0, 9 * sizeof(double));
    Ki[0] = 1.0 / K[0];
    Ki[4] = 1.0 / K[4];
    if (K[1] != 0.0) {
        Ki[1] = -K[1] / (K[0] * K[4]);
        Ki[2] = -(K[2] - K[1] * K[5] / K[4]) / K[0];
    } else {
        Ki[2] = -K[2] / K[0];
    }
    Ki[5] = -K[5] / K[4];
    Ki[8] = 1.0;
}

void epi__fmat_from_pose(const double R[9], const double t[3], const double K1[9], const double K2[9],
                         double F_out[9])
{
    double tx[9] = { 0 }, E[9], K1i[9], K2i[9], K2it[9], tmp[9], F[9];
    tx[1] = -t[2]; tx[2] = t[1];
    tx[3] = t[2];  tx[5] = -t[0];
    tx[6] = -t[1]; tx[7] = t[0];
    epi__mat3_mul(tx, R, E);
    epi__camera_inverse(K1, K1i);
    epi__camera_inverse(K2, K2i);
    epi__mat3_transpose(K2i, K2it); /* K2^-T */
    epi__mat3_mul(E, K1i, tmp);
    epi__mat3_mul(K2it, tmp, F);
    epi__normalize9(F);
    epi__sign_fix9(F);
    memcpy(F_out, F, sizeof F);
}

/* --------------------------------------------------------------------- */
/* Public building blocks                                                 */
/* --------------------------------------------------------------------- */

static int epi__out_overlaps(const void *out, size_t nout, const double *F, const double *f, const double *pp1,
                             const double *pp2, const double *x1, const double *x2, size_t n)
{
    return epi__overlaps(out, nout, F, F != NULL ? 9 * sizeof(double) : 0) ||
           epi__overlaps(out, nout, f, 2 * sizeof(double)) || epi__overlaps(out, nout, pp1, 2 * sizeof(double)) ||
           epi__overlaps(out, nout, pp2, 2 * sizeof(double)) ||
           epi__overlaps(out, nout, x1, 2 * n * sizeof(double)) ||
           epi__overlaps(out, nout, x2, 2 * n * sizeof(double));
}

epi_status epi_motion_from_fmat(const double F[9], const double f[2], const double pp1[2], const double pp2[2],
                                const double *x1, const double *x2, size_t n, double R_out[9], double t_out[3])
{
    epi__frame fr;
    double u[9], Rp[9], tp[3], R[9], t[3], K1[9], K2[9];
    long vote = 0;
    if (F == NULL || f == NULL || pp1 == NULL || pp2 == NULL || x1 == NULL || x2 == NULL || R_out == NULL ||
        t_out == NULL || n < 1)
        return EPI_E_INVALID_ARG;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(F, 9) || !epi__all_finite(f, 2) || !epi__all_finite(pp1, 2) ||
        !epi__all_finite(pp2, 2) || !epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n))
        return EPI_E_NONFINITE;
    if (!(f[0] > 0.0 && f[1] > 0.0) || epi__norm9(F) == 0.0)
        return EPI_E_INVALID_ARG;
    if (epi__out_overlaps(R_out, 9 * sizeof(double), F, f, pp1, pp2, x1, x2, n) ||
        epi__out_overlaps(t_out, 3 * sizeof(double), F, f, pp1, pp2, x1, x2, n) ||
        epi__overlaps(R_out, 9 * sizeof(double), t_out, 3 * sizeof(double)))
        return EPI_E_ALIASING;
    fr.c1x = pp1[0]; fr.c1y = pp1[1];
    fr.c2x = pp2[0]; fr.c2y = pp2[1];
    fr.f0 = sqrt(f[0] * f[1]); /* E of (4.23) is then O(1) in every entry */
    epi__frame_F_to_u_cov(&fr, F, NULL, u, NULL);
    if (!epi__all_finite(u, 9))
        return EPI_E_NUMERICAL;
    epi__camera_ideal(f[0], pp1, K1);
    epi__camera_ideal(f[1], pp2, K2);
    EPI_TRY(epi__motion_u(&fr, u, K1, K2, x1, x2, n, Rp, tp));
    epi__pose_from_chapter(Rp, tp, R, t);
    /* cheirality, eq. (4.59): (4.40) fixed the sign of t relative to F's */
    epi__points_ls(R, t, K1, K2, x1, x2, n, NULL, NULL, &vote);
    if (vote < 0) {
        t[0] = -t[0]; t[1] = -t[1]; t[2] = -t[2];
    }
    if (!epi__all_finite(R, 9) || !epi__all_finite(t, 3))
        return EPI_E_NUMERICAL;
    memcpy(R_out, R, sizeof R);
    memcpy(t_out, t, sizeof t);
    return EPI_OK;
}

epi_status epi_fundamental_from_pose(const double R[9], const double t[3], const double f[2], const double pp1[2],
                                     const double pp2[2], double F_out[9])
{
    double F[9], K1[9], K2[9];
    if (R == NULL || t == NULL || f == NULL || pp1 == NULL || pp2 == NULL || F_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!epi__all_finite(R, 9) || !epi__all_finite(t, 3) || !epi__all_finite(f, 2) || !epi__all_finite(pp1, 2) ||
        !epi__all_finite(pp2, 2))
        return EPI_E_NONFINITE;
    if (!(f[0] > 0.0 && f[1] > 0.0) || epi__dot3(t, t) == 0.0)
        return EPI_E_INVALID_ARG;
    if (epi__overlaps(F_out, sizeof F, R, 9 * sizeof(double)) || epi__overlaps(F_out, sizeof F, t, 3 * sizeof(double)) ||
        epi__overlaps(F_out, sizeof F, f, 2 * sizeof(double)) ||
        epi__overlaps(F_out, sizeof F, pp1, 2 * sizeof(double)) ||
        epi__overlaps(F_out, sizeof F, pp2, 2 * sizeof(double)))
        return EPI_E_ALIASING;
    epi__camera_ideal(f[0], pp1, K1);
    epi__camera_ideal(f[1], pp2, K2);
    epi__fmat_from_pose(R, t, K1, K2, F);
    if (!epi__all_finite(F, 9) || epi__norm9(F) == 0.0)
        return EPI_E_NUMERICAL;
    memcpy(F_out, F, sizeof F);
    return EPI_OK;
}
