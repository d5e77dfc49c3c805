/* SPDX-License-Identifier: BSD-3-Clause */
/* The epi_emat handle: life cycle, parameters, argument checks of the
 * estimate, and the results users read back. The pipeline itself is in
 * estimate_e.c. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "emat_handle.h"

static epi_emat *epi__emat_new(const epi__allocator *a)
{
    epi_emat *est = (epi_emat *)epi__alloc_array(a, 1, sizeof(epi_emat));
    if (est == NULL)
        return NULL;
    memset(est, 0, sizeof *est);
    est->alloc = *a;
    epi__ws_init(&est->ws, &est->alloc);
    epi__emat_param_defaults(est->param);
    return est;
}

epi_emat *epi_emat_create(void)
{
    return epi__emat_new(&epi__default_allocator);
}

epi_emat *epi_emat_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                         void (*free_fn)(void *user, void *ptr), void *user)
{
    epi__allocator a;
    if (epi__allocator_make(&a, alloc_fn, free_fn, user) < 0)
        return NULL;
    return epi__emat_new(&a);
}

void epi_emat_free(epi_emat *est)
{
    epi__allocator a;
    if (est == NULL)
        return;
    a = est->alloc;
    epi__ws_free(&est->ws);
    epi__release(&a, est->mask);
    epi__release(&a, est);
}

size_t epi_emat_memory_bound(size_t n)
{
    size_t b;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return 0;
    /* the handle, the inlier mask, the workspace */
    b = epi__size_add(sizeof(epi_emat) + n, epi__emat_ws_need(n));
    return b == SIZE_MAX ? 0 : b;
}

/* Grow the inlier mask (kept by the handle) and the workspace for n points;
 * the handle holds no result. The old blocks go first: the peak is the new
 * size only. */
static epi_status epi__emat_grow(epi_emat *est, size_t n)
{
    EPI_FAIL_IF(epi__mask_grow(&est->alloc, &est->mask, &est->mask_cap, n) < 0, &est->msg, EPI_E_NO_MEMORY,
                "out of memory (inlier mask of %zu)", n);
    EPI_FAIL_IF(epi__ws_reserve(&est->ws, epi__emat_ws_need(n)) < 0, &est->msg, EPI_E_NO_MEMORY,
                "out of memory (work arrays for %zu points)", n);
    return EPI_OK;
}

epi_status epi_emat_reserve(epi_emat *est, size_t n)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    est->has_result = 0; /* growing the mask loses the result's */
    EPI_FAIL_IF(n > SIZE_MAX / (8 * sizeof(double)), &est->msg, EPI_E_OVERFLOW,
                "n = %zu correspondences: array sizes overflow", n);
    return epi__emat_grow(est, n);
}

epi_status epi_emat_set_param(epi_emat *est, epi_emat_param p, double value)
{
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    return epi__emat_param_set(est->param, (int)p, value, &est->msg);
}

epi_status epi_emat_get_param(const epi_emat *est, epi_emat_param p, double *value_out)
{
    const int row = epi__emat_param_index((int)p);
    if (est == NULL || value_out == NULL || row < 0)
        return EPI_E_INVALID_ARG;
    *value_out = est->param[row];
    return EPI_OK;
}

/* a camera matrix: finite, last row (0, 0, 1), positive focal lengths,
 * invertible */
static epi_status epi__emat_check_camera(epi__msg *msg, const double K[9], const char *which, double Kinv[9])
{
    EPI_FAIL_IF(!epi__all_finite(K, 9), msg, EPI_E_INVALID_CAMERA, "%s contains NaN or infinity", which);
    EPI_FAIL_IF(K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0, msg, EPI_E_INVALID_CAMERA,
                "%s: last row is (%g, %g, %g), must be (0, 0, 1)", which, K[6], K[7], K[8]);
    EPI_FAIL_IF(!(K[0] > 0.0) || !(K[4] > 0.0), msg, EPI_E_INVALID_CAMERA,
                "%s: focal lengths %g, %g must be positive", which, K[0], K[4]);
    EPI_FAIL_IF(epi__emat_kinv(K, Kinv) != 0, msg, EPI_E_INVALID_CAMERA, "%s is singular", which);
    return EPI_OK;
}

epi_status epi_emat_estimate(epi_emat *est, const double *x1, const double *x2, size_t n, const double K1[9],
                             const double K2[9], double E_out[9])
{
    double Ki1[9], Ki2[9];
    const size_t pb = 2 * n * sizeof(double), eb = 9 * sizeof(double);
    epi_status st;
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    est->has_result = 0;
    EPI_FAIL_IF(x1 == NULL || x2 == NULL || K1 == NULL || K2 == NULL || E_out == NULL, &est->msg,
                EPI_E_INVALID_ARG, "x1, x2, K1, K2 and E_out must not be NULL");
    EPI_FAIL_IF(n < 5, &est->msg, EPI_E_TOO_FEW_POINTS, "need at least 5 correspondences for E, got %zu", n);
    EPI_FAIL_IF(n > SIZE_MAX / (8 * sizeof(double)), &est->msg, EPI_E_OVERFLOW,
                "n = %zu correspondences: array sizes overflow", n);
    EPI_FAIL_IF(!epi__all_finite(x1, 2 * n), &est->msg, EPI_E_NONFINITE, "x1 contains NaN or infinity");
    EPI_FAIL_IF(!epi__all_finite(x2, 2 * n), &est->msg, EPI_E_NONFINITE, "x2 contains NaN or infinity");
    EPI_TRY(epi__emat_check_camera(&est->msg, K1, "K1", Ki1));
    EPI_TRY(epi__emat_check_camera(&est->msg, K2, "K2", Ki2));
    EPI_FAIL_IF(epi__overlaps(E_out, eb, x1, pb) || epi__overlaps(E_out, eb, x2, pb) ||
                    epi__overlaps(E_out, eb, K1, eb) || epi__overlaps(E_out, eb, K2, eb),
                &est->msg, EPI_E_ALIASING, "E_out overlaps an input");
    EPI_TRY(epi__emat_grow(est, n));
    st = epi__emat_run(est, x1, x2, n, Ki1, Ki2);
    if (st < 0) {
        est->has_result = 0;
        return st;
    }
    memcpy(E_out, est->E, sizeof est->E);
    est->has_result = 1;
    return st;
}

epi_status epi_emat_pose(const epi_emat *est, double R_out[9], double t_out[3])
{
    if (est == NULL || R_out == NULL || t_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    memcpy(R_out, est->R, sizeof est->R);
    memcpy(t_out, est->t, sizeof est->t);
    return EPI_OK;
}

epi_status epi_emat_inliers(const epi_emat *est, unsigned char *mask_out, size_t n)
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

epi_status epi_emat_covariance(const epi_emat *est, double cov_out[36])
{
    if (est == NULL || cov_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result || !est->has_cov)
        return EPI_E_NO_RESULT;
    memcpy(cov_out, est->cov, sizeof est->cov);
    return EPI_OK;
}

epi_status epi_emat_get_info(const epi_emat *est, epi_emat_info key, double *value_out)
{
    const long k = (long)key - (long)EPI_EMAT_INFO_RESIDUAL;
    if (est == NULL || value_out == NULL || k < 0 || k >= EPI__EMAT_NINFO)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    *value_out = est->info[k];
    return EPI_OK;
}

const char *epi_emat_last_message(const epi_emat *est)
{
    return est == NULL ? "NULL handle" : est->msg.text;
}
