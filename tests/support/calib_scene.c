/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Calibrated synthetic scenes for the essential-matrix tests (calib_scene.h).
 */
#include "calib_scene.h"

#include <math.h>
#include <string.h>

const double epi_calib_K1[9] = { 820.0, 2.5, 310.0, 0.0, 790.0, 245.0, 0.0, 0.0, 1.0 };
const double epi_calib_K2[9] = { 700.0, -1.5, 330.0, 0.0, 735.0, 228.0, 0.0, 0.0, 1.0 };

/* E = [t]x R, unit norm, largest entry positive */
void epi_calib_essential(const double R[9], const double t[3], double E[9])
{
    const double T[9] = {0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0};
    double nrm = 0.0;
    int i, j, k, imax = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += T[3 * i + k] * R[3 * k + j];
            E[3 * i + j] = s;
            nrm += s * s;
        }
    nrm = sqrt(nrm);
    for (i = 0; i < 9; i++) {
        E[i] /= nrm;
        if (fabs(E[i]) > fabs(E[imax]))
            imax = i;
    }
    if (E[imax] < 0.0)
        for (i = 0; i < 9; i++)
            E[i] = -E[i];
}

/* A random calibrated configuration: rotation up to 0.6 rad, a unit
 * translation, n points at depth 2..10 in the field of view of both
 * cameras (normalised coordinates within +-1). */
void epi_calib_config(epi_synth_rng *r, size_t n, double R[9], double t[3], double *X, double *y1,
                          double *y2)
{
    double w[3], nt;
    size_t i;
    int k;
    for (k = 0; k < 3; k++)
        w[k] = 0.35 * (2.0 * epi_synth_uniform(r) - 1.0);
    epi_synth_rotation(w, R);
    for (k = 0; k < 3; k++)
        t[k] = epi_synth_gauss(r);
    nt = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (k = 0; k < 3; k++)
        t[k] /= nt;
    for (i = 0; i < n;) {
        double P[3], Q[3], z = 2.0 + 8.0 * epi_synth_uniform(r);
        P[0] = z * (2.0 * epi_synth_uniform(r) - 1.0);
        P[1] = z * (2.0 * epi_synth_uniform(r) - 1.0);
        P[2] = z;
        for (k = 0; k < 3; k++)
            Q[k] = R[3 * k] * P[0] + R[3 * k + 1] * P[1] + R[3 * k + 2] * P[2] + t[k];
        if (Q[2] < 0.5 || fabs(Q[0] / Q[2]) > 1.0 || fabs(Q[1] / Q[2]) > 1.0)
            continue;
        if (X != NULL)
            memcpy(X + 3 * i, P, sizeof P);
        y1[2 * i] = P[0] / P[2];
        y1[2 * i + 1] = P[1] / P[2];
        y2[2 * i] = Q[0] / Q[2];
        y2[2 * i + 1] = Q[1] / Q[2];
        i++;
    }
}

void epi_calib_to_pixels(const double K[9], const double *y, double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        x[2 * i] = K[0] * y[2 * i] + K[1] * y[2 * i + 1] + K[2];
        x[2 * i + 1] = K[4] * y[2 * i + 1] + K[5];
    }
}

double epi_calib_rot_err(const double A[9], const double B[9])
{
    double c = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        c += A[i] * B[i]; /* trace(A^T B) */
    c = 0.5 * (c - 1.0);
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

/* |A - B| (Frobenius): the angle from the trace bottoms out at 2e-8 */
double epi_calib_rot_dist(const double A[9], const double B[9])
{
    double d = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        d += (A[i] - B[i]) * (A[i] - B[i]);
    return sqrt(d);
}

double epi_calib_t_err(const double a[3], const double b[3])
{
    double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

/* n points, a fraction of them replaced by random mismatches, noise sigma */
void epi_calib_make(epi_calib_scene *sc, size_t n, double outliers, double sigma, uint64_t seed)
{
    epi_synth_rng r;
    size_t i;
    epi_synth_seed(&r, seed);
    sc->n = n;
    epi_calib_config(&r, n, sc->R, sc->t, NULL, sc->y1, sc->y2);
    epi_calib_to_pixels(epi_calib_K1, sc->y1, sc->X1t, n);
    epi_calib_to_pixels(epi_calib_K2, sc->y2, sc->X2t, n);
    for (i = 0; i < n; i++) {
        sc->out[i] = epi_synth_uniform(&r) < outliers;
        sc->x1[2 * i] = sc->X1t[2 * i] + sigma * epi_synth_gauss(&r);
        sc->x1[2 * i + 1] = sc->X1t[2 * i + 1] + sigma * epi_synth_gauss(&r);
        if (sc->out[i]) {
            sc->x2[2 * i] = 640.0 * epi_synth_uniform(&r);
            sc->x2[2 * i + 1] = 480.0 * epi_synth_uniform(&r);
        } else {
            sc->x2[2 * i] = sc->X2t[2 * i] + sigma * epi_synth_gauss(&r);
            sc->x2[2 * i + 1] = sc->X2t[2 * i + 1] + sigma * epi_synth_gauss(&r);
        }
    }
}
