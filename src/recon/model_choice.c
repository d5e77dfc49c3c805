/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The choice between the epipolar model (E or F) and a homography after
 * both robust searches (robust_recon.c), by Torr's GRIC (epi_model_select)
 * over all n correspondences at the epipolar refit's noise level.
 *
 * GRIC prefers H until about a third of the correspondences are off the
 * plane, and a minority of off-plane points is what makes E accurate on a
 * plane-dominated pair. The default therefore takes H only when GRIC
 * prefers it and, besides, fewer than EPI__MC_OFF_PLANE_FRACTION (and
 * fewer than EPI__MC_OFF_PLANE_MIN) of the epipolar inliers lie off H:
 * a plane, or a rotation, with nothing else to measure the pose from.
 * Measured on real pairs (bench/realpairs, "robust reconstruction" lines)
 * with the 5-point search of epi_emat, GRIC alone answers the
 * plane-dominated Castle pairs through H and loses to E there; the guard
 * keeps E and is at least as accurate as E alone on every pair. GRIC
 * alone stays available (EPI__RECON_MS_GRIC).
 */
#include "recon.h"

#define EPI__MC_OFF_PLANE_FRACTION 0.05
#define EPI__MC_OFF_PLANE_MIN 20

int epi__recon_model_choice(const double *x1, const double *x2, size_t n, const epi__recon_searches *s, int ms,
                            double gric_out[2], int *selected_out)
{
    const int epi_model = s->dof == 5 ? EPI_RECON_MODEL_ESSENTIAL : EPI_RECON_MODEL_FUNDAMENTAL;
    double sigma = s->sigma, g[2];
    int sel;
    size_t off;
    if (!(sigma > 0.0) || !isfinite(sigma))
        sigma = s->t_used / 3.0; /* a noise-free fit: the threshold's scale */
    if (!(sigma > 0.0) || epi_model_select(x1, x2, n, s->F, s->dof, s->H, sigma, &sel, g) != EPI_OK) {
        *selected_out = -1;
        return epi_model;
    }
    gric_out[0] = g[0];
    gric_out[1] = g[1];
    *selected_out = sel;
    if (sel != EPI_RECON_MODEL_HOMOGRAPHY)
        return epi_model;
    if (ms == EPI__RECON_MS_GRIC)
        return EPI_RECON_MODEL_HOMOGRAPHY;
    off = s->m_epi > s->m_both ? s->m_epi - s->m_both : 0;
    if ((double)off < EPI__MC_OFF_PLANE_FRACTION * (double)s->m_epi && off < EPI__MC_OFF_PLANE_MIN)
        return EPI_RECON_MODEL_HOMOGRAPHY;
    return epi_model;
}
