/* SPDX-License-Identifier: BSD-3-Clause */
/* The argument checks every public entry point shares: finiteness,
 * overlapping arrays, integer-valued parameters, correspondence arrays. */
#include <math.h>
#include <stdint.h>

#include "../internal.h"

int epi__all_finite(const double *v, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int epi__overlaps(const void *a, size_t na, const void *b, size_t nb)
{
    uintptr_t pa = (uintptr_t)a, pb = (uintptr_t)b;
    if (a == NULL || b == NULL || na == 0 || nb == 0)
        return 0;
    return pa < pb + nb && pb < pa + na;
}

int epi__is_integer(double v)
{
    return isfinite(v) && floor(v) == v;
}

epi_status epi__check_points(epi__msg *msg, const double *x1, const double *x2, size_t n)
{
    EPI_FAIL_IF(x1 == NULL || x2 == NULL, msg, EPI_E_INVALID_ARG, "x1 and x2 must not be NULL");
    EPI_FAIL_IF(n < 8, msg, EPI_E_TOO_FEW_POINTS, "need at least 8 correspondences, got %zu", n);
    /* 2n doubles per image, and internal buffers of up to 4n doubles */
    EPI_FAIL_IF(n > SIZE_MAX / (8 * sizeof(double)), msg, EPI_E_OVERFLOW,
                "n = %zu correspondences: array sizes overflow", n);
    EPI_FAIL_IF(!epi__all_finite(x1, 2 * n), msg, EPI_E_NONFINITE, "x1 contains NaN or infinity");
    EPI_FAIL_IF(!epi__all_finite(x2, 2 * n), msg, EPI_E_NONFINITE, "x2 contains NaN or infinity");
    return EPI_OK;
}
