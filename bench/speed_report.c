/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/speed: the printed report (machine, medians, CPU times, ratios,
 * work per call, targets, the minimal solvers' section).
 */
#define _XOPEN_SOURCE 700 /* getrusage, sysconf */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "speed.h"
#include "speed_minimal.h"
#ifdef EPI_BENCH_OPENCV
#  include "opencv_fm.h"
#endif

/* ------------------------------------------------------------ the machine */

void cpu_model(char *buf, size_t size)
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

void load_average(char *buf, size_t size)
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

static void fmt_bytes(char *buf, size_t size, size_t b)
{
    if (b == 0)
        snprintf(buf, size, "0");
    else if (b < 10000)
        snprintf(buf, size, "%zu B", b);
    else
        snprintf(buf, size, "%.0f kB", (double)b / 1000.0);
}

void speed_report(const speed_run *run)
{
    config (*conf)[MAXCONF] = run->conf;
    const int *nconf = run->nconf, nsizes = run->nsizes, rounds = run->rounds, use_cv = run->use_cv;
    const size_t *sizes = run->sizes;
    const double budget_s = run->budget_s, *unit = run->unit;
    const char *cpu = run->cpu, *la = run->la, *load0 = run->load0, *load1 = run->load1, *handles = run->handles;
    char blas[256];
    struct rusage ru;
    int i, k;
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
    if (!run->have_recon)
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
           now_s() - run->t_start);

}
