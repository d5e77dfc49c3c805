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
    double q[EPI__CB], e[EPI__CB];                                 /* (u, V0[xi^] u), (u, xi^) */
    double r0[EPI__CB], r1[EPI__CB], c0[EPI__CB], c1[EPI__CB];     /* rows 1-2 of F b^ and F^T a^ */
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
#endif

/* sum_k a_k b_k over a block, in two interleaved partial sums */
static inline double epi__cdot(const double *a, const double *b)
{
    double s0 = 0.0, s1 = 0.0;
    int k;
    for (k = 0; k < EPI__CB; k += 2) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
    }
    return s0 + s1;
}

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

/* For the corrections in B->t: x^, (u, V0[xi^] u), the rows r0, r1 of
 * F b^ and c0, c1 of F^T a^ (eq. 99's direction), and e = (u, xi^). All
 * in the block (one object: the compiler sees that the rows do not
 * overlap, and vectorises the loop). */
static void epi__cblock_eval(const double v[9], double f0, epi__cblock *B)
{
    int k;
    for (k = 0; k < EPI__CB; k++) {
        const double t0 = B->t[0][k], t1 = B->t[1][k], t2 = B->t[2][k], t3 = B->t[3][k];
        const double x = B->ax[k] - t0, y = B->ay[k] - t1, xp = B->bx[k] - t2, yp = B->by[k] - t3;
        const double s0 = v[0] * xp + v[1] * yp + v[2] * f0, s1 = v[3] * xp + v[4] * yp + v[5] * f0;
        const double s2 = v[6] * xp + v[7] * yp + v[8] * f0;
        const double g0 = v[0] * x + v[3] * y + v[6] * f0, g1 = v[1] * x + v[4] * y + v[7] * f0;
        B->hx[k] = x;
        B->hy[k] = y;
        B->hxp[k] = xp;
        B->hyp[k] = yp;
        B->q[k] = s0 * s0 + s1 * s1 + g0 * g0 + g1 * g1;
        /* a^T U b^ + ta^T U b^ + a^^T U tb, the three terms of (u, xi^) */
        B->e[k] = B->ax[k] * s0 + B->ay[k] * s1 + f0 * s2 + g0 * t2 + g1 * t3;
        B->r0[k] = s0;
        B->r1[k] = s1;
        B->c0[k] = g0;
        B->c1[k] = g1;
    }
}

/* The loops below divide by q without a test, so that they vectorise (a
 * comparison in the loop keeps gcc from vectorising it under its default
 * -ftrapping-math); the rare slots where q vanishes are set afterwards,
 * here: x~ = 0 and no weight. */
static void epi__cblock_fix(epi__cblock *B, double *out)
{
    int k;
    for (k = 0; k < EPI__CB; k++)
        if (!(B->q[k] > 0.0)) {
            B->t[0][k] = B->t[1][k] = B->t[2][k] = B->t[3][k] = 0.0;
            out[k] = 0.0;
        }
}

/* eq. (99): x~ <- (u, xi^) / (u, V0 u) (F b^, F^T a^) rows 1-2, 0 where
 * (u, V0 u) vanishes (x^ at the epipoles: no direction of correction);
 * Ek = |x~|^2 (0 in unused slots) */
static void epi__cblock_correct(epi__cblock *B, double *Ek)
{
    int k;
    for (k = 0; k < EPI__CB; k++) {
        const double s = B->e[k] / B->q[k];
        const double t0 = s * B->r0[k], t1 = s * B->r1[k], t2 = s * B->c0[k], t3 = s * B->c1[k];
        B->t[0][k] = t0;
        B->t[1][k] = t1;
        B->t[2][k] = t2;
        B->t[3][k] = t3;
        Ek[k] = B->w[k] * (t0 * t0 + t1 * t1 + t2 * t2 + t3 * t3);
    }
    epi__cblock_fix(B, Ek);
}

/* the weights of eq. (21), c of L = sum c V0[xi^] and the carriers xi^ at
 * the corrections in B->t (after epi__cblock_eval); returns nonzero when
 * some (u, V0 u) of the nb used slots vanishes */
static int epi__cblock_carriers(epi__cblock *B, double f0, size_t nb, double *c)
{
    const double f02 = f0 * f0;
    int k, r, bad = 0;
    for (k = 0; k < EPI__CB; k++) {
        const double wk = B->w[k] / B->q[k];
        const double t0 = B->t[0][k], t1 = B->t[1][k], t2 = B->t[2][k], t3 = B->t[3][k];
        const double x = B->ax[k], y = B->ay[k], xp = B->bx[k], yp = B->by[k];
        B->w[k] = wk;
        c[k] = B->e[k] * B->e[k] * wk * wk;
        B->xi[0][k] = x * xp - t0 * t2;
        B->xi[1][k] = x * yp - t0 * t3;
        B->xi[2][k] = f0 * x;
        B->xi[3][k] = y * xp - t1 * t2;
        B->xi[4][k] = y * yp - t1 * t3;
        B->xi[5][k] = f0 * y;
        B->xi[6][k] = f0 * xp;
        B->xi[7][k] = f0 * yp;
        B->xi[8][k] = f02;
    }
    for (k = 0; k < EPI__CB; k++)
        if (!(B->q[k] > 0.0)) {
            bad |= (size_t)k < nb;
            B->w[k] = c[k] = 0.0;
        }
    for (r = 0; r < 9; r++)
        for (k = 0; k < EPI__CB; k++)
            B->wxi[r][k] = B->w[k] * B->xi[r][k];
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
    for (i0 = 0; i0 < d->n; i0 += EPI__CB) {
        const size_t nb = d->n - i0 < EPI__CB ? d->n - i0 : EPI__CB;
        double Ek[EPI__CB], c[EPI__CB];
        int k;
        epi__cblock_load(d, tilde, i0, nb, &B);
        epi__cblock_eval(v, f0, &B);
        epi__cblock_correct(&B, Ek);
        for (k = 0; k < (int)nb; k++) {
            double *t = tilde + 4 * (i0 + (size_t)k);
            t[0] = B.t[0][k];
            t[1] = B.t[1][k];
            t[2] = B.t[2][k];
            t[3] = B.t[3][k];
        }
        sumE += epi__lanes_sum(Ek);
        /* eq. (21) at u for xi^ at the new x^ */
        epi__cblock_eval(v, f0, &B);
        bad |= epi__cblock_carriers(&B, f0, nb, c);
        for (tl = 0; tl < 6; tl++) {
            const int a = 3 * epi__tile_rb[tl], b = 3 * epi__tile_cb[tl];
            epi__tile3(B.wxi[a], B.wxi[a + 1], B.wxi[a + 2], B.xi[b], B.xi[b + 1], B.xi[b + 2], Mt[tl]);
        }
        { /* sum c (x^2, x y, x, y^2, y) of x^, and the same of x^' */
            double cx[EPI__CB], cy[EPI__CB], cxp[EPI__CB], cyp[EPI__CB];
            for (k = 0; k < EPI__CB; k++) {
                cx[k] = c[k] * B.hx[k];
                cy[k] = c[k] * B.hy[k];
                cxp[k] = c[k] * B.hxp[k];
                cyp[k] = c[k] * B.hyp[k];
            }
            Sa[0] += epi__cdot(cx, B.hx);
            Sa[1] += epi__cdot(cx, B.hy);
            Sa[2] += epi__lanes_sum(cx);
            Sa[3] += epi__cdot(cy, B.hy);
            Sa[4] += epi__lanes_sum(cy);
            Sb[0] += epi__cdot(cxp, B.hxp);
            Sb[1] += epi__cdot(cxp, B.hyp);
            Sb[2] += epi__lanes_sum(cxp);
            Sb[3] += epi__cdot(cyp, B.hyp);
            Sb[4] += epi__lanes_sum(cyp);
            sum_c += epi__lanes_sum(c);
        }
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
