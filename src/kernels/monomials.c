/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The moment matrices of uncorrected data through the Kronecker structure
 * of the carrier: xi = a (x) b with a = (x, y, f0), b = (x', y', f0)
 * (000 eq. 4; xi_{3i+k} = a_i b_k), so xi xi^T = (a a^T) (x) (b b^T). The
 * distinct entries of a a^T are f0 powers times the six monomials
 * (x^2, x y, x, y^2, y, 1), those of b b^T the same in x', y', and every
 * sum w xi xi^T is fixed by the 36 sums C = sum w m_a m_b^T: 25
 * multiply-adds and 11 additions per point instead of the 45 products of
 * the 9 carrier entries (bench/breakdown prints the cost of each pass
 * beside its floor). The same monomials give the sums of V0[xi] (eq. 9).
 *
 * Points go through in blocks of EPI__MBLOCK, one array per quantity, so
 * that each sum is a dot product of two rows that gcc vectorises at -O2
 * without -march flags. The slots of a short last block hold a copy of its
 * first point with weight 0, which adds exact zeros. The order of the
 * additions is fixed: results depend on the data only.
 */
#include "kernels.h"

#define EPI__MBLOCK EPI__LANES

typedef struct epi__mblock {
    double ax[EPI__MBLOCK], ay[EPI__MBLOCK], bx[EPI__MBLOCK], by[EPI__MBLOCK];
    double ma[5][EPI__MBLOCK], mb[5][EPI__MBLOCK]; /* x^2, x y, x, y^2, y and the same in x', y' */
    double w[EPI__MBLOCK];                        /* 1, 0 in unused slots */
} epi__mblock;

static void epi__mblock_load(const epi__data *d, size_t i0, size_t nb, epi__mblock *B)
{
    int k;
    epi__lanes_load(d, i0, nb, B->ax, B->ay, B->bx, B->by, B->w);
    for (k = 0; k < EPI__MBLOCK; k++) {
        const double x = B->ax[k], y = B->ay[k], xp = B->bx[k], yp = B->by[k];
        B->ma[0][k] = x * x;
        B->ma[1][k] = x * y;
        B->ma[2][k] = x;
        B->ma[3][k] = y * y;
        B->ma[4][k] = y;
        B->mb[0][k] = xp * xp;
        B->mb[1][k] = xp * yp;
        B->mb[2][k] = xp;
        B->mb[3][k] = yp * yp;
        B->mb[4][k] = yp;
    }
}

/* out[j] += sum_k r_k m_j,k (j < 5) and out[5] += sum_k r_k over the block:
 * one row of C, in two lanes (even and odd k). The row r_k is loaded once
 * for six sums (a dot product per entry would load two operands per
 * multiply-add). With gcc and clang the lanes are one 2-wide vector (SSE2
 * on x86-64, NEON on arm64: no -march flag needed); elsewhere they are two
 * scalars, added in the same order. */
#if defined(__GNUC__) && !defined(EPI_NO_VECTOR_EXT)
typedef double epi__v2d __attribute__((vector_size(16)));
static void epi__mblock_row(const double *r, const double m[5][EPI__MBLOCK], double out[6])
{
    /* six named accumulators: at -O2 gcc keeps them in registers only when
     * the loop over j is written out */
    epi__v2d s0 = { 0.0, 0.0 }, s1 = s0, s2 = s0, s3 = s0, s4 = s0, s5 = s0, rv, m0, m1, m2, m3, m4;
    int k;
    for (k = 0; k < EPI__MBLOCK; k += 2) {
        memcpy(&rv, r + k, sizeof rv);
        memcpy(&m0, m[0] + k, sizeof m0);
        memcpy(&m1, m[1] + k, sizeof m1);
        memcpy(&m2, m[2] + k, sizeof m2);
        memcpy(&m3, m[3] + k, sizeof m3);
        memcpy(&m4, m[4] + k, sizeof m4);
        s0 += rv * m0;
        s1 += rv * m1;
        s2 += rv * m2;
        s3 += rv * m3;
        s4 += rv * m4;
        s5 += rv;
    }
    out[0] += s0[0] + s0[1];
    out[1] += s1[0] + s1[1];
    out[2] += s2[0] + s2[1];
    out[3] += s3[0] + s3[1];
    out[4] += s4[0] + s4[1];
    out[5] += s5[0] + s5[1];
}
#else
static void epi__mblock_row(const double *r, const double m[5][EPI__MBLOCK], double out[6])
{
    double s[6][2] = { { 0.0, 0.0 }, { 0.0, 0.0 }, { 0.0, 0.0 }, { 0.0, 0.0 }, { 0.0, 0.0 }, { 0.0, 0.0 } };
    int j, k;
    for (k = 0; k < EPI__MBLOCK; k += 2) {
        for (j = 0; j < 5; j++) {
            s[j][0] += r[k] * m[j][k];
            s[j][1] += r[k + 1] * m[j][k + 1];
        }
        s[5][0] += r[k];
        s[5][1] += r[k + 1];
    }
    for (j = 0; j < 6; j++)
        out[j] += s[j][0] + s[j][1];
}
#endif

/* C (6 x 6, row-major) += sum_k w_k m_a m_b^T over the block; w is 0 in unused slots */
static void epi__mblock_sums(const epi__mblock *B, const double *w, double C[36])
{
    double wa[5][EPI__MBLOCK];
    int i, k;
    for (i = 0; i < 5; i++)
        for (k = 0; k < EPI__MBLOCK; k++)
            wa[i][k] = w[k] * B->ma[i][k];
    for (i = 0; i < 5; i++)
        epi__mblock_row(wa[i], B->mb, C + 6 * i);
    epi__mblock_row(w, B->mb, C + 30);
}

static inline size_t epi__mblock_len(size_t n, size_t i0) { return n - i0 < EPI__MBLOCK ? n - i0 : EPI__MBLOCK; }

void epi__accum_monomials(const epi__data *d, double C[36])
{
    epi__mblock B;
    size_t i0;
    memset(C, 0, 36 * sizeof(double));
    for (i0 = 0; i0 < d->n; i0 += EPI__MBLOCK) {
        epi__mblock_load(d, i0, epi__mblock_len(d->n, i0), &B);
        epi__mblock_sums(&B, B.w, C);
    }
}

/* the monomial of a_i a_j (a = (x, y, f0)) and its power of f0 */
static const unsigned char epi__mono_of[3][3] = { { 0, 1, 2 }, { 1, 3, 4 }, { 2, 4, 5 } };
static const unsigned char epi__f0pow_of[3][3] = { { 0, 0, 1 }, { 0, 0, 1 }, { 1, 1, 2 } };

void epi__moment_from_monomials(const double C[36], double f0, double M[81])
{
    const double p[5] = { 1.0, f0, f0 * f0, f0 * f0 * f0, f0 * f0 * f0 * f0 };
    int i, j, k, l;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++)
                    M[9 * (3 * i + k) + 3 * j + l] =
                        p[epi__f0pow_of[i][j] + epi__f0pow_of[k][l]] *
                        C[6 * epi__mono_of[i][j] + epi__mono_of[k][l]];
}

void epi__taubin_from_monomials(const double C[36], double f0, double M8[64], double N8[64], double zbar[8])
{
    double S[81], N9[81] = { 0 }, Sa[5], Sb[5];
    const double n = C[35], f02 = f0 * f0;
    int r, c;
    epi__moment_from_monomials(C, f0, S);
    for (r = 0; r < 8; r++) /* eq. (45): z bar = sum z / n, z_r xi_9 = f0^2 z_r */
        zbar[r] = S[9 * r + 8] / (f02 * n);
    for (r = 0; r < 8; r++) /* eq. (44): sum (z - z bar)(z - z bar)^T = sum z z^T - n z bar z bar^T */
        for (c = 0; c < 8; c++)
            M8[8 * r + c] = S[9 * r + c] - n * zbar[r] * zbar[c];
    for (r = 0; r < 5; r++) {
        Sa[r] = C[6 * r + 5];
        Sb[r] = C[30 + r];
    }
    epi__v0_from_sums(Sa, Sb, n, f0, N9);
    for (r = 0; r < 8; r++)
        for (c = 0; c < 8; c++)
            N8[8 * r + c] = N9[9 * r + c];
}

static epi_status epi__accum_ml_kron(const epi__data *d, const double u[9], double M[81], double L[81], double *J)
{
    epi__mblock B;
    double C[36] = { 0 }, Sa[5] = { 0 }, Sb[5] = { 0 }, sum_c = 0.0, sumJ = 0.0, v[9];
    const double f0 = d->fr.f0;
    size_t i0;
    int bad = 0, m;
    memcpy(v, u, sizeof v); /* a local copy: stores into B could alias u for all the compiler knows */
    for (i0 = 0; i0 < d->n; i0 += EPI__MBLOCK) {
        const size_t nb = epi__mblock_len(d->n, i0);
        double w[EPI__MBLOCK], ej[EPI__MBLOCK], c[EPI__MBLOCK], qk[EPI__MBLOCK];
        int k;
        epi__mblock_load(d, i0, nb, &B);
        for (k = 0; k < EPI__MBLOCK; k++) {
            /* e = (u, xi) = a^T U b, q = (u, V0 u) as epi__v0_quad, weight
             * 1 / q: eq. (21); written out, and without a test of q (which
             * keeps gcc from vectorising the loop under its default
             * -ftrapping-math), so that the loop vectorises */
            const double x = B.ax[k], y = B.ay[k], xp = B.bx[k], yp = B.by[k];
            const double r0 = v[0] * xp + v[1] * yp + v[2] * f0, r1 = v[3] * xp + v[4] * yp + v[5] * f0;
            const double r2 = v[6] * xp + v[7] * yp + v[8] * f0;
            const double c0 = v[0] * x + v[3] * y + v[6] * f0, c1 = v[1] * x + v[4] * y + v[7] * f0;
            const double q = r0 * r0 + r1 * r1 + c0 * c0 + c1 * c1;
            const double e = x * r0 + y * r1 + f0 * r2;
            const double wk = B.w[k] / q;
            qk[k] = q;
            w[k] = wk;
            ej[k] = e * e * wk;
            c[k] = ej[k] * wk; /* eq. (21), L = sum c V0[xi] */
        }
        for (k = 0; k < EPI__MBLOCK; k++)
            if (!(qk[k] > 0.0)) { /* a vanishing weight: no result (an unused slot copies slot 0) */
                bad |= (size_t)k < nb;
                w[k] = ej[k] = c[k] = 0.0;
            }
        sumJ += epi__lanes_sum(ej);
        if (L != NULL) {
            double ra[6] = { 0 }, rb[6] = { 0 };
            epi__mblock_row(c, (const double(*)[EPI__MBLOCK])B.ma, ra);
            epi__mblock_row(c, (const double(*)[EPI__MBLOCK])B.mb, rb);
            for (m = 0; m < 5; m++) {
                Sa[m] += ra[m];
                Sb[m] += rb[m];
            }
            sum_c += ra[5];
        }
        if (M != NULL)
            epi__mblock_sums(&B, w, C); /* eq. (21), M */
    }
    if (bad)
        return EPI_E_NUMERICAL;
    if (M != NULL)
        epi__moment_from_monomials(C, f0, M);
    if (L != NULL) {
        memset(L, 0, 81 * sizeof(double));
        epi__v0_from_sums(Sa, Sb, sum_c, f0, L);
    }
    if (J != NULL)
        *J = sumJ;
    return isfinite(sumJ) ? EPI_OK : EPI_E_NUMERICAL;
}

/* Defined here, not in carrier.c, so that neither path is inlined into the
 * other: their block buffers would then share one stack frame (the stack
 * budget of tests/stack counts the deepest chain). */
epi_status epi__accum_ml(const epi__data *d, const double u[9], double M[81], double L[81], double *J)
{
    if (d->tilde == NULL) /* the carriers are Kronecker products */
        return epi__accum_ml_kron(d, u, M, L, J);
    return epi__accum_ml_carriers(d, u, M, L, J);
}
