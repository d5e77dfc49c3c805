/* SPDX-License-Identifier: BSD-3-Clause */
/* A VGG pair with its ground truth (support/vgg_truth.h) and its tracks'
 * world points, and a median: shared by check_recon_vgg.c and
 * check_recon_vgg_robust.c. */
#ifndef EPI_TEST_VGG_PAIR_H
#define EPI_TEST_VGG_PAIR_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vgg.h"
#include "vgg_truth.h"

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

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
