/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/breakdown: where the time of one epi_fmat_estimate goes. Each stage
 * of LS, TAUBIN, EFNS and GOLD_STANDARD is timed on its own by calling the
 * library's internal kernels (this program links the static library and
 * includes src/ headers; it is the only benchmark that does) on the same
 * data as bench/speed, and printed beside its floor: the stage's floating
 * point operations at this machine's measured rate of independent SSE2
 * multiply-adds, or its bytes at the measured rate of reading an array of
 * the stage's size, whichever is larger. The public call is timed too: the
 * difference between it and the sum of its stages (times their counts)
 * is argument validation, copying and control, reported as "rest".
 *
 * Times are thread CPU times (other jobs on a shared machine excluded).
 *
 * Usage: breakdown [--n N[,N...]] [--budget-ms B]
 */
#define _XOPEN_SOURCE 700 /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#include "fmat/methods.h"
#include "scene.h"

/* thread CPU time: the time other jobs take on a shared machine is not
 * counted (a read costs some 0.4 us; batches last a millisecond or more) */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ------------------------------------------------------------ timing */

typedef void (*stage_fn)(void *ctx);

/* Median over 7 batches of the mean microseconds per call; a batch lasts
 * at least budget / 7. */
static double time_us(stage_fn fn, void *ctx, double budget_s)
{
    double t[7], t0;
    size_t reps = 1, r;
    int b;
    fn(ctx); /* warm-up */
    for (;;) {
        t0 = now_s();
        for (r = 0; r < reps; r++)
            fn(ctx);
        if (now_s() - t0 >= budget_s / 7.0 || reps > ((size_t)1 << 24))
            break;
        reps *= 2;
    }
    for (b = 0; b < 7; b++) {
        t0 = now_s();
        for (r = 0; r < reps; r++)
            fn(ctx);
        t[b] = (now_s() - t0) * 1e6 / (double)reps;
    }
    qsort(t, 7, sizeof(double), cmp_double);
    return t[3];
}

/* ------------------------------------------------------------ machine rates */

static volatile double sink;

/* independent multiply-adds on 2-wide vectors, all in registers: 12
 * chains of vector multiply-then-add cover the latencies */
#define RATE_LANES 24
static void rate_flops(void *ctx)
{
    double a[RATE_LANES], x = 1.0 + 1e-9, y = 1e-9;
    int i, k;
    (void)ctx;
    for (k = 0; k < RATE_LANES; k++)
        a[k] = (double)k;
    for (i = 0; i < 4096; i++)
        for (k = 0; k < RATE_LANES; k++)
            a[k] = a[k] * x + y;
    for (k = 0; k < RATE_LANES; k++)
        sink += a[k];
}

typedef struct read_ctx {
    const double *p;
    size_t n;
} read_ctx;

static void rate_read(void *ctx)
{
    const read_ctx *c = (const read_ctx *)ctx;
    double s[8] = { 0 };
    size_t i;
    int k;
    for (i = 0; i + 8 <= c->n; i += 8)
        for (k = 0; k < 8; k++)
            s[k] += c->p[i + (size_t)k];
    sink += s[0] + s[1] + s[2] + s[3] + s[4] + s[5] + s[6] + s[7];
}

/* ------------------------------------------------------------ stages */

typedef struct ctx {
    epi__data d;      /* frame of the data, tilde NULL */
    double u[9];      /* the EFNS result (rank 2) */
    double u_taubin[9];
    double *tilde;    /* the Gold Standard's corrections */
    epi_fmat *h;
    int method;
    double F[9];
    double M_ls[81], M8[64], N8[64]; /* the eigenproblems of LS and Taubin, scaled as the library scales them */
    double M_ml[81], L_ml[81];       /* EFNS's M and L at u: the input of its 9x9 step */
} ctx;

static void st_check(void *p)
{
    ctx *c = (ctx *)p;
    sink += (double)epi__check_points(NULL, c->d.x1, c->d.x2, c->d.n);
}

static void st_frame(void *p)
{
    ctx *c = (ctx *)p;
    epi__frame fr;
    epi__frame_init(NULL, &fr, c->d.x1, c->d.x2, c->d.n, 0, 0.0, 0.0, 0.0);
    sink += fr.f0;
}

static void st_accum_ls(void *p)
{
    ctx *c = (ctx *)p;
    double M[81];
    epi__accum_ls(&c->d, M);
    sink += M[0];
}

static void st_ls(void *p) /* accumulation, eigen-decomposition and the rank test */
{
    ctx *c = (ctx *)p;
    double u[9], ev[9];
    epi__fmat_ls_checked(NULL, &c->d, u, ev);
    sink += u[0];
}

static void st_accum_taubin(void *p)
{
    ctx *c = (ctx *)p;
    double M8[64], N8[64], z[8];
    epi__accum_taubin(&c->d, M8, N8, z);
    sink += M8[0];
}

static void st_taubin(void *p)
{
    ctx *c = (ctx *)p;
    double u[9];
    epi__fmat_taubin(NULL, &c->d, u);
    sink += u[0];
}

static void st_accum_ml(void *p) /* one EFNS iteration's pass over the points: M, L of eq. (21) */
{
    ctx *c = (ctx *)p;
    double M[81], L[81];
    epi__accum_ml(&c->d, c->u, M, L, NULL);
    sink += M[0] + L[0];
}

static void st_gs_pass(void *p) /* one iteration's pass of the Gold Standard: x~ of eq. (99), then M, L at x^ */
{
    ctx *c = (ctx *)p;
    double M[81], L[81], E;
    epi__gs_pass(&c->d, c->u, c->tilde, M, L, &E);
    sink += M[0] + L[0] + E;
}

static void st_accum_results(void *p) /* the final pass: M of the covariance and J */
{
    ctx *c = (ctx *)p;
    double M[81], J;
    epi__accum_ml(&c->d, c->u, M, NULL, &J);
    sink += M[0] + J;
}

static void st_efns_step(void *p) /* the 9x9 part of an EFNS iteration: eqs. (58)-(66) from M and L */
{
    ctx *c = (ctx *)p;
    double u[9], step;
    epi__opts o;
    epi__efns_relax r;
    int done;
    memset(&o, 0, sizeof o); /* a plain fit's relaxation */
    epi__efns_relax_init(&r, &o);
    memcpy(u, c->u, sizeof u);
    (void)epi__efns_step(NULL, &r, c->M_ml, c->L_ml, u, 0.0, &step, &done);
    sink += u[0] + step;
}

static void st_eig9(void *p)
{
    ctx *c = (ctx *)p;
    double eval[9], evec[81];
    epi__la_sym_eig(9, c->M_ls, eval, evec);
    sink += evec[0];
}

static void st_geneig8(void *p)
{
    ctx *c = (ctx *)p;
    double eval[8], evec[64];
    epi__la_sym_geneig(8, c->M8, c->N8, eval, evec);
    sink += evec[0];
}

static void st_svd_correct(void *p)
{
    ctx *c = (ctx *)p;
    double u[9];
    memcpy(u, c->u_taubin, sizeof u);
    epi__fmat_svd_correct(NULL, u);
    sink += u[0];
}

static void st_public(void *p)
{
    ctx *c = (ctx *)p;
    sink += (double)epi_fmat_estimate(c->h, c->d.x1, c->d.x2, c->d.n, c->F);
}

/* ------------------------------------------------------------ report */

typedef struct rates {
    double flops_per_us; /* multiply-adds counted as 2 */
    double bytes_per_us_small, bytes_per_us_large;
} rates;

/* floor in us of a stage of @p flops and @p bytes (the larger of the two) */
static double floor_us(const rates *r, double flops, double bytes, size_t n)
{
    const double bw = 32.0 * (double)n > 256e3 ? r->bytes_per_us_large : r->bytes_per_us_small;
    const double a = flops / r->flops_per_us, b = bytes / bw;
    return a > b ? a : b;
}

static void row(const char *name, double us, double count, double fl)
{
    printf("| %s | %.2f | %.1f | %.2f | %.2f | %.1fx |\n", name, us, count, us * count, fl * count,
           fl > 0.0 ? us / fl : 0.0);
}

static void measure_rates(rates *r, double budget_s)
{
    static double buf[1 << 21]; /* 16 MB */
    read_ctx rc;
    size_t i;
    for (i = 0; i < sizeof buf / sizeof buf[0]; i++)
        buf[i] = (double)i;
    r->flops_per_us = 2.0 * RATE_LANES * 4096.0 / time_us(rate_flops, NULL, budget_s);
    rc.p = buf;
    rc.n = 4 * 1000; /* 32 kB: the points of N = 1000 */
    r->bytes_per_us_small = 8.0 * (double)rc.n / time_us(rate_read, &rc, budget_s);
    rc.n = sizeof buf / sizeof buf[0];
    r->bytes_per_us_large = 8.0 * (double)rc.n / time_us(rate_read, &rc, budget_s);
}

typedef struct stage_times {
    double check, frame, acc_ls, ls, acc_tb, tb, gen, acc_ml, gs, res, it, eig, svd;
    double tot[4], iters[4]; /* the public calls of LS, TAUBIN, EFNS, GOLD_STANDARD and their iterations */
} stage_times;

static void report(size_t n, const rates *rt, const stage_times *t)
{
    const double nn = (double)n;
    printf("\n## N = %zu\n\n", n);
    printf("Public calls (us): LS %.1f, TAUBIN %.1f, EFNS %.1f (%.0f iterations), GOLD_STANDARD %.1f (%.0f "
           "iterations)\n\n",
           t->tot[0], t->tot[1], t->tot[2], t->iters[2], t->tot[3], t->iters[3]);
    printf("| stage | us per call | calls in EFNS | us in EFNS | floor in EFNS | stage / floor |\n"
           "|---|---:|---:|---:|---:|---:|\n");
    /* floors: flops counted on the carrier's Kronecker structure xi = a (x) b,
     * a = (x, y, f0), b = (x', y', f0): sum xi xi^T has 36 distinct sums of
     * products of the 6 monomials of a a^T and b b^T (25 multiply-adds and 11
     * additions per point after 6 products); bytes are the 32 per point read */
    {
        const double fl_check = floor_us(rt, 4.0 * nn, 32.0 * nn, n);
        const double fl_frame = floor_us(rt, 8.0 * nn, 2.0 * 32.0 * nn, n);
        const double fl_mom = floor_us(rt, (6.0 + 2.0 * 25.0 + 11.0) * nn, 32.0 * nn, n);
        /* weighted: e = a^T U b (12), (u, V0 u) (10), w, the 5 + 5 weighted
         * monomials, the 36 sums and the 10 sums of L */
        const double fl_ml = floor_us(rt, (6.0 + 12.0 + 10.0 + 4.0 + 10.0 + 2.0 * 25.0 + 11.0 + 20.0) * nn,
                                      32.0 * nn, n);
        const double fl_eig = floor_us(rt, 4.0 / 3.0 * 729.0 + 6.0 * 729.0, 0.0, n); /* tridiagonal + QR with vectors */
        const double fl_it = floor_us(rt, 729.0 / 3.0 + 4.0 * 2.0 * 2.0 * 81.0 + 4.0 * 81.0, 0.0, n);
        const double fl_svd = floor_us(rt, 300.0, 0.0, n);
        /* the Gold Standard's pass: (u, V0 u), (u, xi^) and x~ (60), the
         * same at the new x^ with xi^ and the weight (40), the 45
         * multiply-adds of sum w xi^ xi^T, the 20 of L; the points and the
         * corrections read (64 bytes) and the corrections written (32) */
        const double fl_gs = floor_us(rt, (60.0 + 40.0 + 90.0 + 40.0) * nn, 96.0 * nn, n);
        double sum;
        row("argument validation (finite, n)", t->check, 1, fl_check);
        row("frame: centroids and f0", t->frame, 1, fl_frame);
        row("LS moment matrix M_LS", t->acc_ls, 1, fl_mom);
        row("LS eigen-decomposition (9x9 dsbev)", t->eig, 1, fl_eig);
        row("Taubin moments from the LS pass (alone: a pass of its own)", t->acc_tb, 0, fl_mom);
        row("Taubin generalised eigenproblem (8x8: dpotrf, reduction, dsbev)", t->gen, 1, fl_eig);
        row("EFNS: weighted M and L (one pass)", t->acc_ml, t->iters[2], fl_ml);
        row("EFNS: projection and the two smallest eigenpairs", t->it, t->iters[2], fl_it);
        row("SVD rank-2 correction (3x3 one-sided Jacobi): of the start and of the result", t->svd, 2, fl_svd);
        row("results: M of the covariance and J (one pass)", t->res, 1, fl_ml);
        /* in the public call LS and Taubin share one pass (fit.c) */
        sum = t->check + t->frame + t->acc_ls + t->eig + t->gen + t->iters[2] * (t->acc_ml + t->it) + 2.0 * t->svd + t->res;
        printf("| rest (copies, F in pixels, its SVD, control): public EFNS - stages | | | %.2f | | |\n",
               t->tot[2] - sum);
        printf("| public EFNS call | %.2f | 1 | %.2f | | |\n", t->tot[2], t->tot[2]);
        printf("\nLS as a whole (pass, eigen-decomposition, rank test) %.2f us, Taubin as a whole %.2f us. Gold "
               "Standard: its pass over the corrected points (the update of x~, eq. 99, and M, L at the new x^) "
               "%.2f us (floor %.2f), %.2f times EFNS's weighted pass.\n",
               t->ls, t->tb, t->gs, fl_gs, t->acc_ml > 0.0 ? t->gs / t->acc_ml : 0.0);
    }
}

static int run_n(size_t n, const rates *rt, double budget_s)
{
    static const struct {
        int id;
        const char *name;
    } meth[4] = { { EPI_FMAT_METHOD_LS, "LS" },
                  { EPI_FMAT_METHOD_TAUBIN, "TAUBIN" },
                  { EPI_FMAT_METHOD_EFNS, "EFNS" },
                  { EPI_FMAT_METHOD_GOLD_STANDARD, "GOLD_STANDARD" } };
    epi_bench_scene sc;
    epi_bench_rng rng;
    ctx c;
    double *x1, *x2;
    stage_times t;
    int m;

    if (epi_bench_scene_make(&sc, n, 7) != 0)
        return -1;
    x1 = (double *)malloc(2 * n * sizeof(double));
    x2 = (double *)malloc(2 * n * sizeof(double));
    c.tilde = (double *)calloc(4 * n, sizeof(double));
    if (x1 == NULL || x2 == NULL || c.tilde == NULL)
        return -1;
    epi_bench_seed(&rng, 1000 + n);
    epi_bench_scene_noisy(&sc, &rng, 1.0, x1, x2);
    c.d.n = n;
    c.d.x1 = x1;
    c.d.x2 = x2;
    c.d.tilde = NULL;
    if (epi__frame_init(NULL, &c.d.fr, x1, x2, n, 0, 0.0, 0.0, 0.0) < 0)
        return -1;
    c.h = epi_fmat_create();
    if (c.h == NULL)
        return -1;
    /* the public calls, and the EFNS and Gold Standard results the stages work at */
    for (m = 0; m < 4; m++) {
        epi_fmat_set_param(c.h, EPI_FMAT_METHOD, meth[m].id);
        if (epi_fmat_estimate(c.h, x1, x2, n, c.F) < 0)
            return -1;
        epi_fmat_get_info(c.h, EPI_FMAT_INFO_ITERATIONS, &t.iters[m]);
        if (meth[m].id == EPI_FMAT_METHOD_EFNS)
            epi__frame_F_to_u(&c.d.fr, c.F, c.u);
        t.tot[m] = time_us(st_public, &c, budget_s);
    }
    epi_fmat_free(c.h);
    epi__fmat_taubin(NULL, &c.d, c.u_taubin);
    epi__triangulate(&c.d, c.u, 10, c.tilde, NULL, NULL);
    { /* the matrices of the two eigenproblems, scaled as ls.c and taubin.c scale them */
        const double f02 = c.d.fr.f0 * c.d.fr.f0, scl = 1.0 / ((double)n * f02 * f02);
        double z[8];
        int i;
        epi__accum_ls(&c.d, c.M_ls);
        epi__accum_taubin(&c.d, c.M8, c.N8, z);
        for (i = 0; i < 81; i++)
            c.M_ls[i] *= scl;
        for (i = 0; i < 64; i++) {
            c.M8[i] *= scl;
            c.N8[i] *= scl * f02;
        }
    }

    t.check = time_us(st_check, &c, budget_s);
    t.frame = time_us(st_frame, &c, budget_s);
    t.acc_ls = time_us(st_accum_ls, &c, budget_s);
    t.ls = time_us(st_ls, &c, budget_s);
    t.eig = time_us(st_eig9, &c, budget_s);
    t.acc_tb = time_us(st_accum_taubin, &c, budget_s);
    t.tb = time_us(st_taubin, &c, budget_s);
    t.gen = time_us(st_geneig8, &c, budget_s);
    t.acc_ml = time_us(st_accum_ml, &c, budget_s);
    t.gs = time_us(st_gs_pass, &c, budget_s);
    t.res = time_us(st_accum_results, &c, budget_s);
    epi__accum_ml(&c.d, c.u, c.M_ml, c.L_ml, NULL);
    t.it = time_us(st_efns_step, &c, budget_s);
    t.svd = time_us(st_svd_correct, &c, budget_s);

    report(n, rt, &t);
    epi_bench_scene_free(&sc);
    free(x1);
    free(x2);
    free(c.tilde);
    return 0;
}

int main(int argc, char **argv)
{
    size_t sizes[8] = { 100, 1000, 10000 };
    int nsizes = 3, i;
    double budget_s = 0.05;
    rates rt;
    for (i = 1; i < argc; i++) {
        if (i + 1 < argc && strcmp(argv[i], "--budget-ms") == 0) {
            budget_s = atof(argv[++i]) / 1000.0;
        } else if (i + 1 < argc && strcmp(argv[i], "--n") == 0) {
            char *p = argv[++i];
            nsizes = 0;
            while (*p != '\0' && nsizes < 8) {
                sizes[nsizes++] = (size_t)strtoul(p, &p, 10);
                if (*p == ',')
                    p++;
                else if (*p != '\0')
                    break;
            }
        } else {
            fprintf(stderr, "usage: breakdown [--n N[,N...]] [--budget-ms B]\n");
            return 2;
        }
    }
    if (!(budget_s > 0.0) || nsizes < 1)
        return 2;
    measure_rates(&rt, budget_s);
    printf("# libepipolar %s: cost of each stage of one estimate (bench/breakdown)\n\n", epi_version_string());
    printf("Machine rates (measured now): %.2f Gflop/s of independent SSE2 multiply-adds, reading %.1f GB/s "
           "(32 kB, in cache), %.1f GB/s (16 MB)\n",
           rt.flops_per_us * 1e-3, rt.bytes_per_us_small * 1e-3, rt.bytes_per_us_large * 1e-3);
    printf("Floor: a stage's flops at that rate or its bytes at that bandwidth, whichever is larger. Medians of 7 "
           "batches; the machine is shared, compare stages of one run.\n");
    for (i = 0; i < nsizes; i++)
        if (sizes[i] < 8 || run_n(sizes[i], &rt, budget_s) != 0) {
            fprintf(stderr, "breakdown: N = %zu failed\n", sizes[i]);
            return 1;
        }
    return 0;
}
