/* SPDX-License-Identifier: BSD-3-Clause */
/* epipolar reconstruct: the result block it prints, and its memory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

/* The names of enum epi_recon_model, as the Python binding spells them. */
const char *epi_cli_model_name(int model)
{
    switch (model) {
    case EPI_RECON_MODEL_FUNDAMENTAL: return "fundamental (F, focal lengths estimated)";
    case EPI_RECON_MODEL_ESSENTIAL: return "essential (known cameras)";
    case EPI_RECON_MODEL_HOMOGRAPHY: return "homography (a planar scene)";
    case EPI_RECON_MODEL_ROTATION: return "rotation (no translation)";
    default: return "unknown";
    }
}

void epi_cli_recon_result_free(epi_cli_recon_result *r)
{
    if (r == NULL)
        return;
    free(r->X);
    free(r->err);
    free(r->front);
    r->X = r->err = NULL;
    r->front = NULL;
}

void epi_cli_recon_print(FILE *f, const epi_cli_recon_result *r)
{
    size_t i;
    double rms = r->n > 0 ? sqrt(r->E / (double)r->n) : NAN, mx = 0;
    for (i = 0; i < r->n; i++)
        if (r->err[i] > mx)
            mx = r->err[i];
    fprintf(f, "F step         %s: %s, residual J = %.6g px^2, sigma = %.4g px\n",
            epi_cli_method_title((int)r->fmat_method), r->fmat_status == 0 ? "ok" : epi_status_message((int)r->fmat_status),
            r->J, r->sigma);
    fprintf(f, "Focal lengths  f1 = %.2f +- %.2f px, f2 = %.2f +- %.2f px  (%s", r->f1, r->f1_sd, r->f2, r->f2_sd,
            epi_cli_focal_name((int)r->focal_used));
    if ((int)r->focal_used != (int)r->focal_method)
        fprintf(f, ", chosen by %s", epi_cli_focal_name((int)r->focal_method));
    fprintf(f, " method; +- one standard deviation)\n");
    fprintf(f, "Rotation R     (X2 = R X1 + t; camera x right, y down, z forward)\n");
    epi_cli_print_mat(f, "               ", r->R);
    fprintf(f, "               = %.4f deg about the axis (%.4f, %.4f, %.4f)\n", r->angle, r->axis[0], r->axis[1],
            r->axis[2]);
    fprintf(f, "Translation t  (%.6f, %.6f, %.6f), |t| = %.6g%s\n", r->t[0], r->t[1], r->t[2], r->scale,
            fabs(r->scale - 1.0) < 1e-12 ? " (unit: the scale is unknown; give --baseline)" : "");
    fprintf(f, "Reprojection   E = %.6g px^2 in total, %.4g px RMS per point, %.4g px at most\n", r->E, rms,
            sqrt(mx));
    fprintf(f, "In front       %.0f of %zu points are in front of both cameras\n", r->n_front, r->n);
    fprintf(f, "Model          %s\n", epi_cli_model_name((int)r->model));
}
