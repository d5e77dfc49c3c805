/* SPDX-License-Identifier: BSD-3-Clause */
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

/* The moment matrices below are sums over points of products of carrier
 * entries. Points go through them in blocks of EPI__BLOCK, stored side by
 * side (one array per coordinate or entry), so that each entry of a sum is
 * a dot product of two rows that the compiler vectorises: 2-2.5 times
 * faster than one rank-1 update per point (M alone is 45 loads, products
 * and stores per point there). The slots of a short last block hold a copy
 * of its first point with weight 0, which adds exact zeros. The order of
 * the additions is fixed, so results do not depend on anything but the
 * data. */
#define EPI__BLOCK EPI__LANES

typedef struct epi__block {
    double ax[EPI__BLOCK], ay[EPI__BLOCK]; /* a = (ax, ay, f0) */
    double bx[EPI__BLOCK], by[EPI__BLOCK]; /* b = (bx, by, f0) */
    double xi[9][EPI__BLOCK];              /* the carriers, entry by entry */
    double w[EPI__BLOCK];                  /* the weights; 0 in unused slots */
} epi__block;

/* the upper triangle of a 9 x 9 matrix, row by row, as (row, column) */
static const unsigned char epi__upper_row[45] = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1,
                                                  1, 1, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3,
                                                  4, 4, 4, 4, 4, 5, 5, 5, 5, 6, 6, 6, 7, 7, 8 };
static const unsigned char epi__upper_col[45] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 1, 2, 3, 4, 5, 6,
                                                  7, 8, 2, 3, 4, 5, 6, 7, 8, 3, 4, 5, 6, 7, 8,
                                                  4, 5, 6, 7, 8, 5, 6, 7, 8, 6, 7, 8, 7, 8, 8 };

/* sum_k a_k b_k over a block, in four interleaved partial sums */
static inline double epi__block_dot(const double *a, const double *b)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int k;
    for (k = 0; k < EPI__BLOCK; k += 4) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    return (s0 + s1) + (s2 + s3);
}

/* the number of points in the block that starts at i0 */
static inline size_t epi__block_len(size_t n, size_t i0) { return n - i0 < EPI__BLOCK ? n - i0 : EPI__BLOCK; }

/* Load points i0 .. i0 + nb - 1 (nb <= EPI__BLOCK) of d: a, b and the
 * carriers, exactly as epi__carrier_at computes them; weights 1, 0 in the
 * unused slots. */
static void epi__block_load(const epi__data *d, size_t i0, size_t nb, epi__block *B)
{
    /* locals: B could alias *d for all the compiler knows */
    const double f0 = d->fr.f0, *tilde = d->tilde;
    int k;
    epi__lanes_load(d, i0, nb, B->ax, B->ay, B->bx, B->by, B->w);
    if (tilde == NULL) {
        for (k = 0; k < EPI__BLOCK; k++) { /* eq. (4) */
            const double x = B->ax[k], y = B->ay[k], xp = B->bx[k], yp = B->by[k];
            B->xi[0][k] = x * xp;
            B->xi[1][k] = x * yp;
            B->xi[2][k] = f0 * x;
            B->xi[3][k] = y * xp;
            B->xi[4][k] = y * yp;
            B->xi[5][k] = f0 * y;
            B->xi[6][k] = f0 * xp;
            B->xi[7][k] = f0 * yp;
            B->xi[8][k] = f0 * f0;
        }
        return;
    }
    tilde += 4 * i0;
    for (k = 0; k < EPI__BLOCK; k++) { /* eq. (94) at x^ = x - x~, as epi__carrier_at */
        const double *t = tilde + 4 * ((size_t)k < nb ? (size_t)k : 0);
        const double x = B->ax[k] - t[0], y = B->ay[k] - t[1], xp = B->bx[k] - t[2], yp = B->by[k] - t[3];
        B->ax[k] = x;
        B->ay[k] = y;
        B->bx[k] = xp;
        B->by[k] = yp;
        B->xi[0][k] = x * xp + xp * t[0] + x * t[2];
        B->xi[1][k] = x * yp + yp * t[0] + x * t[3];
        B->xi[2][k] = f0 * (x + t[0]);
        B->xi[3][k] = y * xp + xp * t[1] + y * t[2];
        B->xi[4][k] = y * yp + yp * t[1] + y * t[3];
        B->xi[5][k] = f0 * (y + t[1]);
        B->xi[6][k] = f0 * (xp + t[2]);
        B->xi[7][k] = f0 * (yp + t[3]);
        B->xi[8][k] = f0 * f0;
    }
}

/* Mu (the 45 upper entries, row by row) += sum_k w_k xi_k xi_k^T */
static void epi__block_moment(const epi__block *B, double Mu[45])
{
    double wxi[9][EPI__BLOCK];
    int r, k, e;
    for (r = 0; r < 9; r++)
        for (k = 0; k < EPI__BLOCK; k++)
            wxi[r][k] = B->w[k] * B->xi[r][k];
    for (e = 0; e < 45; e++)
        Mu[e] += epi__block_dot(wxi[epi__upper_row[e]], B->xi[epi__upper_col[e]]);
}

static void epi__upper_to_full(const double Mu[45], double M[81])
{
    int e;
    for (e = 0; e < 45; e++)
        M[9 * epi__upper_row[e] + epi__upper_col[e]] = M[9 * epi__upper_col[e] + epi__upper_row[e]] = Mu[e];
}

/* The sums fixing sum c V0[xi] (see kernels.h): Sa += sum c (x^2, x y, x,
 * y^2, y) over the block, Sb the same for x', y', *sum_c += sum c. */
static void epi__block_v0_sums(const epi__block *B, const double *c, double Sa[5], double Sb[5], double *sum_c)
{
    double cx[EPI__BLOCK], cy[EPI__BLOCK], cxp[EPI__BLOCK], cyp[EPI__BLOCK];
    int k;
    for (k = 0; k < EPI__BLOCK; k++) {
        cx[k] = c[k] * B->ax[k];
        cy[k] = c[k] * B->ay[k];
        cxp[k] = c[k] * B->bx[k];
        cyp[k] = c[k] * B->by[k];
    }
    *sum_c += epi__lanes_sum(c);
    Sa[0] += epi__block_dot(cx, B->ax);
    Sa[1] += epi__block_dot(cx, B->ay);
    Sa[2] += epi__lanes_sum(cx);
    Sa[3] += epi__block_dot(cy, B->ay);
    Sa[4] += epi__lanes_sum(cy);
    Sb[0] += epi__block_dot(cxp, B->bx);
    Sb[1] += epi__block_dot(cxp, B->by);
    Sb[2] += epi__lanes_sum(cxp);
    Sb[3] += epi__block_dot(cyp, B->by);
    Sb[4] += epi__lanes_sum(cyp);
}

/* L += sum c V0[xi] from those sums: sum c a a^T and sum c b b^T with
 * a_3 = b_3 = f0 */
void epi__v0_from_sums(const double Sa[5], const double Sb[5], double sum_c, double f0, double L[81])
{
    const double A[9] = { Sa[0], Sa[1], f0 * Sa[2], Sa[1], Sa[3], f0 * Sa[4], f0 * Sa[2], f0 * Sa[4], f0 * f0 * sum_c };
    const double Bb[9] = { Sb[0], Sb[1], f0 * Sb[2], Sb[1], Sb[3], f0 * Sb[4], f0 * Sb[2], f0 * Sb[4], f0 * f0 * sum_c };
    epi__v0_assemble(A, Bb, L);
}

void epi__accum_ls(const epi__data *d, double M[81])
{
    epi__block B;
    double Mu[45] = { 0 };
    size_t i0;
    if (d->tilde == NULL) { /* monomials.c */
        double C[36];
        epi__accum_monomials(d, C);
        epi__moment_from_monomials(C, d->fr.f0, M);
        return;
    }
    for (i0 = 0; i0 < d->n; i0 += EPI__BLOCK) {
        epi__block_load(d, i0, epi__block_len(d->n, i0), &B);
        epi__block_moment(&B, Mu);
    }
    epi__upper_to_full(Mu, M);
}

void epi__accum_taubin(const epi__data *d, double M8[64], double N8[64], double zbar[8])
{
    double C[36];
    epi__accum_monomials(d, C);
    epi__taubin_from_monomials(C, d->fr.f0, M8, N8, zbar);
}

epi_status epi__accum_ml_carriers(const epi__data *d, const double u[9], double M[81], double L[81], double *J)
{
    epi__block B;
    double Mu[45] = { 0 }, Sa[5] = { 0 }, Sb[5] = { 0 }, sum_c = 0.0, sumJ = 0.0, v[9];
    const double f0 = d->fr.f0;
    size_t i0;
    int bad = 0;
    memcpy(v, u, sizeof v); /* a local copy: stores into B could alias u for all the compiler knows */
    for (i0 = 0; i0 < d->n; i0 += EPI__BLOCK) {
        const size_t nb = epi__block_len(d->n, i0);
        double ej[EPI__BLOCK], c[EPI__BLOCK];
        int k, r;
        epi__block_load(d, i0, nb, &B);
        for (k = 0; k < EPI__BLOCK; k++) {
            /* (u, V0 u), e = (u, xi), weight 1 / (u, V0 u), eq. (21) */
            const double a[3] = { B.ax[k], B.ay[k], f0 }, b[3] = { B.bx[k], B.by[k], f0 };
            const double q = epi__v0_quad(v, a, b);
            double e = 0.0, w;
            for (r = 0; r < 9; r++)
                e += v[r] * B.xi[r][k];
            w = q > 0.0 ? B.w[k] / q : 0.0;
            bad |= (size_t)k < nb && !(q > 0.0);
            B.w[k] = w;
            ej[k] = e * e * w;
            c[k] = ej[k] * w; /* eq. (21), L = sum c V0[xi] */
        }
        sumJ += epi__lanes_sum(ej);
        if (L != NULL)
            epi__block_v0_sums(&B, c, Sa, Sb, &sum_c);
        if (M != NULL)
            epi__block_moment(&B, Mu); /* eq. (21), M */
    }
    if (bad)
        return EPI_E_NUMERICAL;
    if (M != NULL)
        epi__upper_to_full(Mu, M);
    if (L != NULL) {
        memset(L, 0, 81 * sizeof(double));
        epi__v0_from_sums(Sa, Sb, sum_c, f0, L);
    }
    if (J != NULL)
        *J = sumJ;
    return isfinite(sumJ) ? EPI_OK : EPI_E_NUMERICAL;
}

void epi__leverage_forms(const epi__data *d, const double u[9], const double V[81], double *out)
{
    epi__block B;
    double W[45], v[9];
    const double f0 = d->fr.f0;
    size_t i0;
    int e;
    memcpy(v, u, sizeof v);
    for (e = 0; e < 45; e++) /* (xi, V xi) = sum over the upper triangle, off-diagonal terms twice */
        W[e] = (epi__upper_row[e] == epi__upper_col[e] ? 1.0 : 2.0) * V[9 * epi__upper_row[e] + epi__upper_col[e]];
    for (i0 = 0; i0 < d->n; i0 += EPI__BLOCK) {
        const size_t nb = epi__block_len(d->n, i0);
        double acc[EPI__BLOCK] = { 0 };
        int k;
        epi__block_load(d, i0, nb, &B);
        for (e = 0; e < 45; e++) {
            const double w = W[e], *a = B.xi[epi__upper_row[e]], *b = B.xi[epi__upper_col[e]];
            for (k = 0; k < EPI__BLOCK; k++)
                acc[k] += w * a[k] * b[k];
        }
        for (k = 0; k < (int)nb; k++) {
            const double a[3] = { B.ax[k], B.ay[k], f0 }, b[3] = { B.bx[k], B.by[k], f0 };
            const double q = epi__v0_quad(v, a, b);
            out[i0 + (size_t)k] = q > 0.0 ? acc[k] / q : HUGE_VAL;
        }
    }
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
