/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The one place where the user's convention meets the papers'.
 *
 * User: pixels p = (x, y, 1), x2^T F x1 = 0, F row-major.
 * Papers: x = T p with T = [1/f0 0 -cx/f0; 0 1/f0 -cy/f0; 0 0 1] per image,
 * and (x1, Fp x2) = 0. Hence p2^T (T2^T Fp^T T1) p1 = 0, i.e.
 *     F  = T2^T Fp^T T1,        Fp = T1^-T F^T T2^-1.
 */
#include "kernels.h"

static void epi__frame_T(double cx, double cy, double f0, double T[9])
{
    T[0] = 1.0 / f0; T[1] = 0.0;      T[2] = -cx / f0;
    T[3] = 0.0;      T[4] = 1.0 / f0; T[5] = -cy / f0;
    T[6] = 0.0;      T[7] = 0.0;      T[8] = 1.0;
}

static void epi__frame_Tinv(double cx, double cy, double f0, double Ti[9])
{
    Ti[0] = f0;  Ti[1] = 0.0; Ti[2] = cx;
    Ti[3] = 0.0; Ti[4] = f0;  Ti[5] = cy;
    Ti[6] = 0.0; Ti[7] = 0.0; Ti[8] = 1.0;
}

epi_status epi__frame_init(epi__msg *msg, epi__frame *fr, const double *x1, const double *x2, size_t n,
                           int centre_given, double cx, double cy, double f0)
{
    double s1x = 0, s1y = 0, s2x = 0, s2y = 0, ss = 0;
    size_t i;
    if (centre_given) {
        fr->c1x = fr->c2x = cx;
        fr->c1y = fr->c2y = cy;
    } else {
        for (i = 0; i < n; i++) {
            s1x += x1[2 * i]; s1y += x1[2 * i + 1];
            s2x += x2[2 * i]; s2y += x2[2 * i + 1];
        }
        fr->c1x = s1x / (double)n; fr->c1y = s1y / (double)n;
        fr->c2x = s2x / (double)n; fr->c2y = s2y / (double)n;
    }
    EPI_FAIL_IF(!isfinite(fr->c1x + fr->c1y + fr->c2x + fr->c2y), msg, EPI_E_NUMERICAL,
                "coordinates are too large: their sum overflows");
    if (f0 > 0.0) {
        fr->f0 = f0;
    } else { /* RMS distance from the origin, over both images */
        for (i = 0; i < n; i++) {
            double a = x1[2 * i] - fr->c1x, b = x1[2 * i + 1] - fr->c1y;
            double c = x2[2 * i] - fr->c2x, e = x2[2 * i + 1] - fr->c2y;
            ss += a * a + b * b + c * c + e * e;
        }
        fr->f0 = sqrt(ss / (2.0 * (double)n));
        EPI_FAIL_IF(!isfinite(fr->f0), msg, EPI_E_NUMERICAL,
                    "coordinates are too large: their squares overflow");
        EPI_FAIL_IF(!(fr->f0 > 0.0) || !isfinite(1.0 / fr->f0), msg, EPI_E_DEGENERATE,
                    "all points coincide: F is undetermined");
    }
    return EPI_OK;
}

void epi__sign_fix9(double v[9])
{
    int i, imax = 0;
    for (i = 1; i < 9; i++)
        if (fabs(v[i]) > fabs(v[imax]))
            imax = i;
    if (v[imax] < 0.0)
        for (i = 0; i < 9; i++)
            v[i] = -v[i];
}

/* F = T2^T Fp^T T1 without normalisation */
static void epi__u_to_F_raw(const epi__frame *fr, const double u[9], double F[9])
{
    double T1[9], T2[9], T2t[9], Fpt[9], tmp[9];
    epi__frame_T(fr->c1x, fr->c1y, fr->f0, T1);
    epi__frame_T(fr->c2x, fr->c2y, fr->f0, T2);
    epi__mat3_transpose(T2, T2t);
    epi__mat3_transpose(u, Fpt);
    epi__mat3_mul(T2t, Fpt, tmp);
    epi__mat3_mul(tmp, T1, F);
}

void epi__frame_u_to_F(const epi__frame *fr, const double u[9], double F_out[9])
{
    double F[9];
    epi__u_to_F_raw(fr, u, F);
    epi__normalize9(F);
    epi__sign_fix9(F);
    memcpy(F_out, F, sizeof F);
}

/* Fp = T1^-T F^T T2^-1 without normalisation */
static void epi__F_to_u_raw(const epi__frame *fr, const double F[9], double u[9])
{
    double T1i[9], T2i[9], T1it[9], Ft[9], tmp[9];
    epi__frame_Tinv(fr->c1x, fr->c1y, fr->f0, T1i);
    epi__frame_Tinv(fr->c2x, fr->c2y, fr->f0, T2i);
    epi__mat3_transpose(T1i, T1it);
    epi__mat3_transpose(F, Ft);
    epi__mat3_mul(T1it, Ft, tmp);
    epi__mat3_mul(tmp, T2i, u);
}

void epi__frame_F_to_u(const epi__frame *fr, const double F[9], double u_out[9])
{
    double u[9];
    epi__F_to_u_raw(fr, F, u);
    epi__normalize9(u);
    memcpy(u_out, u, sizeof u);
}

/* Covariance through y = N[A x] with A linear (given by map): to first
 * order dy = (I - y y^T) A dx / |A x|, so V_y = J V_x J^T. */
static void epi__cov_through(void (*map)(const epi__frame *, const double *, double *), const epi__frame *fr,
                             const double x[9], const double Vx[81], double Vy_out[81])
{
    double A[81], e[9], col[9], y[9], J[81], JV[81], nrm;
    int i, j, k;
    for (k = 0; k < 9; k++) { /* A, column by column */
        memset(e, 0, sizeof e);
        e[k] = 1.0;
        map(fr, e, col);
        for (i = 0; i < 9; i++)
            A[9 * i + k] = col[i];
    }
    map(fr, x, y);
    nrm = epi__normalize9(y);
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += ((i == k ? 1.0 : 0.0) - y[i] * y[k]) * A[9 * k + j];
            J[9 * i + j] = s / nrm;
        }
    epi__mat_mul(9, 9, 9, J, Vx, JV);
    /* the upper triangle, mirrored: V_y is symmetric to the bit (computed
     * apart, the two triangles of J V J^T differed in the 8th digit on a
     * fuzz input with J = 3e67 px^2 and entries near 1e-64) */
    for (i = 0; i < 9; i++)
        for (j = i; j < 9; j++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += JV[9 * i + k] * J[9 * j + k];
            Vy_out[9 * i + j] = Vy_out[9 * j + i] = s;
        }
}

void epi__frame_F_to_u_cov(const epi__frame *fr, const double F[9], const double *VF, double u_out[9],
                           double *Vu_out)
{
    epi__frame_F_to_u(fr, F, u_out);
    if (VF != NULL && Vu_out != NULL)
        epi__cov_through(epi__F_to_u_raw, fr, F, VF, Vu_out);
}

void epi__frame_cov_to_F(const epi__frame *fr, const double u[9], const double Vu[81], double VF_out[81])
{
    epi__cov_through(epi__u_to_F_raw, fr, u, Vu, VF_out); /* F = N[A u] */
}
