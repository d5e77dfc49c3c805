/* SPDX-License-Identifier: BSD-3-Clause */
/* The epi_emat handle's state, shared by emat_handle.c, emat_params.c and
 * the estimation pipeline (estimate_e.c). */
#ifndef EPI_EMAT_HANDLE_H
#define EPI_EMAT_HANDLE_H

#include "emat.h"

#define EPI__EMAT_NPARAM 16
#define EPI__EMAT_NINFO 10 /* EPI_EMAT_INFO_RESIDUAL .. EPI_EMAT_INFO_REPROJECTION */

struct epi_emat {
    epi__allocator alloc; /* the caller's, or malloc/free */
    epi__workspace ws;    /* per-call scratch, kept between calls (internal.h) */
    epi__msg msg;
    double param[EPI__EMAT_NPARAM]; /* indexed by epi__emat_param_index */
    /* the last successful estimate */
    int has_result, has_cov;
    double E[9], R[9], t[3], cov[36];
    double info[EPI__EMAT_NINFO]; /* indexed by key - EPI_EMAT_INFO_RESIDUAL */
    size_t n;
    unsigned char *mask; /* n bytes, owned (mask_cap) */
    size_t mask_cap;
    uint64_t rng;
};

#define EPI__EMAT_P(est, key) ((est)->param[epi__emat_param_index(key)])

int epi__emat_param_index(int key);
void epi__emat_param_defaults(double *values);
epi_status epi__emat_param_set(double *values, int key, double value, epi__msg *msg);

/** Workspace bytes of one estimate with n points (estimate_e.c's work
 *  arrays); SIZE_MAX when it overflows. */
size_t epi__emat_ws_need(size_t n);

/** The pipeline on checked arguments; writes the result into est; its
 *  buffers come from est->ws, reserved for n points by the caller.
 *  @return a status of epi_emat_estimate. */
epi_status epi__emat_run(epi_emat *est, const double *x1, const double *x2, size_t n, const double Ki1[9],
                         const double Ki2[9]);

#endif
