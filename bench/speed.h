/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/speed's parts (speed.c: the configurations and the rounds;
 * speed_time.c: one call, its timing and its untimed profile;
 * speed_report.c: the printed tables).
 */
#ifndef EPI_BENCH_SPEED_H
#define EPI_BENCH_SPEED_H

#include <stddef.h>

#include "epipolar.h"
#include "lapack_count.h"
#include "recon_dyn.h"
#include "scene.h"

#define NMETH 9
#define NDATA 8
#define MAXN 8
#define MAXCONF (NMETH + 5)
#define CONF_CV64 (-1)
#define CONF_CV32 (-2)
#define CONF_PIPELINE (-3)
/* calls per draw in the untimed profile pass */
#define PROFILE_REPS 5

/* the recon entry points, filled once in main (recon_dyn.c), read-only after */
extern epi_bench_recon_api speed_recon_api;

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

/* speed_time.c */
double now_s(void);
double cpu_s(void);
double median(double *v, size_t n);
void calibrate(config *c, double budget_s, int rounds);
void time_round(config *c, double *scratch);
void profile(config *c);
void lapack_unit_costs(double out_us[3]);

/* speed_report.c */
void cpu_model(char *buf, size_t size);
void load_average(char *buf, size_t size);

/* What the report prints besides the configurations' results. */
typedef struct speed_run {
    config (*conf)[MAXCONF];
    const int *nconf;
    int nsizes, rounds, use_cv, have_recon;
    const size_t *sizes;
    double budget_s, t_start;
    const double *unit; /* lapack_unit_costs */
    const char *cpu, *la, *load0, *load1, *handles;
} speed_run;
void speed_report(const speed_run *r);

#endif
