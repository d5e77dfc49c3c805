/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Degeneracy guard (DEGENSAC, Chum, Werner & Matas 2005): when five or more
 * of the seven sample points lie on one plane, the sample's F is consistent
 * with that plane and any two further points, and is wrong. Each candidate
 * is tested: from F and three sample points the homography of their plane
 * compatible with F is H = [e']x F - e' (M^-1 b)^T (M the three points of
 * image 1, b_i = (x'_i x A x_i).(x'_i x e') / |x'_i x e'|^2, A = [e']x F);
 * five triplets of the sample are enough, since every 5-subset of 7
 * contains one. If H explains >= 5 of the 7 points, F is searched again as
 * [e']x H with e' from two points off the plane (plane and parallax), and
 * the better of the two goes on. Scenes dominated by one plane are then
 * flagged on the final inliers by the homography test of
 * homography_test.c (the caller's EPI_W_HOMOGRAPHY).
 */
#include <string.h>

#include "robust.h"

/* A projected point whose last coordinate is below this fraction of the
 * others is at infinity: no transfer distance. */
#define EPI__H_INFINITY 1e-12
/* |det M| of the three image-1 points below this: collinear, no plane */
#define EPI__COLLINEAR_DET 1e-12
/* a plane of the sample holds at least this many of its 7 points */
#define EPI__PLANE_MIN 5
/* plane-and-parallax samples per degenerate hypothesis, at most */
#define EPI__PP_MAX_TRIALS 1000
/* points of a plane-and-parallax sample: two off the plane */
#define EPI__PP_SAMPLE 2

/* the largest cross product of two columns of G is orthogonal to all three */
int epi__rs_epipole2(const double G[9], double e[3])
{
    double c[3][3], x[3][3], best = 0.0;
    int a, k, ib = -1;
    for (a = 0; a < 3; a++)
        for (k = 0; k < 3; k++)
            c[a][k] = G[3 * k + a];
    epi__cross3(c[0], c[1], x[0]);
    epi__cross3(c[0], c[2], x[1]);
    epi__cross3(c[1], c[2], x[2]);
    for (a = 0; a < 3; a++) {
        double v = epi__dot3(x[a], x[a]);
        if (v > best) {
            best = v;
            ib = a;
        }
    }
    if (ib < 0)
        return -1;
    memcpy(e, x[ib], sizeof x[ib]);
    return 0;
}

static void epi__skew(const double e[3], double S[9])
{
    S[0] = 0.0;   S[1] = -e[2]; S[2] = e[1];
    S[3] = e[2];  S[4] = 0.0;   S[5] = -e[0];
    S[6] = -e[1]; S[7] = e[0];  S[8] = 0.0;
}

/* squared transfer distance |x2 - H x1| in image 2 (normalised units) */
static double epi__rs_transfer2(const double H[9], const double *q)
{
    double p0 = H[0] * q[0] + H[1] * q[1] + H[2];
    double p1 = H[3] * q[0] + H[4] * q[1] + H[5];
    double p2 = H[6] * q[0] + H[7] * q[1] + H[8];
    if (!(fabs(p2) > EPI__H_INFINITY * (fabs(p0) + fabs(p1))))
        return HUGE_VAL;
    return epi__sq(p0 / p2 - q[2]) + epi__sq(p1 / p2 - q[3]);
}

/* The homography of the plane through the points idx[0..2] compatible
 * with G (Hartley & Zisserman, result 13.6): H = A - e' v^T with A = [e']x G
 * and M v = b, M the three points of image 1, b_k = (x'_k x A x_k).(x'_k x
 * e') / |x'_k x e'|^2. @return 0, or -1 for a collinear triplet. */
int epi__rs_compatible_h(const epi__rs *s, const double G[9], const size_t idx[3], double H[9])
{
    double e[3], S[9], A[9], M[9], b[3], v[3], det;
    int k, j;
    if (epi__rs_epipole2(G, e) < 0)
        return -1;
    epi__skew(e, S);
    epi__mat3_mul(S, G, A);
    for (k = 0; k < 3; k++) {
        const double *q = s->q + 4 * idx[k];
        double p1[3] = { q[0], q[1], 1.0 }, p2[3] = { q[2], q[3], 1.0 }, Ap[3], c1[3], c2[3], w;
        epi__matvec(3, A, p1, Ap);
        epi__cross3(p2, Ap, c1);
        epi__cross3(p2, e, c2);
        w = epi__dot3(c2, c2);
        if (!(w > 0.0))
            return -1;
        b[k] = epi__dot3(c1, c2) / w;
        memcpy(M + 3 * k, p1, sizeof p1);
    }
    det = epi__det3(M);
    if (!(fabs(det) > EPI__COLLINEAR_DET)) /* collinear triplet: no plane */
        return -1;
    for (j = 0; j < 3; j++) { /* v = M^-1 b by Cramer's rule */
        double Mj[9];
        memcpy(Mj, M, sizeof Mj);
        for (k = 0; k < 3; k++)
            Mj[3 * k + j] = b[k];
        v[j] = epi__det3(Mj) / det;
    }
    for (k = 0; k < 3; k++)
        for (j = 0; j < 3; j++)
            H[3 * k + j] = A[3 * k + j] - e[k] * v[j];
    return 0;
}

/* Is the sample H-degenerate for G? Then H_out is the plane's homography
 * and plane_out the three sample points it was built from. */
int epi__rs_h_degenerate(const epi__rs *s, const double G[9], const size_t smp[7], double H_out[9],
                         size_t plane_out[3])
{
    /* every 5-subset of {0..6} contains one of these triplets */
    static const int trip[5][3] = { { 0, 1, 2 }, { 3, 4, 5 }, { 0, 1, 6 }, { 3, 4, 6 }, { 2, 5, 6 } };
    int t, k;
    for (t = 0; t < 5; t++) {
        size_t idx[3];
        double H[9];
        int agree = 0;
        for (k = 0; k < 3; k++)
            idx[k] = smp[trip[t][k]];
        if (epi__rs_compatible_h(s, G, idx, H) < 0)
            continue;
        for (k = 0; k < EPI__RS_SAMPLE; k++)
            agree += epi__rs_transfer2(H, s->q + 4 * smp[k]) <= s->tH2;
        if (agree >= EPI__PLANE_MIN) {
            memcpy(H_out, H, sizeof H);
            memcpy(plane_out, idx, sizeof idx);
            return 1;
        }
    }
    return 0;
}

/* Plane and parallax: F = [e']x H with e' the meet of the lines through
 * H x_a and x'_a for two points a, b off the plane; the best such F goes
 * to c (c->score = HUGE_VAL on entry: it is kept however it compares with
 * the degenerate sample, which it is refined and compared with after). */
void epi__rs_plane_parallax(epi__rs *s, const double H[9], epi__rs_model *c)
{
    size_t i, noff = 0;
    double needed;
    long t, cap;
    for (i = 0; i < s->n; i++)
        if (epi__rs_transfer2(H, s->q + 4 * i) > s->tH2)
            s->off[noff++] = i;
    if (noff < 2)
        return;
    cap = s->o->max_trials < EPI__PP_MAX_TRIALS ? s->o->max_trials : EPI__PP_MAX_TRIALS;
    needed = (double)cap;
    for (t = 0; t < cap && (double)t < needed; t++) {
        size_t a = s->off[epi__rng_below(s->rng, noff)], b = s->off[epi__rng_below(s->rng, noff)];
        double la[3], lb[3], e[3], S[9], Gp[9], sc;
        size_t count;
        int k;
        if (a == b)
            continue;
        for (k = 0; k < 2; k++) {
            const double *q = s->q + 4 * (k == 0 ? a : b);
            double p1[3] = { q[0], q[1], 1.0 }, p2[3] = { q[2], q[3], 1.0 }, Hp[3];
            epi__matvec(3, H, p1, Hp);
            epi__cross3(Hp, p2, k == 0 ? la : lb);
        }
        epi__cross3(la, lb, e);
        if (!(epi__dot3(e, e) > 0.0))
            continue;
        epi__skew(e, S);
        epi__mat3_mul(S, H, Gp);
        if (!(epi__normalize9(Gp) > 0.0) || !epi__all_finite(Gp, 9))
            continue;
        {
            const size_t pair[2] = { a, b };
            if (!epi__rs_oriented(s, Gp, pair, 2))
                continue;
        }
        sc = epi__rs_screen(s, Gp, c->score, &count);
        if (sc < c->score) {
            double w;
            memcpy(c->G, Gp, sizeof Gp);
            c->score = sc;
            c->count = count;
            /* the good pairs are the inliers off the plane */
            w = ((double)c->count - (double)(s->n - noff)) / (double)noff;
            if (s->o->adaptive && w > 0.0)
                needed = epi__trials_needed(s->o->confidence, w > 1.0 ? 1.0 : w, EPI__PP_SAMPLE);
        }
    }
}
