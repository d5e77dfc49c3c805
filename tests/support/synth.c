/* SPDX-License-Identifier: BSD-3-Clause */
#include "synth.h"

#include <math.h>
#include <string.h>

void epi_synth_seed(epi_synth_rng *r, uint64_t seed) { r->s = seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull; }

static uint64_t epi_synth_next(epi_synth_rng *r)
{
    /* splitmix64 */
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double epi_synth_uniform(epi_synth_rng *r) { return (double)(epi_synth_next(r) >> 11) * (1.0 / 9007199254740992.0); }

double epi_synth_gauss(epi_synth_rng *r)
{
    double u1 = epi_synth_uniform(r), u2 = epi_synth_uniform(r);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

void epi_synth_rotation(const double w[3], double R[9])
{
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), k[3], c, s, v;
    if (th == 0.0) {
        memset(R, 0, 9 * sizeof(double));
        R[0] = R[4] = R[8] = 1.0;
        return;
    }
    k[0] = w[0] / th; k[1] = w[1] / th; k[2] = w[2] / th;
    c = cos(th); s = sin(th); v = 1.0 - c;
    R[0] = c + k[0] * k[0] * v;        R[1] = k[0] * k[1] * v - k[2] * s; R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s; R[4] = c + k[1] * k[1] * v;        R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s; R[7] = k[2] * k[1] * v + k[0] * s; R[8] = c + k[2] * k[2] * v;
}

void epi_synth_project(epi_synth_scene *s, const double rot[3], const double t[3])
{
    double K1i[9], K2i[9], tx[9], M[9], Ft[9], nrm = 0.0, big = 0.0;
    size_t i;
    int a, b, c;
    epi_synth_rotation(rot, s->R);
    memcpy(s->t, t, sizeof s->t);
    for (i = 0; i < s->n; i++) {
        const double *X = s->X + 3 * i;
        double Y[3];
        for (a = 0; a < 3; a++)
            Y[a] = s->R[3 * a] * X[0] + s->R[3 * a + 1] * X[1] + s->R[3 * a + 2] * X[2] + t[a];
        s->x1[2 * i] = s->pp1[0] + s->f1 * X[0] / X[2];
        s->x1[2 * i + 1] = s->pp1[1] + s->f1 * X[1] / X[2];
        s->x2[2 * i] = s->pp2[0] + s->f2 * Y[0] / Y[2];
        s->x2[2 * i + 1] = s->pp2[1] + s->f2 * Y[1] / Y[2];
    }
    /* E = [t]x R, F = K2^-T E K1^-1 */
    memset(tx, 0, sizeof tx);
    tx[1] = -t[2]; tx[2] = t[1]; tx[3] = t[2]; tx[5] = -t[0]; tx[6] = -t[1]; tx[7] = t[0];
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += tx[3 * a + c] * s->R[3 * c + b];
            s->E[3 * a + b] = acc;
        }
    memset(K1i, 0, sizeof K1i);
    K1i[0] = K1i[4] = 1.0 / s->f1; K1i[2] = -s->pp1[0] / s->f1; K1i[5] = -s->pp1[1] / s->f1; K1i[8] = 1.0;
    memset(K2i, 0, sizeof K2i);
    K2i[0] = K2i[4] = 1.0 / s->f2; K2i[2] = -s->pp2[0] / s->f2; K2i[5] = -s->pp2[1] / s->f2; K2i[8] = 1.0;
    for (a = 0; a < 3; a++) /* M = E K1^-1 */
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += s->E[3 * a + c] * K1i[3 * c + b];
            M[3 * a + b] = acc;
        }
    for (a = 0; a < 3; a++) /* F = K2^-T M */
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += K2i[3 * c + a] * M[3 * c + b];
            Ft[3 * a + b] = acc;
        }
    for (a = 0; a < 9; a++)
        nrm += Ft[a] * Ft[a];
    nrm = sqrt(nrm);
    for (a = 0; a < 9; a++) {
        s->F[a] = Ft[a] / nrm;
        if (fabs(s->F[a]) > fabs(big))
            big = s->F[a];
    }
    if (big < 0)
        for (a = 0; a < 9; a++)
            s->F[a] = -s->F[a];
}

const double epi_synth_rot2[3] = { 0.02, 0.25, 0.03 };

void epi_synth_make(epi_synth_scene *s, int kind, double f)
{
    size_t n = 0;
    int i, j;
    double rot[3], t[3], tn;
    memset(s, 0, sizeof *s);
    s->f1 = s->f2 = f;
    s->pp1[0] = s->pp1[1] = s->pp2[0] = s->pp2[1] = 300.0;
    if (kind == EPI_SYNTH_TWO_PLANES) {
        /* two planar grids meeting at a vertical edge, 10 m in front (Fig. 3) */
        for (i = 0; i < 10; i++)
            for (j = 0; j < 10; j++) {
                double u = -0.85 + 0.17 * i, v = -1.0 + 0.21 * j; /* grid coordinates */
                double *X = s->X + 3 * n;
                if (i == 5 && (j % 2))
                    continue;
                if (u < 0) { X[0] = u * 0.8; X[2] = 10.0 + u * 1.0; }
                else { X[0] = u * 0.8; X[2] = 10.0 - u * 1.0; }
                X[1] = v;
                n++;
            }
    } else if (kind == EPI_SYNTH_SPHERE) {
        /* grid on the near half of a sphere of radius 2 centred 10 m ahead (Fig. 9) */
        for (i = 0; i < 9; i++)
            for (j = 0; j < 11; j++) {
                double th = -1.2 + 0.3 * i, ph = -1.0 + 0.2 * j;
                double *X = s->X + 3 * n;
                X[0] = 2.0 * sin(th) * cos(ph);
                X[1] = 2.0 * sin(ph);
                X[2] = 10.0 - 2.0 * cos(th) * cos(ph);
                n++;
            }
    } else {
        epi_synth_rng r;
        epi_synth_seed(&r, 12345);
        for (n = 0; n < 100; n++) {
            double *X = s->X + 3 * n;
            X[0] = -2.0 + 4.0 * epi_synth_uniform(&r);
            X[1] = -2.0 + 4.0 * epi_synth_uniform(&r);
            X[2] = 8.0 + 4.0 * epi_synth_uniform(&r);
        }
    }
    s->n = n;
    /* camera 2: moved to the side and turned back towards the scene */
    memcpy(rot, epi_synth_rot2, sizeof rot);
    {
        /* centre C2 = (2.5, 0.2, 0.4) in camera-1 frame: t = -R C2 */
        double C2[3] = { 2.5, 0.2, 0.4 }, R[9];
        epi_synth_rotation(rot, R);
        for (i = 0; i < 3; i++)
            t[i] = -(R[3 * i] * C2[0] + R[3 * i + 1] * C2[1] + R[3 * i + 2] * C2[2]);
    }
    tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (i = 0; i < 3; i++)
        t[i] /= tn;
    for (i = 0; i < (int)(3 * n); i++)
        s->X[i] /= tn;
    epi_synth_project(s, rot, t);
}

void epi_synth_noisy(const epi_synth_scene *s, epi_synth_rng *r, double sigma, double *x1_out, double *x2_out)
{
    size_t i;
    for (i = 0; i < 2 * s->n; i++) {
        x1_out[i] = s->x1[i] + sigma * epi_synth_gauss(r);
        x2_out[i] = s->x2[i] + sigma * epi_synth_gauss(r);
    }
}
