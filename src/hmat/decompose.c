/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Motion and structure from a homography with known cameras.
 *
 * For X2 = R X1 + t and points on the plane n^T X1 = d of camera 1,
 * X2 = (R + t n^T / d) X1, so the calibrated homography G = K2^-1 H K1 is
 * s (R + t n^T / d). Its middle singular value is |s| (Faugeras & Lustman
 * 1988; Ma, Soatto, Kosecka & Sastry, "An Invitation to 3-D Vision", thm.
 * 5.19): with G / sigma2 = U S V^T and v_i the columns of V, the vectors
 * of unit length that G keeps unit are spanned by v2 and
 *     u+- = (sqrt(1 - s3^2) v1 +- sqrt(s1^2 - 1) v3) / sqrt(s1^2 - s3^2),
 * and each pair (v2, u) spans a plane orthogonal to a candidate normal
 * n = v2 x u, on which G acts as R. So R = [G v2, G u, G v2 x G u]
 * [v2, u, v2 x u]^T, t / d = (G - R) n, and (-n, -t / d) solve as well:
 * four solutions. The sign of s is the one that gives the depths of the
 * correspondences, y2 ~ G y1 with y = K^-1 x, positive scale; cheirality
 * (depth 1 / (n . y1) in camera 1 and the third coordinate of R X1 + t in
 * camera 2 positive) removes two of the four, often three.
 */
#include "hmat.h"

epi_status epi__hmat_camera_inverse(epi__msg *msg, const double K[9], double Kinv[9])
{
    const double fx = K[0], s = K[1], cx = K[2], fy = K[4], cy = K[5];
    EPI_FAIL_IF(!epi__all_finite(K, 9), msg, EPI_E_INVALID_CAMERA, "a camera matrix is not finite");
    EPI_FAIL_IF(K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0, msg, EPI_E_INVALID_CAMERA,
                "a camera matrix must be upper triangular with last row (0, 0, 1)");
    EPI_FAIL_IF(!(fx > 0.0 && fy > 0.0) || !isfinite(1.0 / (fx * fy)), msg, EPI_E_INVALID_CAMERA,
                "a camera matrix has a focal length that is not positive");
    Kinv[0] = 1.0 / fx;
    Kinv[1] = -s / (fx * fy);
    Kinv[2] = (s * cy - cx * fy) / (fx * fy);
    Kinv[3] = 0.0;
    Kinv[4] = 1.0 / fy;
    Kinv[5] = -cy / fy;
    Kinv[6] = Kinv[7] = 0.0;
    Kinv[8] = 1.0;
    return EPI_OK;
}

/* G = K2^-1 H K1, both cameras checked */
static epi_status epi__hmat_calibrate(const double H[9], const double K1[9], const double K2[9], double G[9])
{
    double K2inv[9], K1inv[9], T[9];
    EPI_TRY(epi__hmat_camera_inverse(NULL, K1, K1inv));
    EPI_TRY(epi__hmat_camera_inverse(NULL, K2, K2inv));
    epi__mat3_mul(H, K1, T);
    epi__mat3_mul(K2inv, T, G);
    return EPI_OK;
}

static void epi__ray(const double Kinv[9], const double *x, double y[3])
{
    y[0] = Kinv[0] * x[0] + Kinv[1] * x[1] + Kinv[2];
    y[1] = Kinv[4] * x[1] + Kinv[5];
    y[2] = 1.0;
}

/* R = [G v, G u, G v x G u] [v, u, v x u]^T */
static void epi__hmat_solution(const double G[9], const double v[3], const double u[3], double R[9], double t[3],
                               double nv[3])
{
    double Gv[3], Gu[3], w[3], Gw[3], Rn[3];
    int i, j;
    epi__matvec(3, G, v, Gv);
    epi__matvec(3, G, u, Gu);
    epi__cross3(v, u, w);
    epi__cross3(Gv, Gu, Gw);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[3 * i + j] = Gv[i] * v[j] + Gu[i] * u[j] + Gw[i] * w[j];
    memcpy(nv, w, 3 * sizeof(double));
    epi__matvec(3, G, w, t);
    epi__matvec(3, R, w, Rn);
    for (i = 0; i < 3; i++)
        t[i] -= Rn[i];
}

static epi_status epi__hmat_check_pair(const double *x1, const double *x2, size_t n, const double *out,
                                       size_t nout)
{
    if (n == 0 || x1 == NULL || x2 == NULL)
        return EPI_E_INVALID_ARG;
    if (n > ((size_t)-1) / (4 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n))
        return EPI_E_NONFINITE;
    if (out != NULL && (epi__overlaps(out, nout, x1, 2 * n * sizeof(double)) ||
                        epi__overlaps(out, nout, x2, 2 * n * sizeof(double))))
        return EPI_E_ALIASING;
    return EPI_OK;
}

static int epi__all_zero9(const double *H)
{
    int i;
    for (i = 0; i < 9; i++)
        if (H[i] != 0.0)
            return 0;
    return 1;
}

epi_status epi_hmat_decompose(const double H[9], const double K1[9], const double K2[9], const double *x1,
                              const double *x2, size_t n, double R_out[18], double t_out[6], double n_out[6],
                              int *count_out)
{
    double G[9], U[9], S[3], V[9], K1inv[9], K2inv[9], v1[3], v2[3], v3[3], a, b, c, vote = 0.0;
    double Rs[4][9], ts[4][3], ns[4][3];
    long front[4];
    int order[4], k, i, j, kept;
    size_t p;
    if (H == NULL || K1 == NULL || K2 == NULL || R_out == NULL || t_out == NULL || n_out == NULL ||
        count_out == NULL)
        return EPI_E_INVALID_ARG;
    EPI_TRY(epi__hmat_check_pair(x1, x2, n, NULL, 0));
    if (!epi__all_finite(H, 9))
        return EPI_E_NONFINITE;
    if (epi__all_zero9(H))
        return EPI_E_INVALID_ARG;
    EPI_TRY(epi__hmat_calibrate(H, K1, K2, G));
    if (epi__overlaps(R_out, 18 * sizeof(double), t_out, 6 * sizeof(double)) ||
        epi__overlaps(R_out, 18 * sizeof(double), n_out, 6 * sizeof(double)) ||
        epi__overlaps(t_out, 6 * sizeof(double), n_out, 6 * sizeof(double)) ||
        epi__hmat_check_pair(x1, x2, n, R_out, 18 * sizeof(double)) == EPI_E_ALIASING ||
        epi__hmat_check_pair(x1, x2, n, t_out, 6 * sizeof(double)) == EPI_E_ALIASING ||
        epi__hmat_check_pair(x1, x2, n, n_out, 6 * sizeof(double)) == EPI_E_ALIASING)
        return EPI_E_ALIASING;
    (void)epi__hmat_camera_inverse(NULL, K1, K1inv);
    (void)epi__hmat_camera_inverse(NULL, K2, K2inv);
    EPI_TRY(epi__la_svd3(G, U, S, V));
    if (!(S[2] > 1e-12 * S[0]))
        return EPI_E_DEGENERATE; /* H singular: the plane passes through a camera centre */
    if (!((S[0] - S[2]) > 1e-9 * S[1]))
        return EPI_E_DEGENERATE; /* a rotation: no translation to decompose */
    /* the sign of the scale: y2 . G y1 > 0 for the (majority of the) points */
    for (p = 0; p < n; p++) {
        double y1[3], y2[3], Gy[3];
        epi__ray(K1inv, x1 + 2 * p, y1);
        epi__ray(K2inv, x2 + 2 * p, y2);
        epi__matvec(3, G, y1, Gy);
        vote += epi__dot3(y2, Gy) > 0.0 ? 1.0 : -1.0;
    }
    for (i = 0; i < 9; i++)
        G[i] *= (vote >= 0.0 ? 1.0 : -1.0) / S[1];
    for (i = 0; i < 3; i++) {
        v1[i] = V[3 * i];
        v2[i] = V[3 * i + 1];
        v3[i] = V[3 * i + 2];
    }
    S[0] /= S[1];
    S[2] /= S[1];
    S[1] = 1.0;
    a = sqrt(fmax(0.0, 1.0 - S[2] * S[2]));
    b = sqrt(fmax(0.0, S[0] * S[0] - 1.0));
    c = sqrt(S[0] * S[0] - S[2] * S[2]);
    for (k = 0; k < 2; k++) {
        double u[3];
        for (i = 0; i < 3; i++)
            u[i] = (a * v1[i] + (k == 0 ? b : -b) * v3[i]) / c;
        epi__hmat_solution(G, v2, u, Rs[k], ts[k], ns[k]);
        memcpy(Rs[k + 2], Rs[k], sizeof Rs[k]);
        for (i = 0; i < 3; i++) {
            ts[k + 2][i] = -ts[k][i];
            ns[k + 2][i] = -ns[k][i];
        }
    }
    /* cheirality of each solution over the correspondences */
    for (k = 0; k < 4; k++) {
        front[k] = 0;
        for (p = 0; p < n; p++) {
            double y1[3], X[3], z1;
            epi__ray(K1inv, x1 + 2 * p, y1);
            z1 = epi__dot3(ns[k], y1);
            if (!(z1 > 0.0))
                continue;
            for (i = 0; i < 3; i++)
                X[i] = y1[i] / z1;
            if (epi__dot3(Rs[k] + 6, X) + ts[k][2] > 0.0)
                front[k]++;
        }
        order[k] = k;
    }
    for (i = 1; i < 4; i++) /* by points in front, then by the normal's z */
        for (j = i; j > 0; j--) {
            int x = order[j - 1], y = order[j];
            if (front[y] > front[x] || (front[y] == front[x] && ns[y][2] > ns[x][2])) {
                order[j - 1] = y;
                order[j] = x;
            }
        }
    if ((double)front[order[0]] < 0.9 * (double)n)
        return EPI_E_DEGENERATE;
    kept = (double)front[order[1]] >= 0.9 * (double)n ? 2 : 1;
    for (k = 0; k < kept; k++)
        for (i = 0; i < 9; i++)
            if (!isfinite(Rs[order[k]][i]) || (i < 3 && !isfinite(ts[order[k]][i] + ns[order[k]][i])))
                return EPI_E_NUMERICAL;
    for (k = 0; k < 2; k++) {
        int src = order[k < kept ? k : 0];
        memcpy(R_out + 9 * k, Rs[src], 9 * sizeof(double));
        memcpy(t_out + 3 * k, ts[src], 3 * sizeof(double));
        memcpy(n_out + 3 * k, ns[src], 3 * sizeof(double));
    }
    *count_out = kept;
    return EPI_OK;
}

epi_status epi_hmat_rotation(const double H[9], const double K1[9], const double K2[9], double R_out[9])
{
    double G[9], U[9], S[3], V[9], R[9], sgn;
    int i, j, k;
    if (H == NULL || K1 == NULL || K2 == NULL || R_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!epi__all_finite(H, 9))
        return EPI_E_NONFINITE;
    if (epi__all_zero9(H))
        return EPI_E_INVALID_ARG;
    if (epi__overlaps(R_out, 9 * sizeof(double), H, 9 * sizeof(double)) ||
        epi__overlaps(R_out, 9 * sizeof(double), K1, 9 * sizeof(double)) ||
        epi__overlaps(R_out, 9 * sizeof(double), K2, 9 * sizeof(double)))
        return EPI_E_ALIASING;
    EPI_TRY(epi__hmat_calibrate(H, K1, K2, G));
    sgn = epi__det3(G) >= 0.0 ? 1.0 : -1.0; /* G = s R: det G has the sign of s */
    for (i = 0; i < 9; i++)
        G[i] *= sgn;
    EPI_TRY(epi__la_svd3(G, U, S, V));
    if (!(S[2] > 1e-12 * S[0]))
        return EPI_E_DEGENERATE;
    for (i = 0; i < 3; i++) /* the nearest rotation U V^T (det +1 since det G > 0) */
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += U[3 * i + k] * V[3 * j + k];
            R[3 * i + j] = s;
        }
    for (i = 0; i < 9; i++)
        if (!isfinite(R[i]))
            return EPI_E_NUMERICAL;
    memcpy(R_out, R, sizeof R);
    return EPI_OK;
}
