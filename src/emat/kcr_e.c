/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The KCR lower bound of the calibrated model: for isotropic Gaussian
 * pixel noise of standard deviation sigma, the covariance of any unbiased
 * estimator of the pose (w, t) is at least sigma^2 (sum grad d_i
 * grad d_i^T)^-1 at the true pose and the true points (Kanatani's bound,
 * the calibrated form of eq. (76) of the fmat chapter: the 5 x 5 Fisher
 * matrix of the Sampson distances in the chart of refine.c, mapped to
 * (w, t) like epi_emat_covariance).
 */
#include <math.h>

#include "emat.h"

epi_status epi_emat_kcr_bound(const double *x1, const double *x2, size_t n, const double K1[9],
                              const double K2[9], const double R[9], const double t[3], double sigma,
                              double cov_out[36])
{
    epi__emat_problem pb;
    double Ki1[9], Ki2[9], cov[36], tn[3], nt;
    const size_t pbytes = 2 * n * sizeof(double), cb = 36 * sizeof(double);
    int k;
    if (x1 == NULL || x2 == NULL || K1 == NULL || K2 == NULL || R == NULL || t == NULL || cov_out == NULL ||
        !(sigma > 0.0))
        return EPI_E_INVALID_ARG;
    if (n < 5)
        return EPI_E_TOO_FEW_POINTS;
    if (n > SIZE_MAX / (8 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n) || !epi__all_finite(R, 9) ||
        !epi__all_finite(t, 3) || !isfinite(sigma))
        return EPI_E_NONFINITE;
    if (!epi__all_finite(K1, 9) || !epi__all_finite(K2, 9) || K1[6] != 0.0 || K1[7] != 0.0 || K1[8] != 1.0 ||
        K2[6] != 0.0 || K2[7] != 0.0 || K2[8] != 1.0 || !(K1[0] > 0.0) || !(K1[4] > 0.0) || !(K2[0] > 0.0) ||
        !(K2[4] > 0.0) || epi__emat_kinv(K1, Ki1) != 0 || epi__emat_kinv(K2, Ki2) != 0)
        return EPI_E_INVALID_CAMERA;
    if (epi__overlaps(cov_out, cb, x1, pbytes) || epi__overlaps(cov_out, cb, x2, pbytes) ||
        epi__overlaps(cov_out, cb, R, 9 * sizeof(double)) || epi__overlaps(cov_out, cb, t, 3 * sizeof(double)) ||
        epi__overlaps(cov_out, cb, K1, 9 * sizeof(double)) || epi__overlaps(cov_out, cb, K2, 9 * sizeof(double)))
        return EPI_E_ALIASING;
    nt = sqrt(epi__dot3(t, t));
    if (!(nt > 0.0))
        return EPI_E_DEGENERATE;
    for (k = 0; k < 3; k++)
        tn[k] = t[k] / nt;
    pb.x1 = x1; pb.x2 = x2; pb.Ki1 = Ki1; pb.Ki2 = Ki2; pb.idx = NULL; pb.tilde = NULL; pb.m = n;
    if (epi__emat_covariance(&pb, R, tn, sigma * sigma, cov) != EPI_OK)
        return EPI_E_DEGENERATE;
    for (k = 0; k < 36; k++)
        cov_out[k] = cov[k];
    return EPI_OK;
}
