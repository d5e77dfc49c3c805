/* SPDX-License-Identifier: BSD-3-Clause */
/* The KCR lower bound (000 eq. 12) on the covariance of F, for any F and points. */
#include "methods.h"

epi_status epi_kcr_bound(const double *x1, const double *x2, size_t n, const double F[9], double sigma,
                         double cov_out[81])
{
    epi__data d;
    double u[9], Vu[81], VF[81];
    EPI_TRY(epi__check_points(NULL, x1, x2, n));
    if (F == NULL || cov_out == NULL || !(sigma >= 0.0))
        return EPI_E_INVALID_ARG;
    if (!epi__all_finite(F, 9) || !isfinite(sigma))
        return EPI_E_NONFINITE;
    if (epi__overlaps(cov_out, 81 * sizeof(double), x1, 2 * n * sizeof(double)) ||
        epi__overlaps(cov_out, 81 * sizeof(double), x2, 2 * n * sizeof(double)) ||
        epi__overlaps(cov_out, 81 * sizeof(double), F, 9 * sizeof(double)))
        return EPI_E_ALIASING;
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(NULL, &d.fr, x1, x2, n, 0, 0.0, 0.0, 0.0));
    epi__frame_F_to_u(&d.fr, F, u);
    if (!(epi__norm9(u) > 0.5))
        return EPI_E_DEGENERATE;
    if (epi__cov_u(&d, u, sigma * sigma, Vu) < 0)
        return EPI_E_DEGENERATE;
    epi__frame_cov_to_F(&d.fr, u, Vu, VF);
    if (!epi__all_finite(VF, 81))
        return EPI_E_NUMERICAL;
    memcpy(cov_out, VF, sizeof VF);
    return EPI_OK;
}
