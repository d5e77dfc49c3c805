/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The noise level of the data under a hypothesis E, for the automatic
 * inlier threshold. For isotropic Gaussian pixel noise sigma the Sampson
 * distance d of an inlier is to first order N(0, sigma^2). The estimate
 * is the fixed point of
 *     sigma^2 = (S - rho T^3 / 3) / (c (n_T - rho T)),   T = 3 sigma,
 * S the sum of d^2 over the n_T points with |d| < T, rho = n_A / T the
 * density in |d| of the mismatches, assumed uniform near the epipolar
 * lines and measured on the ring T <= |d| < 2T (where inliers are rare),
 * and c = 1 - 6 phi(3) / (2 Phi(3) - 1) = 0.97334 the variance of a unit
 * Gaussian truncated at 3. Below the true sigma the core is flatter than a
 * truncated Gaussian and the iteration grows (up to sqrt(3 / c) per step);
 * above it the mismatches' share is removed, so it settles near the true
 * sigma. Below sigma the ring holds inliers and the correction would
 * remove them: it is applied only when the ring has less than a tenth of
 * the core's points (a Gaussian has 0.4 of it at T = sigma, 0.05 at
 * T = 2 sigma, 0.003 at T = 3 sigma).
 */
#include <math.h>

#include "emat.h"

#define EPI__EMAT_TRUNC3 0.97334 /* variance of N(0, 1) truncated to |d| < 3 */
#define EPI__EMAT_NOISE_ITER 50

double epi__emat_noise_level(const double *x1, const double *x2, size_t n, const double Ki1[9], const double Ki2[9],
                             const double E[9], double sigma0, int *few_out)
{
    double F[9], s = sigma0;
    int it;
    *few_out = 0;
    epi__emat_f_from_e(E, Ki1, Ki2, F);
    for (it = 0; it < EPI__EMAT_NOISE_ITER; it++) {
        const double T = 3.0 * s, T2 = T * T;
        double sum = 0.0, core = 0.0, ring = 0.0, rho, sn;
        size_t i;
        for (i = 0; i < n; i++) {
            const double d2 = epi__emat_sampson2(F, x1 + 2 * i, x2 + 2 * i);
            if (d2 < T2) {
                sum += d2;
                core += 1.0;
            } else if (d2 < 4.0 * T2) {
                ring += 1.0;
            }
        }
        if (!(core >= EPI__EMAT_NOISE_MIN_POINTS)) {
            *few_out = 1; /* too few points near the hypothesis to say more */
            return s;
        }
        rho = ring / T;
        if (ring < 0.1 * core && core - rho * T >= EPI__EMAT_NOISE_MIN_POINTS && sum - rho * T * T2 / 3.0 > 0.0) {
            core -= rho * T;
            sum -= rho * T * T2 / 3.0;
        } /* else T lies inside the inliers' bulk (the ring about as dense as the core): no correction, the
           * plain moment grows */
        sn = sqrt(sum / (EPI__EMAT_TRUNC3 * core));
        if (!isfinite(sn))
            return s;
        if (fabs(sn - s) <= 1e-4 * s) {
            s = sn;
            break;
        }
        s = sn;
    }
    return s;
}
