/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * One estimate of F with the configured method (fit.c): between the
 * epi_fmat handle, which owns the parameters and the results, and the
 * estimators of methods.h. The handle fills an epi__fmat_config from its
 * parameters; nothing here sees the handle.
 */
#ifndef EPI_FMAT_FIT_H
#define EPI_FMAT_FIT_H

#include "methods.h"

/** The parameters of one estimate. */
typedef struct epi__fmat_config {
    int method;             /* enum epi_fmat_method */
    int init;               /* enum epi_fmat_init */
    int solver;             /* enum epi_fmat_solver */
    int max_iter;
    double tol;
    int center_given;       /* EPI_FMAT_CENTER_GIVEN: both images centred at (cx, cy) */
    double cx, cy, f0;      /* px; f0 = 0: automatic */
    int homography_check;   /* 1: the homography test of the methods that minimise J */
    epi__robust_opts robust; /* kind EPI_FMAT_ROBUST_NONE: every point is an inlier */
} epi__fmat_config;

/** Where a fit reports and allocates, and what it runs. */
typedef struct epi__fitter {
    epi__msg *msg;
    const epi__allocator *alloc;
    const epi__fmat_config *cfg;
} epi__fitter;

/** One fit of the configured method: what epi_fmat_estimate computes on the
 *  points it is given (all of them, or the inliers of a robust estimate). */
typedef struct epi__fit {
    double u[9];   /* paper representation of the result */
    double M[81];  /* sum xi xi^T / (u, V0 u) at u, for the covariance */
    double F[9];   /* the user's F */
    double s[3];   /* its singular values */
    epi__frame fr;
    double J, J_H, reproj;
    int iterations, converged, method_used, homography;
} epi__fit;

/** The configured method on the n >= 8 checked points. F_start != NULL: a
 *  trial fit of robust estimation, started from F_start (user F) when the
 *  method iterates; only r->F is computed. */
epi_status epi__fmat_fit(const epi__fitter *f, const double *x1, const double *x2, size_t n, const double *F_start,
                         epi__fit *r);

/** Robust estimation (f->cfg->robust): samples in the frame of all points,
 *  the configured method on the inliers (r receives that fit), the n-byte
 *  inlier mask into mask, the search's figures into info. @p rng is the
 *  handle's generator. */
epi_status epi__fmat_fit_robust(const epi__fitter *f, const double *x1, const double *x2, size_t n, uint64_t *rng,
                                unsigned char *mask, epi__fit *r, epi__robust_info *info);

#endif /* EPI_FMAT_FIT_H */
