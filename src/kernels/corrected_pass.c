/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * One pass of the Gold Standard over its corrected points (000 section 7):
 * per point the correction x~ is updated for u (eq. 99, about the current
 * x^ = x - x~; steps 5-6 of the "Procedure"), then the moments M and L of
 * eq. (21) are accumulated at u for the carrier xi^ of eq. (94) at the new
 * x^ (step 3 of the next round). One read of the points and corrections
 * for both.
 *
 * The carrier of eq. (94) at x^ = x - x~ is the observed carrier minus the
 * Kronecker product of the corrections: with a = (x, y, f0), b = (x', y',
 * f0), ta = (x~, y~, 0), tb = (x~', y~', 0), xi^ = a (x) b - ta (x) tb
 * (expand x^ x^' + x^' x~ + x^ x~' with x^ = x - x~). So (u, xi^) =
 * a^T U b - ta^T U tb, and the entries of xi^ need one product each.
 *
 * Points go through in blocks of EPI__LANES, one array per quantity (see
 * monomials.c). sum w xi^ xi^T is accumulated in 3 x 3 tiles of the 9 x 9
 * matrix: each tile loads three weighted rows and three rows once for
 * nine sums, against two loads per multiply-add of one dot product per
 * entry. The order of the additions is fixed: results depend on the data
 * only.
 */
#include "kernels.h"

#define EPI__CB EPI__LANES

typedef struct epi__cblock {
    double ax[EPI__CB], ay[EPI__CB], bx[EPI__CB], by[EPI__CB];     /* observed, centred px */
    double hx[EPI__CB], hy[EPI__CB], hxp[EPI__CB], hyp[EPI__CB];   /* x^ = x - x~ */
    double t[4][EPI__CB];                                          /* x~ */
    double q[EPI__CB];                                             /* (u, V0[xi^] u) */
    double w[EPI__CB]; /* 1, 0 in unused slots; then the weights 1 / (u, V0 u) */
    double xi[9][EPI__CB];
    double wxi[9][EPI__CB];
} epi__cblock;

/* out[3 i + j] += sum_k r_i,k c_j,k over the block (i, j < 3) */
#if defined(__GNUC__) && !defined(EPI_NO_VECTOR_EXT)
typedef double epi__cv2d __attribute__((vector_size(16)));
static void epi__tile3(const double *r0, const double *r1, const double *r2, const double *c0, const double *c1,
                       const double *c2, double out[9])
{
    epi__cv2d s00 = { 0.0, 0.0 }, s01 = s00, s02 = s00, s10 = s00, s11 = s00, s12 = s00, s20 = s00, s21 = s00,
              s22 = s00, a0, a1, a2, b0, b1, b2;
    int k;
    /* not unrolled: gcc's full unrolling hoists every load of the block
     * and spills the sums */
#pragma GCC unroll 1
    for (k = 0; k < EPI__CB; k += 2) {
        /* the columns held, the rows one at a time: 9 sums, 3 columns and
         * a row fit the 16 vector registers of SSE2 */
        memcpy(&b0, c0 + k, sizeof b0);
        memcpy(&b1, c1 + k, sizeof b1);
        memcpy(&b2, c2 + k, sizeof b2);
        memcpy(&a0, r0 + k, sizeof a0);
        s00 += a0 * b0;
        s01 += a0 * b1;
        s02 += a0 * b2;
        memcpy(&a1, r1 + k, sizeof a1);
        s10 += a1 * b0;
        s11 += a1 * b1;
        s12 += a1 * b2;
        memcpy(&a2, r2 + k, sizeof a2);
        s20 += a2 * b0;
        s21 += a2 * b1;
        s22 += a2 * b2;
    }
    out[0] += s00[0] + s00[1];
    out[1] += s01[0] + s01[1];
    out[2] += s02[0] + s02[1];
    out[3] += s10[0] + s10[1];
    out[4] += s11[0] + s11[1];
    out[5] += s12[0] + s12[1];
    out[6] += s20[0] + s20[1];
    out[7] += s21[0] + s21[1];
    out[8] += s22[0] + s22[1];
}

/* the upper triangle of a diagonal tile (r = c): out[0, 1, 2, 4, 5, 8] */
static void epi__tile3_upper(const double *r0, const double *r1, const double *r2, const double *c0,
                             const double *c1, const double *c2, double out[9])
{
    epi__cv2d s00 = { 0.0, 0.0 }, s01 = s00, s02 = s00, s11 = s00, s12 = s00, s22 = s00, a0, a1, a2, b0, b1, b2;
    int k;
#pragma GCC unroll 1
    for (k = 0; k < EPI__CB; k += 2) {
        memcpy(&b0, c0 + k, sizeof b0);
        memcpy(&b1, c1 + k, sizeof b1);
        memcpy(&b2, c2 + k, sizeof b2);
        memcpy(&a0, r0 + k, sizeof a0);
        s00 += a0 * b0;
        s01 += a0 * b1;
        s02 += a0 * b2;
        memcpy(&a1, r1 + k, sizeof a1);
        s11 += a1 * b1;
        s12 += a1 * b2;
        memcpy(&a2, r2 + k, sizeof a2);
        s22 += a2 * b2;
    }
    out[0] += s00[0] + s00[1];
    out[1] += s01[0] + s01[1];
    out[2] += s02[0] + s02[1];
    out[4] += s11[0] + s11[1];
    out[5] += s12[0] + s12[1];
    out[8] += s22[0] + s22[1];
}

/* out += sum c (x^2, x y, x, y^2, y) over the block, x = h1, y = h2 */
static void epi__v0_sums5(const double *c, const double *h1, const double *h2, double out[5])
{
    epi__cv2d s0 = { 0.0, 0.0 }, s1 = s0, s2 = s0, s3 = s0, s4 = s0, cv, x, y, cx, cy;
    int k;
#pragma GCC unroll 1
    for (k = 0; k < EPI__CB; k += 2) {
        memcpy(&cv, c + k, sizeof cv);
        memcpy(&x, h1 + k, sizeof x);
        memcpy(&y, h2 + k, sizeof y);
        cx = cv * x;
        cy = cv * y;
        s0 += cx * x;
        s1 += cx * y;
        s2 += cx;
        s3 += cy * y;
        s4 += cy;
    }
    out[0] += s0[0] + s0[1];
    out[1] += s1[0] + s1[1];
    out[2] += s2[0] + s2[1];
    out[3] += s3[0] + s3[1];
    out[4] += s4[0] + s4[1];
}
#else
static void epi__tile3(const double *r0, const double *r1, const double *r2, const double *c0, const double *c1,
                       const double *c2, double out[9])
{
    const double *r[3] = { r0, r1, r2 }, *c[3] = { c0, c1, c2 };
    double s[9][2] = { { 0.0 } };
    int i, j, k;
    for (k = 0; k < EPI__CB; k += 2)
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                s[3 * i + j][0] += r[i][k] * c[j][k];
                s[3 * i + j][1] += r[i][k + 1] * c[j][k + 1];
            }
    for (i = 0; i < 9; i++)
        out[i] += s[i][0] + s[i][1];
}
static void epi__tile3_upper(const double *r0, const double *r1, const double *r2, const double *c0,
                             const double *c1, const double *c2, double out[9])
{
    double t[9] = { 0.0 };
    epi__tile3(r0, r1, r2, c0, c1, c2, t);
    out[0] += t[0];
    out[1] += t[1];
    out[2] += t[2];
    out[4] += t[4];
    out[5] += t[5];
    out[8] += t[8];
}
static void epi__v0_sums5(const double *c, const double *h1, const double *h2, double out[5])
{
    double s[5][2] = { { 0.0 } };
    int k, l;
    for (k = 0; k < EPI__CB; k += 2)
        for (l = 0; l < 2; l++) {
            const double cx = c[k + l] * h1[k + l], cy = c[k + l] * h2[k + l];
            s[0][l] += cx * h1[k + l];
            s[1][l] += cx * h2[k + l];
            s[2][l] += cx;
            s[3][l] += cy * h2[k + l];
            s[4][l] += cy;
        }
    for (k = 0; k < 5; k++)
        out[k] += s[k][0] + s[k][1];
}
#endif

/* The tiles (row block, column block) of the upper triangle of 3 x 3 blocks. */
static const unsigned char epi__tile_rb[6] = { 0, 0, 0, 1, 1, 2 };
static const unsigned char epi__tile_cb[6] = { 0, 1, 2, 1, 2, 2 };

/* The corrections of the block: gather from the 4n array (slot k < nb) */
static void epi__cblock_load(const epi__data *d, const double *tilde, size_t i0, size_t nb, epi__cblock *B)
{
    const double *t = tilde + 4 * i0;
    int k;
    epi__lanes_load(d, i0, nb, B->ax, B->ay, B->bx, B->by, B->w);
    for (k = 0; k < EPI__CB; k++) {
        const size_t i = (size_t)k < nb ? (size_t)k : 0;
        B->t[0][k] = t[4 * i];
        B->t[1][k] = t[4 * i + 1];
        B->t[2][k] = t[4 * i + 2];
        B->t[3][k] = t[4 * i + 3];
    }
}

/* At slot k with the corrections t: x^ = x - t into B->hx.., and the
 * rows s0, s1, s2 of U b^ and g0, g1 of U^T a^; returns
 * q = (u, V0[xi^] u) (rows 1-2 only, eq. 99's direction) and *e = (u, xi^)
 * = a^T U b^ + ta^T U b^ + a^^T U tb (the three terms of eq. 94). */
static inline double epi__cslot_eval(const double v[9], double f0, epi__cblock *B, int k, const double t[4],
                                     double *e, double sg[4])
{
    const double x = B->ax[k] - t[0], y = B->ay[k] - t[1], xp = B->bx[k] - t[2], yp = B->by[k] - t[3];
    const double s0 = v[0] * xp + v[1] * yp + v[2] * f0, s1 = v[3] * xp + v[4] * yp + v[5] * f0;
    const double s2 = v[6] * xp + v[7] * yp + v[8] * f0;
    const double g0 = v[0] * x + v[3] * y + v[6] * f0, g1 = v[1] * x + v[4] * y + v[7] * f0;
    B->hx[k] = x;
    B->hy[k] = y;
    B->hxp[k] = xp;
    B->hyp[k] = yp;
    *e = B->ax[k] * s0 + B->ay[k] * s1 + f0 * s2 + g0 * t[2] + g1 * t[3];
    sg[0] = s0;
    sg[1] = s1;
    sg[2] = g0;
    sg[3] = g1;
    return s0 * s0 + s1 * s1 + g0 * g0 + g1 * g1;
}

/* The loops below divide by q without a test, so that they vectorise (a
 * comparison in the loop keeps gcc from vectorising it under its default
 * -ftrapping-math); the rare slots where q vanishes are set afterwards. */

/* eq. (99) for the corrections in B->t: x~ <- (u, xi^) / (u, V0 u)
 * (F b^, F^T a^) rows 1-2, and Ek = |x~|^2 (0 in unused slots); x~ = 0
 * where (u, V0 u) vanishes (x^ at the epipoles: no direction of
 * correction) */
static void epi__cblock_correct(const double v[9], double f0, epi__cblock *B, double *Ek)
{
    int k;
    for (k = 0; k < EPI__CB; k++) {
        const double t[4] = { B->t[0][k], B->t[1][k], B->t[2][k], B->t[3][k] };
        double e, sg[4];
        const double q = epi__cslot_eval(v, f0, B, k, t, &e, sg);
        const double s = e / q;
        const double t0 = s * sg[0], t1 = s * sg[1], t2 = s * sg[2], t3 = s * sg[3];
        B->q[k] = q;
        B->t[0][k] = t0;
        B->t[1][k] = t1;
        B->t[2][k] = t2;
        B->t[3][k] = t3;
        Ek[k] = B->w[k] * (t0 * t0 + t1 * t1 + t2 * t2 + t3 * t3);
    }
    for (k = 0; k < EPI__CB; k++)
        if (!(B->q[k] > 0.0)) {
            B->t[0][k] = B->t[1][k] = B->t[2][k] = B->t[3][k] = 0.0;
            Ek[k] = 0.0;
        }
}

/* At the corrections in B->t: x^, the weights of eq. (21) (B->w, and the
 * weighted carriers B->wxi), c of L = sum c V0[xi^] and the carriers xi^
 * (B->xi; row 8, f0^2, is set by the caller); returns nonzero when some
 * (u, V0 u) of the nb used slots vanishes */
static int epi__cblock_carriers(const double v[9], double f0, epi__cblock *B, size_t nb, double *c)
{
    int k, r, bad = 0;
    for (k = 0; k < EPI__CB; k++) {
        const double t[4] = { B->t[0][k], B->t[1][k], B->t[2][k], B->t[3][k] };
        const double x = B->ax[k], y = B->ay[k], xp = B->bx[k], yp = B->by[k];
        double e, sg[4];
        const double q = epi__cslot_eval(v, f0, B, k, t, &e, sg);
        const double wk = B->w[k] / q;
        const double xi0 = x * xp - t[0] * t[2], xi1 = x * yp - t[0] * t[3], xi2 = f0 * x;
        const double xi3 = y * xp - t[1] * t[2], xi4 = y * yp - t[1] * t[3], xi5 = f0 * y;
        const double xi6 = f0 * xp, xi7 = f0 * yp;
        B->q[k] = q;
        B->w[k] = wk;
        c[k] = e * e * wk * wk;
        B->xi[0][k] = xi0;
        B->xi[1][k] = xi1;
        B->xi[2][k] = xi2;
        B->xi[3][k] = xi3;
        B->xi[4][k] = xi4;
        B->xi[5][k] = xi5;
        B->xi[6][k] = xi6;
        B->xi[7][k] = xi7;
        B->wxi[0][k] = wk * xi0;
        B->wxi[1][k] = wk * xi1;
        B->wxi[2][k] = wk * xi2;
        B->wxi[3][k] = wk * xi3;
        B->wxi[4][k] = wk * xi4;
        B->wxi[5][k] = wk * xi5;
        B->wxi[6][k] = wk * xi6;
        B->wxi[7][k] = wk * xi7;
        B->wxi[8][k] = wk * B->xi[8][k];
    }
    for (k = 0; k < EPI__CB; k++)
        if (!(B->q[k] > 0.0)) {
            bad |= (size_t)k < nb;
            B->w[k] = c[k] = 0.0;
            for (r = 0; r < 9; r++)
                B->wxi[r][k] = 0.0;
        }
    return bad;
}

epi_status epi__gs_pass(const epi__data *d, const double u[9], double *tilde, double M[81], double L[81],
                        double *E_out)
{
    epi__cblock B;
    double Mt[6][9] = { { 0 } }, Sa[5] = { 0 }, Sb[5] = { 0 }, sum_c = 0.0, sumE = 0.0, v[9];
    const double f0 = d->fr.f0;
    size_t i0;
    int bad = 0, tl, i, j;
    memcpy(v, u, sizeof v); /* a local copy: stores into B could alias u for all the compiler knows */
    for (tl = 0; tl < EPI__CB; tl++)
        B.xi[8][tl] = f0 * f0;
    for (i0 = 0; i0 < d->n; i0 += EPI__CB) {
        const size_t nb = d->n - i0 < EPI__CB ? d->n - i0 : EPI__CB;
        double Ek[EPI__CB], c[EPI__CB];
        int k;
        epi__cblock_load(d, tilde, i0, nb, &B);
        epi__cblock_correct(v, f0, &B, Ek);
        for (k = 0; k < (int)nb; k++) {
            double *t = tilde + 4 * (i0 + (size_t)k);
            t[0] = B.t[0][k];
            t[1] = B.t[1][k];
            t[2] = B.t[2][k];
            t[3] = B.t[3][k];
        }
        sumE += epi__lanes_sum(Ek);
        /* eq. (21) at u for xi^ at the new x^ */
        bad |= epi__cblock_carriers(v, f0, &B, nb, c);
        for (tl = 0; tl < 6; tl++) {
            const int a = 3 * epi__tile_rb[tl], b = 3 * epi__tile_cb[tl];
            if (a == b)
                epi__tile3_upper(B.wxi[a], B.wxi[a + 1], B.wxi[a + 2], B.xi[b], B.xi[b + 1], B.xi[b + 2], Mt[tl]);
            else
                epi__tile3(B.wxi[a], B.wxi[a + 1], B.wxi[a + 2], B.xi[b], B.xi[b + 1], B.xi[b + 2], Mt[tl]);
        }
        /* sum c (x^2, x y, x, y^2, y) of x^, and the same of x^' */
        epi__v0_sums5(c, B.hx, B.hy, Sa);
        epi__v0_sums5(c, B.hxp, B.hyp, Sb);
        sum_c += epi__lanes_sum(c);
    }
    if (bad || !isfinite(sumE))
        return EPI_E_NUMERICAL;
    for (tl = 0; tl < 6; tl++) {
        const int a = 3 * epi__tile_rb[tl], b = 3 * epi__tile_cb[tl];
        for (i = 0; i < 3; i++) /* a diagonal tile: its upper triangle */
            for (j = a == b ? i : 0; j < 3; j++)
                M[9 * (a + i) + b + j] = M[9 * (b + j) + a + i] = Mt[tl][3 * i + j];
    }
    memset(L, 0, 81 * sizeof(double));
    epi__v0_from_sums(Sa, Sb, sum_c, f0, L);
    *E_out = sumE;
    return epi__all_finite(M, 81) ? EPI_OK : EPI_E_NUMERICAL;
}
