/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The public choice between an epipolar model (F, or E with known cameras)
 * and a homography for the same correspondences, by Torr's GRIC
 * (kernels/gric.c): F and E live on a 3-dimensional manifold of the 4-D
 * correspondence space, H on a 2-dimensional one, so H wins on a plane or
 * a pure rotation, where F is not determined, and loses once enough points
 * are off the plane. The residuals are the first-order distances from each
 * manifold in pixels: the Sampson error of F (000 eq. 80) and of H's two
 * rows (hmat.h). No allocation: the criteria are summed point by point.
 */
#include "hmat.h"

epi_status epi_model_select(const double *x1, const double *x2, size_t n, const double F[9], int epipolar_dof,
                            const double H[9], double sigma, int *model_out, double gric_out[2])
{
    epi__data d;
    double h[9], gF = 0.0, gH = 0.0;
    size_t i;
    if (x1 == NULL || x2 == NULL || F == NULL || H == NULL || model_out == NULL ||
        (epipolar_dof != 5 && epipolar_dof != 7) || !(sigma > 0.0) || !isfinite(sigma))
        return EPI_E_INVALID_ARG;
    if (n < 4)
        return EPI_E_TOO_FEW_POINTS;
    if (n > ((size_t)-1) / (8 * sizeof(double)))
        return EPI_E_OVERFLOW;
    if (!epi__all_finite(x1, 2 * n) || !epi__all_finite(x2, 2 * n) || !epi__all_finite(F, 9) ||
        !epi__all_finite(H, 9))
        return EPI_E_NONFINITE;
    if (gric_out != NULL && (epi__overlaps(gric_out, 2 * sizeof(double), x1, 2 * n * sizeof(double)) ||
                             epi__overlaps(gric_out, 2 * sizeof(double), x2, 2 * n * sizeof(double)) ||
                             epi__overlaps(gric_out, 2 * sizeof(double), F, 9 * sizeof(double)) ||
                             epi__overlaps(gric_out, 2 * sizeof(double), H, 9 * sizeof(double))))
        return EPI_E_ALIASING;
    if (!(epi__norm9(F) > 0.0) || !(epi__norm9(H) > 0.0))
        return EPI_E_DEGENERATE;
    /* H's Sampson error in the centred frame of the points (px^2 either way,
     * but the frame keeps the terms of J J^T of comparable size) */
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(NULL, &d.fr, x1, x2, n, 0, 0.0, 0.0, 0.0));
    epi__hmat_from_px(&d.fr, H, h);
    for (i = 0; i < n; i++) {
        double a[3], b[3];
        epi__hmat_bases(&d, NULL, i, a, b);
        gF += epi__gric_rho(epi__sampson_px(F, x1 + 2 * i, x2 + 2 * i), sigma, 3);
        gH += epi__gric_rho(epi__hmat_sampson(h, a, b), sigma, 2);
    }
    gF += epi__gric_penalty(n, 3, epipolar_dof);
    gH += epi__gric_penalty(n, 2, 8);
    if (!isfinite(gF) || !isfinite(gH))
        return EPI_E_NUMERICAL;
    /* a tie goes to the general model */
    *model_out = gH < gF ? EPI_RECON_MODEL_HOMOGRAPHY
                         : (epipolar_dof == 7 ? EPI_RECON_MODEL_FUNDAMENTAL : EPI_RECON_MODEL_ESSENTIAL);
    if (gric_out != NULL) {
        gric_out[0] = gF;
        gric_out[1] = gH;
    }
    return EPI_OK;
}
