/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The estimators of 000 (Kanatani & Sugaya 2008), in the papers'
 * representation (kernels.h). Each works on a unit 9-vector u in place:
 * iterative ones start from the u they are given. None of them allocates;
 * only the Gold Standard needs per-point state, which its caller provides.
 */
#ifndef EPI_FMAT_METHODS_H
#define EPI_FMAT_METHODS_H

#include "../kernels/kernels.h"

typedef struct epi__opts {
    int max_iter;   /* iteration limit of every loop */
    double tol;     /* convergence threshold on |u' - u| */
    int solver;     /* enum epi_fmat_solver */
    int trial;      /* 1: a trial fit of robust estimation (one step from a close start) */
} epi__opts;

typedef struct epi__iterinfo {
    int iterations; /* of the last loop run */
    int converged;  /* 1 or 0 */
} epi__iterinfo;

/* Closed-form initial values (unconstrained): LS, eqs. (39)-(40), and Taubin. */
epi_status epi__fmat_taubin(epi__msg *msg, const epi__data *d, double u[9]);  /* eqs. (41)-(46) */
/** LS also tests the rank of the data: EPI_E_DEGENERATE when they leave F
 *  undetermined. ls_eval_out (may be NULL) receives the 9 eigenvalues of
 *  M_LS / (n f0^4), ascending. */
epi_status epi__fmat_ls_checked(epi__msg *msg, const epi__data *d, double u[9], double ls_eval_out[9]);
/** The same two from the monomial sums of d (epi__accum_monomials; NULL:
 *  accumulated here), so that LS and Taubin share one pass over the points. */
epi_status epi__fmat_ls_from(epi__msg *msg, const epi__data *d, const double *mono, double u[9],
                             double ls_eval_out[9]);
epi_status epi__fmat_taubin_from(epi__msg *msg, const epi__data *d, const double *mono, double u[9]);

/* Homography test (homography_test.c): planar scene or pure rotation. */
int epi__fmat_homography_screen(const double ls_eval[9]);
epi_status epi__fmat_homography_residual(const epi__data *d, double *J_H);
int epi__fmat_prefers_homography(double J_F, double J_H, size_t n);

/* Unconstrained ML (section 3.2). */
epi_status epi__fmat_fns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_heiv(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_pgn(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
/** The solver chosen by o->solver. */
epi_status epi__fmat_ml(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);

/* A posteriori rank correction (section 3.1). */
epi_status epi__fmat_svd_correct(epi__msg *msg, double u[9]);
epi_status epi__fmat_optimal_correct(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o,
                                     epi__iterinfo *it);

/* Internal and external access (sections 4, 5). */
epi_status epi__fmat_lm7(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_cfns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
epi_status epi__fmat_efns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it);
/** The state of EFNS's step-6 relaxation (efns.c) between iterations. */
typedef struct epi__efns_relax {
    double local;     /* steps below this take the split relaxation */
    double prev_step; /* the last step */
    int growing;      /* steps in a row that did not shrink */
    int midpoint;     /* 1: the paper's midpoint from now on */
} epi__efns_relax;
void epi__efns_relax_init(epi__efns_relax *r, const epi__opts *o);
/** EFNS's start: u projected to rank 2 (SVD correction), except in a trial fit. */
epi_status epi__efns_start(epi__msg *msg, const epi__opts *o, double u[9]);
/** One EFNS iteration, steps 2-6, from M and L of eq. (21) accumulated at
 *  u: u moves to the relaxed update (to u' itself, with *done = 1, when
 *  *step_out = |u' - u| < tol). */
epi_status epi__efns_step(epi__msg *msg, epi__efns_relax *r, const double M[81], const double L[81], double u[9],
                          double tol, double *step_out, int *done);

/** Gold Standard (section 7): EFNS-based bundle adjustment. @p d->tilde must
 *  be NULL; @p tilde is 4n doubles of scratch that receives the final
 *  corrections. *E_out: reprojection error (eq. 71) in px^2;
 *  *method_out: EPI_FMAT_METHOD_GOLD_STANDARD, or the fallback used. */
epi_status epi__fmat_gold_standard(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o,
                                   epi__iterinfo *it, double *tilde, double *E_out, int *method_out);

/* epi__u_distance and epi__u_align (unit-vector comparisons): kernels.h */

/* ======================================================================
 * Robust estimation: src/fmat/robust/, seven_point.c
 * ====================================================================== */

#include <stdint.h>

/** The 7-point solver in a normalised frame: q1, q2 hold 7 points each as
 *  interleaved (x, y), centred and divided by f0. G_out receives up to
 *  three unit-norm 3x3 matrices (row-major) with (x2, y2, 1) G (x1, y1, 1)^T
 *  = 0 and det G = 0 (G is the transpose of the papers' F in that frame).
 *  @return the number of solutions, 0 when the seven equations are not
 *  independent. */
int epi__seven_point_solve(const double *q1, const double *q2, double G_out[27]);

/** Options of one robust estimate (from the handle's parameters). */
typedef struct epi__robust_opts {
    int kind;             /* enum epi_fmat_robust, not NONE */
    double threshold;     /* inlier threshold on the Sampson distance, px */
    double confidence;    /* of the adaptive stopping rule */
    long max_trials;      /* samples of 7 */
    int adaptive;         /* 1: stop when confidence is reached */
    int degeneracy_check; /* 1: DEGENSAC test of each new best hypothesis */
    uint64_t seed;
} epi__robust_opts;

/** What a final fit knows of its points: its result u in its own frame fr
 *  and M = sum xi xi^T / (u, V0 u) there (the matrix of its covariance). */
typedef struct epi__fit_moments {
    double u[9];
    double M[81];
    epi__frame fr;
} epi__fit_moments;

/** Fit F (user convention) on the m >= 8 correspondences x1, x2 (pixels)
 *  with the configured method. F_start == NULL: a final fit, computed as
 *  epi_fmat_estimate would on these points alone (the caller keeps its
 *  details; the last final fit is the result); moments (may be NULL)
 *  receives its u, M and frame. Otherwise a trial fit (local optimisation,
 *  deletion tests) whose iterations start from the user F F_start (moments
 *  is then NULL); its failures, other than EPI_E_NO_MEMORY, only end that
 *  trial. */
typedef epi_status (*epi__robust_fit_fn)(void *ctx, const double *F_start, const double *x1, const double *x2,
                                         size_t m, double F_out[9], epi__fit_moments *moments);

typedef struct epi__robust_info {
    size_t inliers;    /* of the returned F */
    long trials;       /* samples of 7 drawn */
    long degenerate;   /* best hypotheses found H-degenerate */
    double score;      /* of the returned F: RANSAC inlier count; MSAC, LO: sum min(d^2, t^2) px^2;
                          LMedS median d^2 px^2 */
    double threshold;  /* inlier threshold used, px (LMedS: 2.5 sigma from the median) */
} epi__robust_info;

/** Seed the per-handle generator. */
void epi__robust_seed(uint64_t *state, uint64_t seed);

/** Doubles of one epi__fit_moments */
#define EPI__FIT_MOMENTS_DOUBLES ((sizeof(epi__fit_moments) + sizeof(double) - 1) / sizeof(double))
/** Doubles of the one block epi__robust_estimate allocates for n points:
 *  9n doubles, the final fit's moments, 2n indices, 4n bytes (n <= SIZE_MAX
 *  / 64, checked by the caller). */
#define EPI__ROBUST_WORK_DOUBLES(n) \
    (9 * (n) + EPI__FIT_MOMENTS_DOUBLES + 2 * (n) * ((sizeof(size_t) + sizeof(double) - 1) / sizeof(double)) + \
     (4 * (n) + sizeof(double) - 1) / sizeof(double))
/** Robust estimate on n >= 8 points (checked by the caller) in the frame fr
 *  of all points: search, then refit with @p fit on the inliers until the
 *  set is stable. The last final fit (F_start == NULL) produced F_out. mask_out (n
 *  bytes) receives 1 for the inliers of F_out. Scratch comes from @p al.
 *  On failure mask_out, F_out and info are untouched. */
epi_status epi__robust_estimate(epi__msg *msg, const epi__allocator *al, const epi__robust_opts *o,
                                const double *x1, const double *x2, size_t n, const epi__frame *fr,
                                epi__robust_fit_fn fit, void *ctx, uint64_t *rng, unsigned char *mask_out,
                                double F_out[9], epi__robust_info *info);
/* ====================================================================== end robust */

#endif /* EPI_FMAT_METHODS_H */
