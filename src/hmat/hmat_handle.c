/* SPDX-License-Identifier: BSD-3-Clause */
/* The epi_hmat handle: parameters (hmat_params.def), argument checks, the
 * method, robust estimation around it, and the results users read back. */
#include <stdint.h>
#include <stdlib.h>

#include "hmat.h"

#define EPI__PARAM_DEF "hmat/hmat_params.def" /* relative to src/ */
#define EPI__PARAM_TABLE epi__hmat_param_table
#define EPI__PARAM_HANDLE "epi_hmat"
#define EPI__PARAM_PUBLIC epi_hmat /* defines epi_hmat_param_bounds, _count, _key, _info, _choice */
#include "../core/param_table.inc"

#define EPI__HNPARAM (sizeof epi__hmat_param_table_defs / sizeof epi__hmat_param_table_defs[0])

static int epi__hmat_param_index(int key) { return epi__param_index(&epi__hmat_param_table, key); }

/* --- the handle ------------------------------------------------------------ */

struct epi_hmat {
    epi__allocator alloc; /* the caller's, or malloc/free */
    epi__workspace ws;    /* per-call scratch, kept between calls (internal.h) */
    epi__msg msg;
    double param[EPI__HNPARAM];
    int has_result;
    double cov[81];       /* covariance of the returned H */
    double info[16];      /* indexed by key - EPI_HMAT_INFO_RESIDUAL */
    int has_reprojection;
    int has_robust;
    size_t n;
    unsigned char *mask;  /* inlier mask (owned, mask_cap bytes) */
    size_t mask_cap;
};

#define EPI__P(est, key) ((est)->param[epi__hmat_param_index(key)])
#define EPI__INFO(est, key) ((est)->info[(key) - EPI_HMAT_INFO_RESIDUAL])

static epi_hmat *epi__hmat_new(const epi__allocator *a)
{
    epi_hmat *est = (epi_hmat *)epi__alloc_array(a, 1, sizeof(epi_hmat));
    if (est == NULL)
        return NULL;
    memset(est, 0, sizeof *est);
    est->alloc = *a;
    epi__ws_init(&est->ws, &est->alloc);
    epi__param_defaults(&epi__hmat_param_table, est->param);
    return est;
}

epi_hmat *epi_hmat_create(void)
{
    return epi__hmat_new(&epi__default_allocator);
}

epi_hmat *epi_hmat_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                         void (*free_fn)(void *user, void *ptr), void *user)
{
    epi__allocator a;
    if (epi__allocator_make(&a, alloc_fn, free_fn, user) < 0)
        return NULL;
    return epi__hmat_new(&a);
}

void epi_hmat_free(epi_hmat *est)
{
    epi__allocator a;
    if (est == NULL)
        return;
    a = est->alloc;
    epi__ws_free(&est->ws);
    epi__release(&a, est->mask);
    epi__release(&a, est);
}

/* Workspace bytes of one estimate: 8n doubles (the inliers' coordinates 4n,
 * the Gold Standard's corrections 4n; epi__hmat_estimate) */
static size_t epi__hmat_ws_need(size_t n)
{
    return epi__ws_bytes(8 * n, sizeof(double));
}

size_t epi_hmat_memory_bound(size_t n)
{
    size_t b;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return 0;
    /* the handle, the inlier mask, the workspace */
    b = epi__size_add(sizeof(epi_hmat) + n, epi__hmat_ws_need(n));
    return b == SIZE_MAX ? 0 : b;
}

/* Grow the inlier mask (kept by the handle) and the workspace for n points;
 * the handle holds no result. The old blocks go first: the peak is the new
 * size only. */
static epi_status epi__hmat_grow(epi_hmat *est, size_t n)
{
    EPI_FAIL_IF(epi__mask_grow(&est->alloc, &est->mask, &est->mask_cap, n) < 0, &est->msg, EPI_E_NO_MEMORY,
                "out of memory (%lu bytes)", (unsigned long)n);
    EPI_FAIL_IF(epi__ws_reserve(&est->ws, epi__hmat_ws_need(n)) < 0, &est->msg, EPI_E_NO_MEMORY,
                "out of memory (%lu doubles)", (unsigned long)(8 * n));
    return EPI_OK;
}

epi_status epi_hmat_reserve(epi_hmat *est, size_t n)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    est->has_result = 0; /* growing the mask loses the result's */
    EPI_FAIL_IF(n > SIZE_MAX / (8 * sizeof(double)), &est->msg, EPI_E_OVERFLOW,
                "n = %lu correspondences overflow the buffer sizes", (unsigned long)n);
    return epi__hmat_grow(est, n);
}

epi_status epi_hmat_set_param(epi_hmat *est, epi_hmat_param p, double value)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    return epi__param_set(&epi__hmat_param_table, est->param, (int)p, value, &est->msg);
}

epi_status epi_hmat_get_param(const epi_hmat *est, epi_hmat_param p, double *value_out)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    return epi__param_get(&epi__hmat_param_table, est->param, (int)p, value_out);
}

const char *epi_hmat_last_message(const epi_hmat *est)
{
    if (est == NULL)
        return "epi_hmat handle is NULL";
    return est->msg.text;
}

static epi_status epi__hmat_check(epi_hmat *est, const double *x1, const double *x2, size_t n,
                                  const double *H_out)
{
    EPI_FAIL_IF(x1 == NULL || x2 == NULL || H_out == NULL, &est->msg, EPI_E_INVALID_ARG,
                "x1, x2 and H_out must not be NULL");
    EPI_FAIL_IF(n < 4, &est->msg, EPI_E_TOO_FEW_POINTS, "a homography needs at least 4 correspondences, got %lu",
                (unsigned long)n);
    EPI_FAIL_IF(n > ((size_t)-1) / (8 * sizeof(double)), &est->msg, EPI_E_OVERFLOW,
                "n = %lu correspondences overflow the buffer sizes", (unsigned long)n);
    EPI_FAIL_IF(!epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n), &est->msg, EPI_E_NONFINITE,
                "a coordinate is NaN or infinite");
    EPI_FAIL_IF(epi__overlaps(H_out, 9 * sizeof(double), x1, 2 * n * sizeof(double)) ||
                    epi__overlaps(H_out, 9 * sizeof(double), x2, 2 * n * sizeof(double)),
                &est->msg, EPI_E_ALIASING, "H_out overlaps x1 or x2");
    return EPI_OK;
}

/* The configured method on d from its DLT; t: 4 d->n doubles of scratch. */
static epi_status epi__hmat_fit(epi_hmat *est, const epi__data *d, double *t, double h[9], int *iterations,
                                int *converged, double *E)
{
    const int method = (int)EPI__P(est, EPI_HMAT_METHOD);
    epi__hopts o;
    o.max_iter = (int)EPI__P(est, EPI_HMAT_MAX_ITER);
    o.tol = EPI__P(est, EPI_HMAT_TOL);
    *iterations = 0;
    *converged = 1;
    *E = -1.0;
    EPI_TRY(epi__hmat_dlt(&est->msg, d, h));
    if (method == EPI_HMAT_METHOD_OPTIMAL)
        EPI_TRY(epi__hmat_fns(&est->msg, d, NULL, h, &o, iterations, converged));
    else if (method == EPI_HMAT_METHOD_GOLD_STANDARD)
        EPI_TRY(epi__hmat_gold(&est->msg, d, h, &o, t, iterations, converged, E));
    return EPI_OK;
}

/* Robust: the best sample's inliers, the fit on them, the inliers of the
 * fit, and once more the fit when those changed. */
static epi_status epi__hmat_robust_fit(epi_hmat *est, const epi__data *d, double *buf, double h[9],
                                       int *iterations, int *converged, double *E, size_t *ninl)
{
    epi__hrobust_opts ro;
    epi__hrobust_result rr;
    uint64_t rng;
    epi__data s;
    unsigned char *mask = est->mask;
    int round;
    epi__rng_seed(&rng, (uint64_t)EPI__P(est, EPI_HMAT_SEED));
    ro.kind = (int)EPI__P(est, EPI_HMAT_ROBUST);
    ro.threshold = EPI__P(est, EPI_HMAT_ROBUST_THRESHOLD);
    ro.confidence = EPI__P(est, EPI_HMAT_ROBUST_CONFIDENCE);
    ro.max_trials = (long)EPI__P(est, EPI_HMAT_ROBUST_MAX_TRIALS);
    ro.adaptive = (int)EPI__P(est, EPI_HMAT_ROBUST_ADAPTIVE);
    ro.refit_method = (int)EPI__P(est, EPI_HMAT_METHOD);
    ro.fit.max_iter = (int)EPI__P(est, EPI_HMAT_MAX_ITER);
    ro.fit.tol = EPI__P(est, EPI_HMAT_TOL);
    EPI_TRY(epi__hmat_robust(&est->msg, d, &ro, &rng, mask, h, &rr, buf));
    EPI__INFO(est, EPI_HMAT_INFO_TRIALS) = (double)rr.trials;
    for (round = 0; round < 3; round++) {
        size_t m = epi__hmat_subset(d, mask, buf, buf + 2 * d->n, &s), m2 = 0, i;
        int same = 1;
        EPI_FAIL_IF(m < 4, &est->msg, EPI_E_TOO_FEW_POINTS, "only %lu inliers: a homography needs 4",
                    (unsigned long)m);
        EPI_TRY(epi__hmat_fit(est, &s, buf + 4 * d->n, h, iterations, converged, E));
        /* the inliers of the refit; stop when they no longer change */
        for (i = 0; i < d->n; i++) {
            double a[3], b[3];
            unsigned char in;
            epi__hmat_bases(d, NULL, i, a, b);
            in = epi__hmat_sampson(h, a, b) <= ro.threshold * ro.threshold;
            same &= in == mask[i];
            mask[i] = in;
            m2 += in;
        }
        *ninl = m2;
        if (same)
            break;
    }
    EPI_FAIL_IF(*ninl < 4, &est->msg, EPI_E_TOO_FEW_POINTS, "only %lu inliers: a homography needs 4",
                (unsigned long)*ninl);
    (void)epi__hmat_subset(d, mask, buf, buf + 2 * d->n, &s);
    {
        double sc = 0.0, t2 = ro.threshold * ro.threshold;
        size_t i;
        for (i = 0; i < d->n; i++) {
            double a[3], b[3], e;
            epi__hmat_bases(d, NULL, i, a, b);
            e = epi__hmat_sampson(h, a, b);
            sc += ro.kind == EPI_HMAT_ROBUST_RANSAC ? (e <= t2) : (e < t2 ? e : t2);
        }
        EPI__INFO(est, EPI_HMAT_INFO_ROBUST_SCORE) = sc;
        EPI__INFO(est, EPI_HMAT_INFO_ROBUST_THRESHOLD) = ro.threshold;
    }
    return EPI_OK;
}

static epi_status epi__hmat_estimate(epi_hmat *est, const double *x1, const double *x2, size_t n, double *buf,
                                     double H_out[9])
{
    const int robust = (int)EPI__P(est, EPI_HMAT_ROBUST) != EPI_HMAT_ROBUST_NONE;
    epi__data d, s;
    double h[9], M[81], J, E, sigma2;
    int iterations, converged;
    size_t ninl = n, i;
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(&est->msg, &d.fr, x1, x2, n, 0, 0.0, 0.0, EPI__P(est, EPI_HMAT_F0)));
    if (robust) {
        EPI_TRY(epi__hmat_robust_fit(est, &d, buf, h, &iterations, &converged, &E, &ninl));
        (void)epi__hmat_subset(&d, est->mask, buf, buf + 2 * n, &s);
    } else {
        s = d;
        memset(est->mask, 1, n);
        EPI_TRY(epi__hmat_fit(est, &d, buf + 4 * n, h, &iterations, &converged, &E));
    }
    EPI_FAIL_IF(epi__hmat_accum(&s, NULL, h, M, &J) < 0, &est->msg, EPI_E_NUMERICAL,
                "a point maps to the line at infinity of image 2: H is singular there");
    sigma2 = s.n > 4 ? J / (2.0 * (double)s.n - 8.0) : 0.0;
    EPI_FAIL_IF(epi__hmat_cov_px(&d.fr, h, M, sigma2, est->cov) < 0, &est->msg, EPI_E_NUMERICAL,
                "the covariance of H is not finite");
    epi__hmat_to_px(&d.fr, h, H_out);
    for (i = 0; i < 9; i++)
        EPI_FAIL_IF(!isfinite(H_out[i]), &est->msg, EPI_E_NUMERICAL, "H is not finite");
    EPI__INFO(est, EPI_HMAT_INFO_RESIDUAL) = J;
    EPI__INFO(est, EPI_HMAT_INFO_REPROJECTION_ERROR) = E;
    EPI__INFO(est, EPI_HMAT_INFO_SIGMA) = sqrt(sigma2);
    EPI__INFO(est, EPI_HMAT_INFO_ITERATIONS) = iterations;
    EPI__INFO(est, EPI_HMAT_INFO_CONVERGED) = converged;
    EPI__INFO(est, EPI_HMAT_INFO_METHOD_USED) = EPI__P(est, EPI_HMAT_METHOD);
    EPI__INFO(est, EPI_HMAT_INFO_N) = (double)n;
    EPI__INFO(est, EPI_HMAT_INFO_F0) = d.fr.f0;
    EPI__INFO(est, EPI_HMAT_INFO_INLIERS) = (double)ninl;
    if (!robust)
        EPI__INFO(est, EPI_HMAT_INFO_TRIALS) = 0.0;
    est->has_reprojection = E >= 0.0;
    est->has_robust = robust;
    if (!converged)
        return epi__fail(&est->msg, EPI_W_NOT_CONVERGED, "the iterations stopped at max_iter = %d before converging",
                         (int)EPI__P(est, EPI_HMAT_MAX_ITER));
    return EPI_OK;
}

epi_status epi_hmat_estimate(epi_hmat *est, const double *x1, const double *x2, size_t n, double H_out[9])
{
    double *buf, H[9];
    epi_status st;
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    est->has_result = 0;
    EPI_TRY(epi__hmat_check(est, x1, x2, n, H_out));
    EPI_TRY(epi__hmat_grow(est, n));
    buf = (double *)epi__alloc_array(epi__ws_allocator(&est->ws), 8 * n, sizeof(double));
    EPI_FAIL_IF(buf == NULL, &est->msg, EPI_E_NO_MEMORY, "out of memory (%lu doubles)", (unsigned long)(8 * n));
    st = epi__hmat_estimate(est, x1, x2, n, buf, H);
    epi__release(epi__ws_allocator(&est->ws), buf);
    if (st < 0)
        return st;
    memcpy(H_out, H, sizeof H);
    est->n = n;
    est->has_result = 1;
    return st;
}

epi_status epi_hmat_get_info(const epi_hmat *est, epi_hmat_info key, double *value_out)
{
    int k = (int)key - EPI_HMAT_INFO_RESIDUAL;
    if (est == NULL || value_out == NULL || k < 0 || k > EPI_HMAT_INFO_ROBUST_THRESHOLD - EPI_HMAT_INFO_RESIDUAL ||
        (k > EPI_HMAT_INFO_F0 - EPI_HMAT_INFO_RESIDUAL && k < EPI_HMAT_INFO_INLIERS - EPI_HMAT_INFO_RESIDUAL))
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    if (key == EPI_HMAT_INFO_REPROJECTION_ERROR && !est->has_reprojection)
        return EPI_E_NO_RESULT;
    if ((key == EPI_HMAT_INFO_ROBUST_SCORE || key == EPI_HMAT_INFO_ROBUST_THRESHOLD) && !est->has_robust)
        return EPI_E_NO_RESULT;
    *value_out = est->info[k];
    return EPI_OK;
}

epi_status epi_hmat_covariance(const epi_hmat *est, double cov_out[81])
{
    if (est == NULL || cov_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    memcpy(cov_out, est->cov, sizeof est->cov);
    return EPI_OK;
}

epi_status epi_hmat_inliers(const epi_hmat *est, unsigned char *mask_out, size_t n)
{
    if (est == NULL || mask_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    if (n != est->n)
        return EPI_E_INVALID_ARG;
    memcpy(mask_out, est->mask, n);
    return EPI_OK;
}
