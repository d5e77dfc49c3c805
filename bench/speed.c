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
#define _XOPEN_SOURCE 700 /* clock_gettime, getrusage, sysconf */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "epipolar.h"
#include "lapack_count.h"
#include "recon_dyn.h"
#include "scene.h"
#include "speed_minimal.h"
#ifdef EPI_BENCH_MEMCOUNT
#  include "mem_count.h"
#endif
#ifdef EPI_BENCH_OPENCV
#  include "opencv_fm.h"
#endif

#define NMETH 9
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

#define NDATA 8
#define MAXN 8
#define MAXCONF (NMETH + 4)
#define CONF_CV64 (-1)
#define CONF_CV32 (-2)
#define CONF_PIPELINE (-3)

static epi_bench_recon_api recon_api; /* filled once in main, read-only after */

/* ------------------------------------------------------------ time */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of this thread: excludes the time the scheduler gives to other
 * jobs on a shared machine. A read costs about 0.4 us (a system call), so it
 * is read once per round, not per call. */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/* ------------------------------------------------------------ what is timed */

typedef struct dataset {
    size_t n;
    epi_bench_scene scene;
    double *x1[NDATA], *x2[NDATA];
#ifdef EPI_BENCH_OPENCV
    void *cv32[NDATA];
#endif
} dataset;

/* One configuration: a method of the library or an OpenCV variant. */
typedef struct config {
    const char *name;
    int method;        /* >= 0: library method, or CONF_CV64, CONF_CV32, CONF_PIPELINE */
    epi_fmat *h;
    epi_recon *rec;    /* CONF_PIPELINE */
    const dataset *ds;
    /* results */
    double *samples;
    size_t nsamples, cap, reps;
    double round_med_lo, round_med_hi;
    double cpu_round[64]; /* mean CPU us per call of each round */
    double round_med[64]; /* median us per call of each round */
    int nrounds;
    int failures;
    /* profile pass */
    double la_calls[EPI_LA_NKIND], eig9, la_share, iterations, ferr;
    size_t heap_peak, heap_allocs;
    int profiled, last_status;
} config;

/* one call on draw d; returns the status (< 0 failure) and F */
static int run_once(const config *c, int d, double F[9])
{
    if (c->method >= 0)
        return epi_fmat_estimate(c->h, c->ds->x1[d], c->ds->x2[d], c->ds->n, F);
    if (c->method == CONF_PIPELINE) {
        epi_status st = recon_api.run(c->rec, c->ds->x1[d], c->ds->x2[d], c->ds->n);
        if (st >= 0 && recon_api.fundamental(c->rec, F) != EPI_OK)
            st = EPI_E_NO_RESULT;
        return st;
    }
#ifdef EPI_BENCH_OPENCV
    if (c->method == CONF_CV64)
        return epi_bench_cv_8point_f64(c->ds->x1[d], c->ds->x2[d], c->ds->n, F);
    return epi_bench_cv_8point_f32(c->ds->cv32[d], F);
#else
    (void)d;
    (void)F;
    return -1;
#endif
}

static double fdist(const double *a, const double *b)
{
    double p = 0, m = 0, na = 0, nb = 0;
    int i;
    for (i = 0; i < 9; i++) {
        na += a[i] * a[i];
        nb += b[i] * b[i];
    }
    na = sqrt(na);
    nb = sqrt(nb);
    for (i = 0; i < 9; i++) {
        p += (a[i] / na - b[i] / nb) * (a[i] / na - b[i] / nb);
        m += (a[i] / na + b[i] / nb) * (a[i] / na + b[i] / nb);
    }
    return sqrt(p < m ? p : m);
}

/* Warm up and choose the number of calls per round from the budget. */
static void calibrate(config *c, double budget_s, int rounds)
{
    double F[9], t0, per;
    int d;
    t0 = now_s();
    for (d = 0; d < NDATA; d++)
        if (run_once(c, d, F) < 0)
            c->failures++;
    per = (now_s() - t0) / NDATA;
    c->reps = per > 0.0 ? (size_t)(budget_s / per) : 1000;
    if (c->reps < 3)
        c->reps = 3;
    if (c->reps > 20000)
        c->reps = 20000;
    c->cap = c->reps * (size_t)rounds;
    c->samples = (double *)malloc(c->cap * sizeof(double));
    c->nsamples = 0;
    c->round_med_lo = HUGE_VAL;
    c->round_med_hi = 0.0;
}

static void time_round(config *c, double *scratch)
{
    double F[9], med, c0 = cpu_s();
    size_t r;
    for (r = 0; r < c->reps; r++) {
        double t0 = now_s(), t1;
        int st = run_once(c, (int)(r % NDATA), F);
        t1 = now_s();
        if (st < 0)
            c->failures++;
        scratch[r] = (t1 - t0) * 1e6;
        c->samples[c->nsamples++] = scratch[r];
    }
    if (c->nrounds < 64)
        c->cpu_round[c->nrounds++] = (cpu_s() - c0) * 1e6 / (double)c->reps;
    med = median(scratch, c->reps);
    if (c->nrounds <= 64)
        c->round_med[c->nrounds - 1] = med;
    if (med < c->round_med_lo)
        c->round_med_lo = med;
    if (med > c->round_med_hi)
        c->round_med_hi = med;
}

/* Untimed pass: LAPACK calls, time inside LAPACK, heap use, iterations.
 * Each draw is run PROFILE_REPS times; the share of time inside LAPACK is
 * the median over those calls (one preempted call must not decide it). */
#define PROFILE_REPS 5
static void profile(config *c)
{
    double F[9], iters = 0.0, share[NDATA * PROFILE_REPS];
    unsigned long calls[EPI_LA_NKIND] = { 0 }, eig9 = 0;
    int d, k, rep, ns = 0;
    c->last_status = 0;
    c->heap_peak = c->heap_allocs = 0;
    for (d = 0; d < NDATA; d++)
        for (rep = 0; rep < PROFILE_REPS; rep++) {
            double t0, t1, it = 0.0, la = 0.0;
            int st;
#ifdef EPI_BENCH_MEMCOUNT
            epi_mem_stats ms;
#endif
            epi_la_reset();
            epi_la_timing = 1;
#ifdef EPI_BENCH_MEMCOUNT
            epi_mem_begin();
#endif
            t0 = now_s();
            st = run_once(c, d, F);
            t1 = now_s();
#ifdef EPI_BENCH_MEMCOUNT
            epi_mem_end(&ms);
#endif
            epi_la_timing = 0;
            for (k = 0; k < EPI_LA_NKIND; k++)
                la += epi_la_count.seconds[k];
            share[ns++] = t1 > t0 ? la / (t1 - t0) : 0.0;
            if (rep > 0) /* the counts are deterministic: take them once per draw */
                continue;
#ifdef EPI_BENCH_MEMCOUNT
            if (ms.peak > c->heap_peak)
                c->heap_peak = ms.peak;
            c->heap_allocs += ms.allocations;
#endif
            for (k = 0; k < EPI_LA_NKIND; k++)
                calls[k] += epi_la_count.calls[k];
            eig9 += epi_la_count.by_order[EPI_LA_DSYEV][9] + epi_la_count.by_order[EPI_LA_DSYEVD][9] +
                    epi_la_count.by_order[EPI_LA_DSYEVR][9] + epi_la_count.by_order[EPI_LA_DSBEV][9];
            if (c->method >= 0 && st >= 0)
                epi_fmat_get_info(c->h, EPI_FMAT_INFO_ITERATIONS, &it);
            iters += it;
            if (d == 0)
                c->ferr = st >= 0 ? fdist(F, c->ds->scene.F) : NAN;
            if (st != 0)
                c->last_status = st;
        }
    for (k = 0; k < EPI_LA_NKIND; k++)
        c->la_calls[k] = (double)calls[k] / NDATA;
    c->eig9 = (double)eig9 / NDATA;
    c->la_share = median(share, (size_t)ns);
    c->iterations = iters / NDATA;
    c->heap_allocs /= NDATA;
    c->profiled = 1;
}

/* ------------------------------------------------------------ LAPACK unit costs */

/* Median time of one LAPACK call on matrices like the library's: a 9x9
 * moment matrix (dsyev), an 8x8 Taubin pair (dsygv), a 3x3 F (dgesvd),
 * with the workspace sizes the library uses. */
static void lapack_unit_costs(double out_us[3])
{
    enum { REPS = 3000 };
    static double t[REPS];
    double M[81], M8[64], B[64], A[81], a[81], b[64], w[9], work[34 * 9], s[3], U[9], VT[9], G[9];
    epi_bench_rng r;
    int i, j, k, kind;
    epi_bench_seed(&r, 99);
    for (i = 0; i < 81; i++)
        A[i] = epi_bench_gauss(&r);
    for (i = 0; i < 9; i++) /* M = A A^T: symmetric positive definite */
        for (j = 0; j < 9; j++) {
            double acc = 0.0;
            for (k = 0; k < 9; k++)
                acc += A[9 * i + k] * A[9 * j + k];
            M[9 * i + j] = acc;
        }
    for (i = 0; i < 8; i++)
        for (j = 0; j < 8; j++) {
            M8[8 * i + j] = M[9 * i + j];
            B[8 * i + j] = M[9 * i + j] + (i == j ? 1.0 : 0.0);
        }
    for (i = 0; i < 9; i++)
        G[i] = A[i];
    for (kind = 0; kind < 3; kind++) {
        for (i = 0; i < REPS; i++) {
            double t0, t1;
            memcpy(a, kind == 1 ? M8 : M, kind == 1 ? sizeof M8 : sizeof M);
            memcpy(b, B, sizeof b);
            t0 = now_s();
            if (kind == 0)
                LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'U', 9, a, 9, w, work, 34 * 9);
            else if (kind == 1)
                LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'V', 'U', 8, a, 8, b, 8, w, work, 34 * 9);
            else {
                memcpy(a, G, 9 * sizeof(double));
                LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', 3, 3, a, 3, s, U, 3, VT, 3, work, 128);
            }
            t1 = now_s();
            t[i] = (t1 - t0) * 1e6;
        }
        out_us[kind] = median(t, REPS);
    }
}

/* ------------------------------------------------------------ the machine */

static void cpu_model(char *buf, size_t size)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    snprintf(buf, size, "?");
    if (f == NULL)
        return;
    while (fgets(line, sizeof line, f) != NULL)
        if (strncmp(line, "model name", 10) == 0) {
            char *p = strchr(line, ':');
            if (p != NULL) {
                p += 2;
                p[strcspn(p, "\n")] = '\0';
                snprintf(buf, size, "%s", p);
            }
            break;
        }
    fclose(f);
}

static void load_average(char *buf, size_t size)
{
    FILE *f = fopen("/proc/loadavg", "r");
    snprintf(buf, size, "?");
    if (f != NULL) {
        if (fgets(buf, (int)size, f) != NULL)
            buf[strcspn(buf, "\n")] = '\0';
        fclose(f);
    }
}

/* ------------------------------------------------------------ ratios */

/* Median over the rounds of (round median of a) / (round median of b): both
 * measured in the same round, so the machine's load cancels. */
static double round_ratio(const config *a, const config *b)
{
    double r[64];
    int i, n = a->nrounds < b->nrounds ? a->nrounds : b->nrounds;
    for (i = 0; i < n; i++)
        r[i] = a->round_med[i] / b->round_med[i];
    return n > 0 ? median(r, (size_t)n) : 0.0;
}

static void ratio_table(config conf[][MAXCONF], int nc, int nsizes, const size_t *sizes)
{
    int i, k, cv = -1, efns = -1;
    for (i = 0; i < nc; i++) {
        if (conf[0][i].method == CONF_CV64)
            cv = i;
        if (conf[0][i].method == EPI_FMAT_METHOD_EFNS)
            efns = i;
    }
    printf("\n## Ratios (median over the rounds of the ratio of the two round medians)\n\n| method |");
    for (k = 0; k < nsizes; k++)
        printf(" N = %zu |", sizes[k]);
    printf("\n|---|");
    for (k = 0; k < nsizes; k++)
        printf("---:|");
    printf("\n");
    for (i = 0; cv >= 0 && i < nc; i++) {
        if (i == cv)
            continue;
        printf("| %s / OpenCV FM_8POINT (double) |", conf[0][i].name);
        for (k = 0; k < nsizes; k++)
            printf(" %.2f |", round_ratio(&conf[k][i], &conf[k][cv]));
        printf("\n");
    }
    for (i = 0; efns >= 0 && i < nc; i++) {
        if (conf[0][i].method != EPI_FMAT_METHOD_GOLD_STANDARD)
            continue;
        printf("| GOLD_STANDARD / EFNS |");
        for (k = 0; k < nsizes; k++)
            printf(" %.2f |", round_ratio(&conf[k][i], &conf[k][efns]));
        printf("\n");
    }
}

/* ------------------------------------------------------------ main */

static void usage(void)
{
    fprintf(stderr, "usage: speed [--rounds R] [--budget-ms B] [--n N[,N...]] [--no-opencv]\n");
    exit(2);
}

static void fmt_bytes(char *buf, size_t size, size_t b)
{
    if (b == 0)
        snprintf(buf, size, "0");
    else if (b < 10000)
        snprintf(buf, size, "%zu B", b);
    else
        snprintf(buf, size, "%.0f kB", (double)b / 1000.0);
}

int main(int argc, char **argv)
{
    static dataset ds[MAXN];
    static config conf[MAXN][MAXCONF];
    size_t sizes[MAXN] = { 100, 1000, 10000 };
    int nsizes = 3, rounds = 5, use_cv = 1, nconf[MAXN], i, k, m, rd, have_recon;
    double budget_s = 0.1, unit[3], *scratch;
    char cpu[256], la[1024], blas[256], load0[128], load1[128], handles[256] = "not measured";
    struct rusage ru;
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

    have_recon = epi_bench_recon_api_load(&recon_api) == 0;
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
            hr = recon_api.create();
            epi_mem_end(&ms_r);
            recon_api.release(hr);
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
            /* the whole pipeline with its defaults, and without the
             * homography test (EPI_RECON_HOMOGRAPHY_TEST = 0) to show its share */
            const double pp[2] = { 300.0, 300.0 };
            int v;
            for (v = 0; v < 2; v++) {
                config *c = &conf[k][nconf[k]++];
                memset(c, 0, sizeof *c);
                c->name = v == 0 ? "pipeline: epi_recon_run (defaults: GOLD_STANDARD, focal AUTO)"
                                 : "pipeline without the homography test";
                c->method = CONF_PIPELINE;
                c->ds = &ds[k];
                c->rec = recon_api.create();
                if (c->rec == NULL || recon_api.set_principal_points(c->rec, pp, pp) != EPI_OK ||
                    (v == 1 && recon_api.set_param(c->rec, EPI_RECON_HOMOGRAPHY_TEST, 0.0) != EPI_OK)) {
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

    /* ---------------------------------------------------------- report */
    printf("# libepipolar %s: speed of epi_fmat_estimate, one thread\n\n", epi_version_string());
    printf("CPU: %s (%ld online)\n", cpu, sysconf(_SC_NPROCESSORS_ONLN));
    printf("LAPACK: %s; BLAS: %s\n", la, epi_la_blas(blas, sizeof blas));
    printf("OPENBLAS_NUM_THREADS=%s OMP_NUM_THREADS=%s\n",
           getenv("OPENBLAS_NUM_THREADS") ? getenv("OPENBLAS_NUM_THREADS") : "(unset)",
           getenv("OMP_NUM_THREADS") ? getenv("OMP_NUM_THREADS") : "(unset)");
#ifdef EPI_BENCH_OPENCV
    if (use_cv)
        printf("OpenCV: %s, cv::setNumThreads(0)\n", epi_bench_cv_version());
#endif
    printf("Load average before: %s; after: %s\n", load0, load1);
    if (!have_recon)
        printf("Pipeline (epi_recon_run): not available, the library does not export epi_recon_*\n");
    printf("Handles (heap, once): %s\n", handles);
    printf("One LAPACK call (median): dsyev 9x9 %.2f us, dsygv 8x8 %.2f us, dgesvd 3x3 %.2f us\n", unit[0],
           unit[1], unit[2]);
    printf("Data: random scene (bench/scene.c: points in a box 8-12 ahead, 600x600 px, f = 1200 px), sigma = 1 px,\n"
           "%d noise draws cycled; "
           "%d rounds, about %.0f ms per configuration and round; library defaults for every method.\n",
           NDATA, rounds, budget_s * 1e3);

    printf("\n## Median microseconds per call (range of the %d round medians)\n\n| method |", rounds);
    for (k = 0; k < nsizes; k++)
        printf(" N = %zu |", sizes[k]);
    printf("\n|---|");
    for (k = 0; k < nsizes; k++)
        printf("---:|");
    printf("\n");
    for (i = 0; i < nconf[0]; i++) {
        printf("| %s |", conf[0][i].name);
        for (k = 0; k < nsizes; k++) {
            config *c = &conf[k][i];
            double med = median(c->samples, c->nsamples);
            if (c->failures)
                printf(" %.1f (%.1f-%.1f) FAILED: %s |", med, c->round_med_lo, c->round_med_hi,
                       epi_status_message(c->last_status));
            else
                printf(" %.1f (%.1f-%.1f) |", med, c->round_med_lo, c->round_med_hi);
        }
        printf("\n");
    }

    printf("\n## CPU microseconds per call (thread CPU time per round / calls, median of the %d rounds;\n"
           "insensitive to time lost to other jobs)\n\n| method |", rounds);
    for (k = 0; k < nsizes; k++)
        printf(" N = %zu |", sizes[k]);
    printf("\n|---|");
    for (k = 0; k < nsizes; k++)
        printf("---:|");
    printf("\n");
    for (i = 0; i < nconf[0]; i++) {
        printf("| %s |", conf[0][i].name);
        for (k = 0; k < nsizes; k++) {
            config *c = &conf[k][i];
            printf(" %.1f |", median(c->cpu_round, (size_t)c->nrounds));
        }
        printf("\n");
    }

    ratio_table(conf, nconf[0], nsizes, sizes);

    printf("\n## Work per call (untimed pass: counts are means over the %d draws, the share of time inside LAPACK\n"
           "is the median over %d calls; heap: the library's own allocations during one call, the handle\n"
           "excluded)\n\n", NDATA, NDATA * PROFILE_REPS);
    printf("| method | N | iterations | 9x9 eigen (dsyev, dsbev) | all LAPACK calls | time in LAPACK | library heap peak | "
           "allocations | |F - F_true| | status |\n|---|---:|---:|---:|---|---:|---:|---:|---:|---|\n");
    for (i = 0; i < nconf[0]; i++)
        for (k = 0; k < nsizes; k++) {
            config *c = &conf[k][i];
            char calls[256] = "", heap[32], iters[32] = "";
            size_t len = 0;
            int kind;
            for (kind = 0; kind < EPI_LA_NKIND; kind++)
                if (c->la_calls[kind] > 0.0)
                    len += (size_t)snprintf(calls + len, sizeof calls - len, "%s%s %.1f", len ? ", " : "",
                                            epi_la_kind_name(kind), c->la_calls[kind]);
            fmt_bytes(heap, sizeof heap, c->heap_peak);
            if (c->method >= 0)
                snprintf(iters, sizeof iters, "%.1f", c->iterations);
            if (c->method >= 0 || c->method == CONF_PIPELINE)
                printf("| %s | %zu | %s | %.1f | %s | %.0f%% | %s | %zu | %.2g | %s |\n", c->name, sizes[k],
                       iters, c->eig9, len ? calls : "none", 100.0 * c->la_share,
                       heap, c->heap_allocs, c->ferr, c->last_status ? epi_status_message(c->last_status) : "ok");
            else
                printf("| %s | %zu | | | (not counted) | | %s | %zu | %.2g | %s |\n", c->name, sizes[k], heap,
                       c->heap_allocs, c->ferr, c->last_status ? "failed" : "ok");
        }
#ifndef EPI_BENCH_MEMCOUNT
    printf("\n(heap not measured: built without mem_count.c)\n");
#endif
    if (!epi_la_active())
        printf("\nWARNING: the LAPACKE wrappers saw no call: the counts above are not valid.\n");

    /* the targets of issue 2 */
    {
        static const struct {
            int method;
            size_t n;
            double us;
        } tg[4] = { { EPI_FMAT_METHOD_LS, 100, 15 },
                    { EPI_FMAT_METHOD_EFNS, 100, 100 },
                    { EPI_FMAT_METHOD_GOLD_STANDARD, 100, 250 },
                    { EPI_FMAT_METHOD_LS, 10000, 500 } };
        int t;
        printf("\n## Targets\n\n");
        for (t = 0; t < 4; t++)
            for (k = 0; k < nsizes; k++)
                if (sizes[k] == tg[t].n)
                    for (i = 0; i < nconf[k]; i++)
                        if (conf[k][i].method == tg[t].method) {
                            double med = median(conf[k][i].samples, conf[k][i].nsamples);
                            printf("- N = %zu, %s: %.1f us, target <= %.0f us: %s\n", tg[t].n, conf[k][i].name,
                                   med, tg[t].us, med <= tg[t].us ? "met" : "MISSED");
                        }
    }
    epi_bench_minimal_section(rounds, use_cv);
    getrusage(RUSAGE_SELF, &ru);
    printf("\nPeak RSS of the whole process (data included): %ld kB. Elapsed %.1f s.\n", ru.ru_maxrss,
           now_s() - t_start);

    for (k = 0; k < nsizes; k++) {
        int d;
        for (i = 0; i < nconf[k]; i++) {
            epi_fmat_free(conf[k][i].h);
            if (conf[k][i].rec != NULL)
                recon_api.release(conf[k][i].rec);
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
