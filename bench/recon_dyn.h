/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The reconstruction entry points that bench/speed times, looked up at run
 * time in the already-loaded libepipolar (dlsym on the public names), so
 * that the benchmark builds and runs against a library that declares
 * epi_recon_* in its header but does not export it yet; the pipeline line
 * then reads "not available". Once epi_recon_* ships, direct calls would do.
 */
#ifndef EPI_BENCH_RECON_DYN_H
#define EPI_BENCH_RECON_DYN_H

#include "epipolar.h"

typedef struct epi_bench_recon_api {
    epi_recon *(*create)(void);
    void (*release)(epi_recon *rec);
    epi_status (*set_param)(epi_recon *rec, epi_recon_param p, double value);
    epi_status (*set_principal_points)(epi_recon *rec, const double pp1[2], const double pp2[2]);
    epi_status (*run)(epi_recon *rec, const double *x1, const double *x2, size_t n);
    epi_status (*fundamental)(const epi_recon *rec, double F_out[9]);
} epi_bench_recon_api;

/** @return 0 when every entry point was found, -1 otherwise (api zeroed). */
int epi_bench_recon_api_load(epi_bench_recon_api *api);

#endif
