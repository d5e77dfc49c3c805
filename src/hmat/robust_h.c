/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Robust homography estimation: 4-point samples (the DLT through four
 * points, rejected when three of them are collinear in either image),
 * scored by the Sampson distance of every correspondence (RANSAC: the
 * count within the threshold t; MSAC and LO-RANSAC: sum min(d^2, t^2)),
 * the number of trials adapted to the confidence asked for. LO-RANSAC
 * refits each new best sample on its inliers (DLT and FNS) and keeps the
 * refit when it scores better. The handle then refits the configured
 * method on the inliers (hmat_handle.c).
 * scratch: 4n doubles.
 */
#include "hmat.h"

size_t epi__hmat_classify(const epi__data *d, const double h[9], double threshold, unsigned char *mask)
{
    const double t2 = threshold * threshold;
    size_t i, c = 0;
    for (i = 0; i < d->n; i++) {
        double a[3], b[3];
        epi__hmat_bases(d, NULL, i, a, b);
        mask[i] = epi__hmat_sampson(h, a, b) <= t2;
        c += mask[i];
    }
    return c;
}

size_t epi__hmat_subset(const epi__data *d, const unsigned char *mask, double *xs1, double *xs2, epi__data *out)
{
    size_t i, m = 0;
    for (i = 0; i < d->n; i++)
        if (mask[i]) {
            xs1[2 * m] = d->x1[2 * i];
            xs1[2 * m + 1] = d->x1[2 * i + 1];
            xs2[2 * m] = d->x2[2 * i];
            xs2[2 * m + 1] = d->x2[2 * i + 1];
            m++;
        }
    *out = *d;
    out->n = m;
    out->x1 = xs1;
    out->x2 = xs2;
    return m;
}

/* |det| of three points (twice the triangle's area) against the lengths of
 * its sides: collinear when the smallest height is below 1e-9 of them */
static int epi__collinear3(const double *p, const double *q, const double *r)
{
    double ux = q[0] - p[0], uy = q[1] - p[1], vx = r[0] - p[0], vy = r[1] - p[1];
    double area = fabs(ux * vy - uy * vx), l2 = ux * ux + uy * uy + vx * vx + vy * vy;
    return !(area > 1e-9 * l2);
}

static int epi__sample_degenerate(const double *x, const size_t idx[4])
{
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = i + 1; j < 4; j++)
            for (k = j + 1; k < 4; k++)
                if (epi__collinear3(x + 2 * idx[i], x + 2 * idx[j], x + 2 * idx[k]))
                    return 1;
    return 0;
}

static double epi__hmat_score(const epi__data *d, const double h[9], int kind, double t2, size_t *inl)
{
    double s = 0.0;
    size_t i, c = 0;
    for (i = 0; i < d->n; i++) {
        double a[3], b[3], e;
        epi__hmat_bases(d, NULL, i, a, b);
        e = epi__hmat_sampson(h, a, b);
        c += e <= t2;
        s += kind == EPI_HMAT_ROBUST_RANSAC ? (e <= t2 ? -1.0 : 0.0) : (e < t2 ? e : t2);
    }
    *inl = c;
    return s; /* lower is better */
}

/* DLT + FNS on the inliers of h (LO-RANSAC's local step); 0 on failure */
static int epi__hmat_local(const epi__data *d, const epi__hrobust_opts *o, double t2, double *scratch,
                           unsigned char *mask, double h_out[9])
{
    epi__data s;
    double h[9];
    int it, conv;
    size_t m = 0, i;
    for (i = 0; i < d->n; i++) {
        double a[3], b[3];
        epi__hmat_bases(d, NULL, i, a, b);
        mask[i] = epi__hmat_sampson(h_out, a, b) <= t2;
        m += mask[i];
    }
    if (m < 5)
        return 0;
    (void)epi__hmat_subset(d, mask, scratch, scratch + 2 * d->n, &s);
    if (epi__hmat_dlt(NULL, &s, h) < 0)
        return 0;
    if (o->refit_method != EPI_HMAT_METHOD_DLT && epi__hmat_fns(NULL, &s, NULL, h, &o->fit, &it, &conv) < 0)
        return 0;
    memcpy(h_out, h, sizeof h);
    return 1;
}

epi_status epi__hmat_robust(epi__msg *msg, const epi__data *d, const epi__hrobust_opts *o, uint64_t *rng,
                            unsigned char *mask, double h[9], epi__hrobust_result *res, double *scratch)
{
    const double t2 = o->threshold * o->threshold;
    double best = HUGE_VAL;
    long trial, limit = o->max_trials;
    size_t best_inl = 0;
    int found = 0;
    res->trials = 0;
    for (trial = 0; trial < limit; trial++) {
        size_t idx[4], inl, k;
        double q1[8], q2[8], hs[9], sc;
        epi__data s;
        epi__rng_distinct(rng, d->n, 4, idx);
        res->trials = trial + 1;
        if (epi__sample_degenerate(d->x1, idx) || epi__sample_degenerate(d->x2, idx))
            continue;
        for (k = 0; k < 4; k++) {
            q1[2 * k] = d->x1[2 * idx[k]];
            q1[2 * k + 1] = d->x1[2 * idx[k] + 1];
            q2[2 * k] = d->x2[2 * idx[k]];
            q2[2 * k + 1] = d->x2[2 * idx[k] + 1];
        }
        s = *d;
        s.n = 4;
        s.x1 = q1;
        s.x2 = q2;
        if (epi__hmat_dlt(NULL, &s, hs) < 0)
            continue;
        sc = epi__hmat_score(d, hs, o->kind, t2, &inl);
        if (!(sc < best))
            continue;
        if (o->kind == EPI_HMAT_ROBUST_LO_RANSAC) {
            double hl[9];
            size_t inl2;
            double sc2;
            memcpy(hl, hs, sizeof hl);
            if (epi__hmat_local(d, o, t2, scratch, mask, hl)) {
                sc2 = epi__hmat_score(d, hl, o->kind, t2, &inl2);
                if (sc2 < sc) {
                    memcpy(hs, hl, sizeof hs);
                    sc = sc2;
                    inl = inl2;
                }
            }
        }
        best = sc;
        best_inl = inl;
        memcpy(h, hs, 9 * sizeof(double));
        found = 1;
        if (o->adaptive) {
            double need = epi__trials_needed(o->confidence, (double)inl / (double)d->n, 4);
            if (need < (double)limit)
                limit = need < 1.0 ? 1 : (long)need;
        }
    }
    EPI_FAIL_IF(!found, msg, EPI_E_DEGENERATE, "no sample of 4 correspondences gave a homography in %ld trials",
                res->trials);
    res->score = o->kind == EPI_HMAT_ROBUST_RANSAC ? -best : best;
    res->inliers = epi__hmat_classify(d, h, o->threshold, mask);
    (void)best_inl;
    return EPI_OK;
}
