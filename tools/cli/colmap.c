/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epipolar colmap-verify DATABASE.db: geometric verification of the raw
 * matches of a COLMAP database (docs/scale.md). Every pair without a
 * two-view geometry (every pair with --overwrite) is verified with robust F
 * (LO-RANSAC and the configured refit) by epi_fmat_estimate_batch, in
 * chunks of pairs, each written in one transaction; then, per pair, E where
 * both cameras are calibrated, a robust H and the choice between them
 * (colmap_models.c): config CALIBRATED, UNCALIBRATED, PLANAR,
 * PLANAR_OR_PANORAMIC or PANORAMIC with F, E, H and the inlier matches, or
 * DEGENERATE when no model kept --min-inliers. Pair k of the run is seeded
 * seed + k, as epipolar.colmap.verify_database in Python does: both write
 * the same rows. Progress on stderr, the summary on stdout.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "colmap_db.h"
#include "colmap_models.h"

#define CHUNK 5000
/* Robust threshold on the Sampson distance, px. The library's default (3
 * px) keeps 99.7% of the inliers at a noise of 1 px per coordinate; SIFT
 * keypoints of COLMAP are more precise, and 2 px gives the mapper cleaner
 * tracks (docs/scale.md: a lower mean reprojection error than 3 px on
 * Merton I and Herz-Jesu). */
#define EPI_COLMAP_THRESHOLD 2.0

static const char usage[] =
    "usage: epipolar colmap-verify [--threads N] [--overwrite] [--min-inliers N] [--threshold PX (2)] [--seed S]\n"
    "                              [--quiet] DATABASE.db\n";

typedef struct cv_opts {
    const char *path;
    int threads, overwrite, min_inliers, quiet;
    double threshold, seed;
} cv_opts;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int parse(int argc, char **argv, cv_opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->min_inliers = 15; /* COLMAP's min_num_inliers */
    o->threshold = EPI_COLMAP_THRESHOLD;
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        char *end = NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage, stdout);
            exit(EPI_EXIT_OK);
        } else if (strcmp(a, "--overwrite") == 0) {
            o->overwrite = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
        } else if ((strcmp(a, "--threads") == 0 || strcmp(a, "--min-inliers") == 0 || strcmp(a, "--threshold") == 0 ||
                    strcmp(a, "--seed") == 0) && i + 1 < argc) {
            double v = strtod(argv[++i], &end);
            if (end == argv[i] || *end != '\0' || !(v >= 0 && v <= 1e15)) {
                fprintf(stderr, "epipolar: %s: bad value '%s'\n", a, argv[i]);
                return -1;
            }
            if (strcmp(a, "--threads") == 0)
                o->threads = v <= EPI_BATCH_MAX_THREADS ? (int)v : -1;
            else if (strcmp(a, "--min-inliers") == 0)
                o->min_inliers = (int)(v < 1e9 ? v : 1e9);
            else if (strcmp(a, "--threshold") == 0)
                o->threshold = v;
            else
                o->seed = v;
            if (o->threads < 0) {
                fprintf(stderr, "epipolar: --threads must be at most %d\n", EPI_BATCH_MAX_THREADS);
                return -1;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "epipolar: colmap-verify: unknown option or missing value '%s'\n%s", a, usage);
            return -1;
        } else if (o->path == NULL) {
            o->path = a;
        } else {
            fprintf(stderr, "epipolar: colmap-verify: one database only\n%s", usage);
            return -1;
        }
    }
    if (o->path == NULL) {
        fputs(usage, stderr);
        return -1;
    }
    return 0;
}

static epi_fmat *make_estimator(const cv_opts *o)
{
    epi_fmat *est = epi_fmat_create();
    if (est == NULL) {
        fprintf(stderr, "epipolar: colmap-verify: out of memory\n");
        return NULL;
    }
    if (epi_fmat_set_param(est, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_LO_RANSAC) < 0 ||
        epi_fmat_set_param(est, EPI_FMAT_ROBUST_THRESHOLD, o->threshold) < 0) {
        fprintf(stderr, "epipolar: colmap-verify: %s\n", epi_fmat_last_message(est));
        epi_fmat_free(est);
        return NULL;
    }
    return est;
}

typedef struct cv_buffers {
    double *x1, *x2, *F, *res;
    size_t *off;
    epi_status *st;
    unsigned char *mask;
    epi_colmap_geometry *g;
    epi_cm_pair *in;
} cv_buffers;

static void free_buffers(cv_buffers *b)
{
    free(b->x1);
    free(b->x2);
    free(b->F);
    free(b->res);
    free(b->off);
    free(b->st);
    free(b->mask);
    free(b->g);
    free(b->in);
}

/* Verify pairs [first, first + count) into b->g; returns the inlier matches written. */
static int verify_chunk(epi_fmat *est, const epi_colmap_db *db, const cv_opts *o, size_t first, size_t count,
                        cv_buffers *b, size_t *n_inl, size_t *n_ok, size_t n_cfg[8])
{
    size_t k, i, total = 0;
    epi_cm_settings set;
    char err[512];
    for (k = 0; k < count; k++)
        total += db->pairs[first + k].n;
    free(b->x1);
    free(b->x2);
    free(b->mask);
    b->x1 = (double *)malloc(2 * total * sizeof(double) + 1);
    b->x2 = (double *)malloc(2 * total * sizeof(double) + 1);
    b->mask = (unsigned char *)malloc(total + 1);
    if (b->x1 == NULL || b->x2 == NULL || b->mask == NULL)
        return -1;
    b->off[0] = 0;
    for (k = 0; k < count; k++) {
        const epi_colmap_pair *p = &db->pairs[first + k];
        size_t o0 = b->off[k];
        for (i = 0; i < p->n; i++) {
            memcpy(b->x1 + 2 * (o0 + i), p->im1->xy + 2 * p->m[2 * i], 2 * sizeof(double));
            memcpy(b->x2 + 2 * (o0 + i), p->im2->xy + 2 * p->m[2 * i + 1], 2 * sizeof(double));
        }
        b->off[k + 1] = o0 + p->n;
    }
    /* pair k of the run: seed + k */
    if (epi_fmat_set_param(est, EPI_FMAT_SEED, o->seed + (double)first) < 0 ||
        epi_fmat_estimate_batch(est, b->x1, b->x2, b->off, count, o->threads, b->F, b->st, b->mask, b->res) < 0) {
        fprintf(stderr, "epipolar: colmap-verify: %s\n", epi_fmat_last_message(est));
        return -1;
    }
    for (k = 0; k < count; k++) {
        epi_cm_pair *in = &b->in[k];
        in->x1 = b->x1 + 2 * b->off[k];
        in->x2 = b->x2 + 2 * b->off[k];
        in->n = b->off[k + 1] - b->off[k];
        in->seed = o->seed + (double)(first + k);
        in->f_status = b->st[k];
        in->F = b->F + 9 * k;
        in->f_residual = b->res[k];
        in->mask = b->mask + b->off[k];
    }
    set.threshold = o->threshold;
    set.min_inliers = o->min_inliers;
    if (epi_cm_run(&set, db->pairs + first, b->in, count, o->threads, b->g, err, sizeof err) < 0) {
        fprintf(stderr, "epipolar: colmap-verify: %s\n", err);
        return -1;
    }
    for (k = 0; k < count; k++)
        if (b->g[k].config != EPI_COLMAP_CONFIG_DEGENERATE) {
            *n_inl += b->g[k].n_inliers;
            ++*n_ok;
            n_cfg[b->g[k].config]++;
        }
    return 0;
}

int epi_cli_colmap_verify(int argc, char **argv)
{
    cv_opts o;
    epi_colmap_db db;
    cv_buffers b;
    epi_fmat *est;
    size_t first, n_inl = 0, n_ok = 0, n_cfg[8] = { 0 };
    double t0 = now();
    int rc = EPI_EXIT_OK;
    if (parse(argc, argv, &o) < 0)
        return EPI_EXIT_USAGE;
    if (epi_colmap_open(&db, o.path, 5000) < 0 || epi_colmap_read(&db, o.overwrite) < 0) {
        fprintf(stderr, "epipolar: colmap-verify: %s (the database is unchanged)\n", db.err);
        epi_colmap_close(&db);
        return EPI_EXIT_INPUT;
    }
    est = make_estimator(&o); /* says why when it fails */
    memset(&b, 0, sizeof b);
    b.F = (double *)malloc(9 * CHUNK * sizeof(double));
    b.res = (double *)malloc(CHUNK * sizeof(double));
    b.off = (size_t *)malloc((CHUNK + 1) * sizeof(size_t));
    b.st = (epi_status *)malloc(CHUNK * sizeof(epi_status));
    b.g = (epi_colmap_geometry *)malloc(CHUNK * sizeof(epi_colmap_geometry));
    b.in = (epi_cm_pair *)malloc(CHUNK * sizeof(epi_cm_pair));
    if (est == NULL) {
        rc = EPI_EXIT_USAGE;
    } else if (!b.F || !b.res || !b.off || !b.st || !b.g || !b.in) {
        fprintf(stderr, "epipolar: colmap-verify: out of memory\n");
        rc = EPI_EXIT_FAILED;
    }
    for (first = 0; rc == EPI_EXIT_OK && first < db.n_pairs; first += CHUNK) {
        size_t count = db.n_pairs - first < CHUNK ? db.n_pairs - first : CHUNK;
        if (verify_chunk(est, &db, &o, first, count, &b, &n_inl, &n_ok, n_cfg) < 0) {
            rc = EPI_EXIT_FAILED;
        } else if (epi_colmap_write(&db, first, count, b.g) < 0) {
            fprintf(stderr, "epipolar: colmap-verify: %s (%zu pairs were written before)\n", db.err, first);
            rc = EPI_EXIT_OUTPUT;
        } else if (!o.quiet) {
            fprintf(stderr, "colmap-verify: %zu/%zu pairs, %zu verified, %.1f s\n", first + count, db.n_pairs, n_ok,
                    now() - t0);
        }
    }
    if (rc == EPI_EXIT_OK)
        printf("pairs %zu, skipped %zu, verified %zu, rejected %zu, inlier matches %zu, %.2f s\n"
               "configs: calibrated %zu, uncalibrated %zu, planar %zu, planar_or_panoramic %zu, panoramic %zu\n",
               db.n_matched, db.n_skipped, n_ok, db.n_pairs - n_ok, n_inl, now() - t0,
               n_cfg[EPI_COLMAP_CONFIG_CALIBRATED], n_cfg[EPI_COLMAP_CONFIG_UNCALIBRATED],
               n_cfg[EPI_COLMAP_CONFIG_PLANAR], n_cfg[EPI_COLMAP_CONFIG_PLANAR_OR_PANORAMIC],
               n_cfg[EPI_COLMAP_CONFIG_PANORAMIC]);
    free_buffers(&b);
    epi_fmat_free(est);
    epi_colmap_close(&db);
    return rc;
}
