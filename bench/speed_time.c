/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/speed: one call of a configuration, its timing in rounds, and the
 * untimed profile pass (LAPACK calls, heap, iterations); the cost of one
 * LAPACK call on matrices like the library's.
 */
#define _XOPEN_SOURCE 700 /* clock_gettime */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "speed.h"
#ifdef EPI_BENCH_MEMCOUNT
#  include "mem_count.h"
#endif
#ifdef EPI_BENCH_OPENCV
#  include "opencv_fm.h"
#endif

epi_bench_recon_api speed_recon_api;

/* ------------------------------------------------------------ time */

double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of this thread: excludes the time the scheduler gives to other
 * jobs on a shared machine. A read costs about 0.4 us (a system call), so it
 * is read once per round, not per call. */
double cpu_s(void)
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

double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}


/* one call on draw d; returns the status (< 0 failure) and F */
static int run_once(const config *c, int d, double F[9])
{
    if (c->method >= 0)
        return epi_fmat_estimate(c->h, c->ds->x1[d], c->ds->x2[d], c->ds->n, F);
    if (c->method == CONF_PIPELINE) {
        epi_status st = speed_recon_api.run(c->rec, c->ds->x1[d], c->ds->x2[d], c->ds->n);
        if (st >= 0 && speed_recon_api.fundamental(c->rec, F) != EPI_OK)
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
void calibrate(config *c, double budget_s, int rounds)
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

void time_round(config *c, double *scratch)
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
void profile(config *c)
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
void lapack_unit_costs(double out_us[3])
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

