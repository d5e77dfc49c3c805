/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Geometry helpers of the reconstruction fuzz targets (recon, cameras): a
 * rotation from an angle-axis vector, and the property check of a returned
 * rotation. Aborts through EPI_FZ_ASSERT (fuzz_input.h).
 */
#ifndef EPI_FUZZ_GEOMETRY_H
#define EPI_FUZZ_GEOMETRY_H

#include "fuzz_input.h"

/* Rodrigues: R = exp([w]x) */
static inline void epi_fz_rotation(const double w[3], double R[9])
{
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), k[3], c, s, v;
    if (th < 1e-300) {
        memset(R, 0, 9 * sizeof(double));
        R[0] = R[4] = R[8] = 1;
        return;
    }
    k[0] = w[0] / th; k[1] = w[1] / th; k[2] = w[2] / th;
    c = cos(th); s = sin(th); v = 1 - c;
    R[0] = c + k[0] * k[0] * v;        R[1] = k[0] * k[1] * v - k[2] * s; R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s; R[4] = c + k[1] * k[1] * v;        R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s; R[7] = k[2] * k[1] * v + k[0] * s; R[8] = c + k[2] * k[2] * v;
}

/* R finite, R R^T = I and det R = 1 within 1e-9 */
static inline void epi_fz_check_rotation(const double R[9])
{
    int i, j, k;
    double det;
    EPI_FZ_ASSERT(epi_fz_all_finite(R, 9), "R not finite");
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double d = 0;
            for (k = 0; k < 3; k++)
                d += R[3 * i + k] * R[3 * j + k];
            EPI_FZ_ASSERT(fabs(d - (i == j)) <= 1e-9, "R R^T (%d, %d) = %.17g", i, j, d);
        }
    det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) + R[2] * (R[3] * R[7] - R[4] * R[6]);
    EPI_FZ_ASSERT(fabs(det - 1) <= 1e-9, "det R = %.17g", det);
}

#endif
