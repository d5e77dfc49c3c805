/* SPDX-License-Identifier: BSD-3-Clause */
/* The epi_fmat handle: parameters, argument checks, and the results users
 * read back. The estimate itself is fit.c, robust estimation around it
 * src/fmat/robust/. */
#include <float.h>
#include <stdlib.h>

#include "batch.h"
#include "fit.h"

#define EPI__PARAM_DEF "fmat/fmat_params.def" /* relative to src/ */
#define EPI__PARAM_TABLE epi__fmat_param_table
#define EPI__PARAM_HANDLE "epi_fmat"
#define EPI__PARAM_PUBLIC epi_fmat /* defines epi_fmat_param_bounds, _count, _key, _info, _choice */
#include "../core/param_table.inc"

#define EPI__NPARAM (sizeof epi__fmat_param_table_defs / sizeof epi__fmat_param_table_defs[0])
/* the last result key of enum epi_fmat_info: it sizes info[], and EPI__INFO
 * rejects any key past it at compile time */
#define EPI__FMAT_INFO_LAST EPI_FMAT_INFO_DEGENERATE_SAMPLES
#define EPI__NFINFO (EPI__FMAT_INFO_LAST - EPI_FMAT_INFO_RESIDUAL + 1)

struct epi_fmat {
    epi__allocator alloc;  /* the caller's, or malloc/free */
    epi__workspace ws;     /* per-call scratch, kept between calls (internal.h) */
    epi__msg msg;
    /* parameters, in the rows of fmat_params.def */
    double param[EPI__NPARAM];
    /* results of the last successful estimate */
    int has_result;
    double u[9];           /* paper representation of the result */
    double M[81];          /* sum xi xi^T / (u, V0 u) at u, for the covariance */
    epi__frame fr;
    double info[EPI__NFINFO]; /* indexed by key - EPI_FMAT_INFO_RESIDUAL */
    int has_reprojection;
    int has_robust;        /* the result came from robust estimation: mask and robust info are valid */
    size_t n;              /* correspondences of the result */
    unsigned char *mask;   /* inlier mask of a robust result (owned, mask_cap bytes) */
    size_t mask_cap;
    uint64_t rng;          /* robust sampling, seeded from EPI_FMAT_SEED at every estimate */
};

static int epi__fmat_param_index(epi_fmat_param p) { return epi__param_index(&epi__fmat_param_table, (int)p); }

epi_fmat *epi__fmat_new(const epi__allocator *a)
{
    epi_fmat *est = (epi_fmat *)epi__alloc_array(a, 1, sizeof(epi_fmat));
    if (est == NULL)
        return NULL;
    memset(est, 0, sizeof *est);
    est->alloc = *a;
    epi__ws_init(&est->ws, &est->alloc);
    epi__param_defaults(&epi__fmat_param_table, est->param);
    return est;
}

epi_fmat *epi_fmat_create(void)
{
    return epi__fmat_new(&epi__default_allocator);
}

epi_fmat *epi_fmat_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                         void (*free_fn)(void *user, void *ptr), void *user)
{
    epi__allocator a;
    if (epi__allocator_make(&a, alloc_fn, free_fn, user) < 0)
        return NULL;
    return epi__fmat_new(&a);
}

void epi_fmat_free(epi_fmat *est)
{
    epi__allocator a;
    if (est == NULL)
        return;
    a = est->alloc;
    epi__ws_free(&est->ws);
    epi__release(&a, est->mask);
    epi__release(&a, est);
}

epi_status epi_fmat_set_param(epi_fmat *est, epi_fmat_param p, double value)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    return epi__param_set(&epi__fmat_param_table, est->param, (int)p, value, &est->msg);
}

epi_status epi_fmat_get_param(const epi_fmat *est, epi_fmat_param p, double *value_out)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    return epi__param_get(&epi__fmat_param_table, est->param, (int)p, value_out);
}

const char *epi_fmat_last_message(const epi_fmat *est)
{
    if (est == NULL)
        return "epi_fmat handle is NULL";
    return est->msg.text;
}

#define EPI__P(est, key) ((est)->param[epi__fmat_param_index(key)])
/* a result key as an index of info[]; a key past EPI__FMAT_INFO_LAST does not compile */
#define EPI__INFO(est, key) ((est)->info[(key) - EPI_FMAT_INFO_RESIDUAL + 0 * EPI__INFO_CHECK(key)])
#define EPI__INFO_CHECK(key) (int)sizeof(char[(key) >= EPI_FMAT_INFO_RESIDUAL && (key) <= EPI__FMAT_INFO_LAST ? 1 : -1])

/* The parameters of an estimate, for fit.c. */
static void epi__fmat_config_of(const epi_fmat *est, epi__fmat_config *c)
{
    c->method = (int)EPI__P(est, EPI_FMAT_METHOD);
    c->init = (int)EPI__P(est, EPI_FMAT_INIT);
    c->solver = (int)EPI__P(est, EPI_FMAT_ML_SOLVER);
    c->max_iter = (int)EPI__P(est, EPI_FMAT_MAX_ITER);
    c->tol = EPI__P(est, EPI_FMAT_TOL);
    c->center_given = EPI__P(est, EPI_FMAT_CENTERING) == EPI_FMAT_CENTER_GIVEN;
    c->cx = EPI__P(est, EPI_FMAT_CENTER_X);
    c->cy = EPI__P(est, EPI_FMAT_CENTER_Y);
    c->f0 = EPI__P(est, EPI_FMAT_F0);
    c->homography_check = EPI__P(est, EPI_FMAT_HOMOGRAPHY_CHECK) != 0.0;
    c->robust.kind = (int)EPI__P(est, EPI_FMAT_ROBUST);
    c->robust.threshold = EPI__P(est, EPI_FMAT_ROBUST_THRESHOLD);
    c->robust.confidence = EPI__P(est, EPI_FMAT_ROBUST_CONFIDENCE);
    c->robust.max_trials = (long)EPI__P(est, EPI_FMAT_ROBUST_MAX_TRIALS);
    c->robust.adaptive = EPI__P(est, EPI_FMAT_ROBUST_ADAPTIVE) != 0.0;
    c->robust.degeneracy_check = EPI__P(est, EPI_FMAT_ROBUST_DEGENERACY_CHECK) != 0.0;
    c->robust.seed = (uint64_t)EPI__P(est, EPI_FMAT_SEED);
}

/* Workspace bytes of one estimate: the robust search's block, and inside
 * it (its trial and final fits) the Gold Standard's 4n corrections. */
static size_t epi__fmat_ws_need(size_t n, int robust, int gold)
{
    size_t b = 0; /* SIZE_MAX when it overflows (n <= SIZE_MAX / 64 keeps the counts exact) */
    if (robust)
        b = epi__ws_bytes(EPI__ROBUST_WORK_DOUBLES(n), sizeof(double));
    if (gold)
        b = epi__size_add(b, epi__ws_bytes(4 * n, sizeof(double)));
    return b;
}

size_t epi__fmat_memory_bound(size_t n, int robust)
{
    size_t b;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return 0;
    /* the handle, the inlier mask (robust only), the workspace */
    b = epi__size_add(sizeof(epi_fmat) + (robust ? n : 0), epi__fmat_ws_need(n, robust, 1));
    return b == SIZE_MAX ? 0 : b;
}

size_t epi_fmat_memory_bound(size_t n)
{
    return epi__fmat_memory_bound(n, 1);
}

/* Grow the inlier mask (robust only; kept by the handle) and the workspace
 * for n points. */
static epi_status epi__fmat_grow(epi_fmat *est, size_t n, int robust, int gold)
{
    EPI_FAIL_IF(robust && epi__mask_grow(&est->alloc, &est->mask, &est->mask_cap, n) < 0, &est->msg,
                EPI_E_NO_MEMORY, "cannot allocate the inlier mask of %zu bytes", n);
    EPI_FAIL_IF(epi__ws_reserve(&est->ws, epi__fmat_ws_need(n, robust, gold)) < 0, &est->msg, EPI_E_NO_MEMORY,
                "cannot allocate the workspace for %zu correspondences", n);
    return EPI_OK;
}

epi_status epi__fmat_reserve(epi_fmat *est, size_t n, int robust)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    est->has_result = 0; /* growing the mask loses a robust result's */
    EPI_FAIL_IF(n > SIZE_MAX / (8 * sizeof(double)), &est->msg, EPI_E_OVERFLOW,
                "n = %zu correspondences: array sizes overflow", n);
    return epi__fmat_grow(est, n, robust, 1);
}

epi_status epi_fmat_reserve(epi_fmat *est, size_t n)
{
    return epi__fmat_reserve(est, n, 1);
}

epi_status epi_fmat_estimate(epi_fmat *est, const double *x1, const double *x2, size_t n, double F_out[9])
{
    epi__fmat_config cfg;
    epi__fitter f;
    epi__fit r;
    epi__robust_info ri;
    size_t n_fit = n;
    int method, robust;

    if (est == NULL)
        return EPI_E_INVALID_ARG;
    method = (int)EPI__P(est, EPI_FMAT_METHOD);
    robust = (int)EPI__P(est, EPI_FMAT_ROBUST);
    epi__msg_clear(&est->msg);
    est->has_result = 0;
    EPI_FAIL_IF(F_out == NULL, &est->msg, EPI_E_INVALID_ARG, "F_out must not be NULL");
    EPI_TRY(epi__check_points(&est->msg, x1, x2, n));
    EPI_FAIL_IF(epi__overlaps(F_out, 9 * sizeof(double), x1, 2 * n * sizeof(double)) ||
                    epi__overlaps(F_out, 9 * sizeof(double), x2, 2 * n * sizeof(double)),
                &est->msg, EPI_E_ALIASING, "F_out overlaps x1 or x2");

    EPI_TRY(epi__fmat_grow(est, n, robust != EPI_FMAT_ROBUST_NONE, method == EPI_FMAT_METHOD_GOLD_STANDARD));

    memset(&ri, 0, sizeof ri);
    epi__fmat_config_of(est, &cfg);
    f.msg = &est->msg;
    f.alloc = epi__ws_allocator(&est->ws);
    f.cfg = &cfg;
    if (robust == EPI_FMAT_ROBUST_NONE) {
        EPI_TRY(epi__fmat_fit(&f, x1, x2, n, NULL, &r));
    } else {
        EPI_TRY(epi__fmat_fit_robust(&f, x1, x2, n, &est->rng, est->mask, &r, &ri));
        n_fit = ri.inliers;
    }

    memcpy(est->u, r.u, sizeof r.u);
    memcpy(est->M, r.M, sizeof r.M);
    est->fr = r.fr;
    EPI__INFO(est, EPI_FMAT_INFO_RESIDUAL) = r.J;
    EPI__INFO(est, EPI_FMAT_INFO_REPROJECTION_ERROR) = r.reproj;
    est->has_reprojection = (method == EPI_FMAT_METHOD_GOLD_STANDARD);
    EPI__INFO(est, EPI_FMAT_INFO_SIGMA) = sqrt(r.J / (double)(n_fit - 7));
    EPI__INFO(est, EPI_FMAT_INFO_ITERATIONS) = r.iterations;
    EPI__INFO(est, EPI_FMAT_INFO_CONVERGED) = r.converged;
    EPI__INFO(est, EPI_FMAT_INFO_METHOD_USED) = r.method_used;
    EPI__INFO(est, EPI_FMAT_INFO_N) = (double)n;
    EPI__INFO(est, EPI_FMAT_INFO_F0) = r.fr.f0;
    EPI__INFO(est, EPI_FMAT_INFO_RANK_RATIO) = r.s[2] / r.s[0];
    EPI__INFO(est, EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL) = r.J_H;
    EPI__INFO(est, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED) = r.homography;
    EPI__INFO(est, EPI_FMAT_INFO_INLIERS) = (double)n_fit;
    EPI__INFO(est, EPI_FMAT_INFO_TRIALS) = (double)ri.trials;
    EPI__INFO(est, EPI_FMAT_INFO_ROBUST_SCORE) = ri.score;
    EPI__INFO(est, EPI_FMAT_INFO_ROBUST_THRESHOLD) = ri.threshold;
    EPI__INFO(est, EPI_FMAT_INFO_DEGENERATE_SAMPLES) = (double)ri.degenerate;
    est->has_robust = (robust != EPI_FMAT_ROBUST_NONE);
    est->n = n;
    est->has_result = 1;
    memcpy(F_out, r.F, sizeof r.F);
    /* the homography is the cause when both apply: a degenerate scene is
     * also why the iterations wander */
    if (r.homography)
        return epi__fail(&est->msg, EPI_W_HOMOGRAPHY,
                         "a homography explains the %s as well as F (residual %.6g vs %.6g px^2): "
                         "planar scene or pure rotation; F is not reliable%s",
                         robust == EPI_FMAT_ROBUST_NONE ? "correspondences" : "inliers", r.J_H, r.J,
                         r.converged ? "" : " (the iterations did not converge either)");
    if (!r.converged)
        return epi__fail(&est->msg, EPI_W_NOT_CONVERGED,
                         "method \"%s\" did not converge (%d iterations, max_iter %d); the last iterate is returned",
                         epi__param_choice_name(&epi__fmat_param_table, EPI_FMAT_METHOD, method), r.iterations,
                         (int)EPI__P(est, EPI_FMAT_MAX_ITER));
    return EPI_OK;
}

epi_status epi_fmat_get_info(const epi_fmat *est, epi_fmat_info key, double *value_out)
{
    long long k = (long long)key - (long long)EPI_FMAT_INFO_RESIDUAL; /* in long long: no overflow for any key */
    if (est == NULL || value_out == NULL || k < 0 ||
        k >= (long long)EPI__NFINFO)
        return EPI_E_INVALID_ARG;
    if (!est->has_result || (key == EPI_FMAT_INFO_REPROJECTION_ERROR && !est->has_reprojection) ||
        ((key == EPI_FMAT_INFO_ROBUST_SCORE || key == EPI_FMAT_INFO_ROBUST_THRESHOLD) && !est->has_robust))
        return EPI_E_NO_RESULT;
    *value_out = est->info[k];
    return EPI_OK;
}

epi_status epi_fmat_covariance(const epi_fmat *est, double cov_out[81])
{
    double Vu[81], VF[81], sigma;
    if (est == NULL || cov_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    sigma = EPI__INFO(est, EPI_FMAT_INFO_SIGMA);
    if (epi__cov_u_from_M(est->u, est->M, sigma * sigma, Vu) < 0)
        return EPI_E_NUMERICAL;
    epi__frame_cov_to_F(&est->fr, est->u, Vu, VF);
    if (!epi__all_finite(VF, 81))
        return EPI_E_NUMERICAL;
    memcpy(cov_out, VF, sizeof VF);
    return EPI_OK;
}

epi_status epi_fmat_inliers(const epi_fmat *est, unsigned char *mask_out, size_t n)
{
    if (est == NULL || mask_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    if (n != est->n)
        return EPI_E_INVALID_ARG;
    if (est->has_robust)
        memcpy(mask_out, est->mask, n);
    else
        memset(mask_out, 1, n);
    return EPI_OK;
}

/* ---------------------------------------------------------------------
 * Services for batch.c (batch.h)
 * --------------------------------------------------------------------- */

epi_fmat *epi__fmat_clone(const epi_fmat *est, const epi__allocator *a)
{
    epi_fmat *c = (epi_fmat *)epi__alloc_array(a, 1, sizeof(epi_fmat));
    if (c == NULL)
        return NULL;
    memset(c, 0, sizeof *c);
    c->alloc = *a;
    /* the clone's workspace draws on the clone's own allocator copy, never
     * on est's: each batch worker grows and frees only its own */
    epi__ws_init(&c->ws, &c->alloc);
    memcpy(c->param, est->param, sizeof c->param);
    return c;
}

const epi__allocator *epi__fmat_allocator(const epi_fmat *est)
{
    return &est->alloc;
}

epi__msg *epi__fmat_reset(epi_fmat *est)
{
    est->has_result = 0;
    epi__msg_clear(&est->msg);
    return &est->msg;
}
