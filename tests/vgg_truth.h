/* SPDX-License-Identifier: BSD-3-Clause */
/* The VGG ground truth shared by check_recon_vgg.c and
 * check_recon_vgg_robust.c: cameras split from P, the relative pose, a
 * pair with its tracks' world points, and a median. */
#ifndef EPI_TEST_VGG_TRUTH_H
#define EPI_TEST_VGG_TRUTH_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vgg.h"

typedef struct gt_cam {
    double K[9], R[9], t[3];
} gt_cam;

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* P (3x4, row-major) = lambda K [R | t], K upper triangular with positive
 * diagonal and K33 = 1, the sign of lambda chosen so that the world point
 * Xw has positive depth. RQ by Gram-Schmidt on the rows from the bottom.
 * @return 0, or -1 if R is not a proper rotation. */
static inline int gt_from_P(const double P[12], int mirror, const double Xw[3], gt_cam *c)
{
    double M[9], p4[3], lam, w, r1[3], r2[3], r3[3], det, X[3];
    int i;
    for (i = 0; i < 3; i++) {
        M[3 * i] = P[4 * i]; M[3 * i + 1] = P[4 * i + 1]; M[3 * i + 2] = P[4 * i + 2];
        p4[i] = P[4 * i + 3];
        X[i] = mirror ? -Xw[i] : Xw[i];
    }
    if (mirror)
        for (i = 0; i < 9; i++)
            M[i] = -M[i];
    w = dot3(M + 6, X) + p4[2];
    lam = sqrt(dot3(M + 6, M + 6)) * (w > 0 ? 1 : -1);
    for (i = 0; i < 9; i++)
        M[i] /= lam;
    for (i = 0; i < 3; i++)
        p4[i] /= lam;
    memset(c->K, 0, sizeof c->K);
    c->K[8] = 1;
    for (i = 0; i < 3; i++)
        r3[i] = M[6 + i];
    c->K[5] = dot3(M + 3, r3);
    for (i = 0; i < 3; i++)
        r2[i] = M[3 + i] - c->K[5] * r3[i];
    c->K[4] = sqrt(dot3(r2, r2));
    for (i = 0; i < 3; i++)
        r2[i] /= c->K[4];
    c->K[2] = dot3(M, r3);
    c->K[1] = dot3(M, r2);
    for (i = 0; i < 3; i++)
        r1[i] = M[i] - c->K[2] * r3[i] - c->K[1] * r2[i];
    c->K[0] = sqrt(dot3(r1, r1));
    for (i = 0; i < 3; i++) {
        r1[i] /= c->K[0];
        c->R[i] = r1[i]; c->R[3 + i] = r2[i]; c->R[6 + i] = r3[i];
    }
    c->t[2] = p4[2];
    c->t[1] = (p4[1] - c->K[5] * c->t[2]) / c->K[4];
    c->t[0] = (p4[0] - c->K[1] * c->t[1] - c->K[2] * c->t[2]) / c->K[0];
    det = r1[0] * (r2[1] * r3[2] - r2[2] * r3[1]) - r1[1] * (r2[0] * r3[2] - r2[2] * r3[0]) +
          r1[2] * (r2[0] * r3[1] - r2[1] * r3[0]);
    return det > 0 ? 0 : -1;
}

static inline double gt_focal(const gt_cam *c) { return sqrt(c->K[0] * c->K[4]); }

/* X2 = R X1 + t between the two ground-truth cameras, |t| = 1 */
static inline void gt_relative(const gt_cam *a, const gt_cam *b, double R[9], double t[3])
{
    int i, j, k;
    double n;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++)
                s += b->R[3 * i + k] * a->R[3 * j + k];
            R[3 * i + j] = s;
        }
    for (i = 0; i < 3; i++)
        t[i] = b->t[i] - dot3(R + 3 * i, a->t);
    n = sqrt(dot3(t, t));
    for (i = 0; i < 3; i++)
        t[i] /= n;
}

typedef struct pair_data {
    epi_vgg_pair p;
    gt_cam a, b;
    double Rg[9], tg[3], pp1[2], pp2[2], f1, f2;
    double *Xw; /* world points of the pair's tracks, 3n (mirrored for Model House) */
} pair_data;

static inline void load_pair(const char *set, int vi, int vj, pair_data *d)
{
    char dir[1024], err[512];
    double *P3 = NULL;
    size_t n3 = 0, i;
    int k, mirror = strstr(set, "house") != NULL;
    snprintf(dir, sizeof dir, "%s/%s", EPI_SHARED_DATA, set);
    ck_assert_msg(epi_vgg_load_pair(dir, vi, vj, &d->p, err, sizeof err) == 0, "%s", err);
    ck_assert_msg(d->p.has_P, "no camera matrices for %s", set);
    ck_assert_msg(epi_vgg_load_points3d(dir, &P3, &n3, err, sizeof err) == 0, "%s", err);
    d->Xw = (double *)malloc(3 * d->p.n * sizeof(double));
    ck_assert_ptr_nonnull(d->Xw);
    for (i = 0; i < d->p.n; i++) {
        ck_assert(d->p.track[i] < n3);
        for (k = 0; k < 3; k++)
            d->Xw[3 * i + k] = (mirror ? -1 : 1) * P3[3 * d->p.track[i] + k];
    }
    ck_assert_int_eq(gt_from_P(d->p.P1, mirror, P3 + 3 * d->p.track[0], &d->a), 0);
    ck_assert_int_eq(gt_from_P(d->p.P2, mirror, P3 + 3 * d->p.track[0], &d->b), 0);
    free(P3);
    gt_relative(&d->a, &d->b, d->Rg, d->tg);
    d->pp1[0] = d->a.K[2]; d->pp1[1] = d->a.K[5];
    d->pp2[0] = d->b.K[2]; d->pp2[1] = d->b.K[5];
    d->f1 = gt_focal(&d->a);
    d->f2 = gt_focal(&d->b);
}

static inline void free_pair(pair_data *d)
{
    epi_vgg_free(&d->p);
    free(d->Xw);
}

static inline int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static inline double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), cmp_double);
    return 0.5 * (v[(n - 1) / 2] + v[n / 2]);
}

#endif
