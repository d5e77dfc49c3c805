/* Carrier vectors xi, their covariance V0[xi] in sparse form, and the
 * weighted moment matrices of 000 eqs. (15), (21), (40), (44). No buffer of
 * size N is used: every sum is accumulated point by point. */
#include "kernels.h"

void epi__carrier(const epi__data *d, size_t i, double xi[9], double a[3], double b[3])
{
    static const double zero[4] = { 0.0, 0.0, 0.0, 0.0 };
    const double p[4] = { d->x1[2 * i] - d->fr.c1x, d->x1[2 * i + 1] - d->fr.c1y, d->x2[2 * i] - d->fr.c2x,
                          d->x2[2 * i + 1] - d->fr.c2y };
    epi__carrier_at(d->fr.f0, p, d->tilde != NULL ? d->tilde + 4 * i : zero, xi, a, b);
}

void epi__v0_apply(const double u[9], const double a[3], const double b[3], double out[9])
{
    /* V0 u = g_x (g_x.u) + g_y (g_y.u) + g_x' (g_x'.u) + g_y' (g_y'.u) */
    double r0 = u[0] * b[0] + u[1] * b[1] + u[2] * b[2];
    double r1 = u[3] * b[0] + u[4] * b[1] + u[5] * b[2];
    double c0 = u[0] * a[0] + u[3] * a[1] + u[6] * a[2];
    double c1 = u[1] * a[0] + u[4] * a[1] + u[7] * a[2];
    int k;
    for (k = 0; k < 3; k++) {
        out[k] = r0 * b[k];
        out[3 + k] = r1 * b[k];
        out[6 + k] = 0.0;
    }
    for (k = 0; k < 3; k++) {
        out[3 * k] += c0 * a[k];
        out[3 * k + 1] += c1 * a[k];
    }
}

void epi__v0_assemble(const double Sa[9], const double Sb[9], double L[81])
{
    int i, j, r;
    for (r = 0; r < 2; r++) /* g_x, g_y: rows/columns 3r..3r+2 carry b */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                L[(3 * r + i) * 9 + 3 * r + j] += Sb[3 * i + j];
    for (r = 0; r < 2; r++) /* g_x', g_y': rows/columns r, 3+r, 6+r carry a */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                L[(3 * i + r) * 9 + 3 * j + r] += Sa[3 * i + j];
}

void epi__symmetrize_upper(int n, double *A)
{
    int i, j;
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++)
            A[i * n + j] = A[j * n + i];
}

/* A += w v v^T on the upper triangle, 9 x 9 */
static inline void epi__rank1_upper9(double *A, double w, const double *v)
{
    int i, j;
    for (i = 0; i < 9; i++) {
        double wi = w * v[i];
        for (j = i; j < 9; j++)
            A[i * 9 + j] += wi * v[j];
    }
}

/* S += w v v^T, 3 x 3 full */
static inline void epi__rank1_3(double *S, double w, const double *v)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            S[3 * i + j] += w * v[i] * v[j];
}

void epi__accum_ls(const epi__data *d, double M[81])
{
    double xi[9], a[3], b[3];
    size_t i;
    memset(M, 0, 81 * sizeof(double));
    for (i = 0; i < d->n; i++) {
        epi__carrier(d, i, xi, a, b);
        epi__rank1_upper9(M, 1.0, xi);
    }
    epi__symmetrize_upper(9, M);
}

void epi__accum_taubin(const epi__data *d, double M8[64], double N8[64], double zbar[8])
{
    double xi[9], a[3], b[3], Sa[9] = { 0 }, Sb[9] = { 0 }, N9[81] = { 0 }, z[8];
    size_t i;
    int r, c;
    memset(zbar, 0, 8 * sizeof(double));
    memset(M8, 0, 64 * sizeof(double));
    for (i = 0; i < d->n; i++) { /* first pass: mean of z and sum of V0 (eq. 45, 44) */
        epi__carrier(d, i, xi, a, b);
        for (r = 0; r < 8; r++)
            zbar[r] += xi[r];
        epi__rank1_3(Sa, 1.0, a);
        epi__rank1_3(Sb, 1.0, b);
    }
    for (r = 0; r < 8; r++)
        zbar[r] /= (double)d->n;
    for (i = 0; i < d->n; i++) { /* second pass: centred moments, stable for large offsets */
        epi__carrier(d, i, xi, a, b);
        for (r = 0; r < 8; r++)
            z[r] = xi[r] - zbar[r];
        for (r = 0; r < 8; r++)
            for (c = r; c < 8; c++)
                M8[8 * r + c] += z[r] * z[c];
    }
    epi__symmetrize_upper(8, M8);
    epi__v0_assemble(Sa, Sb, N9);
    for (r = 0; r < 8; r++)
        for (c = 0; c < 8; c++)
            N8[8 * r + c] = N9[9 * r + c];
}

epi_status epi__accum_ml(const epi__data *d, const double u[9], double M[81], double L[81], double *J)
{
    double xi[9], a[3], b[3], Sa[9] = { 0 }, Sb[9] = { 0 }, sumJ = 0.0;
    size_t i;
    if (M != NULL)
        memset(M, 0, 81 * sizeof(double));
    for (i = 0; i < d->n; i++) {
        double q, e, w;
        epi__carrier(d, i, xi, a, b);
        q = epi__v0_quad(u, a, b);
        if (!(q > 0.0))
            return EPI_E_NUMERICAL;
        e = epi__dot9(u, xi);
        w = 1.0 / q;
        sumJ += e * e * w;
        if (M != NULL)
            epi__rank1_upper9(M, w, xi); /* eq. (21), M */
        if (L != NULL) {
            double c = e * e * w * w; /* eq. (21), L = sum c V0[xi] */
            epi__rank1_3(Sa, c, a);
            epi__rank1_3(Sb, c, b);
        }
    }
    if (M != NULL)
        epi__symmetrize_upper(9, M);
    if (L != NULL) {
        memset(L, 0, 81 * sizeof(double));
        epi__v0_assemble(Sa, Sb, L);
    }
    if (J != NULL)
        *J = sumJ;
    return isfinite(sumJ) ? EPI_OK : EPI_E_NUMERICAL;
}

double epi__residual(const epi__data *d, const double u[9])
{
    double J = HUGE_VAL;
    if (epi__accum_ml(d, u, NULL, NULL, &J) < 0)
        return HUGE_VAL;
    return J;
}

epi_status epi__accum_hessian(const epi__data *d, const double u[9], double M[81], double L[81], double H[81])
{
    /* eq. (107): grad^2 J = 2 (M - L) - 8 (S - T), S and T of eq. (108) */
    double S[81] = { 0 }, T[81] = { 0 }, xi[9], a[3], b[3], Vu[9];
    size_t n;
    int i, j;
    EPI_TRY(epi__accum_ml(d, u, M, L, NULL));
    for (n = 0; n < d->n; n++) {
        double q, e, ws, wt;
        epi__carrier(d, n, xi, a, b);
        q = epi__v0_quad(u, a, b);
        e = epi__dot9(u, xi);
        epi__v0_apply(u, a, b, Vu);
        ws = 0.5 * e / (q * q);
        wt = e * e / (q * q * q);
        for (i = 0; i < 9; i++)
            for (j = i; j < 9; j++) {
                S[9 * i + j] += ws * (xi[i] * Vu[j] + Vu[i] * xi[j]);
                T[9 * i + j] += wt * Vu[i] * Vu[j];
            }
    }
    epi__symmetrize_upper(9, S);
    epi__symmetrize_upper(9, T);
    for (i = 0; i < 81; i++)
        H[i] = 2.0 * (M[i] - L[i]) - 8.0 * (S[i] - T[i]);
    return epi__all_finite(H, 81) ? EPI_OK : EPI_E_NUMERICAL;
}
