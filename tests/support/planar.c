/* SPDX-License-Identifier: BSD-3-Clause */
#include "planar.h"

#include <math.h>
#include <string.h>

static void mul3(const double *A, const double *B, double *C)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

void epi_planar_make(epi_planar_scene *s, epi_synth_rng *r, size_t n, double tilt_deg, const double rot[3],
                     const double t[3], double f)
{
    const double th = tilt_deg * 3.14159265358979323846 / 180.0;
    const int rotation = t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0;
    double G[9], T[9], K1inv[9], nrm, big = 0.0;
    size_t i;
    int k, imax = 0;
    memset(s, 0, sizeof *s);
    s->n = n > 512 ? 512 : n;
    s->f = f;
    epi_synth_rotation(rot, s->R);
    memcpy(s->t, t, sizeof s->t);
    s->nrm[0] = 0.0;
    s->nrm[1] = sin(th);
    s->nrm[2] = cos(th);
    s->K1[0] = s->K1[4] = f;
    s->K1[2] = s->K1[5] = 300.0;
    s->K1[8] = 1.0;
    memcpy(s->K2, s->K1, sizeof s->K2);
    for (i = 0; i < s->n; i++) {
        double y[3], X[3], X2[3], depth;
        y[0] = (50.0 + 500.0 * epi_synth_uniform(r) - 300.0) / f;
        y[1] = (50.0 + 500.0 * epi_synth_uniform(r) - 300.0) / f;
        y[2] = 1.0;
        depth = rotation ? 1.0 + 4.0 * epi_synth_uniform(r)
                         : 1.0 / (s->nrm[0] * y[0] + s->nrm[1] * y[1] + s->nrm[2] * y[2]);
        for (k = 0; k < 3; k++)
            X[k] = depth * y[k];
        for (k = 0; k < 3; k++)
            X2[k] = s->R[3 * k] * X[0] + s->R[3 * k + 1] * X[1] + s->R[3 * k + 2] * X[2] + t[k];
        memcpy(s->X + 3 * i, X, sizeof X);
        s->x1[2 * i] = f * y[0] + 300.0;
        s->x1[2 * i + 1] = f * y[1] + 300.0;
        s->x2[2 * i] = f * X2[0] / X2[2] + 300.0;
        s->x2[2 * i + 1] = f * X2[1] / X2[2] + 300.0;
    }
    /* H = K2 (R + t n^T) K1^-1 */
    for (k = 0; k < 9; k++)
        G[k] = s->R[k] + t[k / 3] * s->nrm[k % 3];
    memset(K1inv, 0, sizeof K1inv);
    K1inv[0] = K1inv[4] = 1.0 / f;
    K1inv[2] = K1inv[5] = -300.0 / f;
    K1inv[8] = 1.0;
    mul3(G, K1inv, T);
    mul3(s->K2, T, s->H);
    nrm = 0.0;
    for (k = 0; k < 9; k++)
        nrm += s->H[k] * s->H[k];
    nrm = sqrt(nrm);
    for (k = 0; k < 9; k++) {
        s->H[k] /= nrm;
        if (fabs(s->H[k]) > big) {
            big = fabs(s->H[k]);
            imax = k;
        }
    }
    if (s->H[imax] < 0.0)
        for (k = 0; k < 9; k++)
            s->H[k] = -s->H[k];
}
