/* SPDX-License-Identifier: BSD-3-Clause */
#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void epi_bench_seed(epi_bench_rng *r, uint64_t seed) { r->s = seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull; }

static uint64_t epi_bench_next(epi_bench_rng *r)
{
    /* splitmix64: small, fast, and good enough for noise */
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double epi_bench_uniform(epi_bench_rng *r) { return (double)(epi_bench_next(r) >> 11) * (1.0 / 9007199254740992.0); }

double epi_bench_gauss(epi_bench_rng *r)
{
    double u1 = epi_bench_uniform(r), u2 = epi_bench_uniform(r);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2); /* Box-Muller */
}

/* R (rows: the camera's x, y, z axes in camera-1 coordinates) of a camera
 * at C looking at P, image y pointing down as in camera 1 */
static void epi_bench_look_at(const double C[3], const double P[3], double R[9])
{
    double z[3], x[3], y[3], nz, nx;
    int a;
    for (a = 0; a < 3; a++)
        z[a] = P[a] - C[a];
    nz = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (a = 0; a < 3; a++)
        z[a] /= nz;
    /* x = N[down x z] with down = (0, 1, 0); y = z x x */
    x[0] = z[2];
    x[1] = 0.0;
    x[2] = -z[0];
    nx = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= nx;
    x[2] /= nx;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (a = 0; a < 3; a++) {
        R[a] = x[a];
        R[3 + a] = y[a];
        R[6 + a] = z[a];
    }
}

int epi_bench_scene_make(epi_bench_scene *s, size_t n, uint64_t seed)
{
    /* camera 2 to the right and above, looking at a point below the box
     * centre: the optical axes pass about 0.7 apart (a fixating pair, whose
     * axes meet, leaves the focal lengths undetermined, 001 section 4.6,
     * which the pipeline benchmark must not hit) */
    const double C2[3] = { 2.5, -1.0, 0.4 }, P2[3] = { 0.0, 0.7, 10.0 };
    double tx[9], E[9], nrm = 0.0, big = 0.0;
    epi_bench_rng r;
    size_t i;
    int a, b, c;
    memset(s, 0, sizeof *s);
    s->x1 = (double *)malloc(2 * n * sizeof(double));
    s->x2 = (double *)malloc(2 * n * sizeof(double));
    if (s->x1 == NULL || s->x2 == NULL) {
        epi_bench_scene_free(s);
        return -1;
    }
    s->n = n;
    s->f = 1200.0;
    s->pp[0] = s->pp[1] = 300.0;
    epi_bench_look_at(C2, P2, s->R);
    for (a = 0; a < 3; a++) /* camera centre C2: t = -R C2 */
        s->t[a] = -(s->R[3 * a] * C2[0] + s->R[3 * a + 1] * C2[1] + s->R[3 * a + 2] * C2[2]);
    epi_bench_seed(&r, seed);
    for (i = 0; i < n; i++) {
        double X[3], Y[3];
        X[0] = -1.6 + 3.2 * epi_bench_uniform(&r);
        X[1] = -1.6 + 3.2 * epi_bench_uniform(&r);
        X[2] = 8.0 + 4.0 * epi_bench_uniform(&r);
        for (a = 0; a < 3; a++)
            Y[a] = s->R[3 * a] * X[0] + s->R[3 * a + 1] * X[1] + s->R[3 * a + 2] * X[2] + s->t[a];
        s->x1[2 * i] = s->pp[0] + s->f * X[0] / X[2];
        s->x1[2 * i + 1] = s->pp[1] + s->f * X[1] / X[2];
        s->x2[2 * i] = s->pp[0] + s->f * Y[0] / Y[2];
        s->x2[2 * i + 1] = s->pp[1] + s->f * Y[1] / Y[2];
    }
    /* F = K^-T [t]x R K^-1 with K^-1 = [1/f 0 -px/f; 0 1/f -py/f; 0 0 1] */
    memset(tx, 0, sizeof tx);
    tx[1] = -s->t[2]; tx[2] = s->t[1]; tx[3] = s->t[2]; tx[5] = -s->t[0]; tx[6] = -s->t[1]; tx[7] = s->t[0];
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double acc = 0.0;
            for (c = 0; c < 3; c++)
                acc += tx[3 * a + c] * s->R[3 * c + b];
            E[3 * a + b] = acc;
        }
    {
        const double Ki[9] = { 1.0 / s->f, 0.0, -s->pp[0] / s->f, 0.0, 1.0 / s->f, -s->pp[1] / s->f, 0.0, 0.0, 1.0 };
        double M[9];
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                double acc = 0.0;
                for (c = 0; c < 3; c++)
                    acc += E[3 * a + c] * Ki[3 * c + b];
                M[3 * a + b] = acc;
            }
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                double acc = 0.0;
                for (c = 0; c < 3; c++)
                    acc += Ki[3 * c + a] * M[3 * c + b];
                s->F[3 * a + b] = acc;
            }
    }
    for (a = 0; a < 9; a++)
        nrm += s->F[a] * s->F[a];
    nrm = sqrt(nrm);
    for (a = 0; a < 9; a++) {
        s->F[a] /= nrm;
        if (fabs(s->F[a]) > fabs(big))
            big = s->F[a];
    }
    if (big < 0.0)
        for (a = 0; a < 9; a++)
            s->F[a] = -s->F[a];
    return 0;
}

void epi_bench_scene_free(epi_bench_scene *s)
{
    free(s->x1);
    free(s->x2);
    s->x1 = s->x2 = NULL;
    s->n = 0;
}

void epi_bench_scene_noisy(const epi_bench_scene *s, epi_bench_rng *r, double sigma, double *x1_out, double *x2_out)
{
    size_t i;
    for (i = 0; i < 2 * s->n; i++) {
        x1_out[i] = s->x1[i] + sigma * epi_bench_gauss(r);
        x2_out[i] = s->x2[i] + sigma * epi_bench_gauss(r);
    }
}
