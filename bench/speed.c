/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/speed: median microseconds per epi_fmat_estimate call of every method
 * for N = 100, 1000, 10000, the LAPACK calls each makes, the library's heap
 * use, and OpenCV's findFundamentalMat(FM_8POINT) on the same data in the
 * same process when OpenCV was found at build time.
 *
 * Method: one handle per method, created outside the timed region; NDATA
 * noise draws (sigma = 1 px) of one random scene cycled; every call timed
 * on its own with CLOCK_MONOTONIC; R rounds that visit every configuration
 * in turn (so slow drifts of the machine's load hit all of them alike);
 * reported: the median over all calls and the range of the round medians,
 * and the thread CPU time per call (median over the rounds). The counts come
 * from a separate untimed pass (lapack_count.c, mem_count.c). The whole
 * pipeline (epi_recon_run) is timed the same way when the library has it.
 *
 * Usage: speed [--rounds R] [--budget-ms B] [--n N[,N...]] [--no-opencv]
 * Run it with one thread: OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 (see
 * docs/benchmarks.md).
 */
#define _XOPEN_SOURCE 700 /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "speed.h"
#ifdef EPI_BENCH_MEMCOUNT
#  include "mem_count.h"
#endif
#ifdef EPI_BENCH_OPENCV
#  include "opencv_fm.h"
#endif

static const struct {
    int id;
    const char *name;
} methods[NMETH] = {
    { EPI_FMAT_METHOD_LS, "LS" },
    { EPI_FMAT_METHOD_TAUBIN, "TAUBIN" },
    { EPI_FMAT_METHOD_ML_SVD, "ML_SVD" },
    { EPI_FMAT_METHOD_ML_OPTIMAL, "ML_OPTIMAL" },
    { EPI_FMAT_METHOD_LM7, "LM7" },
    { EPI_FMAT_METHOD_CFNS, "CFNS" },
    { EPI_FMAT_METHOD_EFNS, "EFNS" },
    { EPI_FMAT_METHOD_HYBRID, "HYBRID" },
    { EPI_FMAT_METHOD_GOLD_STANDARD, "GOLD_STANDARD" },
};


static void usage(void)
{
    fprintf(stderr, "usage: speed [--rounds R] [--budget-ms B] [--n N[,N...]] [--no-opencv]\n");
    exit(2);
}


int main(int argc, char **argv)
{
    static dataset ds[MAXN];
    static config conf[MAXN][MAXCONF];
    size_t sizes[MAXN] = { 100, 1000, 10000 };
    int nsizes = 3, rounds = 5, use_cv = 1, nconf[MAXN], i, k, m, rd, have_recon;
    double budget_s = 0.1, unit[3], *scratch;
    char cpu[256], la[1024], load0[128], load1[128], handles[256] = "not measured";
    speed_run run;
    double t_start = now_s();

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--no-opencv") == 0) {
            use_cv = 0;
        } else if (i + 1 < argc && strcmp(argv[i], "--rounds") == 0) {
            rounds = atoi(argv[++i]);
        } else if (i + 1 < argc && strcmp(argv[i], "--budget-ms") == 0) {
            budget_s = atof(argv[++i]) / 1000.0;
        } else if (i + 1 < argc && strcmp(argv[i], "--n") == 0) {
            char *p = argv[++i];
            nsizes = 0;
            while (*p != '\0' && nsizes < MAXN) {
                sizes[nsizes++] = (size_t)strtoul(p, &p, 10);
                if (*p == ',')
                    p++;
                else if (*p != '\0')
                    usage();
            }
        } else {
            usage();
        }
    }
    if (rounds < 1 || rounds > 64 || !(budget_s > 0.0) || nsizes < 1)
        usage();
    for (k = 0; k < nsizes; k++)
        if (sizes[k] < 8)
            usage();
#ifndef EPI_BENCH_OPENCV
    use_cv = 0;
#else
    if (use_cv)
        epi_bench_cv_sequential();
#endif

    have_recon = epi_bench_recon_api_load(&speed_recon_api) == 0;
#ifdef EPI_BENCH_MEMCOUNT
    { /* the handles themselves: allocated once, outside the timed calls */
        epi_mem_stats ms_f, ms_r = { 0, 0, 0 };
        epi_fmat *hf;
        epi_mem_begin();
        hf = epi_fmat_create();
        epi_mem_end(&ms_f);
        epi_fmat_free(hf);
        if (have_recon) {
            epi_recon *hr;
            epi_mem_begin();
            hr = speed_recon_api.create();
            epi_mem_end(&ms_r);
            speed_recon_api.release(hr);
        }
        if (have_recon)
            snprintf(handles, sizeof handles,
                     "epi_fmat_create %zu B in %zu allocation(s), epi_recon_create %zu B in %zu allocation(s)",
                     ms_f.bytes, ms_f.allocations, ms_r.bytes, ms_r.allocations);
        else
            snprintf(handles, sizeof handles, "epi_fmat_create %zu B in %zu allocation(s)", ms_f.bytes,
                     ms_f.allocations);
    }
#endif
    load_average(load0, sizeof load0);
    cpu_model(cpu, sizeof cpu);
    lapack_unit_costs(unit);
    epi_la_library(la, sizeof la);

    /* data and configurations */
    for (k = 0; k < nsizes; k++) {
        epi_bench_rng r;
        int d;
        ds[k].n = sizes[k];
        if (epi_bench_scene_make(&ds[k].scene, sizes[k], 7) != 0) {
            fprintf(stderr, "speed: out of memory\n");
            return 1;
        }
        epi_bench_seed(&r, 1000 + sizes[k]);
        for (d = 0; d < NDATA; d++) {
            ds[k].x1[d] = (double *)malloc(2 * sizes[k] * sizeof(double));
            ds[k].x2[d] = (double *)malloc(2 * sizes[k] * sizeof(double));
            if (ds[k].x1[d] == NULL || ds[k].x2[d] == NULL) {
                fprintf(stderr, "speed: out of memory\n");
                return 1;
            }
            epi_bench_scene_noisy(&ds[k].scene, &r, 1.0, ds[k].x1[d], ds[k].x2[d]);
#ifdef EPI_BENCH_OPENCV
            ds[k].cv32[d] = use_cv ? epi_bench_cv_prepare_f32(ds[k].x1[d], ds[k].x2[d], sizes[k]) : NULL;
#endif
        }
        nconf[k] = 0;
        for (m = 0; m < NMETH; m++) {
            config *c = &conf[k][nconf[k]++];
            memset(c, 0, sizeof *c);
            c->name = methods[m].name;
            c->method = methods[m].id;
            c->ds = &ds[k];
            c->h = epi_fmat_create();
            if (c->h == NULL || epi_fmat_set_param(c->h, EPI_FMAT_METHOD, methods[m].id) != EPI_OK) {
                fprintf(stderr, "speed: cannot create an estimator\n");
                return 1;
            }
        }
        if (have_recon) {
            /* the whole pipeline with its defaults, without the homography
             * test (EPI_RECON_HOMOGRAPHY_TEST = 0) to show its share, and with
             * the focal lengths given (the scene's f for both cameras) */
            const double pp[2] = { 300.0, 300.0 };
            int v;
            static const char *const name[3] = { "pipeline: epi_recon_run (defaults: GOLD_STANDARD, focal AUTO)",
                                                 "pipeline without the homography test",
                                                 "pipeline with the focal lengths known (EPI_FOCAL_KNOWN)" };
            for (v = 0; v < 3; v++) {
                config *c = &conf[k][nconf[k]++];
                memset(c, 0, sizeof *c);
                c->name = name[v];
                c->method = CONF_PIPELINE;
                c->ds = &ds[k];
                c->rec = speed_recon_api.create();
                if (c->rec == NULL || speed_recon_api.set_principal_points(c->rec, pp, pp) != EPI_OK ||
                    (v == 1 && speed_recon_api.set_param(c->rec, EPI_RECON_HOMOGRAPHY_TEST, 0.0) != EPI_OK) ||
                    (v == 2 && (speed_recon_api.set_param(c->rec, EPI_RECON_FOCAL_METHOD, EPI_FOCAL_KNOWN) != EPI_OK ||
                                speed_recon_api.set_param(c->rec, EPI_RECON_F1, ds[k].scene.f) != EPI_OK ||
                                speed_recon_api.set_param(c->rec, EPI_RECON_F2, ds[k].scene.f) != EPI_OK))) {
                    fprintf(stderr, "speed: cannot create a reconstruction handle\n");
                    return 1;
                }
            }
        }
        if (use_cv) {
            config *c = &conf[k][nconf[k]++];
            memset(c, 0, sizeof *c);
            c->name = "OpenCV FM_8POINT, double input";
            c->method = CONF_CV64;
            c->ds = &ds[k];
            c = &conf[k][nconf[k]++];
            memset(c, 0, sizeof *c);
            c->name = "OpenCV FM_8POINT, Point2f input";
            c->method = CONF_CV32;
            c->ds = &ds[k];
        }
    }

    /* calibrate (also the warm-up), profile, then the timed rounds */
    for (k = 0; k < nsizes; k++)
        for (i = 0; i < nconf[k]; i++) {
            calibrate(&conf[k][i], budget_s, rounds);
            if (conf[k][i].samples == NULL) {
                fprintf(stderr, "speed: out of memory\n");
                return 1;
            }
            profile(&conf[k][i]);
        }
    {
        size_t maxreps = 0;
        for (k = 0; k < nsizes; k++)
            for (i = 0; i < nconf[k]; i++)
                if (conf[k][i].reps > maxreps)
                    maxreps = conf[k][i].reps;
        scratch = (double *)malloc(maxreps * sizeof(double));
        if (scratch == NULL)
            return 1;
    }
    for (rd = 0; rd < rounds; rd++)
        for (k = 0; k < nsizes; k++)
            for (i = 0; i < nconf[k]; i++)
                time_round(&conf[k][i], scratch);
    load_average(load1, sizeof load1);

    run.conf = conf;
    run.nconf = nconf;
    run.nsizes = nsizes;
    run.rounds = rounds;
    run.use_cv = use_cv;
    run.have_recon = have_recon;
    run.sizes = sizes;
    run.budget_s = budget_s;
    run.t_start = t_start;
    run.unit = unit;
    run.cpu = cpu;
    run.la = la;
    run.load0 = load0;
    run.load1 = load1;
    run.handles = handles;
    speed_report(&run);

    for (k = 0; k < nsizes; k++) {
        int d;
        for (i = 0; i < nconf[k]; i++) {
            epi_fmat_free(conf[k][i].h);
            if (conf[k][i].rec != NULL)
                speed_recon_api.release(conf[k][i].rec);
            free(conf[k][i].samples);
        }
        for (d = 0; d < NDATA; d++) {
            free(ds[k].x1[d]);
            free(ds[k].x2[d]);
#ifdef EPI_BENCH_OPENCV
            if (ds[k].cv32[d] != NULL)
                epi_bench_cv_release_f32(ds[k].cv32[d]);
#endif
        }
        epi_bench_scene_free(&ds[k].scene);
    }
    free(scratch);
    return 0;
}
